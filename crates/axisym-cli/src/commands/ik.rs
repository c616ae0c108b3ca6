//! `axisym ik`: TCP positions to arm angles and yaw, row by row.

use crate::stream::{self, Columns, Io};
use anyhow::{bail, Result};
use axisym::ik::{self, YawSeed};
use axisym::{IkError, IkSolution, Manipulator};
use clap::builder::{PossibleValue, TypedValueParser};
use clap::error::ErrorKind;
use std::process::ExitCode;

/// The IK method of `--method` (DESIGN §2): the library's.
pub use axisym::ik::Method;

/// Parses `--method` with the library's names; an unknown name says
/// "unknown method" and lists the methods.
#[derive(Clone)]
pub struct MethodParser;

impl TypedValueParser for MethodParser {
    type Value = Method;

    fn parse_ref(
        &self,
        cmd: &clap::Command,
        _arg: Option<&clap::Arg>,
        value: &std::ffi::OsStr,
    ) -> Result<Method, clap::Error> {
        value.to_string_lossy().parse::<Method>().map_err(|e| {
            clap::Error::raw(ErrorKind::InvalidValue, format!("{e} (for `--method`)\n"))
                .with_cmd(cmd)
        })
    }

    fn possible_values(&self) -> Option<Box<dyn Iterator<Item = PossibleValue> + '_>> {
        Some(Box::new(
            Method::ALL
                .iter()
                .map(|m| PossibleValue::new(m.name()).help(m.summary())),
        ))
    }
}

/// A path solver for one (concrete) method: continuation from the previous
/// pose's yaw, as [`axisym::ik::PathIk`]; after a failed pose the next one
/// starts again from the reference seed.
struct Solver<'m> {
    manipulator: &'m Manipulator,
    method: Method,
    previous: Option<f64>,
}

impl Solver<'_> {
    #[inline]
    fn solve(&mut self, tcp: [f64; 3]) -> Result<IkSolution, IkError> {
        let seed = self.previous.map_or(YawSeed::Reference, YawSeed::Near);
        let result = ik::solve_with(self.manipulator, tcp, self.method, seed);
        self.previous = result.as_ref().ok().map(|s| s.phi);
        result
    }
}

const COLUMNS: Columns = Columns {
    input: ["x", "y", "z"],
    output: ["q1", "q2", "q3", "phi"],
};

/// The method, resolved for the robot (an error if it does not apply).
fn resolve(m: &Manipulator, method: Method) -> Result<Method> {
    match method.resolve(m) {
        Ok(method) => Ok(method),
        Err(e) => bail!("robot `{}`: {e}", m.name()),
    }
}

/// Degrees or radians on output.
fn unit(io: &Io<'_>) -> fn(f64) -> f64 {
    if io.degrees {
        f64::to_degrees
    } else {
        std::convert::identity
    }
}

/// `--independent`: every row from the reference seed, as a single-pose
/// call would. The semi-numerical method (also for `--method auto`) solves
/// each block of rows with `axisym::batch::ik` (all cores, SIMD lanes); the
/// other methods row by row.
pub fn run_independent(m: &Manipulator, method: Method, io: Io<'_>) -> Result<ExitCode> {
    // `auto` picks the batch path: it agrees with every applicable method
    // to rounding, and is the fastest on many independent poses
    let method = if method == Method::Auto {
        Method::SemiNumerical
    } else {
        resolve(m, method)?
    };
    let unit = unit(&io);
    let row = move |r: &Result<IkSolution, IkError>| -> stream::RowResult {
        let sol = r.as_ref().map_err(IkError::status)?;
        let [q1, q2, q3] = sol.q;
        Ok([unit(q1), unit(q2), unit(q3), unit(sol.phi)])
    };
    let mut solved: Vec<Result<IkSolution, IkError>> = Vec::new();
    stream::run_blocks(&io, &COLUMNS, |inputs, results| {
        if method == Method::SemiNumerical {
            solved.clear();
            solved.resize(inputs.len(), Err(IkError::NoYaw { arm: 1 }));
            if axisym::batch::ik(m, inputs, &mut solved).is_ok() {
                for (result, r) in results.iter_mut().zip(&solved) {
                    *result = row(r);
                }
                return;
            }
        }
        for (result, &tcp) in results.iter_mut().zip(inputs) {
            *result = row(&ik::solve_with(m, tcp, method, YawSeed::Reference));
        }
    })
}

/// Runs the inverse kinematics on every row of the input (DESIGN §4). A
/// method that does not apply to the robot is an error (exit 2) before any
/// row is read.
pub fn run(m: &Manipulator, method: Method, io: Io<'_>) -> Result<ExitCode> {
    let method = resolve(m, method)?;
    let columns = COLUMNS;
    let unit = unit(&io);
    let mut solver = Solver {
        manipulator: m,
        method,
        previous: None,
    };
    stream::run(&io, &columns, |tcp| {
        let sol = solver.solve(tcp).map_err(|e| e.status())?;
        let [q1, q2, q3] = sol.q;
        Ok([unit(q1), unit(q2), unit(q3), unit(sol.phi)])
    })
}
