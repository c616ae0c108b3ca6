//! The length-ratio study of the paper's §VI: for the Symmetric SCARA, the
//! quadrilateral of the coupled arm (arm 3) that gives the least yaw span,
//! at lower-arm link to upper-arm length ratios from 1.0 to 3.0.
//!
//! ```sh
//! cargo run --release -p axisym-cli --example ratio_study [OUT_DIR] [EVALUATIONS]
//! ```
//!
//! writes `OUT_DIR/ratio-study.csv`, `.md` and `.png`/`.svg` (default
//! `docs/design`, 1500 evaluations per ratio).
//!
//! For each ratio ρ = l / a the start is a Parallel Symmetric SCARA with upper
//! arms `a = 2.2 m / (1 + ρ)` and links `l = ρ a` (so the outer reach stays
//! 2.2 m), the platform joints of `symmetric-parallel`, home at x = 1.2 m,
//! every link dropping 0.6 m. The task region is the radial range that the
//! start solves at z = 0, less a tenth at each end, at z = −0.1, 0, 0.1 m
//! (a box: along one line the yaw can be made flat by many shapes). The
//! design module moves `a`, `θ`, `px`, `py` of both links of arm 3 for the
//! least yaw span, condition number at most 100. The shape measure is the
//! horizontal distance between the two upper-arm joints of arm 3 over that
//! between its two platform joints, at home: 0 is a triangle, 1 a
//! parallelogram.

use axisym::design::{parameters, DesignProblem, Optimiser, Region};
use axisym::ik::PathIk;
use axisym::{Arm, Home, Link, Manipulator, ManipulatorSpec, WorkingMode};
use plotters::prelude::*;
use std::io::Write;
use std::path::PathBuf;

const DROP: f64 = 0.6;
const HOME: [f64; 3] = [1.2, 0.0, 0.0];

/// The start for a ratio: (h, platform joint) per link, arm angles from the
/// law of cosines in each arm's mode.
fn start(ratio: f64) -> Option<ManipulatorSpec> {
    let a = 2.2 / (1.0 + ratio);
    let l = ratio * a;
    let d = (l * l - DROP * DROP).sqrt();
    let arm = |mode: WorkingMode, joints: &[(f64, f64, [f64; 2])]| -> Option<(Arm, f64)> {
        // the first link fixes the arm angle
        let (a0, _, p0) = joints[0];
        let p = [HOME[0] + p0[0], HOME[1] + p0[1]];
        let r = p[0].hypot(p[1]);
        let c = (r * r + a0 * a0 - d * d) / (2.0 * a0 * r);
        if c.abs() >= 1.0 {
            return None;
        }
        let beta = p[1].atan2(p[0]);
        let q = match mode {
            WorkingMode::Right => beta - c.acos(),
            WorkingMode::Left => beta + c.acos(),
        };
        let u0 = [a0 * q.cos(), a0 * q.sin()];
        let links = joints
            .iter()
            .enumerate()
            .map(|(i, &(ai, h, pi))| {
                // a link at ai on the same arm, parallel to the first
                let ui = [ai * q.cos(), ai * q.sin()];
                let pp = if i == 0 {
                    pi
                } else {
                    [p0[0] + ui[0] - u0[0], p0[1] + ui[1] - u0[1]]
                };
                let pf = [HOME[0] + pp[0], HOME[1] + pp[1]];
                let len = ((pf[0] - ui[0]).powi(2) + (pf[1] - ui[1]).powi(2) + DROP * DROP).sqrt();
                Link {
                    a: ai,
                    h,
                    l: len,
                    p: [pp[0], pp[1], h - DROP],
                    theta: 0.0,
                }
            })
            .collect();
        Some((
            Arm {
                mode,
                links,
                offset: 0.0,
            },
            q,
        ))
    };
    let (a1, _) = arm(
        WorkingMode::Right,
        &[(a, 0.0, [0.0, -0.129]), (a, 0.2, [0.0, -0.129])],
    )?;
    let (a2, _) = arm(
        WorkingMode::Left,
        &[(a, 0.3, [0.0, 0.129]), (a, 0.5, [0.0, 0.129])],
    )?;
    let (a3, _) = arm(
        WorkingMode::Left,
        &[(a, 0.6, [-0.21, -0.216]), (0.63 * a, 0.8, [0.0, 0.0])],
    )?;
    Some(ManipulatorSpec {
        name: format!("symmetric-ratio-{ratio:.2}"),
        description: String::new(),
        home: Home {
            tcp: HOME,
            yaw: 0.0,
            q: None,
        },
        arms: vec![a1, a2, a3],
        limits: Default::default(),
        drives: Default::default(),
        mass: None,
        stiffness: None,
    })
}

/// The radial range solved at z = 0 by continuation from home.
fn reach(m: &Manipulator) -> [f64; 2] {
    let mut out = [HOME[0], HOME[0]];
    for (k, step) in [(0, -0.005), (1, 0.005)] {
        let mut ik = PathIk::new(m);
        let mut r = HOME[0];
        while r > 0.05 && r < 5.0 && ik.solve([r, 0.0, 0.0]).is_ok() {
            out[k] = r;
            r += step;
        }
    }
    out
}

/// Horizontal |U31 − U32| over |P31 − P32| at home.
fn shape(m: &Manipulator) -> f64 {
    let h = m.home();
    let c = m.structure().coupled_arm();
    let links = &m.arms()[c].links;
    let (s, co) = h.phi.sin_cos();
    let u = |l: &Link| {
        [
            l.a * (h.q[c] + l.theta).cos(),
            l.a * (h.q[c] + l.theta).sin(),
        ]
    };
    let p = |l: &Link| [co * l.p[0] - s * l.p[1], s * l.p[0] + co * l.p[1]];
    let (u1, u2, p1, p2) = (u(&links[0]), u(&links[1]), p(&links[0]), p(&links[1]));
    (u1[0] - u2[0]).hypot(u1[1] - u2[1]) / (p1[0] - p2[0]).hypot(p1[1] - p2[1])
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let dir = PathBuf::from(args.next().unwrap_or_else(|| "docs/design".into()));
    let evaluations: usize = args.next().map_or(Ok(1500), |s| s.parse())?;
    std::fs::create_dir_all(&dir)?;
    let mut rows = Vec::new();
    for i in 0..=8 {
        let ratio = 1.0 + 0.25 * i as f64;
        let m = Manipulator::new(start(ratio).ok_or("no home for this ratio")?)?;
        let [r0, r1] = reach(&m);
        let margin = 0.1 * (r1 - r0);
        let region = Region::grid([r0 + margin, r1 - margin], [-0.1, 0.1], 41, 3);
        let mut problem = DesignProblem::new(m.clone(), region);
        problem.parameters = Some(parameters::default_parameters(&m, &[], false));
        let r = problem.solve(&Optimiser {
            evaluations,
            seed: 1,
            starts: None,
        })?;
        let (b, a) = (
            r.before.figures.ok_or("start")?,
            r.after.figures.ok_or("result")?,
        );
        let row = (
            ratio,
            r0 + margin,
            r1 - margin,
            b.yaw_span.to_degrees(),
            a.yaw_span.to_degrees(),
            shape(&m),
            shape(&r.manipulator),
            a.worst_condition,
            r.feasible(),
        );
        println!("{row:?}");
        rows.push(row);
    }
    let mut csv = std::fs::File::create(dir.join("ratio-study.csv"))?;
    writeln!(csv, "ratio,r0,r1,span_parallel_deg,span_designed_deg,shape_start,shape_designed,worst_condition,feasible")?;
    let mut md = std::fs::File::create(dir.join("ratio-study.md"))?;
    writeln!(md, "| l / a | region r (m) | yaw span, parallel | yaw span, designed | shape (0 triangle, 1 parallelogram) | worst cond |")?;
    writeln!(md, "|---|---|---|---|---|---|")?;
    for &(ratio, r0, r1, s0, s1, _, shape1, cond, feasible) in &rows {
        writeln!(
            csv,
            "{ratio},{r0:.4},{r1:.4},{s0:.4},{s1:.4},1,{shape1:.4},{cond:.2},{feasible}"
        )?;
        writeln!(
            md,
            "| {ratio:.2} | {r0:.2} … {r1:.2} | {s0:.1}° | {s1:.2}° | {shape1:.2} | {cond:.0} |"
        )?;
    }
    plot(&dir, &rows)?;
    println!("wrote {}/ratio-study.{{csv,md,png,svg}}", dir.display());
    Ok(())
}

type Row = (f64, f64, f64, f64, f64, f64, f64, f64, bool);

fn plot(dir: &std::path::Path, rows: &[Row]) -> Result<(), Box<dyn std::error::Error>> {
    static FONT: &[u8] = include_bytes!("../assets/DejaVuSans-subset.ttf");
    let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    let png = dir.join("ratio-study.png");
    let svg = dir.join("ratio-study.svg");
    draw(
        BitMapBackend::new(&png, (900, 420)).into_drawing_area(),
        rows,
    )?;
    draw(SVGBackend::new(&svg, (900, 420)).into_drawing_area(), rows)?;
    Ok(())
}

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, plotters::coord::Shift>,
    rows: &[Row],
) -> Result<(), String> {
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let shape: Vec<(f64, f64)> = rows.iter().map(|r| (r.0, r.6)).collect();
    let span: Vec<(f64, f64)> = rows.iter().map(|r| (r.0, r.4)).collect();
    let smax = span.iter().map(|p| p.1).fold(0.0_f64, f64::max).max(1.0) * 1.2;
    let hmax = shape.iter().map(|p| p.1).fold(1.2_f64, f64::max) * 1.1;
    root.fill(&WHITE).map_err(e)?;
    let (left, right) = root.split_horizontally(450);
    for (area, data, title, ylabel, ymax, colour) in [
        (
            &left,
            &shape,
            "designed shape of arm 3",
            "|U31 U32| / |P31 P32|  (0 triangle, 1 parallelogram)",
            hmax,
            RGBColor(30, 90, 200),
        ),
        (
            &right,
            &span,
            "least yaw span over the region",
            "yaw span (deg)",
            smax,
            RGBColor(0, 150, 0),
        ),
    ] {
        let mut chart = ChartBuilder::on(area)
            .caption(title, ("sans-serif", 18))
            .margin(14)
            .x_label_area_size(40)
            .y_label_area_size(56)
            .build_cartesian_2d(0.9..3.1, 0.0..ymax)
            .map_err(e)?;
        chart
            .configure_mesh()
            .x_desc("lower-arm link / upper-arm length")
            .y_desc(ylabel)
            .label_style(("sans-serif", 13))
            .draw()
            .map_err(e)?;
        chart
            .draw_series(LineSeries::new(
                data.iter().copied(),
                colour.stroke_width(2),
            ))
            .map_err(e)?;
        chart
            .draw_series(data.iter().map(|&p| Circle::new(p, 4, colour.filled())))
            .map_err(e)?;
    }
    root.present().map_err(e)?;
    Ok(())
}
