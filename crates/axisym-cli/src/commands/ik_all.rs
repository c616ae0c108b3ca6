//! `axisym ik --all`: every IK solution of each pose, one output row per
//! solution (the polynomial solver, no initial guess).

use crate::stream::{self, Io};
use anyhow::Result;
use axisym::ik::polynomial;
use axisym::Manipulator;
use std::process::ExitCode;

/// Writes `x,y,z,solution,q1,q2,q3,phi,modes,status`; `solution` counts from
/// 1, `modes` are the arms' working modes as letters (`R`, `L`, or `M` for a
/// coupled arm whose links are in different modes). A pose without any
/// solution gives one row with status `unreachable`.
pub fn run(m: &Manipulator, io: Io<'_>) -> Result<ExitCode> {
    let unit = if io.degrees {
        f64::to_degrees
    } else {
        std::convert::identity
    };
    let header = [
        "x", "y", "z", "solution", "q1", "q2", "q3", "phi", "modes", "status",
    ];
    stream::run_rows(&io, ["x", "y", "z"], &header, |fields, tcp, out| {
        let status = match polynomial::solve_all(m, tcp) {
            Ok(all) if !all.is_empty() => {
                let mut letters = [0u8; 3];
                for (n, s) in all.iter().enumerate() {
                    for v in fields {
                        out.maybe(v)?;
                    }
                    out.text(itoa(n + 1, &mut [0u8; 4]))?;
                    for v in s.q {
                        out.number(unit(v))?;
                    }
                    out.number(unit(s.phi))?;
                    for (l, mode) in letters.iter_mut().zip(s.modes) {
                        *l = mode.letter() as u8;
                    }
                    out.text(std::str::from_utf8(&letters).unwrap_or("???"))?;
                    out.text("ok")?;
                    out.end_row()?;
                }
                return Ok(Ok(()));
            }
            Ok(_) => "unreachable",
            Err(e) => e.status(),
        };
        for v in fields {
            out.maybe(v)?;
        }
        for _ in 0..6 {
            out.maybe(None)?;
        }
        out.text(status)?;
        out.end_row()?;
        Ok(Err(status))
    })
}

/// Formats a small count without allocating.
fn itoa(n: usize, buf: &mut [u8; 4]) -> &str {
    let mut n = n.min(9999);
    let mut i = buf.len();
    loop {
        i -= 1;
        buf[i] = b'0' + (n % 10) as u8;
        n /= 10;
        if n == 0 {
            break;
        }
    }
    std::str::from_utf8(&buf[i..]).unwrap_or("0")
}
