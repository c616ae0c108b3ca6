//! Inverse kinematics: the TCP position (x, y, z) gives the arm angles
//! q1, q2, q3 and the parasitic yaw φ.
//!
//! Once φ is known every arm is an [arm sub-problem](crate::arm). The
//! methods differ in how they find φ; each lives in its own module.
//! [`semi_numerical`] always applies (paper §V-B).
//!
//! Inside, in layers: `root_selection` (from a root of the coupled arm's
//! equation to a solution, and the fallback over every root) and
//! `analytical` (what the closed-form methods share) sit below the methods;
//! `dispatch` ([`solve_with`]) sits above them.

mod analytical;
mod dispatch;
pub mod lanes;
pub mod numerical;
pub mod parallel;
pub mod polynomial;
mod root_selection;
pub mod semi_numerical;
pub mod tcp_at_joint;
pub mod triangular;

pub use crate::model::method::{Method, UnknownMethod};
pub use crate::model::solution::{IkSolution, YawSeed};
pub use dispatch::solve_with;

use crate::manipulator::Manipulator;
use crate::model::error::IkError;

/// Solves the inverse kinematics of one pose with the semi-numerical method
/// from the reference seed. See [`semi_numerical::solve`] for seeds.
///
/// ```
/// let m = axisym::presets::get("tau-triangular").unwrap();
/// let sol = axisym::ik::solve(&m, [1.0, 0.2, 0.1]).unwrap();
/// assert!(m.max_closure_error(sol.q, [1.0, 0.2, 0.1], sol.phi) < 1e-12);
/// ```
///
/// # Errors
///
/// [`IkError`]: out of reach, singular, or a non-finite input.
pub fn solve(m: &Manipulator, tcp: [f64; 3]) -> Result<IkSolution, IkError> {
    semi_numerical::solve(m, tcp, YawSeed::Reference)
}

/// Inverse kinematics along a path: each pose is seeded with the previous
/// pose's yaw (continuation); after a failed pose the next one starts again
/// from the reference seed. The tracker is the per-call state; the
/// manipulator stays untouched.
///
/// ```
/// let m = axisym::presets::get("symmetric-parallel").unwrap();
/// let mut path = axisym::ik::PathIk::new(&m);
/// for i in 0..10 {
///     let tcp = [0.8 + 0.1 * i as f64, 0.0, 0.0];
///     let sol = path.solve(tcp).unwrap();
///     assert!(m.max_closure_error(sol.q, tcp, sol.phi) < 1e-12);
/// }
/// ```
#[derive(Debug, Clone)]
pub struct PathIk<'m> {
    manipulator: &'m Manipulator,
    previous: Option<f64>,
}

impl<'m> PathIk<'m> {
    /// A tracker that starts from the reference seed.
    pub fn new(manipulator: &'m Manipulator) -> Self {
        PathIk {
            manipulator,
            previous: None,
        }
    }

    /// Solves the next pose of the path.
    ///
    /// # Errors
    ///
    /// As [`solve`]; the next call then restarts from the reference seed.
    pub fn solve(&mut self, tcp: [f64; 3]) -> Result<IkSolution, IkError> {
        let seed = self.previous.map_or(YawSeed::Reference, YawSeed::Near);
        let result = semi_numerical::solve(self.manipulator, tcp, seed);
        self.previous = result.as_ref().ok().map(|s| s.phi);
        result
    }

    /// Forgets the previous pose.
    pub fn reset(&mut self) {
        self.previous = None;
    }
}

/// Test support shared by the methods' unit tests.
#[cfg(test)]
pub(crate) mod test_support {
    use super::semi_numerical;
    use crate::formulas::arm::wrap;
    use crate::manipulator::Manipulator;
    use crate::model::error::IkError;
    use crate::model::solution::{IkSolution, YawSeed};

    /// Asserts that `solve` agrees with the semi-numerical method to 1e-12
    /// rad on each preset along the line `start + i · step`, i = 0..=n.
    pub(crate) fn agrees_with_semi_numerical(
        names: &[&str],
        start: [f64; 3],
        step: f64,
        n: usize,
        solve: impl Fn(&Manipulator, [f64; 3], YawSeed) -> Result<IkSolution, IkError>,
    ) {
        for name in names {
            let m = crate::presets::get(name).unwrap();
            for i in 0..=n {
                let tcp = [start[0] + step * i as f64, start[1], start[2]];
                let a = solve(&m, tcp, YawSeed::Reference).unwrap();
                let b = semi_numerical::solve(&m, tcp, YawSeed::Reference).unwrap();
                assert!(wrap(a.phi - b.phi).abs() < 1e-12, "{name} {tcp:?}");
                for k in 0..3 {
                    assert!(wrap(a.q[k] - b.q[k]).abs() < 1e-12, "{name} {tcp:?}");
                }
            }
        }
    }
}
