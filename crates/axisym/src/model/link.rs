//! A lower-arm link and an arm's working mode: plain data (paper §III).

#[cfg(not(feature = "std"))]
use crate::math::Float as _;
use serde::{Deserialize, Serialize};

/// One lower-arm link `L_ij` (paper §III, eq. 1–6).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Link {
    /// `a_ij`: perpendicular distance of the upper-arm joint `U_ij` from the
    /// common axis (m).
    pub a: f64,
    /// `h_ij`: height of `U_ij` (m).
    pub h: f64,
    /// `l_ij`: link length, `|P_ij − U_ij|` (m).
    pub l: f64,
    /// `Mp_ij`: the platform joint `P_ij` in the tool frame M (m).
    pub p: [f64; 3],
    /// `θ_ij`: angular offset of `U_ij` around the axis from the arm's
    /// reference line (rad); the paper has 0.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub theta: f64,
}

impl Link {
    /// The upper-arm joint `U_ij` in the base frame F when its arm reads `q`
    /// (eq. 1): `(a cos(q + θ), a sin(q + θ), h)`.
    ///
    /// ```
    /// let link = axisym::Link { a: 0.8, h: 0.1, l: 1.0, p: [0.0; 3], theta: 0.0 };
    /// let u = link.upper_joint(std::f64::consts::FRAC_PI_2);
    /// assert!(u[0].abs() < 1e-15 && (u[1] - 0.8).abs() < 1e-15 && u[2] == 0.1);
    /// ```
    pub fn upper_joint(&self, q: f64) -> [f64; 3] {
        let (s, c) = (q + self.theta).sin_cos();
        [self.a * c, self.a * s, self.h]
    }

    /// The platform joint `P_ij` in F for the platform at `tcp` with yaw
    /// `phi` (eq. 2): `tcp + R_z(φ) Mp_ij`.
    ///
    /// ```
    /// let link = axisym::Link { a: 0.8, h: 0.0, l: 1.0, p: [0.1, 0.0, -0.2], theta: 0.0 };
    /// let p = link.platform_joint([1.0, 0.0, 0.0], std::f64::consts::FRAC_PI_2);
    /// assert!((p[0] - 1.0).abs() < 1e-15 && (p[1] - 0.1).abs() < 1e-15 && p[2] == -0.2);
    /// ```
    pub fn platform_joint(&self, tcp: [f64; 3], phi: f64) -> [f64; 3] {
        let (s, c) = phi.sin_cos();
        let [mx, my, mz] = self.p;
        [
            tcp[0] + c * mx - s * my,
            tcp[1] + s * mx + c * my,
            tcp[2] + mz,
        ]
    }
}

fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

/// The working mode of an upper arm (paper Fig. 3, eq. 11).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum WorkingMode {
    /// `q + θ = q_m − q_d`: seen from above, the upper arm is clockwise of the
    /// direction to the platform joint.
    Right,
    /// `q + θ = q_m + q_d`.
    Left,
}

impl WorkingMode {
    /// `'R'` or `'L'`.
    ///
    /// ```
    /// assert_eq!(axisym::WorkingMode::Left.letter(), 'L');
    /// ```
    pub fn letter(self) -> char {
        match self {
            WorkingMode::Right => 'R',
            WorkingMode::Left => 'L',
        }
    }
}

impl core::fmt::Display for WorkingMode {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            WorkingMode::Right => "right",
            WorkingMode::Left => "left",
        })
    }
}
