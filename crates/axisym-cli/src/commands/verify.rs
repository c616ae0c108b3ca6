//! `axisym verify`: the paper's §VI verification, reproduced.
//!
//! For the Parallel Symmetric SCARA (parallel method, Fig. 5a), the
//! Quadrilateral Symmetric SCARA (tcp-at-joint, Fig. 5b) and the Triangular
//! SCARA-Tau (triangular, Fig. 5c): the radial sweep of the TCP at
//! y = z = 0, x from 0.5 to 2.0 m, solved by the semi-numerical method
//! (continuation from the previous pose) and by the analytical one, and
//! cross-checked with the numerical and polynomial methods. Prints, per
//! manipulator and method, the largest difference from semi-numerical over
//! the sweep in q1, q2, q3 and φ (degrees; the paper reports 2e-8, 7e-10 and
//! 4e-8), and writes the three plots of Fig. 5 (φ, q1, q2, q3 against x) as
//! PNG and SVG. Exit status 0 only if every pose is solved by every method
//! and every difference is below [`BOUND_DEG`].

use anyhow::{anyhow, bail, Context, Result};
use axisym::ik::{self, Method, YawSeed};
use axisym::{presets, IkSolution, Manipulator};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::io::Write;
use std::path::Path;
use std::process::ExitCode;

/// The bound on every difference (degrees): an order of magnitude below the
/// paper's best figure.
pub const BOUND_DEG: f64 = 1e-9;

/// The sweep of Fig. 5 (m).
const X_RANGE: (f64, f64) = (0.5, 2.0);

/// One panel of Fig. 5.
struct Case {
    preset: &'static str,
    method: Method,
    figure: &'static str,
    title: &'static str,
    /// The paper's largest difference (degrees).
    paper: f64,
}

const CASES: [Case; 3] = [
    Case {
        preset: "symmetric-parallel",
        method: Method::Parallel,
        figure: "fig5a",
        title: "(a) Parallel Symmetric SCARA (2/2/2)",
        paper: 2e-8,
    },
    Case {
        preset: "symmetric-quadrilateral",
        method: Method::TcpAtJoint,
        figure: "fig5b",
        title: "(b) Quadrilateral Symmetric SCARA (2/2/2)",
        paper: 7e-10,
    },
    Case {
        preset: "tau-triangular",
        method: Method::Triangular,
        figure: "fig5c",
        title: "(c) Triangular SCARA-Tau (3/2/1)",
        paper: 4e-8,
    },
];

/// The methods compared with semi-numerical: the case's analytical one,
/// then the general ones.
fn methods(case: &Case) -> [Method; 3] {
    [case.method, Method::Numerical, Method::Polynomial]
}

/// Largest differences of one method from semi-numerical over a sweep.
#[derive(Default)]
struct Worst {
    /// q1, q2, q3, φ (degrees).
    deg: [f64; 4],
    /// Poses where one of the two failed.
    failed: usize,
}

/// Runs the verification; writes the plots into `out`.
pub fn run(out: &Path, step: f64) -> Result<ExitCode> {
    let smallest = (X_RANGE.1 - X_RANGE.0) / crate::bounds::MAX_SWEEP_SAMPLES as f64;
    if !(step.is_finite() && step >= smallest && step <= X_RANGE.1 - X_RANGE.0) {
        bail!("--step must be a length in [{smallest:e}, 1.5] m, it is {step}");
    }
    std::fs::create_dir_all(out)
        .with_context(|| format!("cannot create the output folder `{}`", out.display()))?;
    let n = ((X_RANGE.1 - X_RANGE.0) / step).round() as usize;
    let xs: Vec<f64> = (0..=n)
        .map(|i| X_RANGE.0 + (X_RANGE.1 - X_RANGE.0) * i as f64 / n as f64)
        .collect();
    let mut stdout = std::io::stdout().lock();
    writeln!(
        stdout,
        "Radial sweep x = {:.1}..{:.1} m at y = z = 0, {} poses; largest difference from \
         semi-numerical (degrees), bound {BOUND_DEG:.0e}",
        X_RANGE.0,
        X_RANGE.1,
        xs.len()
    )?;
    writeln!(
        stdout,
        "{:<24} {:<13} {:>10} {:>10} {:>10} {:>10}  {:>6}  paper",
        "manipulator", "method", "q1", "q2", "q3", "phi", "failed"
    )?;
    let mut ok = true;
    let mut written = Vec::new();
    let mut spans = Vec::new();
    for case in &CASES {
        let m = presets::get(case.preset)
            .ok_or_else(|| anyhow!("the preset `{}` is missing", case.preset))?;
        let (semi, worst) = sweep(&m, case, &xs)?;
        for (method, w) in methods(case).iter().zip(&worst) {
            let within = w.failed == 0 && w.deg.iter().all(|&d| d <= BOUND_DEG);
            ok &= within;
            let paper = if *method == case.method {
                format!("{:.0e}", case.paper)
            } else {
                String::new()
            };
            let line = format!(
                "{:<24} {:<13} {:>10.1e} {:>10.1e} {:>10.1e} {:>10.1e}  {:>6}  {paper}{}",
                case.preset,
                method.name(),
                w.deg[0],
                w.deg[1],
                w.deg[2],
                w.deg[3],
                w.failed,
                if within { "" } else { "  ABOVE BOUND" }
            );
            writeln!(stdout, "{}", line.trim_end())?;
        }
        let span = yaw_span(&semi);
        spans.push(span);
        let title = format!("{}: yaw span {span:.1}°", case.title);
        for ext in ["png", "svg"] {
            let path = out.join(format!("{}-{}.{ext}", case.figure, case.preset));
            plot(&path, &title, &xs, &semi)
                .with_context(|| format!("cannot write `{}`", path.display()))?;
            written.push(path);
        }
    }
    ok &= yaw_ordering(&mut stdout, &xs, &spans)?;
    let names: Vec<String> = written.iter().map(|p| p.display().to_string()).collect();
    writeln!(stdout, "plots: {}", names.join(", "))?;
    writeln!(
        stdout,
        "{}",
        if ok {
            "verify: every difference below the bound"
        } else {
            "verify: FAILED"
        }
    )?;
    stdout.flush()?;
    Ok(if ok {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

/// The span (max − min, degrees) of the yaw along a sweep, continued along
/// it; infinite when a pose failed.
fn yaw_span(sols: &[Option<IkSolution>]) -> f64 {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut previous: Option<f64> = None;
    for sol in sols {
        let Some(s) = sol else {
            return f64::INFINITY;
        };
        let phi = previous.map_or(s.phi, |p| p + axisym::arm::wrap(s.phi - p));
        previous = Some(phi);
        lo = lo.min(phi);
        hi = hi.max(phi);
    }
    (hi - lo).to_degrees()
}

/// Prints the yaw span of each manipulator beside the paper's statement
/// (§VI) and checks the ordering: the Parallel Symmetric SCARA has the
/// largest of Fig. 5's three, the Quadrilateral variants less than the
/// Parallel ones. `spans` are those of [`CASES`], in order.
fn yaw_ordering(out: &mut impl Write, xs: &[f64], spans: &[f64]) -> Result<bool> {
    let tau = |name: &str| -> Result<f64> {
        let m = presets::get(name).ok_or_else(|| anyhow!("the preset `{name}` is missing"))?;
        let mut path = ik::PathIk::new(&m);
        let sols: Vec<Option<IkSolution>> =
            xs.iter().map(|&x| path.solve([x, 0.0, 0.0]).ok()).collect();
        Ok(yaw_span(&sols))
    };
    let (sp, sq, tt) = (spans[0], spans[1], spans[2]);
    let (tq, tp) = (tau("tau-quadrilateral")?, tau("tau-parallel")?);
    let yes = |b: bool| if b { "yes" } else { "NO" };
    let largest = sp > sq && sp > tt;
    let tau_less = tq < tp;
    writeln!(
        out,
        "Parasitic yaw on the sweep (span of φ, degrees). The paper (§VI): \"the largest variation for \
         the Parallel Symmetric SCARA\"; \"the Quadrilateral variants minimise this variation\""
    )?;
    writeln!(out, "{:<24} {:>8}", "manipulator", "span")?;
    writeln!(
        out,
        "{:<24} {sp:>7.2}°  largest of Fig. 5's three: {}",
        "symmetric-parallel",
        yes(largest)
    )?;
    writeln!(
        out,
        "{:<24} {sq:>7.2}°  below symmetric-parallel: {}",
        "symmetric-quadrilateral",
        yes(sq < sp)
    )?;
    writeln!(
        out,
        "{:<24} {tt:>7.2}°  below symmetric-parallel: {}",
        "tau-triangular",
        yes(tt < sp)
    )?;
    writeln!(
        out,
        "{:<24} {tq:>7.2}°  below tau-parallel: {}",
        "tau-quadrilateral",
        yes(tau_less)
    )?;
    writeln!(out, "{:<24} {tp:>7.2}°", "tau-parallel")?;
    let holds = largest && sq < sp && tau_less;
    writeln!(
        out,
        "yaw ordering of Fig. 5: {}",
        if holds {
            "as the paper says"
        } else {
            "NOT as the paper says"
        }
    )?;
    Ok(holds)
}

/// Solves the sweep with semi-numerical (continuation) and, from the same
/// seeds, with every compared method. Returns the semi-numerical solutions
/// (`None` where it failed) and the worst differences per method.
fn sweep(
    m: &Manipulator,
    case: &Case,
    xs: &[f64],
) -> Result<(Vec<Option<IkSolution>>, [Worst; 3])> {
    let compared = methods(case);
    for method in compared {
        method
            .resolve(m)
            .with_context(|| format!("robot `{}`", case.preset))?;
    }
    let mut worst: [Worst; 3] = Default::default();
    let mut solutions = Vec::with_capacity(xs.len());
    let mut seed = YawSeed::Reference;
    for &x in xs {
        let tcp = [x, 0.0, 0.0];
        let semi = ik::solve_with(m, tcp, Method::SemiNumerical, seed).ok();
        for (method, w) in compared.iter().zip(worst.iter_mut()) {
            match (semi, ik::solve_with(m, tcp, *method, seed)) {
                (Some(a), Ok(b)) => {
                    let d = [
                        axisym::arm::wrap(a.q[0] - b.q[0]),
                        axisym::arm::wrap(a.q[1] - b.q[1]),
                        axisym::arm::wrap(a.q[2] - b.q[2]),
                        axisym::arm::wrap(a.phi - b.phi),
                    ];
                    for (wd, di) in w.deg.iter_mut().zip(d) {
                        *wd = wd.max(di.abs().to_degrees());
                    }
                }
                _ => w.failed += 1,
            }
        }
        seed = semi.map_or(YawSeed::Reference, |s| YawSeed::Near(s.phi));
        solutions.push(semi);
    }
    Ok((solutions, worst))
}

/// Writes one panel of Fig. 5, PNG or SVG by the extension.
fn plot(path: &Path, title: &str, xs: &[f64], sols: &[Option<IkSolution>]) -> Result<()> {
    // text in the DejaVu Sans subset bundled in `assets/`: no system font
    super::draw::register_font();
    // Unwrapped along the sweep, in degrees: [φ, q1, q2, q3].
    let mut curves: [Vec<(f64, f64)>; 4] = Default::default();
    let mut previous: Option<[f64; 4]> = None;
    for (&x, sol) in xs.iter().zip(sols) {
        let Some(s) = sol else {
            previous = None;
            continue;
        };
        let mut v = [s.phi, s.q[0], s.q[1], s.q[2]];
        if let Some(p) = previous {
            for (vi, pi) in v.iter_mut().zip(p) {
                *vi = pi + axisym::arm::wrap(*vi - pi);
            }
        }
        previous = Some(v);
        for (curve, vi) in curves.iter_mut().zip(v) {
            curve.push((x, vi.to_degrees()));
        }
    }
    let (lo, hi) = curves
        .iter()
        .flatten()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &(_, y)| {
            (lo.min(y), hi.max(y))
        });
    let (lo, hi) = if lo.is_finite() {
        (lo.min(-150.0), hi.max(150.0))
    } else {
        (-150.0, 150.0)
    };
    let size = (800, 600);
    match path.extension().and_then(|e| e.to_str()) {
        Some("png") => {
            let root = BitMapBackend::new(path, size).into_drawing_area();
            draw(&root, title, &curves, (lo, hi))?;
            root.present().map_err(|e| anyhow!("{e}"))
        }
        _ => {
            let root = SVGBackend::new(path, size).into_drawing_area();
            draw(&root, title, &curves, (lo, hi))?;
            root.present().map_err(|e| anyhow!("{e}"))
        }
    }
}

/// The paper's line styles: φ thick solid green, q1 thin dashed blue, q2
/// thin solid red, q3 thick dashed black.
fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    curves: &[Vec<(f64, f64)>; 4],
    (lo, hi): (f64, f64),
) -> Result<()> {
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow!("{e}");
    root.fill(&WHITE).map_err(e)?;
    let mut chart = ChartBuilder::on(root)
        .caption(title, ("sans-serif", 22))
        .margin(16)
        .x_label_area_size(44)
        .y_label_area_size(60)
        .build_cartesian_2d(0.4..2.2, lo.floor()..hi.ceil())
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_desc("x (m)")
        .y_desc("Angles (deg.)")
        .label_style(("sans-serif", 15))
        .draw()
        .map_err(e)?;
    let green = RGBColor(0, 150, 0);
    let styles = [
        ("φ", green.stroke_width(3), false),
        ("q1", BLUE.stroke_width(1), true),
        ("q2", RED.stroke_width(1), false),
        ("q3", BLACK.stroke_width(3), true),
    ];
    for (curve, (label, style, dashed)) in curves.iter().zip(styles) {
        let series = if dashed {
            chart.draw_series(DashedLineSeries::new(curve.iter().copied(), 8, 5, style))
        } else {
            chart.draw_series(LineSeries::new(curve.iter().copied(), style))
        };
        series
            .map_err(e)?
            .label(label)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], style));
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::LowerRight)
        .label_font(("sans-serif", 16))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(e)?;
    Ok(())
}
