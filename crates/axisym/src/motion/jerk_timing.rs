//! The jerk-limited timing of one stretch (step 4 of [`super::plan()`]): the
//! second-order law of the scaled accelerations ([`super::jerk_scale`])
//! smoothed by its window, then the jerk passes ([`super::jerk_pass`]).

#[cfg(not(feature = "std"))]
use crate::math::Float as _;
use crate::motion::binding::Binding;
use crate::motion::error::MotionError;
use crate::motion::joint_path::GridPoint;
use crate::motion::limits::MotionLimits;
use crate::motion::time_law::TimeLaw;
use crate::motion::topp::{time_optimal, Profile, Scale, TorqueRows};
use alloc::vec::Vec;

/// Jerk passes at most before the uniform stretch takes what is left.
const JERK_PASSES: usize = 12;
/// The passes that widen the spanning window before any tightening.
const WIDENING_PASSES: usize = 4;

/// The limits' scales of `n` gridpoints with every acceleration scaled by
/// `alpha` ([`super::jerk_scale`]) and the speeds as given.
pub(crate) fn scaled(n: usize, alpha: f64) -> Vec<Scale> {
    alloc::vec![
        Scale {
            speed: 1.0,
            acceleration: alpha,
        };
        n
    ]
}

/// The time (s) the second-order `profile` spends bound by the joints' or
/// the TCP's accelerations, or braking ahead: the part of it that the
/// accelerations' scale lengthens ([`super::jerk_scale`]).
pub(crate) fn accelerating_time(profile: &Profile) -> f64 {
    let mut t = 0.0;
    for i in 0..profile.binding.len() {
        let accelerating = matches!(
            profile.binding[i],
            Binding::Acceleration(_) | Binding::TcpAcceleration | Binding::Braking
        );
        let speed = profile.x[i].max(0.0).sqrt() + profile.x[i + 1].max(0.0).sqrt();
        if accelerating && speed > 0.0 {
            t += 2.0 * (profile.s[i + 1] - profile.s[i]) / speed;
        }
    }
    t
}

/// The jerk-limited timing of one stretch: the law smoothed, then the
/// jerk passes ([`super::jerk_pass`]).
pub(crate) struct JerkTiming<'a> {
    pub points: &'a [GridPoint],
    pub limits: &'a MotionLimits,
    pub torque: Option<&'a [TorqueRows]>,
    pub jerk: [f64; 3],
    /// The servo period (s).
    pub period: f64,
}

impl JerkTiming<'_> {
    /// The step at which a pass samples `law`: the period, or a 200th of
    /// the smoothing window where that is longer. The smoothed law's
    /// jerk changes over a window, so a slow law (a low jerk limit, hours
    /// of samples) is judged from a few thousand samples a pass; what the
    /// coarser step misses, the samples' own check at the period takes by
    /// the uniform stretch.
    fn step(&self, law: &TimeLaw) -> f64 {
        self.period.max(law.window() / 200.0)
    }

    /// One jerk pass over `law` at [`Self::step`]: the largest excess
    /// ratio, with `scales` tightened where it exceeds a limit.
    fn worst(&self, law: &TimeLaw, scales: &mut [Scale]) -> f64 {
        super::jerk_pass::tighten(
            law,
            self.points,
            self.limits,
            self.jerk,
            self.step(law),
            scales,
        )
    }

    /// From the second-order `law` (and its `binding`) of the
    /// accelerations scaled by `alpha`, smoothed by `window`: the
    /// jerk-limited law, its binding and the passes it took. With `widen`,
    /// the first passes widen the window by the excess instead of
    /// tightening the limits locally: the spanning window of
    /// [`super::jerk_scale::spanning`] keeps its shape that way, where a
    /// local tightening would break the alignment of its steps.
    pub(crate) fn run(
        &self,
        alpha: f64,
        window: f64,
        law: TimeLaw,
        binding: Vec<Binding>,
        widen: bool,
    ) -> Result<(TimeLaw, Vec<Binding>, usize), MotionError> {
        let uniform = scaled(self.points.len(), alpha);
        let mut scales = uniform.clone();
        let (mut law, mut binding) = (law.smoothed(window), binding);
        let mut passes = 0;
        if widen {
            for _ in 0..WIDENING_PASSES {
                let worst = self.worst(&law, &mut scales);
                scales.clone_from(&uniform);
                if worst <= 1.0 + 1e-4 {
                    return Ok((law, binding, passes));
                }
                passes += 1;
                let w = law.window() * worst * 1.001;
                law = law.smoothed(w);
            }
        }
        // the window as the widening left it
        let window = law.window();
        for _ in 0..JERK_PASSES {
            let worst = self.worst(&law, &mut scales);
            if worst <= 1.0 + 1e-4 {
                break;
            }
            passes += 1;
            let profile = time_optimal(self.points, self.limits, self.torque, &scales)?;
            law = TimeLaw::new(&profile)?.smoothed(window);
            binding = profile.binding;
        }
        Ok((law, binding, passes))
    }
}
