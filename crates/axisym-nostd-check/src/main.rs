//! Agreement of axisym's `no_std` build with its `std` build.
//!
//! `dump` writes the IK (every method that applies, and all solutions) of a
//! radial sweep and a circle on every preset, and the FK of each IK result,
//! one value a line; `compare A B TOL` reads two dumps and fails unless they
//! have the same lines, the same statuses, and every value within `TOL`
//! (radians for angles, metres for positions; angles compared modulo 2π).
//!
//! Build it once without and once with the `std` feature (see `.ci/nostd`):
//! `cargo run -p axisym-nostd-check` alone builds axisym without `std`,
//! because no other package of the workspace is selected to enable it.

use axisym::ik::{self, Method, YawSeed};
use axisym::{fk, presets};
use std::process::ExitCode;

fn poses() -> Vec<[f64; 3]> {
    let mut out = Vec::new();
    for i in 0..=150 {
        out.push([0.5 + 0.01 * f64::from(i), 0.0, 0.0]);
    }
    for i in 0..72 {
        let t = f64::from(i) * std::f64::consts::TAU / 72.0;
        out.push([1.3 * t.cos(), 1.3 * t.sin(), 0.1 * (3.0 * t).sin()]);
    }
    out
}

fn dump() {
    for name in presets::names() {
        let Some(m) = presets::get(name) else {
            println!("{name} build error");
            continue;
        };
        let methods: Vec<Method> = m.applicability().methods().collect();
        for (i, tcp) in poses().into_iter().enumerate() {
            for &method in &methods {
                let key = format!("{name} {} {i}", method.name());
                match ik::solve_with(&m, tcp, method, YawSeed::Reference) {
                    Ok(s) => {
                        println!("{key} q1 a {:?}", s.q[0]);
                        println!("{key} q2 a {:?}", s.q[1]);
                        println!("{key} q3 a {:?}", s.q[2]);
                        println!("{key} phi a {:?}", s.phi);
                        if method == Method::SemiNumerical {
                            let key = format!("{name} fk {i}");
                            match fk::solve(&m, s.q, fk::FkSeed::Home) {
                                Ok(f) => {
                                    for (k, v) in f.tcp.iter().enumerate() {
                                        println!("{key} x{k} m {v:?}");
                                    }
                                    println!("{key} phi a {:?}", f.phi);
                                }
                                Err(e) => println!("{key} status {}", e.status()),
                            }
                        }
                    }
                    Err(e) => println!("{key} status {}", e.status()),
                }
            }
            let key = format!("{name} all {i}");
            match ik::polynomial::solve_all(&m, tcp) {
                Ok(all) => {
                    println!("{key} count {}", all.len());
                    for (n, s) in all.iter().enumerate() {
                        println!("{key}.{n} phi a {:?}", s.phi);
                    }
                }
                Err(e) => println!("{key} status {}", e.status()),
            }
        }
    }
}

/// `(key, kind, value)` of a dump line: kind `a` (angle), `m` (metres), or a
/// word compared exactly.
fn parse(line: &str) -> Option<(String, String, String)> {
    let mut parts = line.rsplitn(3, ' ');
    let value = parts.next()?.to_string();
    let kind = parts.next()?.to_string();
    let key = parts.next()?.to_string();
    Some((key, kind, value))
}

fn compare(a: &str, b: &str, tol: f64) -> Result<f64, String> {
    let read = |p: &str| std::fs::read_to_string(p).map_err(|e| format!("{p}: {e}"));
    let (a, b) = (read(a)?, read(b)?);
    let (la, lb): (Vec<&str>, Vec<&str>) = (a.lines().collect(), b.lines().collect());
    if la.len() != lb.len() {
        return Err(format!("{} lines against {}", la.len(), lb.len()));
    }
    if la.is_empty() {
        return Err("empty dumps".into());
    }
    let mut worst = 0.0_f64;
    for (n, (x, y)) in la.iter().zip(&lb).enumerate() {
        let (Some((kx, tx, vx)), Some((ky, ty, vy))) = (parse(x), parse(y)) else {
            return Err(format!("line {}: unreadable", n + 1));
        };
        if kx != ky || tx != ty {
            return Err(format!("line {}: `{x}` against `{y}`", n + 1));
        }
        match tx.as_str() {
            "a" | "m" => {
                let (Ok(u), Ok(v)) = (vx.parse::<f64>(), vy.parse::<f64>()) else {
                    return Err(format!("line {}: not numbers", n + 1));
                };
                let mut d = (u - v).abs();
                if tx == "a" {
                    d = d.rem_euclid(std::f64::consts::TAU);
                    d = d.min(std::f64::consts::TAU - d);
                }
                if !(d <= tol) {
                    return Err(format!("line {}: `{x}` against `{y}` ({d:e})", n + 1));
                }
                worst = worst.max(d);
            }
            _ if vx != vy => return Err(format!("line {}: `{x}` against `{y}`", n + 1)),
            _ => {}
        }
    }
    Ok(worst)
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args
        .iter()
        .map(String::as_str)
        .collect::<Vec<_>>()
        .as_slice()
    {
        ["dump"] => {
            dump();
            ExitCode::SUCCESS
        }
        ["compare", a, b, tol] => {
            let Ok(tol) = tol.parse::<f64>() else {
                eprintln!("bad tolerance `{tol}`");
                return ExitCode::from(2);
            };
            match compare(a, b, tol) {
                Ok(worst) => {
                    println!(
                        "no_std and std builds agree: largest difference {worst:e} (bound {tol:e})"
                    );
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    eprintln!("no_std and std builds differ: {e}");
                    ExitCode::FAILURE
                }
            }
        }
        _ => {
            eprintln!("usage: axisym-nostd-check dump | compare A B TOLERANCE");
            ExitCode::from(2)
        }
    }
}
