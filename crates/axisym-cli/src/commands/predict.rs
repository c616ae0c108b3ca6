//! `axisym calibrate --predict POSES.csv --predict-out PRED.csv`: the TCP
//! error a calibration predicts at the poses a user will use.
//!
//! The poses are joint readings (columns q1,q2,q3, radians or with
//! `--degrees` degrees) or TCPs (x,y,z, m; used when there are no q
//! columns). Every input row goes out with its columns as read, then
//! `sigma` (the RMS of the predicted 3-D TCP error, √tr Σ, m), `bound90`
//! (the 90 % quantile of its length, m) and `status` (`ok`, or why there is
//! no prediction: `unreachable`, `singular`, `invalid`, …). The covariance
//! is the calibration's just made, or with `--covariance REPORT.json` the
//! one a calibration's report keeps (`covariance` in the JSON), the robot
//! then being the calibrated file.

use crate::csv_io;
use anyhow::{anyhow, bail, Context, Result};
use axisym::calibration::{Covariance, Predictor};
use axisym::Manipulator;
use std::io::Write;
use std::path::Path;

/// What the predictions came to.
pub struct Written {
    /// Rows written.
    pub rows: usize,
    /// Rows without a prediction.
    pub failed: usize,
    /// The first of those: its line and status.
    pub first_failure: Option<(u64, &'static str)>,
}

/// The poses of a `--predict` file, read and checked whole before
/// anything is written.
pub struct Poses {
    header: csv::ByteRecord,
    records: Vec<(u64, csv::ByteRecord)>,
    cols: [usize; 3],
    joints: bool,
    unit: f64,
}

/// Reads the poses of `input`: a bad header, a row of the wrong length or
/// an unreadable file is an error here, naming the file and the line.
pub fn read(input: &Path, degrees: bool) -> Result<Poses> {
    let name = csv_io::input_name(Some(input));
    let (mut reader, lines) = csv_io::reader_with_lines(Some(input))?;
    let header = reader
        .byte_headers()
        .map_err(|e| csv_io::read_error(&name, e))?
        .clone();
    let has = |c: &str| header.iter().any(|f| f.trim_ascii() == c.as_bytes());
    let joints = has("q1") && has("q2") && has("q3");
    let cols = if joints {
        csv_io::find_columns(&name, &header, ["q1", "q2", "q3"])?
    } else if has("x") || has("y") || has("z") {
        csv_io::find_columns(&name, &header, ["x", "y", "z"])?
    } else {
        bail!(
            "{name}, line 1: --predict needs columns q1,q2,q3 (joint readings) or x,y,z (TCP, m)"
        );
    };
    let unit = if degrees && joints {
        1f64.to_radians()
    } else {
        1.0
    };
    let mut records = Vec::new();
    let mut record = csv::ByteRecord::new();
    while reader
        .read_byte_record(&mut record)
        .map_err(|e| csv_io::read_error(&name, e))?
    {
        records.push((lines.of(&record), record.clone()));
    }
    Ok(Poses {
        header,
        records,
        cols,
        joints,
        unit,
    })
}

/// Writes the predictions of `predictor` at `poses` to `output`; on a
/// write error the file is removed, not left half written.
pub fn write(predictor: &Predictor, poses: &Poses, output: &Path) -> Result<Written> {
    let result = write_rows(predictor, poses, output);
    if result.is_err() {
        let _ = std::fs::remove_file(output);
    }
    result
}

fn write_rows(predictor: &Predictor, poses: &Poses, output: &Path) -> Result<Written> {
    let mut out = csv_io::writer(Some(output))?;
    for field in poses.header.iter() {
        out.text(&String::from_utf8_lossy(field))?;
    }
    for h in ["sigma", "bound90", "status"] {
        out.text(h)?;
    }
    out.end_row()?;
    let mut written = Written {
        rows: 0,
        failed: 0,
        first_failure: None,
    };
    for (line, record) in &poses.records {
        let v = poses
            .cols
            .map(|c| csv_io::solver_value(record.get(c).and_then(csv_io::parse_number)));
        let result = if !v.iter().all(|x| x.is_finite()) {
            Err("invalid")
        } else if poses.joints {
            predictor
                .at_q(v.map(|x| x * poses.unit))
                .map_err(|e| e.status())
        } else {
            predictor.at_tcp(v).map_err(|e| e.status())
        };
        for field in record.iter() {
            out.text(&String::from_utf8_lossy(field))?;
        }
        match result {
            Ok(p) => {
                out.number(p.sigma)?;
                out.number(p.bound90)?;
                out.text("ok")?;
            }
            Err(status) => {
                out.maybe(None)?;
                out.maybe(None)?;
                out.text(status)?;
                written.failed += 1;
                written.first_failure.get_or_insert((*line, status));
            }
        }
        out.end_row()?;
        written.rows += 1;
    }
    out.flush()
        .with_context(|| format!("cannot write `{}`", output.display()))?;
    Ok(written)
}

/// Says what was written, and which rows failed, on standard output and
/// error.
pub fn report(w: &Written, output: &Path) -> Result<()> {
    writeln!(
        std::io::stdout(),
        "predicted TCP error at {} poses ({} without a prediction) -> {}",
        w.rows,
        w.failed,
        output.display()
    )?;
    if let Some((line, status)) = w.first_failure {
        let _ = writeln!(
            std::io::stderr(),
            "warning: {} poses have no prediction (first at line {line}: {status})",
            w.failed
        );
    }
    Ok(())
}

/// The line said when a prediction includes a model error.
pub fn model_error_note(c: &Covariance) -> Option<String> {
    (c.model_error > 0.0).then(|| {
        format!(
            "note: the fit's residuals ({:.3e} m per axis) exceed what the expected noise ({:.3e} \
             m, --noise) explains: a model error of {:.3e} m per axis is added to every \
             prediction",
            c.sigma, c.noise, c.model_error
        )
    })
}

/// The covariance a calibration's report keeps.
pub fn read_covariance(path: &Path) -> Result<Covariance> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("cannot read `{}`", path.display()))?;
    let json: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| anyhow!("{}: not JSON: {e}", path.display()))?;
    let c = json
        .get("covariance")
        .filter(|c| !c.is_null())
        .ok_or_else(|| {
            anyhow!(
            "{}: no `covariance` (a report of `axisym calibrate --report`, of a calibration with \
             redundant measurements)",
            path.display()
        )
        })?;
    let number = |key: &str| -> Result<f64> {
        c.get(key)
            .and_then(serde_json::Value::as_f64)
            .ok_or_else(|| anyhow!("{}: covariance.{key} is not a number", path.display()))
    };
    let parameters = c
        .get("parameters")
        .and_then(serde_json::Value::as_array)
        .and_then(|a| {
            a.iter()
                .map(|v| v.as_str().map(str::to_string))
                .collect::<Option<Vec<String>>>()
        })
        .ok_or_else(|| {
            anyhow!(
                "{}: covariance.parameters is not a list of names",
                path.display()
            )
        })?;
    let matrix = c
        .get("matrix")
        .and_then(serde_json::Value::as_array)
        .and_then(|rows| {
            let mut out = Vec::new();
            for row in rows {
                for v in row.as_array()? {
                    out.push(v.as_f64()?);
                }
            }
            Some(out)
        })
        .ok_or_else(|| {
            anyhow!(
                "{}: covariance.matrix is not a list of rows of numbers",
                path.display()
            )
        })?;
    Ok(Covariance {
        parameters,
        matrix,
        sigma: number("sigma")?,
        noise: number("noise")?,
        model_error: number("model_error")?,
    })
}

/// The covariance as the report keeps it.
pub fn covariance_json(c: &Covariance) -> serde_json::Value {
    let n = c.parameters.len();
    let rows: Vec<&[f64]> = c.matrix.chunks(n.max(1)).collect();
    serde_json::json!({
        "parameters": c.parameters,
        "matrix": rows,
        "sigma": c.sigma,
        "noise": c.noise,
        "model_error": c.model_error,
    })
}

/// `--predict` alone: the calibrated robot `m` and the covariance of
/// `--covariance`.
pub fn run_alone(
    m: &Manipulator,
    covariance: &Path,
    input: &Path,
    output: &Path,
    degrees: bool,
) -> Result<std::process::ExitCode> {
    let c = read_covariance(covariance)?;
    let predictor = c
        .predictor(m)
        .map_err(|e| anyhow!("{}: {e}", covariance.display()))?;
    let poses = read(input, degrees)?;
    if let Some(note) = model_error_note(&c) {
        writeln!(std::io::stdout(), "{note}")?;
    }
    let w = write(&predictor, &poses, output)?;
    report(&w, output)?;
    Ok(if w.failed == 0 {
        std::process::ExitCode::SUCCESS
    } else {
        std::process::ExitCode::from(1)
    })
}
