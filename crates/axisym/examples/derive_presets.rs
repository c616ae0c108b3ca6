//! Re-derives the joint positions of the two Quadrilateral presets with the
//! design module, and checks the yaw ordering of the paper's Fig. 5 on the
//! presets as shipped.
//!
//! ```sh
//! cargo run --release -p axisym --example derive_presets
//! ```
//!
//! Each Quadrilateral preset starts from the layout that a search for the
//! best worst-case conditioning on the radial sweep gave (written out below,
//! in the same form as `presets.rs`), and the design module moves the joints
//! of its links outside the parallelograms for the least yaw span over the
//! paper's sweep x = 0.5..2.0 m at y = z = 0, the condition number at most
//! 80 at every pose, the home pose fixed. `symmetric-quadrilateral` keeps its
//! TCP above P31 (Fig. 5b, the tcp-at-joint method). The printed joint lines,
//! rounded to 0.1 mm and 1e-4 rad, are those of `presets.rs`. The Parallel
//! and Triangular presets keep their conditioning-searched layouts.

use axisym::design::{DesignProblem, Keep, Optimiser, Region};
use axisym::{Arm, Home, Link, Manipulator, ManipulatorSpec, WorkingMode};

const DEG: f64 = std::f64::consts::PI / 180.0;
/// Drop of every link from its upper-arm joint to its platform joint (m).
const DROP: f64 = 0.6;
const HOME: [f64; 3] = [1.2, 0.0, 0.0];
/// The largest condition number allowed on the sweep: that of the
/// conditioning-searched layouts.
const MAX_CONDITION: f64 = 80.0;

/// (a, h, x, y) of a link: U at (a, h), P at (x, y, h − DROP) in M.
type J = (f64, f64, f64, f64);

/// A layout assembled at home (yaw 0): every link length from home.
fn layout(name: &str, q_deg: [f64; 3], arms: [(WorkingMode, &[J]); 3]) -> ManipulatorSpec {
    let arms = arms
        .iter()
        .zip(q_deg)
        .map(|((mode, joints), q)| Arm {
            mode: *mode,
            links: joints
                .iter()
                .map(|&(a, h, x, y)| {
                    let (s, c) = (q * DEG).sin_cos();
                    let d = [HOME[0] + x - a * c, HOME[1] + y - a * s, -DROP];
                    Link {
                        a,
                        h,
                        l: (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt(),
                        p: [x, y, h - DROP],
                        theta: 0.0,
                    }
                })
                .collect(),
            offset: 0.0,
        })
        .collect();
    ManipulatorSpec {
        name: name.to_string(),
        description: String::new(),
        home: Home {
            tcp: HOME,
            yaw: 0.0,
            q: None,
        },
        arms,
        limits: Default::default(),
        drives: Default::default(),
        mass: None,
        stiffness: None,
    }
}

use WorkingMode::{Left, Right};

/// The sweep of Fig. 5 over which the presets are compared.
fn sweep() -> Region {
    Region::sweep(0.5, 2.0, 0.0)
}

/// The yaw span (deg) of a manipulator on the sweep, solved along the path.
fn span(m: &Manipulator) -> Option<f64> {
    let paths = sweep().paths().ok()?;
    let e = axisym::design::objective::evaluate(m, &paths, &Default::default());
    e.figures
        .filter(|f| f.reachable >= 1.0)
        .map(|f| f.yaw_span.to_degrees())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let starts = [
        (
            layout(
                "symmetric-quadrilateral",
                [-74.1, 76.3, -75.3],
                [
                    (Right, &[(1.0, 0.0, 0.0, -0.121), (1.0, 0.2, 0.0, -0.121)]),
                    (Left, &[(1.0, 0.3, 0.0, 0.121), (1.0, 0.5, 0.0, 0.121)]),
                    (Right, &[(1.0, 0.6, 0.0, 0.0), (0.71, 0.8, 0.257, -0.266)]),
                ],
            ),
            vec![Keep::TcpAtJoint],
        ),
        (
            layout(
                "tau-quadrilateral",
                [-71.2, 94.3, 68.9],
                [
                    (
                        Right,
                        &[
                            (1.0, 0.0, 0.0, -0.123),
                            (1.0, 0.2, 0.0, -0.123),
                            (0.65, 0.1, -0.127, 0.254),
                        ],
                    ),
                    (Left, &[(1.0, 0.3, 0.0, 0.123), (1.0, 0.5, 0.0, 0.123)]),
                    (Left, &[(1.0, 0.6, -0.131, 0.184)]),
                ],
            ),
            vec![],
        ),
    ];
    for (spec, keep) in starts {
        let m = Manipulator::new(spec)?;
        let mut problem = DesignProblem::new(m.clone(), sweep());
        problem.keep = keep;
        problem.constraints.max_condition = Some(MAX_CONDITION);
        let optimiser = Optimiser {
            evaluations: 4000,
            seed: 1,
            starts: None,
        };
        let r = problem.solve(&optimiser)?;
        let (b, a) = (
            r.before.figures.ok_or("start not evaluated")?,
            r.after.figures.ok_or("no result")?,
        );
        println!(
            "{}: yaw span {:.2}° → {:.2}°, worst condition {:.1} → {:.1}, feasible {}",
            m.name(),
            b.yaw_span.to_degrees(),
            a.yaw_span.to_degrees(),
            b.worst_condition,
            a.worst_condition,
            r.feasible()
        );
        for (i, arm) in r.spec.arms.iter().enumerate() {
            let links: Vec<String> = arm
                .links
                .iter()
                .map(|l| {
                    format!(
                        "jt({:.4}, {:.1}, {:.4}, {:.4}, {:.4})",
                        l.a, l.h, l.theta, l.p[0], l.p[1]
                    )
                })
                .collect();
            println!("    arm {}: {}", i + 1, links.join(", "));
        }
    }
    println!("\nthe presets as shipped, yaw span on x = 0.5..2.0 m at y = z = 0:");
    let mut spans = std::collections::HashMap::new();
    for name in axisym::presets::names() {
        let m = axisym::presets::get(name).ok_or("a preset is invalid")?;
        let s = span(&m);
        println!(
            "    {name:<24} {}",
            s.map_or("not solved".into(), |s| format!("{s:.2}°"))
        );
        spans.insert(name, s.unwrap_or(f64::NAN));
    }
    let holds = spans["symmetric-quadrilateral"] < spans["symmetric-parallel"]
        && spans["tau-triangular"] < spans["symmetric-parallel"]
        && spans["tau-quadrilateral"] < spans["tau-parallel"];
    println!(
        "Fig. 5 ordering (Parallel largest, Quadrilateral below Parallel): {}",
        if holds { "holds" } else { "FAILS" }
    );
    Ok(())
}
