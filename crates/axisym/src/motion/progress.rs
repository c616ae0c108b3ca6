//! How far a [`plan_with_progress`](super::plan_with_progress) call has
//! come, for a progress bar on long paths.

/// One report of [`plan_with_progress`](super::plan_with_progress): which
/// step runs, and how much of it is done.
///
/// The timing (the grid's IK, TOPP-RA and the jerk passes) goes stretch by
/// stretch along the path; the samples are solved in chunks (on every core
/// for a long trajectory, so the reports may come from several threads),
/// and are solved again if a uniform stretch was needed (`attempt` counts
/// from 0). Both counts only grow within a step.
///
/// ```
/// use axisym::motion::Progress;
/// let p = Progress::Sampling { done: 640, total: 1280, attempt: 0 };
/// assert_eq!(p.fraction(), 0.5);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum Progress {
    /// The path timed up to arc length `s` of `length` (metres).
    Timing {
        /// Arc length timed so far (m).
        s: f64,
        /// The path's whole length (m).
        length: f64,
    },
    /// `done` samples of `total` solved by the IK.
    Sampling {
        /// Samples solved so far.
        done: usize,
        /// Samples of the trajectory.
        total: usize,
        /// 0 the first time; 1, 2, … after a uniform stretch.
        attempt: usize,
    },
}

impl Progress {
    /// The step's fraction done, in `[0, 1]`.
    ///
    /// ```
    /// use axisym::motion::Progress;
    /// assert_eq!(Progress::Timing { s: 0.3, length: 1.2 }.fraction(), 0.25);
    /// assert_eq!(Progress::Timing { s: 0.0, length: 0.0 }.fraction(), 1.0);
    /// ```
    pub fn fraction(&self) -> f64 {
        let (done, total) = match *self {
            Progress::Timing { s, length } => (s, length),
            Progress::Sampling { done, total, .. } => (done as f64, total as f64),
        };
        if total > 0.0 {
            (done / total).clamp(0.0, 1.0)
        } else {
            1.0
        }
    }
}
