//! `axisym calibrate`: identify a robot's geometry and encoder offsets from
//! measured TCP positions, or plan where to measure (`--plan N`).
//!
//! Exit status: 0 when every row was used and the calibration succeeded, 1
//! when some rows were skipped (or dropped as outliers) and the rest
//! sufficed, or when the calibration failed (did not converge, does not fit
//! the data to the expected noise, leaves poses not measured far worse than
//! the noise: said on stderr with a hint), 2 for bad input.

use crate::csv_io;
use anyhow::{anyhow, bail, Context, Result};
use axisym::calibration::{
    self, Calibration, CalibrationError, Measurement, Options, PlanOptions, Prior, Region,
};
use axisym::{robot_file, Manipulator};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::fmt::Write as _;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// The options of `axisym calibrate`.
#[derive(clap::Args)]
pub struct Args {
    /// The nominal robot: a preset name or the path of a robot file.
    #[arg(short, long, value_name = "R")]
    pub robot: String,
    /// Measurements: CSV with columns q1,q2,q3 (joint readings) and x,y,z
    /// (the TCP measured in the base frame, m); other columns ignored.
    #[arg(value_name = "MEASUREMENTS", required_unless_present_any = ["plan", "covariance"])]
    pub input: Option<PathBuf>,
    /// The calibrated robot file (TOML), or with --plan the poses (CSV).
    #[arg(
        short,
        long,
        value_name = "OUT",
        required_unless_present = "covariance"
    )]
    pub output: Option<PathBuf>,
    /// Predict the TCP error at these poses: CSV with columns q1,q2,q3
    /// (joint readings) or x,y,z (TCP, m); written to --predict-out with
    /// the columns sigma (RMS of the predicted error, m), bound90 (90 %
    /// quantile of its length, m) and status.
    #[arg(
        long,
        value_name = "POSES.csv",
        requires = "predict_out",
        conflicts_with = "plan"
    )]
    pub predict: Option<PathBuf>,
    /// Where --predict writes (CSV).
    #[arg(long, value_name = "PRED.csv", requires = "predict")]
    pub predict_out: Option<PathBuf>,
    /// With --predict and no measurements: the report of the calibration
    /// (--report REPORT.json), whose `covariance` it predicts with; the
    /// robot (--robot) is then the calibrated file.
    #[arg(
        long,
        value_name = "REPORT.json",
        requires = "predict",
        conflicts_with = "input"
    )]
    pub covariance: Option<PathBuf>,
    /// Parameters to keep at their nominal values, comma-separated names or
    /// prefixes ending in `*`: arm1.link2.a, arm2.offset, arm3.*.
    #[arg(long, value_name = "NAMES", value_delimiter = ',')]
    pub fix: Vec<String>,
    /// Write a JSON report: residuals, parameters, gauges, observability.
    #[arg(long, value_name = "REPORT.json")]
    pub report: Option<PathBuf>,
    /// Folder for the plot of the residuals per measurement (SVG and PNG).
    #[arg(long, value_name = "DIR")]
    pub plot: Option<PathBuf>,
    /// Joint readings in degrees (input, and the --plan output).
    #[arg(long)]
    pub degrees: bool,
    /// Drop the measurement with the largest residual while it exceeds
    /// this many times the median, fitting again after each (one outlier
    /// costs one row).
    #[arg(long, value_name = "K", allow_hyphen_values = true)]
    pub outliers: Option<f64>,
    /// Fail (exit 2) on the first unusable row instead of skipping it.
    #[arg(long)]
    pub strict: bool,
    /// Plan N measurement poses instead of calibrating.
    #[arg(long, value_name = "N", value_parser = crate::bounds::plan, allow_hyphen_values = true)]
    pub plan: Option<usize>,
    /// The region, `r=MIN:MAX,z=MIN:MAX,azimuth=MIN:MAX` (m, m, degrees;
    /// any part may be left out): where --plan chooses the poses, and
    /// where calibrating predicts the accuracy. Default: the workspace box,
    /// ±90° of azimuth about home's.
    #[arg(long, value_name = "REGION", allow_hyphen_values = true)]
    pub region: Option<String>,
    /// With --plan: candidate configurations to choose from.
    #[arg(long, value_name = "N", default_value_t = 10_000, value_parser = crate::bounds::plan, allow_hyphen_values = true)]
    pub candidates: usize,
    /// The expected measurement noise, standard deviation per axis (m): a
    /// residual more than 3 times it fails the calibration.
    #[arg(
        long,
        value_name = "M",
        default_value_t = 50e-6,
        allow_hyphen_values = true
    )]
    pub noise: f64,
    /// The build tolerance of the drawing (m, one standard deviation of
    /// every length): the prior of the fit (MAP, Tikhonov toward the
    /// nominal values). 0: plain least squares, no prior.
    #[arg(
        long,
        value_name = "M",
        default_value_t = 0.5e-3,
        allow_hyphen_values = true
    )]
    pub tolerance: f64,
    /// The build tolerance of every link angle θ (degrees).
    #[arg(
        long,
        value_name = "DEG",
        default_value_t = 0.1,
        allow_hyphen_values = true
    )]
    pub tolerance_angle: f64,
}

/// Runs the command.
pub fn run(args: &Args) -> Result<ExitCode> {
    let m = crate::robot::resolve(&args.robot)?;
    if let (Some(cov), Some(poses), Some(out)) =
        (&args.covariance, &args.predict, &args.predict_out)
    {
        return super::predict::run_alone(&m, cov, poses, out, args.degrees);
    }
    let Some(output) = &args.output else {
        bail!("--output is missing (the calibrated robot file, or with --plan the poses)");
    };
    match args.plan {
        Some(n) => plan(&m, n, output, args),
        None => calibrate(&m, output, args),
    }
}

fn plan(m: &Manipulator, n: usize, output: &Path, args: &Args) -> Result<ExitCode> {
    let mut region = Region::of(m);
    if let Some(text) = &args.region {
        parse_region(text, &mut region)?;
    }
    let options = PlanOptions {
        region: Some(region),
        candidates: args.candidates,
        fix: args.fix.clone(),
        ..PlanOptions::default()
    };
    let p = calibration::plan(m, n, &options)?;
    let mut w = csv_io::writer(Some(output))?;
    let k = if args.degrees {
        180.0 / std::f64::consts::PI
    } else {
        1.0
    };
    for h in ["q1", "q2", "q3", "x", "y", "z", "phi"] {
        w.text(h)?;
    }
    w.end_row()?;
    for c in &p.configurations {
        for v in c.q {
            w.number(v * k)?;
        }
        for v in c.tcp {
            w.number(v)?;
        }
        w.number(c.phi * k)?;
        w.end_row()?;
    }
    w.flush()?;
    let o = &p.observability;
    writeln!(
        std::io::stdout(),
        "{n} poses chosen from {} candidates ({} exchanges) -> {}",
        p.candidates,
        p.exchanges,
        output.display()
    )?;
    writeln!(std::io::stdout(),
        "observability: O1 (product) {:.4e}, smallest singular value {:.4e}, noise amplification {:.4e}, condition {:.4e}",
        o.product, o.smallest, o.noise_amplification, o.condition
    )?;
    Ok(ExitCode::SUCCESS)
}

fn parse_region(text: &str, region: &mut Region) -> Result<()> {
    for part in text.split(',').filter(|p| !p.trim().is_empty()) {
        let (key, range) = part
            .split_once('=')
            .ok_or_else(|| anyhow!("--region: `{part}` is not KEY=MIN:MAX"))?;
        let (lo, hi) = range
            .split_once(':')
            .ok_or_else(|| anyhow!("--region: `{range}` is not MIN:MAX"))?;
        let lo: f64 = lo
            .trim()
            .parse()
            .with_context(|| format!("--region: `{lo}`"))?;
        let hi: f64 = hi
            .trim()
            .parse()
            .with_context(|| format!("--region: `{hi}`"))?;
        match key.trim() {
            "r" => region.r = [lo, hi],
            "z" => region.z = [lo, hi],
            "azimuth" => region.azimuth = [lo.to_radians(), hi.to_radians()],
            other => bail!("--region: unknown key `{other}` (r, z or azimuth)"),
        }
    }
    Ok(())
}

/// The measurements, and the file's line of each (from 1, the header is
/// line 1, as every command counts).
fn read_measurements(path: &Path, degrees: bool) -> Result<(Vec<Measurement>, Vec<usize>)> {
    let name = csv_io::input_name(Some(path));
    let (mut reader, lines) = csv_io::reader_with_lines(Some(path))?;
    let header = reader
        .byte_headers()
        .map_err(|e| csv_io::read_error(&name, e))?
        .clone();
    let cols = csv_io::find_columns(&name, &header, ["q1", "q2", "q3", "x", "y", "z"])?;
    let k = if degrees {
        std::f64::consts::PI / 180.0
    } else {
        1.0
    };
    let mut out = Vec::new();
    let mut numbers = Vec::new();
    let mut record = csv::ByteRecord::new();
    loop {
        match reader.read_byte_record(&mut record) {
            Ok(true) => {}
            Ok(false) => break,
            Err(e) => return Err(csv_io::read_error(&name, e)),
        }
        numbers.push(usize::try_from(lines.of(&record)).unwrap_or(usize::MAX));
        // a missing or non-numeric field becomes NaN: the library names the row
        let v = cols.map(|c| {
            record
                .get(c)
                .and_then(csv_io::parse_number)
                .unwrap_or(f64::NAN)
        });
        out.push(Measurement {
            q: [v[0] * k, v[1] * k, v[2] * k],
            tcp: [v[3], v[4], v[5]],
        });
    }
    Ok((out, numbers))
}

fn calibrate(m: &Manipulator, output: &Path, args: &Args) -> Result<ExitCode> {
    let Some(input) = &args.input else {
        bail!("the measurements file is missing");
    };
    let (rows, lines) = read_measurements(input, args.degrees)?;
    // the poses to predict at, read whole before anything is written
    let poses = args
        .predict
        .as_deref()
        .map(|p| super::predict::read(p, args.degrees))
        .transpose()?;
    let mut region = Region::of(m);
    if let Some(text) = &args.region {
        parse_region(text, &mut region)?;
    }
    if !(args.tolerance >= 0.0 && args.tolerance.is_finite()) {
        bail!("--tolerance: `{}` is not a length ≥ 0 (m)", args.tolerance);
    }
    if !(args.tolerance_angle > 0.0 && args.tolerance_angle.is_finite()) {
        bail!(
            "--tolerance-angle: `{}` is not a positive angle (degrees)",
            args.tolerance_angle
        );
    }
    if !(args.noise > 0.0 && args.noise.is_finite()) {
        bail!("--noise: `{}` is not a positive length (m)", args.noise);
    }
    let prior = (args.tolerance > 0.0).then(|| Prior {
        length: args.tolerance,
        angle: args.tolerance_angle.to_radians(),
        ..Prior::default()
    });
    let options = Options {
        fix: args.fix.clone(),
        outliers: args.outliers,
        skip_bad_rows: !args.strict,
        noise: args.noise,
        prior,
        region: Some(region),
        row_numbers: Some(lines),
        ..Options::default()
    };
    let cal = calibration::identify(m, &rows, &options).map_err(|e| {
        let hint = match &e {
            CalibrationError::TooManySkipped { .. }
            | CalibrationError::TooFewMeasurements { .. }
            | CalibrationError::Unreachable { .. } => {
                units_hint(&rows, args.degrees) + &length_hint(&rows, m)
            }
            _ => String::new(),
        };
        anyhow!(
            "{}: {e} (rows are named by their line in the file, the header is line 1){hint}",
            input.display()
        )
    })?;
    let text = robot_file::to_toml(&cal.spec);
    // the file must read back as a valid robot
    robot_file::parse(&text).map_err(|e| anyhow!("the calibrated robot file is not valid: {e}"))?;
    // the prediction, checked before anything is written
    let predictor = match (&poses, &cal.covariance) {
        (Some(_), None) => bail!(
            "--predict: no prediction without redundant measurements (the fit has no residual \
             to estimate the noise from)"
        ),
        (Some(_), Some(c)) => Some(
            c.predictor(&cal.manipulator)
                .map_err(|e| anyhow!("--predict: {e}"))?,
        ),
        _ => None,
    };
    std::fs::write(output, &text)
        .with_context(|| format!("cannot write `{}`", output.display()))?;
    let summary = summary(&cal, rows.len());
    write!(std::io::stdout(), "{summary}")?;
    writeln!(
        std::io::stdout(),
        "calibrated robot file -> {}",
        output.display()
    )?;
    let mut predictions_ok = true;
    if let (Some(p), Some(poses), Some(out)) = (&predictor, &poses, &args.predict_out) {
        let w = super::predict::write(p, poses, out)?;
        super::predict::report(&w, out)?;
        predictions_ok = w.failed == 0;
    }
    if let Some(path) = &args.report {
        std::fs::write(path, report(&cal)?)
            .with_context(|| format!("cannot write `{}`", path.display()))?;
        writeln!(std::io::stdout(), "report -> {}", path.display())?;
    }
    if let Some(dir) = &args.plot {
        std::fs::create_dir_all(dir)
            .with_context(|| format!("cannot create `{}`", dir.display()))?;
        for ext in ["svg", "png"] {
            let path = dir.join(format!("residuals.{ext}"));
            plot(&cal, &path)?;
            writeln!(std::io::stdout(), "plot -> {}", path.display())?;
        }
    }
    let mut err = std::io::stderr();
    for s in &cal.skipped {
        // the error names its row
        let _ = writeln!(err, "warning: skipped {}", s.error);
    }
    if !cal.dropped.is_empty() {
        let _ = writeln!(err, "warning: rows dropped as outliers: {:?}", cal.dropped);
    }
    if cal.failed() {
        let _ = writeln!(
            err,
            "error: the calibration failed ({} written, but do not trust it):",
            output.display()
        );
        for f in &cal.failures {
            let _ = writeln!(err, "  - {f}");
        }
    }
    Ok(
        if cal.skipped.is_empty() && cal.dropped.is_empty() && !cal.failed() && predictions_ok {
            ExitCode::SUCCESS
        } else {
            ExitCode::from(1)
        },
    )
}

/// A hint when the readings' units look wrong: with `--degrees`, values
/// that all look like radians; without it, values beyond a turn.
fn units_hint(rows: &[Measurement], degrees: bool) -> String {
    let k = if degrees {
        180.0 / std::f64::consts::PI
    } else {
        1.0
    };
    let values: Vec<f64> = rows
        .iter()
        .flat_map(|r| r.q)
        .filter(|v| v.is_finite())
        .map(|v| v * k)
        .collect();
    if values.is_empty() {
        return String::new();
    }
    let largest = values.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
    let tau = 2.0 * std::f64::consts::PI;
    if degrees && largest <= tau {
        format!(
            "; hint: every reading is within ±{largest:.3} (as given), as radians would be: \
             drop --degrees if they are radians"
        )
    } else if !degrees && largest > tau {
        format!(
            "; hint: readings up to {largest:.1} are beyond a turn in radians: add --degrees if \
             they are degrees"
        )
    } else {
        String::new()
    }
}

/// A hint when the measured TCPs look like millimetres: the farthest from
/// the base is hundreds of times the robot's size, and a thousandth of it
/// would be of that size.
fn length_hint(rows: &[Measurement], m: &Manipulator) -> String {
    let far = rows
        .iter()
        .map(|r| r.tcp.iter().map(|v| v * v).sum::<f64>().sqrt())
        .filter(|v| v.is_finite())
        .fold(0.0_f64, f64::max);
    let h = m.home().tcp;
    let size = m
        .scale()
        .max((h[0] * h[0] + h[1] * h[1] + h[2] * h[2]).sqrt());
    if far > 100.0 * size && far / 1000.0 < 10.0 * size {
        format!(
            "; hint: the measured TCPs reach {far:.1} from the base, where the robot spans about \
             {size:.3} m: are x,y,z in millimetres? They must be in metres (divide by 1000)"
        )
    } else {
        String::new()
    }
}

fn summary(cal: &Calibration, total: usize) -> String {
    let mut s = String::new();
    let (b, a) = (&cal.before, &cal.after);
    let _ = writeln!(
        s,
        "{} of {total} measurements used, {} iterations",
        a.rows.len(),
        cal.iterations
    );
    let _ = writeln!(
        s,
        "TCP error before: RMS {:.3e} m, largest {:.3e} m (row {})",
        b.rms, b.max, b.max_row
    );
    let _ = writeln!(
        s,
        "TCP error after:  RMS {:.3e} m, largest {:.3e} m (row {})",
        a.rms, a.max, a.max_row
    );
    let _ = writeln!(s, "changed parameters (value, change, std dev):");
    for e in &cal.estimates {
        let change = e.value - e.nominal;
        // below a nanometre or a nanoradian: rounding, not a change
        if !(change.abs() > 1e-9) {
            continue;
        }
        let unit = if e.name.ends_with("theta") || e.name.ends_with("offset") {
            "rad"
        } else {
            "m"
        };
        let sd = e.std_dev.map_or("-".to_string(), |v| format!("{v:.2e}"));
        let _ = writeln!(
            s,
            "  {:<18} {:>14.8} {unit}  {:>+10.3e}  ± {sd}",
            e.name, e.value, change
        );
    }
    let _ = writeln!(
        s,
        "unidentifiable directions (kept at their nominal values):"
    );
    for g in &cal.gauges {
        let _ = writeln!(s, "  {}: {}", g.name, g.description);
    }
    match &cal.predicted {
        Some(p) => {
            let _ = writeln!(
                s,
                "accuracy to expect on poses not measured (over the region, {} poses): RMS {:.3e} m \
                 (median; 80% between {:.3e} and {:.3e} m), worst pose {:.3e} m at ({:.3}, {:.3}, {:.3})",
                p.poses, p.rms, p.range[0], p.range[1], p.max, p.max_at[0], p.max_at[1], p.max_at[2]
            );
            let _ = writeln!(
                s,
                "  of which {} poses near a singularity (closer than the plan's margin): RMS {:.3e} m \
                 there, {:.3e} m over the others",
                p.near_singular, p.near_singular_rms, p.clear_rms
            );
        }
        None => {
            let _ = writeln!(
                s,
                "accuracy to expect on poses not measured: unknown (no redundant measurements)"
            );
        }
    }
    if let Some(note) = cal
        .covariance
        .as_ref()
        .and_then(super::predict::model_error_note)
    {
        let _ = writeln!(s, "{note}");
    }
    let _ = writeln!(
        s,
        "calibration: {}",
        if cal.failed() {
            "FAILED (see the errors on stderr)"
        } else {
            "ok"
        }
    );
    let o = &cal.observability;
    let _ = writeln!(
        s,
        "observability: {} identifiable, condition {:.3e}, O1 (product) {:.3e}, smallest singular value {:.3e}, noise amplification {:.3e}",
        o.singular_values.len(),
        o.condition,
        o.product,
        o.smallest,
        o.noise_amplification
    );
    s
}

fn report(cal: &Calibration) -> Result<String> {
    use serde_json::json;
    let residuals = |r: &calibration::Residuals| {
        json!({
            "rms": r.rms, "max": r.max, "max_row": r.max_row,
            "rows": r.rows, "errors": r.errors,
        })
    };
    let o = &cal.observability;
    let value = json!({
        "before": residuals(&cal.before),
        "after": residuals(&cal.after),
        "sigma": cal.sigma,
        "iterations": cal.iterations,
        "parameters": cal.estimates.iter().map(|e| json!({
            "name": e.name, "nominal": e.nominal, "value": e.value,
            "change": e.value - e.nominal, "std_dev": e.std_dev, "free": e.free,
        })).collect::<Vec<_>>(),
        "gauges": cal.gauges.iter().map(|g| json!({
            "name": g.name, "description": g.description, "components": g.components,
        })).collect::<Vec<_>>(),
        "observability": {
            "singular_values": o.singular_values,
            "condition": if o.condition.is_finite() { Some(o.condition) } else { None },
            "product": o.product, "smallest": o.smallest,
            "noise_amplification": o.noise_amplification,
        },
        "predicted": cal.predicted.map(|p| json!({
            "rms": p.rms, "range": p.range, "mean_square_root": p.mean_square_root,
            "max": p.max, "max_at": p.max_at, "poses": p.poses,
            "near_singular": p.near_singular, "near_singular_rms": p.near_singular_rms,
            "clear_rms": p.clear_rms, "model_error": p.model_error,
        })),
        "covariance": cal.covariance.as_ref().map(super::predict::covariance_json),
        "failed": cal.failed(),
        "failures": cal.failures.iter().map(|f| f.to_string()).collect::<Vec<_>>(),
        "dropped": cal.dropped,
        "skipped": cal.skipped.iter().map(|s| json!({
            "row": s.row, "reason": s.error.to_string(),
        })).collect::<Vec<_>>(),
    });
    Ok(serde_json::to_string_pretty(&value)? + "\n")
}

fn plot(cal: &Calibration, path: &Path) -> Result<()> {
    // text in the DejaVu Sans subset bundled in `assets/`: no system font
    super::draw::register_font();
    let size = (900, 500);
    match path.extension().and_then(|e| e.to_str()) {
        Some("png") => {
            let root = BitMapBackend::new(path, size).into_drawing_area();
            draw(&root, cal)?;
            root.present().map_err(|e| anyhow!("{e}"))
        }
        _ => {
            let root = SVGBackend::new(path, size).into_drawing_area();
            draw(&root, cal)?;
            root.present().map_err(|e| anyhow!("{e}"))
        }
    }
}

/// Residual |e| per measurement (µm, logarithmic), before and after.
fn draw<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, cal: &Calibration) -> Result<()> {
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow!("{e}");
    root.fill(&WHITE).map_err(e)?;
    let series = |r: &calibration::Residuals| -> Vec<(f64, f64)> {
        r.rows
            .iter()
            .zip(r.norms())
            .map(|(&row, n)| (row as f64, (n * 1e6).max(1e-3)))
            .collect()
    };
    let (before, after) = (series(&cal.before), series(&cal.after));
    let hi = before.iter().chain(&after).map(|p| p.1).fold(1.0, f64::max) * 2.0;
    let lo = before.iter().chain(&after).map(|p| p.1).fold(hi, f64::min) / 2.0;
    let n = before.iter().map(|p| p.0).fold(1.0, f64::max) + 1.0;
    let mut chart = ChartBuilder::on(root)
        .caption("TCP error per measurement", ("sans-serif", 22))
        .margin(16)
        .x_label_area_size(44)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..n, (lo..hi).log_scale())
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_desc("measurement (line in the file)")
        .y_desc("|error| (micrometres)")
        .label_style(("sans-serif", 15))
        .draw()
        .map_err(e)?;
    for (points, label, color) in [(before, "before", RED), (after, "after", BLUE)] {
        chart
            .draw_series(points.iter().map(|&p| Circle::new(p, 3, color.filled())))
            .map_err(e)?
            .label(label)
            .legend(move |(x, y)| Circle::new((x + 10, y), 3, color.filled()));
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::MiddleRight)
        .label_font(("sans-serif", 16))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(e)?;
    Ok(())
}
