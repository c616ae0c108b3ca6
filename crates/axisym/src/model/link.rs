//! A lower-arm link and an arm's working mode: plain data (paper §III).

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
