//! Query parameters, read by hand so that every refusal is a JSON
//! [`ApiError`] with a message that names the parameter: numbers must be
//! finite and within [`MAX_MAGNITUDE`], counts within their bounds, no key
//! twice, the query at most [`MAX_QUERY`] bytes.

use crate::error::ApiError;

/// The longest query string accepted (bytes).
pub const MAX_QUERY: usize = 4096;
/// The most parameters of one query.
pub const MAX_PARAMETERS: usize = 32;
/// The largest magnitude of a length (m) or an angle (rad) accepted: far
/// beyond any robot, small enough that no arithmetic on it overflows.
pub const MAX_MAGNITUDE: f64 = 1e6;

/// A request's query parameters.
#[derive(Debug, Clone, Default)]
pub struct Params {
    pairs: Vec<(String, String)>,
}

impl Params {
    /// Reads a query string (without the `?`).
    ///
    /// # Errors
    ///
    /// [`ApiError::BadRequest`] for a query longer than [`MAX_QUERY`], with
    /// more than [`MAX_PARAMETERS`] parameters, or with a key given twice.
    pub fn parse(query: Option<&str>) -> Result<Self, ApiError> {
        let query = query.unwrap_or("");
        if query.len() > MAX_QUERY {
            return Err(ApiError::BadRequest(format!(
                "the query string has {} bytes: at most {MAX_QUERY}",
                query.len()
            )));
        }
        let mut pairs: Vec<(String, String)> = Vec::new();
        for (key, value) in form_urlencoded::parse(query.as_bytes()) {
            if pairs.len() == MAX_PARAMETERS {
                return Err(ApiError::BadRequest(format!(
                    "more than {MAX_PARAMETERS} query parameters"
                )));
            }
            if pairs.iter().any(|(k, _)| *k == key) {
                return Err(ApiError::BadRequest(format!(
                    "parameter `{key}` given twice"
                )));
            }
            pairs.push((key.into_owned(), value.into_owned()));
        }
        Ok(Params { pairs })
    }

    /// The raw text of a parameter.
    pub fn text(&self, name: &str) -> Option<&str> {
        self.pairs
            .iter()
            .find(|(k, _)| k == name)
            .map(|(_, v)| v.as_str())
    }

    /// A required finite number.
    ///
    /// # Errors
    ///
    /// [`ApiError::Missing`], or [`ApiError::BadParameter`] for text that is
    /// not a number, NaN, an infinity, or a magnitude above [`MAX_MAGNITUDE`].
    pub fn number(&self, name: &'static str) -> Result<f64, ApiError> {
        self.optional_number(name)?
            .ok_or(ApiError::Missing { name })
    }

    /// An optional finite number (as [`Params::number`] when present).
    ///
    /// # Errors
    ///
    /// As [`Params::number`], except for a missing one.
    pub fn optional_number(&self, name: &'static str) -> Result<Option<f64>, ApiError> {
        let Some(text) = self.text(name) else {
            return Ok(None);
        };
        let value: f64 = text
            .trim()
            .parse()
            .map_err(|_| ApiError::parameter(name, format!("`{}` is not a number", clip(text))))?;
        if !value.is_finite() {
            return Err(ApiError::parameter(
                name,
                format!("`{}` is not a finite number", clip(text)),
            ));
        }
        if value.abs() > MAX_MAGNITUDE {
            return Err(ApiError::parameter(
                name,
                format!("{value:e} is out of range: at most {MAX_MAGNITUDE:e} in magnitude"),
            ));
        }
        Ok(Some(value))
    }

    /// A whole number in `lo..=hi`, `default` when absent; the messages are
    /// the command line's (`N is too large: at most HI WHAT`).
    ///
    /// # Errors
    ///
    /// [`ApiError::BadParameter`] for text that is not a whole number or a
    /// value outside the bounds.
    pub fn count(
        &self,
        name: &'static str,
        (lo, hi): (usize, usize),
        default: usize,
        what: &str,
    ) -> Result<usize, ApiError> {
        let Some(text) = self.text(name) else {
            return Ok(default);
        };
        let n: usize = text.trim().parse().map_err(|_| {
            ApiError::parameter(
                name,
                format!("`{}` is not a whole number ({what})", clip(text)),
            )
        })?;
        if n < lo {
            return Err(ApiError::parameter(
                name,
                format!("{n} is too small: at least {lo} {what}"),
            ));
        }
        if n > hi {
            return Err(ApiError::parameter(
                name,
                format!("{n} is too large: at most {hi} {what}"),
            ));
        }
        Ok(n)
    }

    /// A TCP from the parameters `x`, `y`, `z` (m).
    ///
    /// # Errors
    ///
    /// As [`Params::number`].
    pub fn tcp(&self) -> Result<[f64; 3], ApiError> {
        Ok([self.number("x")?, self.number("y")?, self.number("z")?])
    }

    /// Joint readings from the parameters `q1`, `q2`, `q3` (rad).
    ///
    /// # Errors
    ///
    /// As [`Params::number`].
    pub fn readings(&self) -> Result<[f64; 3], ApiError> {
        Ok([self.number("q1")?, self.number("q2")?, self.number("q3")?])
    }
}

/// At most 40 characters of a user's text, for messages.
pub fn clip(text: &str) -> String {
    let mut out: String = text.chars().take(40).collect();
    if text.chars().count() > 40 {
        out.push('…');
    }
    out
}
