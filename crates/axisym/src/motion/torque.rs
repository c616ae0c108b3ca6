//! The torque limits of the timing from the dynamics: the mass model's
//! inverse dynamics ([`crate::dynamics::Dynamics`]) as the planner's
//! [`InverseDynamics`].

use super::plan::InverseDynamics;
use crate::analysis::Configuration;
use crate::dynamics::Dynamics;
use crate::manipulator::Manipulator;

impl InverseDynamics for Dynamics {
    /// `τ(q, q̇, q̈)` of the mass model; `None` at a pose where the dynamics
    /// cannot be computed (a direct singularity).
    fn torque(
        &self,
        m: &Manipulator,
        c: &Configuration,
        qd: [f64; 3],
        qdd: [f64; 3],
    ) -> Option<[f64; 3]> {
        self.inverse(m, c, qd, qdd).ok()
    }
}

#[cfg(test)]
mod tests {
    use crate::dynamics::Dynamics;
    use crate::model::mass::MassModel;
    use crate::motion::{plan, MotionLimits, Path, PlanOptions};

    /// With a torque limit, the samples' torques hold it, and the timing is
    /// slower than without; without a torque limit but with a mass model,
    /// the samples carry the torques all the same.
    #[test]
    fn torque_limits_hold_on_the_samples() {
        let m = crate::presets::get("tau-triangular").unwrap();
        let mass = MassModel {
            arm_inertia: [1.0, 1.0, 1.0],
            link_mass: alloc::vec![0.05],
            platform_mass: 0.3,
            payload: 0.2,
            ..MassModel::default()
        };
        let d = Dynamics::with_mass(&m, &mass).unwrap();
        let path = Path::spline(&[[1.0, -0.3, 0.0], [1.3, 0.1, 0.05], [1.6, 0.3, 0.0]]).unwrap();
        let free = MotionLimits {
            velocity: Some([3.0; 3]),
            acceleration: Some([40.0; 3]),
            ..Default::default()
        };
        let o = PlanOptions::default();
        let fast = plan(&m, &path, &free, &o, Some(&d)).unwrap();
        let peak = fast
            .samples
            .iter()
            .filter_map(|s| s.tau)
            .flat_map(|t| t.map(f64::abs))
            .fold(0.0_f64, f64::max);
        assert!(peak > 0.0);
        // the drives must hold the pose at rest at both ends
        let hold = [fast.samples.first().unwrap(), fast.samples.last().unwrap()]
            .iter()
            .flat_map(|s| s.tau.unwrap().map(f64::abs))
            .fold(0.0_f64, f64::max);
        let limit = (0.6 * peak).max(1.1 * hold);
        assert!(
            limit < 0.9 * peak,
            "{limit} vs {peak}: the test needs a binding limit"
        );
        let bounded = MotionLimits {
            torque: Some([limit; 3]),
            ..free
        };
        let slow = plan(&m, &path, &bounded, &o, Some(&d)).unwrap();
        assert!(slow.summary.duration > fast.summary.duration);
        for s in &slow.samples {
            for t in s.tau.unwrap() {
                assert!(t.abs() <= limit * 1.005, "{t} > {limit}");
            }
        }
        assert!(slow.summary.peaks.torque.iter().any(|p| *p > 0.99));
        // a limit below the holding torque at the ends: not even at rest
        let weak = MotionLimits {
            torque: Some([0.9 * hold; 3]),
            ..free
        };
        let e = plan(&m, &path, &weak, &o, Some(&d)).unwrap_err();
        // the drive named holds more than its limit there
        match e {
            crate::motion::MotionError::HoldingTorque {
                drive,
                torque,
                limit,
                ..
            } => {
                assert!((1..=3).contains(&drive), "{e}");
                assert!(
                    torque.abs() > limit && (limit - 0.9 * hold).abs() < 1e-12,
                    "{e}"
                );
            }
            _ => panic!("{e}"),
        }
    }
}
