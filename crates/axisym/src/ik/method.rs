//! The IK methods by name, and [`solve_with`], which runs one of them.
//!
//! | method | applies | paper |
//! |---|---|---|
//! | [`Method::SemiNumerical`] | always | §V-B, eq. 14/15 |
//! | [`Method::TcpAtJoint`] | the TCP has the horizontal position of a coupled-arm platform joint | §V-C, eq. 16/17 |
//! | [`Method::Parallel`] | the coupled arm's two links are parallel | §V-D, eq. 18–20 |
//! | [`Method::Triangular`] | the coupled arm's two upper-arm joints coincide horizontally | §V-D, Fig. 4b |
//! | [`Method::Polynomial`] | always | beyond the paper |
//! | [`Method::Numerical`] | always | §VII's baseline |
//! | [`Method::Auto`] | always: the first that applies of tcp-at-joint, parallel, triangular, semi-numerical | |
//!
//! Whether a method applies is decided from the geometry when the
//! manipulator is built ([`crate::Applicability`]).

use super::{numerical, parallel, polynomial, semi_numerical, tcp_at_joint, triangular};
use super::{IkSolution, YawSeed};
use crate::error::IkError;
use crate::model::Manipulator;

/// An inverse-kinematics method.
///
/// ```
/// use axisym::ik::Method;
/// let m: Method = "tcp-at-joint".parse().unwrap();
/// assert_eq!(m, Method::TcpAtJoint);
/// assert_eq!(m.name(), "tcp-at-joint");
/// assert!("newton".parse::<Method>().is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Method {
    /// The fastest exact method that applies ([`crate::Applicability::auto`]).
    #[default]
    Auto,
    /// Semi-numerical: the yaw from the coupled arm's eq. (14)/(15), then the
    /// other arms (paper §V-B). Always applies.
    SemiNumerical,
    /// The TCP has the horizontal position of a platform joint of the
    /// coupled arm: that arm's angle at once, the yaw from eq. (16) in closed
    /// form (paper §V-C).
    TcpAtJoint,
    /// The coupled arm's two links are parallel: `φ − q` is constant, one
    /// triangle gives q (paper §V-D, eq. 18–20, Fig. 4a).
    Parallel,
    /// The coupled arm's two upper-arm joints share their horizontal
    /// position: two circle intersections (paper §V-D, Fig. 4b).
    Triangular,
    /// Every root of the eliminated degree-8 yaw polynomial, the valid one
    /// nearest the seed (beyond the paper). Always applies.
    Polynomial,
    /// Newton on all four unknowns and the four independent length
    /// equations at once (the baseline the paper's §VII asks for). Always
    /// applies.
    Numerical,
}

impl Method {
    /// Every method, in the order of the command line's help.
    pub const ALL: [Method; 7] = [
        Method::Auto,
        Method::SemiNumerical,
        Method::TcpAtJoint,
        Method::Parallel,
        Method::Triangular,
        Method::Polynomial,
        Method::Numerical,
    ];

    /// The concrete methods in `auto`'s order of preference: analytical ones
    /// first (fastest first, as measured on the presets), then the general
    /// ones.
    pub const PREFERENCE: [Method; 6] = [
        Method::TcpAtJoint,
        Method::Parallel,
        Method::Triangular,
        Method::SemiNumerical,
        Method::Polynomial,
        Method::Numerical,
    ];

    /// The method's name on the command line.
    ///
    /// ```
    /// assert_eq!(axisym::ik::Method::SemiNumerical.name(), "semi-numerical");
    /// ```
    pub fn name(self) -> &'static str {
        match self {
            Method::Auto => "auto",
            Method::SemiNumerical => "semi-numerical",
            Method::TcpAtJoint => "tcp-at-joint",
            Method::Parallel => "parallel",
            Method::Triangular => "triangular",
            Method::Polynomial => "polynomial",
            Method::Numerical => "numerical",
        }
    }

    /// One line about the method, for help texts.
    ///
    /// ```
    /// assert!(axisym::ik::Method::Parallel.summary().contains("parallel"));
    /// ```
    pub fn summary(self) -> &'static str {
        match self {
            Method::Auto => "the fastest exact method that applies to the robot",
            Method::SemiNumerical => "yaw from the coupled arm's equation, then the arms (§V-B)",
            Method::TcpAtJoint => "TCP above a coupled-arm platform joint (§V-C)",
            Method::Parallel => "the coupled arm's links are parallel (§V-D, Fig. 4a)",
            Method::Triangular => "the coupled arm's upper-arm joints coincide (§V-D, Fig. 4b)",
            Method::Polynomial => "every root of the degree-8 yaw polynomial, no initial guess",
            Method::Numerical => "Newton on all four unknowns at once (baseline)",
        }
    }

    /// Whether the method is one of the paper's closed-form solutions.
    ///
    /// ```
    /// use axisym::ik::Method;
    /// assert!(Method::Triangular.is_analytical() && !Method::Numerical.is_analytical());
    /// ```
    pub fn is_analytical(self) -> bool {
        matches!(
            self,
            Method::TcpAtJoint | Method::Parallel | Method::Triangular
        )
    }

    /// The concrete method this one stands for on `m`: [`Method::Auto`]
    /// becomes [`crate::Applicability::auto`], any other method itself if it
    /// applies.
    ///
    /// ```
    /// use axisym::ik::Method;
    /// let m = axisym::presets::get("tau-parallel").unwrap();
    /// assert_eq!(Method::Auto.resolve(&m), Ok(Method::Parallel));
    /// assert!(Method::Triangular.resolve(&m).is_err());
    /// ```
    ///
    /// # Errors
    ///
    /// [`IkError::NotApplicable`], with the reason, for a method that does
    /// not apply to `m`.
    pub fn resolve(self, m: &Manipulator) -> Result<Method, IkError> {
        if self == Method::Auto {
            return Ok(m.applicability().auto());
        }
        m.applicability()
            .applies(self)
            .map(|()| self)
            .map_err(|why| IkError::NotApplicable {
                method: self.name(),
                why,
            })
    }
}

impl std::fmt::Display for Method {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A method name that is not one of [`Method::ALL`].
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown method `{name}`; the methods are: auto, semi-numerical, tcp-at-joint, parallel, triangular, polynomial, numerical")]
pub struct UnknownMethod {
    /// The name given.
    pub name: String,
}

impl std::str::FromStr for Method {
    type Err = UnknownMethod;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Method::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| UnknownMethod {
                name: s.to_string(),
            })
    }
}

/// Solves one pose with a given method. The seed starts the iterative
/// methods; the analytical ones use it only to choose between two valid
/// solutions (which the branch invariants rarely leave).
///
/// ```
/// use axisym::ik::{self, Method, YawSeed};
/// let m = axisym::presets::get("tau-triangular").unwrap();
/// let tcp = [1.3, -0.2, 0.1];
/// let exact = ik::solve_with(&m, tcp, Method::Triangular, YawSeed::Reference).unwrap();
/// let semi = ik::solve_with(&m, tcp, Method::SemiNumerical, YawSeed::Reference).unwrap();
/// assert!((exact.phi - semi.phi).abs() < 1e-12);
/// assert!(ik::solve_with(&m, tcp, Method::Parallel, YawSeed::Reference).is_err());
/// ```
///
/// # Errors
///
/// [`IkError::NotApplicable`] when the method does not apply to `m`, else
/// the method's own errors (out of reach, singular, non-finite input).
pub fn solve_with(
    m: &Manipulator,
    tcp: [f64; 3],
    method: Method,
    seed: YawSeed,
) -> Result<IkSolution, IkError> {
    match method {
        Method::Auto => solve_with(m, tcp, m.applicability().auto(), seed),
        Method::SemiNumerical => semi_numerical::solve(m, tcp, seed),
        Method::TcpAtJoint => tcp_at_joint::solve(m, tcp, seed),
        Method::Parallel => parallel::solve(m, tcp, seed),
        Method::Triangular => triangular::solve(m, tcp, seed),
        Method::Polynomial => polynomial::solve(m, tcp, seed),
        Method::Numerical => numerical::solve(m, tcp, seed),
    }
}

/// A candidate solution of the coupled arm: `(cos φ, sin φ)` and
/// `(cos q, sin q)`, closing both of its links. The analytical methods
/// build them without `atan2` or `acos`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Candidate {
    pub cos_phi: f64,
    pub sin_phi: f64,
    pub cos_q: f64,
    pub sin_q: f64,
}

/// The end of every analytical method: of the candidates, the ones in the
/// arm's working mode on home's branch (`ik::judge`), the nearest to the
/// seed; then the other arms ([`super::complete_at`]).
///
/// A closed form is exact in exact arithmetic, but near a tangency (a circle
/// intersection or a triangle at its limit) rounding in the square root
/// grows to ~√ε. So every candidate's closure of the coupled arm's two links
/// is checked; one that misses by more than 1e-12 of the scale is polished
/// by Newton on the eliminated equation (as the semi-numerical method
/// iterates) and kept only if it then closes.
pub(crate) fn select(
    m: &Manipulator,
    tcp: [f64; 3],
    candidates: &[Candidate],
    seed: YawSeed,
) -> Result<IkSolution, IkError> {
    let coupled = super::Coupled::new(&m.constraints, tcp);
    // the seed's (sin, cos), computed only when two candidates are valid
    let mut seed_dir: Option<(f64, f64)> = None;
    let mut best: Option<Candidate> = None;
    let mut singular = None;
    for &cand in candidates {
        let j = coupled.j.at(cand.cos_phi, cand.sin_phi);
        let k = coupled.k.at(cand.cos_phi, cand.sin_phi);
        let miss = (j.g(cand.sin_q, cand.cos_q) / m.constraints[0].l)
            .abs()
            .max((k.g(cand.sin_q, cand.cos_q) / m.constraints[1].l).abs());
        let (cand, root) = if miss <= 2e-12 * m.scale {
            // the link equations are at hand: classify from them
            let root = super::classify_abc(
                j,
                k,
                coupled.j.derivative_at(cand.cos_phi, cand.sin_phi),
                coupled.k.derivative_at(cand.cos_phi, cand.sin_phi),
                cand.sin_q,
                cand.cos_q,
            );
            (cand, root)
        } else {
            let phi = cand.sin_phi.atan2(cand.cos_phi);
            let polished = super::semi_numerical::newton_at(&coupled, phi)
                .and_then(|(p, c, s)| super::semi_numerical::candidate_at(m, &coupled, p, c, s));
            let Some(p) = polished else { continue };
            let cand = Candidate {
                cos_phi: p.cos_phi,
                sin_phi: p.sin_phi,
                cos_q: p.cos_q,
                sin_q: p.sin_q,
            };
            (
                cand,
                coupled.classify(cand.cos_phi, cand.sin_phi, cand.sin_q, cand.cos_q),
            )
        };
        match super::judge(m, &root) {
            super::Verdict::Valid => match best {
                None => best = Some(cand),
                Some(b) => {
                    // the nearer to the seed has the larger cos(φ − φ0)
                    let (s0, c0) = *seed_dir.get_or_insert_with(|| seed.value(m, tcp).sin_cos());
                    if cand.cos_phi * c0 + cand.sin_phi * s0 > b.cos_phi * c0 + b.sin_phi * s0 {
                        best = Some(cand);
                    }
                }
            },
            super::Verdict::Singular(s) => singular = singular.or(Some(s)),
            super::Verdict::Other => {}
        }
    }
    match (best, singular) {
        (Some(c), _) => {
            let phi = c.sin_phi.atan2(c.cos_phi);
            super::complete_at(m, tcp, phi, c.cos_phi, c.sin_phi, c.cos_q, c.sin_q)
        }
        (None, Some(s)) => Err(IkError::Singular(s)),
        (None, None) => Err(IkError::NoYaw {
            arm: m.constraints[0].arm + 1,
        }),
    }
}

/// The two roots of `A + B sin φ + C cos φ = 0` as `(cos φ, sin φ)`:
/// `φ = β ∓ δ` with `β = atan2(B, C)` and `cos δ = −A / hypot(B, C)` (the
/// geometric form of eq. 9/11), computed without `atan2`/`acos`; `cos δ`
/// is clamped only within rounding. `None` when there is no real root, or
/// when `B = C = 0` (the equation does not depend on φ).
pub(crate) fn trig_roots(a: f64, b: f64, c: f64) -> Option<[(f64, f64); 2]> {
    let rho = (b * b + c * c).sqrt();
    if !(rho > 0.0) {
        return None;
    }
    let cos_d = -a / rho;
    let cos_d = if cos_d.abs() <= 1.0 {
        cos_d
    } else if cos_d.abs() <= 1.0 + crate::arm::ACOS_ROUNDING {
        cos_d.signum()
    } else {
        return None;
    };
    let sin_d = (1.0 - cos_d * cos_d).max(0.0).sqrt();
    let (cos_b, sin_b) = (c / rho, b / rho);
    Some([
        (cos_b * cos_d + sin_b * sin_d, sin_b * cos_d - cos_b * sin_d),
        (cos_b * cos_d - sin_b * sin_d, sin_b * cos_d + cos_b * sin_d),
    ])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trig_roots_solve_the_equation() {
        for (a, b, c) in [
            (0.3, 1.0, -0.5),
            (-1.0, 0.2, 2.0),
            (0.0, 0.0, 1.0),
            (1.0, 1.0, 0.0),
        ] {
            let roots = trig_roots(a, b, c).unwrap();
            for (cos, sin) in roots {
                assert!((a + b * sin + c * cos).abs() < 1e-15);
                assert!((cos * cos + sin * sin - 1.0).abs() < 1e-15);
            }
        }
        assert!(trig_roots(2.0, 1.0, 1.0).is_none());
        assert!(trig_roots(0.0, 0.0, 0.0).is_none());
    }

    #[test]
    fn every_name_parses_back() {
        for method in Method::ALL {
            assert_eq!(method.name().parse::<Method>(), Ok(method));
            assert_eq!(method.to_string(), method.name());
        }
        let err = "fast".parse::<Method>().unwrap_err();
        assert!(err.to_string().contains("unknown method `fast`"));
    }
}
