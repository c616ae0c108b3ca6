//! What the solvers return and where they start: plain data.

/// One solution of the inverse kinematics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkSolution {
    /// Arm angles q1, q2, q3 (rad, wrapped to (−π, π]), in the robot file's arm order.
    pub q: [f64; 3],
    /// Platform yaw φ (rad, wrapped to (−π, π]).
    pub phi: f64,
}

/// The sines and cosines of a solved pose's angles as the solver computed
/// them: `(cos φ, sin φ)`, and for each of the four constraint links (in
/// the manipulator's constraint order) `(cos ψ, sin ψ)` of its arm's
/// direction `ψ = q_arm + θ` (eq. 1). The analysis of the pose (its path
/// derivatives) takes them instead of computing five `sin_cos` again.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct PoseTrig {
    /// `(cos φ, sin φ)`.
    pub phi: [f64; 2],
    /// `(cos ψ_k, sin ψ_k)` of each constraint link.
    pub psi: [[f64; 2]; 4],
}

/// Where the yaw search starts.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum YawSeed {
    /// Home's branch: the yaw tabulated over the workspace by continuation
    /// from home when the manipulator was built, at the TCP's radius, height
    /// and azimuth; where the table has no entry, the paper's seed
    /// `atan2(y, x) + φ_m` (eq. 13, `φ_m` from home).
    #[default]
    Reference,
    /// A known nearby yaw, e.g. the previous pose's on a path.
    Near(f64),
}

/// One solution of the forward kinematics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FkSolution {
    /// TCP position in F (m).
    pub tcp: [f64; 3],
    /// Platform yaw φ (rad, wrapped to (−π, π]).
    pub phi: f64,
}

/// Where the forward-kinematics search starts.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum FkSeed {
    /// No seed (a cold call): every assembly by elimination
    /// (`fk::solve_all`), and home's; among several on home's assembly, the
    /// one that joint-space continuation reaches from the configuration
    /// tabulated on home's branch nearest in joint space.
    #[default]
    Home,
    /// A nearby known configuration, e.g. the previous one on a path: its
    /// arm angles and pose. Newton from it is kept when it settles on home's
    /// assembly; otherwise every assembly by elimination and, among several
    /// on home's, the one nearest this pose if its arm angles are within one
    /// continuation step (`fk::MAX_JOINT_STEP`) of the target's, else as
    /// [`FkSeed::Home`].
    Near {
        /// The arm angles of the known configuration.
        q: [f64; 3],
        /// Its pose.
        pose: FkSolution,
    },
}
