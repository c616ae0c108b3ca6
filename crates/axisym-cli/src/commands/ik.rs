//! `axisym ik`: TCP positions to arm angles and yaw, row by row.

use crate::stream::{self, Columns, Io};
use anyhow::Result;
use axisym::ik::PathIk;
use axisym::{IkError, IkSolution, Manipulator};
use clap::builder::{EnumValueParser, PossibleValue, TypedValueParser};
use clap::error::ErrorKind;
use clap::ValueEnum;
use std::process::ExitCode;

/// The IK method of `--method` (DESIGN §2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, ValueEnum)]
pub enum Method {
    /// The fastest exact method that applies (currently semi-numerical).
    #[default]
    Auto,
    /// Semi-numerical: solve for the yaw on the coupled arm, then the other arms (paper §V-B).
    SemiNumerical,
}

/// Parses `--method` like clap's enum parser, but says "unknown method".
#[derive(Clone)]
pub struct MethodParser;

impl TypedValueParser for MethodParser {
    type Value = Method;

    fn parse_ref(
        &self,
        cmd: &clap::Command,
        arg: Option<&clap::Arg>,
        value: &std::ffi::OsStr,
    ) -> Result<Method, clap::Error> {
        EnumValueParser::<Method>::new()
            .parse_ref(cmd, arg, value)
            .map_err(|_| {
                let known = Method::value_variants()
                    .iter()
                    .filter_map(|m| m.to_possible_value())
                    .map(|p| p.get_name().to_string())
                    .collect::<Vec<_>>()
                    .join(", ");
                clap::Error::raw(
                    ErrorKind::InvalidValue,
                    format!(
                        "unknown method `{}` for `--method`; the methods are: {known}\n",
                        value.to_string_lossy()
                    ),
                )
                .with_cmd(cmd)
            })
    }

    fn possible_values(&self) -> Option<Box<dyn Iterator<Item = PossibleValue> + '_>> {
        Some(Box::new(
            Method::value_variants()
                .iter()
                .filter_map(ValueEnum::to_possible_value),
        ))
    }
}

/// A path solver for one method.
enum Solver<'m> {
    SemiNumerical(PathIk<'m>),
}

impl<'m> Solver<'m> {
    fn new(m: &'m Manipulator, method: Method) -> Self {
        match method {
            Method::Auto | Method::SemiNumerical => Solver::SemiNumerical(PathIk::new(m)),
        }
    }

    #[inline]
    fn solve(&mut self, tcp: [f64; 3]) -> Result<IkSolution, IkError> {
        match self {
            Solver::SemiNumerical(path) => path.solve(tcp),
        }
    }
}

/// Runs the inverse kinematics on every row of the input (DESIGN §4).
pub fn run(m: &Manipulator, method: Method, io: Io<'_>) -> Result<ExitCode> {
    let columns = Columns {
        input: ["x", "y", "z"],
        output: ["q1", "q2", "q3", "phi"],
    };
    let unit = if io.degrees {
        f64::to_degrees
    } else {
        std::convert::identity
    };
    let mut solver = Solver::new(m, method);
    stream::run(&io, &columns, |tcp| {
        let sol = solver.solve(tcp).map_err(|e| e.status())?;
        let [q1, q2, q3] = sol.q;
        Ok([unit(q1), unit(q2), unit(q3), unit(sol.phi)])
    })
}
