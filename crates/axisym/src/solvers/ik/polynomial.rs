//! All solutions of the inverse kinematics, with no initial guess
//! (DESIGN §2, "polynomial"; beyond the paper).
//!
//! The coupled arm's angle is eliminated from its two length equations
//! (both are linear in `sin q`, `cos q`: Cramer's rule, then
//! `sin² + cos² = 1`), which leaves one trigonometric equation of degree 4 in
//! φ, a polynomial of degree 8 in `t = tan(φ/2)`. Every real root is found
//! (see the `yaw_roots` module: root isolation by the roots of the
//! derivatives, polishing on the original equation, roots at φ = π and
//! double roots included). Each root fixes the coupled arm's angle; each of
//! the other two arms then has up to two angles, one per working mode. So a
//! pose has at most 8 · 2 · 2 = 32 solutions, returned in a fixed-capacity
//! [`Solutions`] without heap allocation, each tagged with its arms' working
//! modes and whether it is on home's branch.
//!
//! [`solve`] is the polynomial method as a single-solution IK: of all
//! solutions, the one on home's branch nearest the seed.

use super::root_selection::nearest_valid_root_direct;
use crate::formulas::arm::{self, wrap, ArmRoots};
use crate::formulas::coupled::Coupled;
use crate::formulas::yaw_roots;
use crate::manipulator::Manipulator;
#[cfg(not(feature = "std"))]
use crate::math::Float as _;
use crate::model::error::IkError;
use crate::model::link::WorkingMode;
use crate::model::solution::{IkSolution, YawSeed};
use crate::solvers::branch::{judge, Verdict};
use crate::solvers::completion::{check_finite, check_tcp, complete_at};
use alloc::string::String;

/// The most solutions a pose can have: 8 yaw roots × 2 × 2 arm modes.
pub const MAX_SOLUTIONS: usize = 32;

/// The working mode of one arm in a solution.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ArmMode {
    /// Every link of the arm is in the right working mode.
    Right,
    /// Every link of the arm is in the left working mode.
    Left,
    /// The coupled arm's two links are in different modes (one right, one
    /// left): a valid closure of the links, but not a working mode an arm
    /// can be declared in.
    Mixed,
}

impl ArmMode {
    /// `'R'`, `'L'` or `'M'`.
    ///
    /// ```
    /// assert_eq!(axisym::ik::polynomial::ArmMode::Mixed.letter(), 'M');
    /// ```
    pub fn letter(self) -> char {
        match self {
            ArmMode::Right => 'R',
            ArmMode::Left => 'L',
            ArmMode::Mixed => 'M',
        }
    }
}

impl From<WorkingMode> for ArmMode {
    fn from(mode: WorkingMode) -> Self {
        match mode {
            WorkingMode::Right => ArmMode::Right,
            WorkingMode::Left => ArmMode::Left,
        }
    }
}

/// One solution of the inverse kinematics, tagged.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Solution {
    /// Arm angles (rad, wrapped to (−π, π]).
    pub q: [f64; 3],
    /// Yaw (rad, wrapped to (−π, π]).
    pub phi: f64,
    /// The working mode of each arm, in arm order.
    pub modes: [ArmMode; 3],
    /// Whether the solution is on home's branch: every arm in its declared
    /// working mode and home's signs of df/dφ and of the forward Jacobian's
    /// determinant (DESIGN §2). The semi-numerical method returns the one of
    /// these nearest its seed.
    pub home_branch: bool,
}

impl Solution {
    /// The modes as letters, e.g. `"RLL"` (the `modes` column of `ik --all`).
    ///
    /// ```
    /// let m = axisym::presets::get("tau-triangular").unwrap();
    /// let all = axisym::ik::polynomial::solve_all(&m, m.home().tcp).unwrap();
    /// let home = all.iter().find(|s| s.home_branch).unwrap();
    /// assert_eq!(home.mode_letters(), "RLL");
    /// ```
    pub fn mode_letters(&self) -> String {
        self.modes.iter().map(|m| m.letter()).collect()
    }
}

/// Every solution of a pose: a fixed-capacity set.
#[derive(Debug, Clone, Copy)]
pub struct Solutions {
    len: usize,
    items: [Solution; MAX_SOLUTIONS],
}

impl Solutions {
    const EMPTY: Solution = Solution {
        q: [0.0; 3],
        phi: 0.0,
        modes: [ArmMode::Right; 3],
        home_branch: false,
    };

    fn new() -> Self {
        Solutions {
            len: 0,
            items: [Self::EMPTY; MAX_SOLUTIONS],
        }
    }

    fn push(&mut self, s: Solution) {
        if self.len < MAX_SOLUTIONS {
            self.items[self.len] = s;
            self.len += 1;
        }
    }

    /// The solutions: those on home's branch first, then the others, each
    /// group ordered by yaw root, then by the modes of the other arms.
    pub fn as_slice(&self) -> &[Solution] {
        &self.items[..self.len]
    }

    /// Iterates over the solutions.
    pub fn iter(&self) -> core::slice::Iter<'_, Solution> {
        self.as_slice().iter()
    }

    /// How many solutions.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether the pose has no solution at all.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
}

impl<'a> IntoIterator for &'a Solutions {
    type Item = &'a Solution;
    type IntoIter = core::slice::Iter<'a, Solution>;
    fn into_iter(self) -> Self::IntoIter {
        self.iter()
    }
}

/// Every real solution of the inverse kinematics of a pose. An empty set
/// means the pose cannot be reached in any mode.
///
/// ```
/// let m = axisym::presets::get("symmetric-parallel").unwrap();
/// let tcp = [1.3, 0.2, 0.0];
/// let all = axisym::ik::polynomial::solve_all(&m, tcp).unwrap();
/// let semi = axisym::ik::solve(&m, tcp).unwrap();
/// assert!(all.iter().any(|s| s.home_branch && (s.phi - semi.phi).abs() < 1e-9));
/// for s in &all {
///     assert!(m.max_closure_error(s.q, tcp, s.phi) < 1e-10);
/// }
/// ```
///
/// # Errors
///
/// [`IkError::NonFinite`] for a non-finite TCP.
pub fn solve_all(m: &Manipulator, tcp: [f64; 3]) -> Result<Solutions, IkError> {
    check_finite(tcp)?;
    if check_tcp(m, tcp).is_err() {
        return Ok(Solutions::new());
    }
    let coupled = Coupled::new(&m.constraints, tcp);
    let roots = yaw_roots::all(&coupled);
    let mut out = Solutions::new();
    let coupled_arm = m.constraints[0].arm;
    let tol = 1e-9 * m.scale;
    for &phi in roots.as_slice() {
        let (s, c) = phi.sin_cos();
        let v = coupled.value(c, s);
        let Some((sq, cq)) = coupled.arm_angle(&v) else {
            continue;
        };
        let j = coupled.j.at(c, s);
        let k = coupled.k.at(c, s);
        let ej = j.g(sq, cq).abs() / (2.0 * m.constraints[0].l);
        let ek = k.g(sq, cq).abs() / (2.0 * m.constraints[1].l);
        if !(ej <= tol && ek <= tol) {
            continue;
        }
        let root = coupled.classify(c, s, sq, cq);
        let coupled_mode = if root.modes[0] == root.modes[1] {
            ArmMode::from(root.modes[0])
        } else {
            ArmMode::Mixed
        };
        let yaw_branch = matches!(judge(m, &root), Verdict::Valid);
        // the other two arms: up to two angles each
        let mut options = [[(0.0, ArmMode::Right); 2]; 2];
        let mut counts = [0usize; 2];
        for (slot, constraint) in m.constraints[2..].iter().enumerate() {
            let link = &m.arms()[constraint.arm].links[constraint.link];
            let p = constraint.platform_joint(tcp, c, s);
            if let ArmRoots::Two { right, left } = arm::geometric(link, p) {
                options[slot][0] = (right, ArmMode::Right);
                counts[slot] = 1;
                if wrap(right - left).abs() > 0.0 {
                    options[slot][1] = (left, ArmMode::Left);
                    counts[slot] = 2;
                }
            }
        }
        for &(q2, mode2) in &options[0][..counts[0]] {
            for &(q3, mode3) in &options[1][..counts[1]] {
                let mut q = [0.0; 3];
                let mut modes = [ArmMode::Right; 3];
                q[coupled_arm] = sq.atan2(cq);
                modes[coupled_arm] = coupled_mode;
                q[m.constraints[2].arm] = q2;
                modes[m.constraints[2].arm] = mode2;
                q[m.constraints[3].arm] = q3;
                modes[m.constraints[3].arm] = mode3;
                let declared = (0..3).all(|i| modes[i] == ArmMode::from(m.arms()[i].mode));
                let home_branch =
                    declared && yaw_branch && complete_at(m, tcp, phi, c, s, cq, sq).is_ok();
                out.push(Solution {
                    q,
                    phi: wrap(phi),
                    modes,
                    home_branch,
                });
            }
        }
    }
    // home's branch first (stable)
    out.items[..out.len].sort_by_key(|s| !s.home_branch);
    Ok(out)
}

/// The polynomial method as a single-solution IK: every real yaw root, and
/// of the solutions on home's branch the one nearest the seed.
///
/// ```
/// use axisym::ik::{polynomial, semi_numerical, YawSeed};
/// let m = axisym::presets::get("tau-quadrilateral").unwrap();
/// let tcp = [1.5, -0.4, 0.1];
/// let a = polynomial::solve(&m, tcp, YawSeed::Reference).unwrap();
/// let b = semi_numerical::solve(&m, tcp, YawSeed::Reference).unwrap();
/// assert!((a.phi - b.phi).abs() < 1e-12);
/// ```
///
/// # Errors
///
/// As [`crate::ik::semi_numerical::solve`].
pub fn solve(m: &Manipulator, tcp: [f64; 3], seed: YawSeed) -> Result<IkSolution, IkError> {
    check_tcp(m, tcp)?;
    let coupled = Coupled::new(&m.constraints, tcp);
    let phi0 = m.seed_yaw(seed, tcp);
    nearest_valid_root_direct(m, &coupled, tcp, phi0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn capacity_covers_every_combination() {
        assert_eq!(MAX_SOLUTIONS, yaw_roots::MAX_ROOTS * 2 * 2);
    }

    #[test]
    fn complete_agrees_on_home_branch_solutions() {
        let m = crate::presets::get("triangular-411-a").unwrap();
        let tcp = [1.0, 0.5, -0.1];
        let all = solve_all(&m, tcp).unwrap();
        let on_branch: Vec<_> = all.iter().filter(|s| s.home_branch).collect();
        assert!(!on_branch.is_empty());
        for s in on_branch {
            let (sp, cp) = s.phi.sin_cos();
            let (sq, cq) = s.q[m.constraints[0].arm].sin_cos();
            let c = complete_at(&m, tcp, s.phi, cp, sp, cq, sq).unwrap();
            for i in 0..3 {
                assert!(wrap(c.q[i] - s.q[i]).abs() < 1e-12);
            }
        }
    }
}
