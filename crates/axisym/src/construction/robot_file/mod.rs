//! Robot files: the TOML format of DESIGN §4, read with serde.
//!
//! Parsing text is not I/O: the caller reads the file (the command line
//! does) and passes its text; errors carry the line, column and field, and
//! the caller adds the file name.
//!
//! | file | what |
//! |---|---|
//! | `mod.rs` | [`parse`], [`parse_spec`], [`RobotFileError`]: text to a validated manipulator, errors with line, column and field |
//! | `document.rs` | the file's tables as serde reads them, with their spans, and the plain description they give |
//! | `locate.rs` | where in the file a [`ModelError`] (or a value of the wrong type) points: the span and the field's path |
//! | `write.rs` | [`to_toml`]: a description written back as a robot file |
//!
//! ```
//! let text = axisym::robot_file::to_toml(&axisym::presets::spec("tau-triangular").unwrap());
//! let m = axisym::robot_file::parse(&text).unwrap();
//! assert_eq!(m.name(), "tau-triangular");
//! ```

mod document;
mod locate;
mod write;

pub use write::to_toml;

use crate::construction::rehome;
use crate::manipulator::Manipulator;
use crate::model::error::ModelError;
use crate::model::spec::ManipulatorSpec;
use core::ops::Range;
use document::FileDoc;

/// Why a robot file was rejected, with where.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("line {line}, column {column}: {field}{sep}{message}", sep = if field.is_empty() { "" } else { ": " })]
#[non_exhaustive]
pub struct RobotFileError {
    /// Line (from 1).
    pub line: usize,
    /// Column (from 1).
    pub column: usize,
    /// The field, as a TOML path (`arm[1].link[2].l`), or empty when the
    /// error is not about one field.
    pub field: String,
    /// What is wrong.
    pub message: String,
    /// The model error behind it, when the file parsed but the manipulator is
    /// not valid.
    pub model: Option<ModelError>,
}

fn position(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before
        .rfind('\n')
        .map_or(before.len(), |n| before.len() - n - 1)
        + 1;
    (line, column)
}

fn error_at(text: &str, span: Range<usize>, field: String, message: String) -> RobotFileError {
    let (line, column) = position(text, span.start);
    RobotFileError {
        line,
        column,
        field,
        message,
        model: None,
    }
}

/// Parses a robot file's text into a plain description (not yet validated).
///
/// # Errors
///
/// A [`RobotFileError`] for TOML syntax, a missing or unknown field, or a
/// value of the wrong type.
pub fn parse_spec(text: &str) -> Result<ManipulatorSpec, RobotFileError> {
    let doc = parse_doc(text)?;
    resolved(text, &doc)
}

/// The description, with home found from the readings `q` where the file
/// gives them without a full pose (`tcp` or `yaw` missing).
fn resolved(text: &str, doc: &FileDoc) -> Result<ManipulatorSpec, RobotFileError> {
    let mut spec = document::to_spec(doc);
    let home = doc.home.get_ref();
    let missing = |field: &str| {
        error_at(
            text,
            doc.home.span(),
            "home".into(),
            format!("missing field `{field}` (give `tcp` and `yaw`, or the readings `q`)"),
        )
    };
    match home.q {
        None if home.tcp.is_none() => return Err(missing("tcp")),
        None if home.yaw.is_none() => return Err(missing("yaw")),
        Some(_) if home.tcp.is_none() || home.yaw.is_none() => {
            let q = spec.home.q.unwrap_or_default();
            let tcp = home.tcp.as_ref().map(|t| *t.get_ref());
            let yaw = home.yaw.as_ref().map(|y| *y.get_ref());
            spec.home = rehome::from_readings(&spec, q, tcp, yaw)
                .map_err(|model| model_error(text, doc, model))?;
        }
        _ => {}
    }
    Ok(spec)
}

fn model_error(text: &str, doc: &FileDoc, model: ModelError) -> RobotFileError {
    let (span, field) = locate::locate(doc, &model);
    let mut err = error_at(text, span, field, model.to_string());
    err.model = Some(model);
    err
}

fn parse_doc(text: &str) -> Result<FileDoc, RobotFileError> {
    toml::from_str::<FileDoc>(text).map_err(|e| {
        let span = e.span().unwrap_or(0..0);
        let field = locate::field_at(text, span.start);
        error_at(text, span, field, e.message().trim().to_string())
    })
}

/// Parses and validates a robot file.
///
/// ```
/// let bad = axisym::robot_file::to_toml(&axisym::presets::spec("tau-triangular").unwrap())
///     .replacen("l = ", "l = -", 1);
/// let err = axisym::robot_file::parse(&bad).unwrap_err();
/// assert_eq!(err.field, "arm[1].link[1].l");
/// assert!(err.message.contains("must be positive"));
/// ```
///
/// # Errors
///
/// A [`RobotFileError`] naming the line, column and field, with the
/// [`ModelError`] when the file is well-formed but the manipulator invalid.
pub fn parse(text: &str) -> Result<Manipulator, RobotFileError> {
    let doc = parse_doc(text)?;
    let spec = resolved(text, &doc)?;
    Manipulator::new(spec).map_err(|model| model_error(text, &doc, model))
}

#[cfg(test)]
mod tests;
