//! `axisym fk --all`: every assembly of the platform for each set of arm
//! angles, one output row per solution (elimination, no initial guess).

use crate::stream::{self, Io};
use anyhow::Result;
use axisym::fk;
use axisym::Manipulator;
use std::process::ExitCode;

/// Writes `q1,q2,q3,solution,x,y,z,phi,assembly,status`; `solution` counts
/// from 1 (home's assembly first), `assembly` is `home`, `other` (assembled
/// across a singularity from home) or `singular`. Arm angles without any
/// assembly give one row with empty fields and status `unreachable`.
pub fn run(m: &Manipulator, io: Io<'_>) -> Result<ExitCode> {
    let degrees = io.degrees;
    let header = [
        "q1", "q2", "q3", "solution", "x", "y", "z", "phi", "assembly", "status",
    ];
    stream::run_rows(&io, ["q1", "q2", "q3"], &header, |fields, q, out| {
        let q = if degrees { q.map(f64::to_radians) } else { q };
        let status = match fk::solve_all(m, q) {
            Ok(all) if !all.is_empty() => {
                for (n, s) in all.iter().enumerate() {
                    for v in fields {
                        out.maybe(v)?;
                    }
                    out.text(itoa(n + 1, &mut [0u8; 4]))?;
                    for v in s.tcp {
                        out.number(v)?;
                    }
                    out.number(if degrees { s.phi.to_degrees() } else { s.phi })?;
                    out.text(s.assembly.name())?;
                    out.text("ok")?;
                    out.end_row()?;
                }
                return Ok(Ok(()));
            }
            Ok(_) => axisym::FkError::Unreachable.status(),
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
