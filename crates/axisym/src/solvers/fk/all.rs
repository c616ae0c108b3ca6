//! Every assembly of the platform for one set of arm angles, with no initial
//! guess: the forward kinematics by elimination (beyond the paper).
//!
//! The four independent length equations are reduced to one trigonometric
//! polynomial in the yaw φ (`solvers/fk/elimination.rs`, eq. F1–F7: degree 4,
//! or degree 2 with two heights per root when all sphere centres are level),
//! every real root of it is isolated over the whole circle
//! (`formulas/trig_roots/`), the TCP is recovered at each root, polished by
//! Newton's method on the four length equations, and kept if **all** links
//! close (the parallelogram partners too) to [`CLOSURE_TOLERANCE`] times
//! the scale. So an empty set is a proof that no assembly exists (no real
//! root, or none whose links close), not a failed iteration.
//!
//! Each solution is tagged with its [`Assembly`]: home's (every arm in its
//! declared working mode, home's yaw branch, and home's sign of the forward
//! Jacobian's determinant, DESIGN §3), another one, or singular (the
//! determinant below [`DIRECT_SINGULAR`], or home's modes at an inverse
//! singularity). At most [`MAX_SOLUTIONS`] = 8 solutions, in a fixed-capacity
//! [`FkSolutions`]: no heap allocation.

use super::elimination::{LevelPair, Spheres, Tcps};
use crate::formulas::arm::wrap;
use crate::formulas::coupled::Coupled;
use crate::formulas::determinant::det4;
use crate::manipulator::Manipulator;
#[cfg(not(feature = "std"))]
use crate::math::Float as _;
use crate::model::error::FkError;
use crate::model::link::WorkingMode;
use crate::model::singularity::{Singularity, DIRECT_SINGULAR};
use crate::model::solution::FkSolution;
use crate::solvers::branch::{judge, Verdict};
use crate::solvers::ik::polynomial::ArmMode;
use nalgebra::{Matrix4, Vector4};

/// The most assemblies one set of arm angles can have: the 8 real roots of
/// the degree-4 equation (F4), or 4 roots × 2 heights in the level case.
pub const MAX_SOLUTIONS: usize = 8;

/// A solution's links must close to this times the scale (every link).
pub const CLOSURE_TOLERANCE: f64 = 1e-9;

/// Newton steps of the polish on the four length equations.
const POLISH_ITERATIONS: usize = 8;

/// A level-case TCP whose forward Jacobian's |determinant| is at least
/// this decides its mirror image's sign (the other one).
const MIRROR_DECIDES: f64 = 1e-3;

/// The assembly mode of a solution.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Assembly {
    /// Home's: every arm in its declared working mode, home's yaw branch,
    /// home's sign of the forward Jacobian's determinant. The robot reaches
    /// it from home without crossing a singularity of this kind.
    Home,
    /// Another assembly mode (or working mode): assembled, but across a
    /// singularity from home.
    Other,
    /// At a singularity: the forward Jacobian's |det| is below
    /// [`DIRECT_SINGULAR`] (two assemblies meet), or home's modes at an
    /// inverse singularity.
    Singular,
}

impl Assembly {
    /// `"home"`, `"other"` or `"singular"` (the `assembly` column of
    /// `fk --all`).
    ///
    /// ```
    /// assert_eq!(axisym::fk::all::Assembly::Other.name(), "other");
    /// ```
    pub fn name(self) -> &'static str {
        match self {
            Assembly::Home => "home",
            Assembly::Other => "other",
            Assembly::Singular => "singular",
        }
    }
}

impl core::fmt::Display for Assembly {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.name())
    }
}

/// One assembly of the platform, tagged.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Solution {
    /// TCP position in F (m).
    pub tcp: [f64; 3],
    /// Yaw φ (rad, wrapped to (−π, π]).
    pub phi: f64,
    /// Home's assembly, another one, or singular.
    pub assembly: Assembly,
    /// The forward Jacobian's determinant, signed (rows: unit link
    /// directions, yaw column divided by the scale, as
    /// [`crate::Singularity::Direct`]); home's sign is the assembly's.
    pub det: f64,
    /// Each arm's working mode at this assembly, in arm order.
    pub modes: [ArmMode; 3],
    /// Whether df/dφ of the coupled arm has home's sign (home's yaw branch).
    pub yaw_branch: bool,
    /// The singularity, when `assembly` is [`Assembly::Singular`].
    pub singularity: Option<Singularity>,
}

impl Solution {
    /// The pose alone.
    ///
    /// ```
    /// let m = axisym::presets::get("tau-triangular").unwrap();
    /// let all = axisym::fk::solve_all(&m, m.home().q).unwrap();
    /// let home = all.home().unwrap().pose();
    /// assert!((home.phi - m.home().phi).abs() < 1e-9);
    /// ```
    pub fn pose(&self) -> FkSolution {
        FkSolution {
            tcp: self.tcp,
            phi: self.phi,
        }
    }

    /// Whether every arm is in its declared working mode.
    pub(crate) fn declared_modes(&self, m: &Manipulator) -> bool {
        (0..3).all(|i| self.modes[i] == ArmMode::from(m.arms()[i].mode))
    }
}

/// Every assembly of one set of arm angles: a fixed-capacity set.
#[derive(Debug, Clone, Copy)]
pub struct FkSolutions {
    len: usize,
    items: [Solution; MAX_SOLUTIONS],
}

impl FkSolutions {
    const EMPTY: Solution = Solution {
        tcp: [0.0; 3],
        phi: 0.0,
        assembly: Assembly::Other,
        det: 0.0,
        modes: [ArmMode::Right; 3],
        yaw_branch: false,
        singularity: None,
    };

    pub(crate) fn new() -> Self {
        FkSolutions {
            len: 0,
            items: [Self::EMPTY; MAX_SOLUTIONS],
        }
    }

    /// The solutions: home's assembly first, then the others, then the
    /// singular ones; within each, by yaw (ascending in (−π, π]), then by
    /// height.
    pub fn as_slice(&self) -> &[Solution] {
        &self.items[..self.len]
    }

    /// Iterates over the solutions.
    pub fn iter(&self) -> core::slice::Iter<'_, Solution> {
        self.as_slice().iter()
    }

    /// How many assemblies.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether no assembly exists (proven: see the module documentation).
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The first solution on home's assembly, if any.
    pub fn home(&self) -> Option<&Solution> {
        self.iter().find(|s| s.assembly == Assembly::Home)
    }
}

impl<'a> IntoIterator for &'a FkSolutions {
    type Item = &'a Solution;
    type IntoIter = core::slice::Iter<'a, Solution>;
    fn into_iter(self) -> Self::IntoIter {
        self.iter()
    }
}

/// Every assembly of the platform for the arm angles `q`. An empty set
/// means no assembly exists.
///
/// ```
/// use axisym::fk::{self, all::Assembly};
/// let m = axisym::presets::get("tau-quadrilateral").unwrap();
/// let q = axisym::ik::solve(&m, [1.1, 0.3, -0.1]).unwrap().q;
/// let all = fk::solve_all(&m, q).unwrap();
/// let home = all.iter().find(|s| s.assembly == Assembly::Home).unwrap();
/// assert!((home.tcp[0] - 1.1).abs() < 1e-9 && (home.tcp[1] - 0.3).abs() < 1e-9);
/// for s in &all {
///     assert!(m.max_closure_error(q, s.tcp, s.phi) < 1e-9 * m.scale());
/// }
/// // no assembly at all (the links cannot close): proven, not a failure
/// assert!(fk::solve_all(&m, [0.0, 0.0, 0.0]).unwrap().is_empty());
/// ```
///
/// # Errors
///
/// [`FkError::NonFinite`] for a non-finite angle; [`FkError::Singular`]
/// with `det` 0 when the eliminated equation vanishes identically (the
/// platform moves with the arms locked: a continuum of assemblies).
pub fn solve_all(m: &Manipulator, q: [f64; 3]) -> Result<FkSolutions, FkError> {
    let mut out = FkSolutions::new();
    eliminate(m, q, false, &mut out)?;
    Ok(out)
}

/// The solutions of [`solve_all`] on home's assembly, and only those: the
/// same elimination, but a TCP whose forward Jacobian's determinant has
/// the other sign (or is singular), or whose arms are not in their declared
/// working modes, is dropped as soon as that is known, before its closure
/// check (the single-solution FK falls back to [`solve_all`] when there is
/// none, for the status).
pub(crate) fn solve_home_candidates(
    m: &Manipulator,
    q: [f64; 3],
    out: &mut FkSolutions,
) -> Result<(), FkError> {
    eliminate(m, q, true, out)
}

/// [`solve_all`], or with `home_only` [`solve_home_candidates`].
/// The solutions are written into `out` (emptied first): no copy of the
/// fixed-capacity set on the way out.
fn eliminate(
    m: &Manipulator,
    q: [f64; 3],
    home_only: bool,
    out: &mut FkSolutions,
) -> Result<(), FkError> {
    out.len = 0;
    for (i, v) in q.iter().enumerate() {
        if !v.is_finite() {
            return Err(FkError::NonFinite { arm: i + 1 });
        }
    }
    let arms = q.map(f64::sin_cos);
    let spheres = Spheres::new(m, &arms);
    let equation = spheres.equation();
    if equation.is_zero() {
        return Err(FkError::Singular(Singularity::Direct { det: 0.0 }));
    }
    let roots = equation.roots();
    let tol = CLOSURE_TOLERANCE * m.scale;
    // Level case: the two heights of a root are mirror images in the plane
    // of the sphere centres, and the forward Jacobian's determinant is
    // `(T_z − c_z) K` with `K` the same for both (its z column is
    // `(T_z − c_z)/l_k`, the other columns do not depend on `T_z`): of the
    // two, exactly one has home's sign. Home's side of the plane first.
    let pairs = home_only && spheres.level;
    let home_above = m.home().tcp[2] > spheres.z[0];
    let exactly_level = spheres.exactly_level();
    let context = Context {
        m,
        arms: &arms,
        home_only,
        tol,
    };
    for (phi, c, s) in roots.with_cos_sin() {
        // the TCPs of this root: both heights from one evaluation when the
        // centres are exactly level (rows shared but for the sign of the z
        // column, so the determinants are exact negatives), else (F3)/(F7)
        let heights = if exactly_level {
            match spheres.level_pair(c, s, m.scale) {
                Some(pair) => Heights::Pair(pair),
                None => continue,
            }
        } else {
            let mut tcps = spheres.tcps_at(c, s);
            if pairs && tcps.len == 2 && (tcps.tcp[1][2] > spheres.z[0]) == home_above {
                tcps.tcp.swap(0, 1);
            }
            Heights::Tcps(tcps)
        };
        let count = match &heights {
            Heights::Pair(pair) => 1 + usize::from(pair.h != 0.0),
            Heights::Tcps(tcps) => tcps.len,
        };
        let mut mirror_excluded = false;
        for index in 0..count {
            if index == 1 && mirror_excluded {
                break;
            }
            let polished = match &heights {
                Heights::Pair(pair) => {
                    let up = (index == 0) == (!pairs || home_above);
                    let sign = if up { 1.0 } else { -1.0 };
                    let tcp = [pair.txy[0], pair.txy[1], pair.zc + sign * pair.h];
                    if pair.residual <= 1e-14 * m.scale {
                        let mut rows = pair.rows_up;
                        for row in &mut rows {
                            row[2] *= sign;
                        }
                        Some((tcp, wrap(phi), (c, s), rows))
                    } else {
                        polish(m.scale, &spheres, tcp, phi, (c, s))
                    }
                }
                Heights::Tcps(tcps) => polish(m.scale, &spheres, tcps.tcp[index], phi, (c, s)),
            };
            let Some((tcp, phi, (c, s), rows)) = polished else {
                continue;
            };
            let det = context.consider(tcp, phi, c, s, &rows, out);
            if pairs && count == 2 && index == 0 && det.abs() >= MIRROR_DECIDES {
                // the mirror's determinant has the other sign (the centres'
                // heights differ by at most LEVEL_CENTRES × scale, which
                // moves it by far less than MIRROR_DECIDES)
                mirror_excluded = home_sign(m, det);
            }
        }
    }
    out.items[..out.len].sort_unstable_by(|a, b| {
        a.assembly
            .cmp(&b.assembly)
            .then(a.phi.total_cmp(&b.phi))
            .then(a.tcp[2].total_cmp(&b.tcp[2]))
            .then(a.tcp[0].total_cmp(&b.tcp[0]))
            .then(a.tcp[1].total_cmp(&b.tcp[1]))
    });
    Ok(())
}

/// The TCPs at one root of the eliminated equation.
enum Heights {
    /// Exactly level centres: two heights sharing one evaluation.
    Pair(LevelPair),
    /// (F3) or (F7), each to be polished.
    Tcps(Tcps),
}

/// What every candidate of one call is checked against.
struct Context<'a> {
    m: &'a Manipulator,
    arms: &'a [(f64, f64); 3],
    home_only: bool,
    /// The closure tolerance (m).
    tol: f64,
}

impl Context<'_> {
    /// Classifies a polished candidate (with its scaled Jacobian rows) and
    /// adds it to `out` unless it is a duplicate, does not close every
    /// link, or (with `home_only`) is not on home's assembly. Returns its
    /// forward Jacobian's determinant.
    ///
    /// Home's assembly is decided by the determinant's sign first, the
    /// other arms' modes next, the coupled arm's last: with `home_only`,
    /// each test that fails ends the work on the candidate.
    fn consider(
        &self,
        tcp: [f64; 3],
        phi: f64,
        c: f64,
        s: f64,
        rows: &[[f64; 4]; 4],
        out: &mut FkSolutions,
    ) -> f64 {
        let m = self.m;
        let det = det4(rows);
        if self.home_only && !home_sign(m, det) {
            return det;
        }
        let signs = Signs::at(m, self.arms, tcp, c, s, det);
        if self.home_only && !signs.others_declared {
            return det;
        }
        if out.as_slice().iter().any(|o| {
            wrap(o.phi - phi).abs() <= 1e-9
                && (0..3).all(|k| (o.tcp[k] - tcp[k]).abs() <= 1e-7 * m.scale)
        }) {
            return det;
        }
        let solution = classify(m, self.arms, tcp, phi, c, s, signs);
        if self.home_only && solution.assembly != Assembly::Home {
            return det;
        }
        if !(m.max_closure_error_at(self.arms, tcp, c, s) <= self.tol) {
            return det;
        }
        if out.len < MAX_SOLUTIONS {
            out.items[out.len] = solution;
            out.len += 1;
        }
        det
    }
}

/// Newton's method on the four length equations `(|T − c_k(φ)|² − l_k²)/(2 l_k)`
/// in (x, y, z, φ) from a root of the eliminated equation (with its
/// `(cos φ, sin φ)`); returns the polished pose (φ wrapped), its
/// `(cos φ, sin φ)` and the scaled forward Jacobian there, or `None` for a
/// non-finite iterate.
#[allow(clippy::type_complexity)]
pub(crate) fn polish(
    scale: f64,
    spheres: &Spheres,
    tcp: [f64; 3],
    phi: f64,
    cs: (f64, f64),
) -> Option<([f64; 3], f64, (f64, f64), [[f64; 4]; 4])> {
    let mut v = [tcp[0], tcp[1], tcp[2], phi];
    let mut rows = [[0.0; 4]; 4];
    let (mut c, mut s) = cs;
    for iteration in 0..POLISH_ITERATIONS {
        if iteration > 0 {
            (s, c) = v[3].sin_cos();
        }
        let mut r = [0.0; 4];
        let mut yaw = [0.0; 4];
        let mut residual = 0.0_f64;
        for k in 0..4 {
            let ck = spheres.centre(k, c, s);
            let d = [v[0] - ck[0], v[1] - ck[1], v[2] - ck[2]];
            let l = spheres.l[k];
            let inv_l = 1.0 / l;
            r[k] = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2] - l * l) * 0.5 * inv_l;
            residual = residual.max(r[k].abs());
            // R(φ) Mp_k and its φ-derivative (−ry, rx)
            let [px, py] = spheres.p[k];
            let (rx, ry) = (c * px - s * py, s * px + c * py);
            yaw[k] = (d[1] * rx - d[0] * ry) * inv_l;
            rows[k] = [d[0] * inv_l, d[1] * inv_l, d[2] * inv_l, yaw[k] / scale];
        }
        if !residual.is_finite() {
            return None;
        }
        if residual <= 1e-14 * scale && iteration == 0 {
            // closed at rounding level already (the usual case): no step
            return Some(([v[0], v[1], v[2]], wrap(v[3]), (c, s), rows));
        }
        let jac = Matrix4::from_fn(|k, col| if col < 3 { rows[k][col] } else { yaw[k] });
        let r = Vector4::from(r);
        let Some(delta) = jac.lu().solve(&(-r)) else {
            break;
        };
        let done = residual <= 1e-14 * scale;
        let step = delta.fixed_rows::<3>(0).norm() / (0.1 * scale) + delta[3].abs() / 0.3;
        let delta = if step > 1.0 { delta / step } else { delta };
        for (vi, di) in v.iter_mut().zip(delta.iter()) {
            *vi += di;
        }
        if done {
            // at rounding level: the last correction applied (its yaw part
            // turns (cos, sin) to first order, exact for |δ| ≲ 1e-8), the
            // rows are those of the point just before it (equal to rounding)
            let d = delta[3];
            if d.abs() <= 1e-8 {
                (c, s) = (c - s * d, s + c * d);
            } else {
                (s, c) = v[3].sin_cos();
            }
            if !v.iter().all(|x| x.is_finite()) {
                return None;
            }
            return Some(([v[0], v[1], v[2]], wrap(v[3]), (c, s), rows));
        }
    }
    if !v.iter().all(|x| x.is_finite()) {
        return None;
    }
    let (s, c) = v[3].sin_cos();
    Some(([v[0], v[1], v[2]], wrap(v[3]), (c, s), rows))
}

/// The cheap part of the classification: the forward Jacobian's
/// determinant and the working modes of the arms other than the coupled one.
#[derive(Debug, Clone, Copy)]
struct Signs {
    /// The scaled forward Jacobian's determinant.
    det: f64,
    /// The other arms' modes (the coupled arm's entry is filled by
    /// [`classify`]).
    modes: [ArmMode; 3],
    /// Whether every other arm is in its declared working mode.
    others_declared: bool,
}

impl Signs {
    /// The signs at a closed TCP with its forward Jacobian's determinant
    /// `det`.
    fn at(
        m: &Manipulator,
        arms: &[(f64, f64); 3],
        tcp: [f64; 3],
        c: f64,
        s: f64,
        det: f64,
    ) -> Signs {
        let mut modes = [ArmMode::Right; 3];
        let mut others_declared = true;
        for constraint in &m.constraints[2..] {
            let (sq, cq) = arms[constraint.arm];
            let mode = if constraint.g_q_at(tcp, c, s, sq, cq) < 0.0 {
                WorkingMode::Right
            } else {
                WorkingMode::Left
            };
            modes[constraint.arm] = ArmMode::from(mode);
            others_declared &= mode == constraint.mode;
        }
        Signs {
            det,
            modes,
            others_declared,
        }
    }
}

/// Whether a forward Jacobian's determinant can be home's: not singular,
/// and of home's sign.
fn home_sign(m: &Manipulator, det: f64) -> bool {
    det.abs() >= DIRECT_SINGULAR && (det > 0.0) == m.assembly
}

/// Tags a closed assembly, from its [`Signs`].
fn classify(
    m: &Manipulator,
    arms: &[(f64, f64); 3],
    tcp: [f64; 3],
    phi: f64,
    c: f64,
    s: f64,
    signs: Signs,
) -> Solution {
    let Signs {
        det,
        mut modes,
        others_declared,
    } = signs;
    let coupled = Coupled::new(&m.constraints, tcp);
    let arm = m.constraints[0].arm;
    let (sq, cq) = arms[arm];
    let root = coupled.classify(c, s, sq, cq);
    modes[arm] = if root.modes[0] == root.modes[1] {
        ArmMode::from(root.modes[0])
    } else {
        ArmMode::Mixed
    };
    let (assembly, singularity) = if !(det.abs() >= DIRECT_SINGULAR) {
        (
            Assembly::Singular,
            Some(Singularity::Direct { det: det.abs() }),
        )
    } else if !others_declared {
        (Assembly::Other, None)
    } else {
        match judge(m, &root) {
            Verdict::Valid if (det > 0.0) == m.assembly => (Assembly::Home, None),
            Verdict::Valid | Verdict::Other => (Assembly::Other, None),
            Verdict::Singular(s) => (Assembly::Singular, Some(s)),
        }
    };
    Solution {
        tcp,
        phi,
        assembly,
        det,
        modes,
        yaw_branch: (root.slope > 0.0) == m.branch,
        singularity,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn home_is_found_and_tagged_home_on_every_preset() {
        for name in crate::presets::names() {
            let m = crate::presets::get(name).unwrap();
            let h = m.home();
            let all = solve_all(&m, h.q).unwrap();
            let homes: Vec<_> = all
                .iter()
                .filter(|s| s.assembly == Assembly::Home)
                .collect();
            assert!(!homes.is_empty(), "{name}: {:?}", all.as_slice());
            assert!(
                homes.iter().any(|s| wrap(s.phi - h.phi).abs() < 1e-9
                    && (0..3).all(|k| (s.tcp[k] - h.tcp[k]).abs() < 1e-9)),
                "{name}"
            );
            assert_eq!(all.as_slice()[0].assembly, Assembly::Home);
            for s in &all {
                assert!(m.max_closure_error(h.q, s.tcp, s.phi) <= 1e-9 * m.scale());
            }
        }
    }

    #[test]
    fn home_candidates_are_exactly_the_home_solutions() {
        // arm angles from random poses and from random readings (some with
        // no assembly, some on other assemblies only)
        for name in crate::presets::names() {
            let m = crate::presets::get(name).unwrap();
            for q in crate::test_support::arm_readings(&m, 200, 0x0dd_ba11) {
                let all = solve_all(&m, q).unwrap();
                let mut candidates = FkSolutions::new();
                solve_home_candidates(&m, q, &mut candidates).unwrap();
                let homes: Vec<_> = all
                    .iter()
                    .filter(|s| s.assembly == Assembly::Home)
                    .collect();
                assert_eq!(candidates.len(), homes.len(), "{name} {q:?}");
                for (a, b) in candidates.iter().zip(homes) {
                    assert_eq!(a, b, "{name} {q:?}");
                }
            }
        }
    }

    #[test]
    fn level_case_pairs_heights() {
        // presets have all sphere centres level: assemblies come in pairs
        // mirrored in the plane of the centres, one per sign of (F6)
        let m = crate::presets::get("symmetric-parallel").unwrap();
        let h = m.home();
        let all = solve_all(&m, h.q).unwrap();
        let zc = -m.constraints[0].dz;
        for s in &all {
            assert!(all.iter().any(|o| wrap(o.phi - s.phi).abs() < 1e-9
                && (o.tcp[2] - zc + (s.tcp[2] - zc)).abs() < 1e-9));
        }
    }
}
