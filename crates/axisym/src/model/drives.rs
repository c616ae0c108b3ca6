//! The drives' limits, the robot file's optional `[drives]` table: per arm,
//! in the joint readings' sense (rad, rad/s, rad/s², rad/s³, N·m).

use serde::{Deserialize, Serialize};

/// Per-arm limits of the actuated drives (`[drives]` in the robot file).
///
/// Every entry is optional; a given one has three strictly positive finite
/// values, arm order as in the file. The kinematics ignore them; the
/// motion planner (`axisym::motion`) times paths under them and the
/// dynamics (`axisym::dynamics`) checks torques against `torque`.
///
/// ```
/// let d = axisym::Drives { velocity: Some([3.0, 3.0, 3.0]), ..Default::default() };
/// assert!(!d.is_empty());
/// assert!(axisym::Drives::default().is_empty());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Drives {
    /// `|q̇_k| ≤ velocity[k]` (rad/s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub velocity: Option<[f64; 3]>,
    /// `|q̈_k| ≤ acceleration[k]` (rad/s²).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub acceleration: Option<[f64; 3]>,
    /// `|q⃛_k| ≤ jerk[k]` (rad/s³).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub jerk: Option<[f64; 3]>,
    /// `|τ_k| ≤ torque[k]` (N·m), the drive torque on arm k about +z.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub torque: Option<[f64; 3]>,
    /// `position[k][0] ≤ q_k ≤ position[k][1]` (rad): each arm's range of
    /// travel, in the readings' sense (the soft limits of a controller).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub position: Option<[[f64; 2]; 3]>,
}

impl Drives {
    /// Whether no limit is set.
    pub fn is_empty(&self) -> bool {
        self.velocity.is_none()
            && self.acceleration.is_none()
            && self.jerk.is_none()
            && self.torque.is_none()
            && self.position.is_none()
    }

    /// Whether the readings `q` are within the position ranges (true
    /// without any), and if not the first arm (from 1) outside its range.
    ///
    /// ```
    /// let d = axisym::Drives { position: Some([[-1.0, 1.0]; 3]), ..Default::default() };
    /// assert_eq!(d.outside_position([0.0, 1.5, 0.0]), Some(2));
    /// assert_eq!(d.outside_position([0.0, 0.5, 0.0]), None);
    /// ```
    pub fn outside_position(&self, q: [f64; 3]) -> Option<usize> {
        let range = self.position?;
        (0..3)
            .find(|&k| !(range[k][0] <= q[k] && q[k] <= range[k][1]))
            .map(|k| k + 1)
    }

    /// The per-arm limits with their field names, in the file's order
    /// (`position`, a range per arm, apart).
    ///
    /// ```
    /// let d = axisym::Drives { jerk: Some([1.0, 2.0, 3.0]), ..Default::default() };
    /// assert_eq!(d.fields()[2], ("jerk", Some([1.0, 2.0, 3.0])));
    /// ```
    pub fn fields(&self) -> [(&'static str, Option<[f64; 3]>); 4] {
        [
            ("velocity", self.velocity),
            ("acceleration", self.acceleration),
            ("jerk", self.jerk),
            ("torque", self.torque),
        ]
    }
}
