//! The validated, immutable [`Manipulator`] (layer 3): the type every solver
//! takes by reference, with what depends only on the geometry precomputed.
//!
//! A [`ManipulatorSpec`] is plain data (what a robot file says). Building a
//! `Manipulator` from it ([`Manipulator::new`], in the construction layer,
//! `crate::construction::build`) validates the structure (DESIGN §1), finds
//! the vertical parallelograms and the coupled arm, checks that the home
//! configuration closes, and precomputes everything that depends only on the
//! geometry. Solvers take `&Manipulator` and never change it. This module
//! defines the type and its accessors; it imports nothing above the formulas.

pub(crate) mod seed_table;

use crate::formulas::applicability::Applicability;
use crate::formulas::closure::closure;
#[cfg(doc)]
use crate::formulas::closure::link_error;
use crate::formulas::length_equation::LinkConstants;
use crate::formulas::structure::Structure;
#[cfg(not(feature = "std"))]
use crate::math::Float as _;
use crate::model::solution::YawSeed;
use crate::model::spec::{Arm, HomeConfiguration, ManipulatorSpec};
use alloc::vec::Vec;
use seed_table::SeedTable;

/// A validated, immutable manipulator.
///
/// ```
/// let m = axisym::presets::get("tau-triangular").unwrap();
/// assert_eq!(m.structure().clustering(), "3/2/1");
/// assert_eq!(m.structure().coupled_arm(), 0); // arms count from 0 in the API
/// ```
#[derive(Debug, Clone)]
pub struct Manipulator {
    pub(crate) spec: ManipulatorSpec,
    /// The arms with each encoder offset folded into the links' θ (offsets 0).
    pub(crate) arms: Vec<Arm>,
    pub(crate) structure: Structure,
    /// Constraints 0 and 1: the coupled arm's two links; 2 and 3: one link of
    /// each other arm.
    pub(crate) constraints: [LinkConstants; 4],
    /// Every link, arm by arm (the parallelogram partners too): for closure
    /// checks of all six.
    pub(crate) links: Vec<LinkConstants>,
    /// Longest link or upper-arm distance (m): the length scale of every
    /// tolerance.
    pub(crate) scale: f64,
    pub(crate) home: HomeConfiguration,
    /// `φ_m` estimate: home's φ − atan2(y, x) (eq. 13), used for seeds.
    pub(crate) yaw_offset: f64,
    /// Whether df/dφ is positive at home (DESIGN §2): identifies home's yaw branch.
    pub(crate) branch: bool,
    /// Whether det of the forward Jacobian is positive at home: identifies
    /// home's assembly mode.
    pub(crate) assembly: bool,
    /// Configurations on home's branch tabulated over the radial half-plane:
    /// seeds for IK and FK.
    pub(crate) table: SeedTable,
    /// Which IK methods apply (found from the geometry at build time).
    pub(crate) applicability: Applicability,
}

impl Manipulator {
    /// The description it was built from.
    pub fn spec(&self) -> &ManipulatorSpec {
        &self.spec
    }

    /// Its name.
    pub fn name(&self) -> &str {
        &self.spec.name
    }

    /// The arms as the kinematics sees them: each arm's encoder
    /// [`Arm::offset`] is folded into its links' `θ` (and the offsets are
    /// 0), so that a link's upper-arm joint is at angle `q + θ` for the
    /// reading `q`. [`Manipulator::spec`] keeps the file's values.
    ///
    /// ```
    /// let mut spec = axisym::presets::spec("tau-triangular").unwrap();
    /// spec.arms[1].offset = 0.01;
    /// let m = axisym::Manipulator::new(spec.clone()).unwrap();
    /// assert_eq!(m.spec().arms[1].offset, 0.01);
    /// assert_eq!(m.arms()[1].offset, 0.0);
    /// assert_eq!(m.arms()[1].links[0].theta, spec.arms[1].links[0].theta + 0.01);
    /// ```
    pub fn arms(&self) -> &[Arm] {
        &self.arms
    }

    /// Parallelograms, clustering and the coupled arm.
    pub fn structure(&self) -> &Structure {
        &self.structure
    }

    /// The home configuration, solved to machine precision.
    pub fn home(&self) -> HomeConfiguration {
        self.home
    }

    /// The length scale of every tolerance: the longest link or upper-arm
    /// distance (m).
    pub fn scale(&self) -> f64 {
        self.scale
    }

    /// Which IK methods apply to this manipulator, and why the others do not
    /// (see [`crate::Applicability`]).
    ///
    /// ```
    /// use axisym::ik::Method;
    /// let m = axisym::presets::get("symmetric-quadrilateral").unwrap();
    /// assert!(m.applicability().applies(Method::TcpAtJoint).is_ok());
    /// ```
    pub fn applicability(&self) -> &Applicability {
        &self.applicability
    }

    /// The paper's seed for the yaw at a TCP, `atan2(y, x) + φ_m` (eq. 13),
    /// with `φ_m` taken from home.
    ///
    /// ```
    /// let m = axisym::presets::get("tau-triangular").unwrap();
    /// let h = m.home();
    /// assert!((m.reference_yaw(h.tcp) - h.phi).abs() < 1e-12);
    /// ```
    pub fn reference_yaw(&self, tcp: [f64; 3]) -> f64 {
        crate::formulas::arm::wrap(tcp[1].atan2(tcp[0]) + self.yaw_offset)
    }

    /// The length error (m) of every link, `|P_ij − U_ij| − l_ij`, in arm and
    /// link order, at a configuration. All six link equations, parallelogram
    /// partners included.
    ///
    /// ```
    /// let m = axisym::presets::get("symmetric-quadrilateral").unwrap();
    /// let h = m.home();
    /// for arm in m.closure(h.q, h.tcp, h.phi) {
    ///     for err in arm { assert!(err.abs() < 1e-12); }
    /// }
    /// ```
    pub fn closure(&self, q: [f64; 3], tcp: [f64; 3], phi: f64) -> Vec<Vec<f64>> {
        closure(&self.arms, q, tcp, phi)
    }

    /// The largest |length error| (m) over all links, see [`Manipulator::closure`].
    /// NaN if any link's is.
    pub fn max_closure_error(&self, q: [f64; 3], tcp: [f64; 3], phi: f64) -> f64 {
        let (s, c) = phi.sin_cos();
        self.max_closure_error_at(&q.map(f64::sin_cos), tcp, c, s)
    }

    /// [`Self::max_closure_error`] with the arm angles given as their
    /// `(sin q, cos q)` and the yaw as `(cos φ, sin φ)`: from the link
    /// constants, `U` by the angle sum (as [`link_error`] has it).
    pub(crate) fn max_closure_error_at(
        &self,
        arms: &[(f64, f64); 3],
        tcp: [f64; 3],
        c: f64,
        s: f64,
    ) -> f64 {
        let mut worst = 0.0_f64;
        for link in &self.links {
            let (sq, cq) = arms[link.arm];
            let (cp, sp) = (
                cq * link.cos_theta - sq * link.sin_theta,
                sq * link.cos_theta + cq * link.sin_theta,
            );
            let [px, py, _] = link.m;
            let d = [
                tcp[0] + c * px - s * py - link.a * cp,
                tcp[1] + s * px + c * py - link.a * sp,
                tcp[2] + link.dz,
            ];
            let e = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt() - link.l;
            worst = if e.is_nan() { e } else { worst.max(e.abs()) };
        }
        worst
    }

    /// Where a yaw search starts for a seed (see [`YawSeed`]).
    pub(crate) fn seed_yaw(&self, seed: YawSeed, tcp: [f64; 3]) -> f64 {
        match seed {
            YawSeed::Reference => self
                .table
                .yaw(tcp)
                .unwrap_or_else(|| self.reference_yaw(tcp)),
            YawSeed::Near(phi) if phi.is_finite() => phi,
            YawSeed::Near(_) => self.reference_yaw(tcp),
        }
    }
}
