//! For a controller that plans in Cartesian space (LinuxCNC in world mode):
//! TCP limits that keep every joint within its own over a work volume, and a
//! G-code program post-processed so that its feeds are those the joints
//! allow where it runs.
//!
//! Such a planner limits the TCP's speed and acceleration and each axis's,
//! not the joints': with these kinematics the joint velocities are
//! `q̇ = J ṗ` and the accelerations `q̈ = J p̈ + ṗᵀ H ṗ` (`J = ∂q/∂p`, `H_k`
//! the Hessian of `q_k`), which vary over the workspace by an order of
//! magnitude. So:
//!
//! * [`VolumeBounds::over`] bounds `‖J_k‖` and `‖H_k‖` over a [`WorkVolume`];
//!   [`VolumeBounds::tcp_limits`] turns them into [`TcpLimits`]: an
//!   acceleration limit per axis `a_axis` with `‖J_k‖₁ a_axis ≤ (1 −
//!   reserve) · a_k` everywhere (LinuxCNC limits each axis on its own; the
//!   reserve is left for the velocity-product term `ṗᵀ H_k ṗ`), and a
//!   speed, either the largest the joints allow in some direction
//!   somewhere in the volume (a cap for programs that go through [`post()`])
//!   or the one they allow everywhere in every direction (for any program).
//! * [`post()`] lowers each move's feed to what the joints allow along it,
//!   given those limits, splitting a move where the allowed feed changes,
//!   and refuses a move that leaves a joint's range anywhere along it.
//!
//! | file | what |
//! |---|---|
//! | `volume` | [`WorkVolume`], [`VolumeBounds`], [`TcpLimits`]: bounds of the IK's first and second derivatives over a box |
//! | `post` | [`post()`]: the feeds the joints allow along each move, the pieces, [`PostPlan`] |
//! | `rewrite` | [`PostPlan::write`]: the program written again with those feeds |
//! | `error` | [`ControllerError`] |

mod error;
mod post;
mod rewrite;
mod volume;

pub use error::ControllerError;
pub use post::{post, Limiter, Piece, PostOptions, PostPlan};
pub use volume::{TcpLimits, VolumeBounds, WorkVolume, SAMPLING_MARGIN};
