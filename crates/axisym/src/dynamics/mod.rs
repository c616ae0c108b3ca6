//! Inverse dynamics of the closed chain, in the arm angles (issue 21).
//!
//! # The mass model (the robot file's `[mass]`, [`MassModel`](crate::MassModel))
//!
//! SI units; gravity `g` (default 9.81 m/s²) along −z of the fixed frame F.
//!
//! * **Upper arm k**: turns about the column axis with moment of inertia
//!   `J_k` (`arm_inertia`, rotor and reflected gearbox inertia included):
//!   `T = ½ J_k q̇_k²`; gravity does no work on it.
//! * **Link** (all of them, parallelogram partners included): a uniform
//!   slender rod of mass `m` (`link_mass`) between its joint centres `U`
//!   and `P`, no spin about its axis:
//!   `T = m/6 (|U̇|² + U̇·Ṗ + |Ṗ|²)`, `V = m g (U_z + P_z)/2`. Exactly the
//!   same as point masses `m/6` at `U` and at `P` and `2m/3` at the middle
//!   (Simpson's rule is exact for the quadratic `|v(λ)|²`).
//! * **Platform**: translates and yaws; mass `m_p` (`platform_mass`) at
//!   `C = T + R(φ)·c` (`platform_com` = `c` in the tool frame),
//!   `I_z` (`platform_inertia_z`) about the vertical through `C`:
//!   `T = ½ m_p |Ċ|² + ½ I_z φ̇²`, `V = m_p g C_z`.
//! * **Payload**: a point mass `m_L` at the TCP `T`.
//!
//! `τ_k` is the drive torque on arm k about +z: a positive `τ_k`
//! accelerates `q_k` positively. Angles, rates and torques are in the joint
//! readings' sense (the encoder offset shifts the angle, not the torque).
//!
//! # The equations
//!
//! The arm angles `q` are the generalised coordinates; the platform's pose
//! `x = (x, y, z, φ)` follows from them through the four independent length
//! equations, and so does every point of the model. Its exact velocity and
//! acceleration maps ([`platform_motion`], derived in its module) are
//!
//! ```text
//! ẋ = G q̇,     ẍ = G q̈ + β(q, q̇),     G = −A⁻¹ B,  β = −A⁻¹ b
//! ```
//!
//! d'Alembert's principle (virtual work of the inertia and gravity forces
//! against the drive torques, for every virtual `δq`; the joints are ideal)
//! gives, with `J_p = ∂p/∂q` of each point mass `m_p`,
//!
//! ```text
//! τ = Σ_p J_pᵀ m_p (p̈ + g e_z) + diag(J) q̈ + I_z φ̈ Gφᵀ
//!   = M(q) q̈ + c(q, q̇) + g(q)
//! M = Σ_p m_p J_pᵀ J_p + diag(J) + I_z Gφᵀ Gφ
//! c = Σ_p m_p J_pᵀ p̈|_{q̈=0} + I_z β_φ Gφᵀ,   g = Σ_p m_p g J_pᵀ e_z
//! ```
//!
//! where `Gφ` is `G`'s yaw row. A point on arm k (`U`, at angle
//! `ψ = q_k + θ`) has `J_U = ∂U/∂q_k e_kᵀ` and
//! `Ü = ∂U/∂q_k q̈_k − q̇_k² (a cos ψ, a sin ψ, 0)`; a point on the platform
//! with offset `o` has `J = [I₃ | ∂(R(φ)o)/∂φ] G` and
//! `p̈ = T̈ + φ̈ ∂(R(φ)o)/∂φ − φ̇² R(φ)o_xy`. A rod's three points combine to
//! the forces `f_U = m/3 ã_U + m/6 ã_P` on `U` and `f_P = m/3 ã_P + m/6 ã_U`
//! on `P` (`ã = a + g e_z`). The platform's forces are summed into one
//! generalised force in `x` and mapped by `Gᵀ`; nothing is differentiated
//! numerically and nothing is allocated.
//!
//! The forces in the links ([`Dynamics::link_forces`]) follow from the same
//! point accelerations by Newton–Euler: each rod's moment about `U`, then the
//! platform's six equations for the six tensions.
//!
//! The energy `T + V` ([`Dynamics::energy`]) is summed body by body from the
//! definitions above; along any motion `Σ τ_k q̇_k = d/dt (T + V)`, the
//! independent check of the tests.
//!
//! ```
//! use axisym::analysis::Configuration;
//! use axisym::dynamics::Dynamics;
//! let m = axisym::presets::get("tau-triangular").unwrap();
//! let mass = axisym::MassModel {
//!     arm_inertia: [0.05; 3], link_mass: vec![0.4], platform_mass: 1.2,
//!     payload: 0.5, ..Default::default()
//! };
//! let d = Dynamics::with_mass(&m, &mass)?;
//! let tcp = [1.1, 0.2, -0.1];
//! let c = Configuration::new(tcp, axisym::ik::solve(&m, tcp).unwrap());
//! let tau = d.inverse(&m, &c, [0.5, -0.3, 0.2], [3.0, 1.0, -2.0])?;
//! assert!(tau.iter().all(|t| t.is_finite()));
//! # Ok::<(), axisym::dynamics::DynamicsError>(())
//! ```

mod energy;
mod error;
mod forces;
mod inverse;
mod kinematics;
mod mjcf;
mod model;

pub use error::DynamicsError;
pub use forces::{LinkForces, RESOLVED_LINKS};
pub use inverse::Terms;
pub use kinematics::{platform_motion, PlatformMotion};
pub use mjcf::MJCF_EPSILON;
pub use model::Dynamics;
