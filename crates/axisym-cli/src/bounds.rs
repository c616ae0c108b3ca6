//! Sizes and counts from the command line, checked against what memory and
//! the problem allow before anything is allocated: a clear error (exit 2)
//! instead of an abort, and no silent substitute for a value out of range.

use axisym::analysis::workspace::Cell;

/// The most cells per side of `axisym workspace`'s grid: 2000² cells of
/// [`Cell`] are about 0.4 GB, with the pictures' pixels on top.
pub use axisym::analysis::workspace::MAX_RESOLUTION;
/// The most poses along r of a design region (`--samples`).
pub const MAX_SAMPLES: usize = 100_000;
/// The most rows of a design box (`--rows`).
pub const MAX_ROWS: usize = 10_000;
/// The most poses of a design region in all (`--samples` × `--rows`).
pub const MAX_REGION_POSES: usize = 1_000_000;
/// The most candidate evaluations of a design (each solves the region).
pub const MAX_EVALUATIONS: usize = 10_000_000;
/// The most starts of a design.
pub const MAX_STARTS: usize = 1024;
/// The most poses of a calibration plan (and candidates to choose from).
pub const MAX_PLAN: usize = 1_000_000;
/// The most samples of `axisym verify`'s sweep (`--step` ≥ 1.5 m / this).
pub const MAX_SWEEP_SAMPLES: usize = 1_500_000;

fn count(s: &str, lo: usize, hi: usize, what: &str) -> Result<usize, String> {
    let n: usize = s.trim().parse().map_err(|_| {
        if s.trim().parse::<f64>().is_ok_and(|v| v < 0.0) {
            format!(
                "{} is negative: must be positive, at least {lo} {what}",
                s.trim()
            )
        } else {
            format!("`{s}` is not a whole number ({what})")
        }
    })?;
    if n < lo {
        return Err(format!("{n} is too small: at least {lo} {what}"));
    }
    if n > hi {
        return Err(format!("{n} is too large: at most {hi} {what}"));
    }
    Ok(n)
}

/// `workspace --resolution N`: 2 to [`MAX_RESOLUTION`].
pub fn resolution(s: &str) -> Result<usize, String> {
    count(s, 2, usize::MAX, "cells per side").and_then(|n| {
        if n > MAX_RESOLUTION {
            let gb = |n: usize| (n as f64).powi(2) * std::mem::size_of::<Cell>() as f64 / 1e9;
            Err(format!(
                "{n} is too large: at most {MAX_RESOLUTION} cells per side ({n}² cells would \
                 need {:.0} GB of memory, {MAX_RESOLUTION}² take {:.1} GB)",
                gb(n),
                gb(MAX_RESOLUTION)
            ))
        } else {
            Ok(n)
        }
    })
}

/// `design --samples N`: 2 to [`MAX_SAMPLES`].
pub fn samples(s: &str) -> Result<usize, String> {
    count(s, 2, MAX_SAMPLES, "poses along r")
}

/// `design --rows N`: 1 to [`MAX_ROWS`].
pub fn rows(s: &str) -> Result<usize, String> {
    count(s, 1, MAX_ROWS, "rows")
}

/// `design --evaluations N`: 1 to [`MAX_EVALUATIONS`].
pub fn evaluations(s: &str) -> Result<usize, String> {
    count(s, 1, MAX_EVALUATIONS, "evaluations")
}

/// `design --starts K`: 1 to [`MAX_STARTS`].
pub fn starts(s: &str) -> Result<usize, String> {
    count(s, 1, MAX_STARTS, "starts")
}

/// `calibrate --plan N` and `--candidates N`: 1 to [`MAX_PLAN`].
pub fn plan(s: &str) -> Result<usize, String> {
    count(s, 1, MAX_PLAN, "poses")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_out_of_range_are_refused_with_the_bound() {
        assert_eq!(resolution("2"), Ok(2));
        assert_eq!(resolution("2000"), Ok(2000));
        assert!(resolution("0").unwrap_err().contains("at least 2"));
        let err = resolution("100000").unwrap_err();
        assert!(err.contains("at most 2000 cells per side"), "{err}");
        let err = resolution("-1").unwrap_err();
        assert!(err.contains("-1 is negative: must be positive"), "{err}");
        assert!(resolution("1.5")
            .unwrap_err()
            .contains("not a whole number"));
        assert!(resolution("99999999999999999999999").is_err());
        assert!(samples("1").is_err());
        assert!(rows("0").is_err());
        assert!(evaluations("0").is_err());
        assert!(starts("100000").is_err());
        assert_eq!(plan("12"), Ok(12));
    }
}
