//! Free parameters of a design, their bounds, and the parametrisation that
//! turns a vector of values into an assembled candidate.
//!
//! The home pose (TCP, yaw, arm angles) stays fixed; a parameter moves a
//! joint (`a`, `θ`, `h` of the upper-arm joint `U_ij`, `Mp_ij` of the
//! platform joint), and every link length follows from home:
//! `l_ij = |P_ij − U_ij|` there (paper eq. 1–6). So every candidate closes
//! at home by construction, in the same arm angles. A parameter of a link in
//! a vertical parallelogram moves the whole parallelogram (both links), so
//! the structure is kept. Freeing a link length `l` instead derives the drop
//! `Mp_z` from it.

use super::error::DesignError;
use super::names::{Field, Keep, ParameterId};
use crate::{HomeConfiguration, Link, Manipulator, ManipulatorSpec};
use std::str::FromStr;

impl FromStr for ParameterId {
    type Err = DesignError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = || DesignError::BadParameterName {
            name: s.to_string(),
        };
        let digits = s
            .find(|c: char| c.is_ascii_digit())
            .filter(|&i| s.len() == i + 2)
            .ok_or_else(bad)?;
        let (name, numbers) = s.split_at(digits);
        let field = Field::ALL
            .into_iter()
            .find(|f| f.name() == name)
            .ok_or_else(bad)?;
        let mut n = numbers.chars().filter_map(|c| c.to_digit(10));
        let (arm, link) = (n.next().ok_or_else(bad)?, n.next().ok_or_else(bad)?);
        if arm == 0 || link == 0 {
            return Err(bad());
        }
        Ok(ParameterId {
            arm: arm as usize,
            link: link as usize,
            field,
        })
    }
}

/// A free parameter with its bounds (inclusive).
///
/// ```
/// use axisym::design::Parameter;
/// let p = Parameter::new("a32".parse().unwrap(), 0.4, 1.2);
/// assert!(p.contains(0.7) && !p.contains(1.3));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Parameter {
    /// Which field of which link.
    pub id: ParameterId,
    /// Lower bound.
    pub lower: f64,
    /// Upper bound.
    pub upper: f64,
}

impl Parameter {
    /// A parameter with bounds.
    pub fn new(id: ParameterId, lower: f64, upper: f64) -> Self {
        Parameter { id, lower, upper }
    }

    /// Whether a value lies within the bounds.
    pub fn contains(&self, value: f64) -> bool {
        value >= self.lower && value <= self.upper
    }
}

impl FromStr for Keep {
    type Err = DesignError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        [Keep::TcpAtJoint, Keep::Parallel, Keep::Triangular]
            .into_iter()
            .find(|k| k.name() == s)
            .ok_or_else(|| DesignError::BadKeep {
                name: s.to_string(),
            })
    }
}

/// The links that one parameter moves together: a single link, or every
/// link of a vertical parallelogram (arm and links from 0).
fn class_of(m: &Manipulator, arm: usize, link: usize) -> Vec<usize> {
    m.structure()
        .parallelograms()
        .into_iter()
        .find(|(a, links)| *a == arm && links.contains(&link))
        .map_or_else(|| vec![link], |(_, links)| links)
}

/// The links (arm, link, from 0) in no parallelogram: the ones a design
/// moves by default.
pub fn single_links(m: &Manipulator) -> Vec<(usize, usize)> {
    let pairs = m.structure().parallelograms();
    let mut out = Vec::new();
    for (i, arm) in m.arms().iter().enumerate() {
        for j in 0..arm.links.len() {
            if !pairs.iter().any(|(a, l)| *a == i && l.contains(&j)) {
                out.push((i, j));
            }
        }
    }
    out
}

/// Default bounds of a field around its start value, in units of the
/// manipulator's scale `s`: `a` ± 0.4 s (at least 0.05 s), `θ` ± 0.8 rad,
/// `px`, `py`, `pz`, `h` ± 0.3 s, `l` ± 30 %.
pub fn default_bounds(m: &Manipulator, id: ParameterId) -> Option<Parameter> {
    let link = m
        .arms()
        .get(id.arm.checked_sub(1)?)?
        .links
        .get(id.link.checked_sub(1)?)?;
    let s = m.scale();
    let v = id.field.get(link);
    let (lower, upper) = match id.field {
        Field::A => ((v - 0.4 * s).max(0.05 * s).min(v), v + 0.4 * s),
        Field::Theta => (v - 0.8, v + 0.8),
        Field::Px | Field::Py | Field::Pz | Field::H => (v - 0.3 * s, v + 0.3 * s),
        Field::L => (0.7 * v, 1.3 * v),
    };
    Some(Parameter::new(id, lower, upper))
}

/// The default free parameters: `a`, `θ`, `px`, `py` of every link in no
/// parallelogram (plus `pz` when `with_height`, for a region that spans
/// heights), less what the kept properties derive. The yaw depends on the
/// coupled arm alone (its two constraints fix φ for a TCP); when that arm has
/// no link outside a parallelogram (4/1/1), its two parallelograms are free
/// too. On a plane at home's
/// height only the horizontal layout matters: the drop of each link there is
/// that of home.
///
/// ```
/// let m = axisym::presets::get("symmetric-parallel").unwrap();
/// let free = axisym::design::parameters::default_parameters(&m, &[], false);
/// let names: Vec<String> = free.iter().map(|p| p.id.to_string()).collect();
/// assert_eq!(names, ["theta31", "px31", "py31", "a31", "theta32", "px32", "py32", "a32"]);
/// ```
pub fn default_parameters(m: &Manipulator, keep: &[Keep], with_height: bool) -> Vec<Parameter> {
    let derived = derived_fields(m, keep);
    let c = m.structure().coupled_arm();
    let mut links = single_links(m);
    if !links.iter().any(|&(arm, _)| arm == c) {
        // 4/1/1: the yaw is the coupled arm's alone, so free its parallelograms
        links.extend(m.structure().coupled_links().map(|l| (c, l)));
        links.sort_unstable();
    }
    let mut out = Vec::new();
    for (arm, link) in links {
        for field in [Field::Theta, Field::Px, Field::Py, Field::Pz, Field::A] {
            if field == Field::Pz && !with_height {
                continue;
            }
            let id = ParameterId {
                arm: arm + 1,
                link: link + 1,
                field,
            };
            if derived.contains(&(arm, link, field)) {
                continue;
            }
            out.extend(default_bounds(m, id));
        }
    }
    out
}

/// The joint of the coupled arm under the TCP (`Mp_xy = 0`), from 0, if any.
fn tcp_joint(m: &Manipulator) -> Option<usize> {
    let tol = crate::EXACT_GEOMETRY * m.scale();
    let arm = &m.arms()[m.structure().coupled_arm()];
    m.structure()
        .coupled_links()
        .into_iter()
        .find(|&l| arm.links[l].p[0].hypot(arm.links[l].p[1]) <= tol)
}

/// Fields (arm, link, field; from 0) that the kept properties derive.
fn derived_fields(m: &Manipulator, keep: &[Keep]) -> Vec<(usize, usize, Field)> {
    let c = m.structure().coupled_arm();
    let [_, k] = m.structure().coupled_links();
    let mut out = Vec::new();
    for keep in keep {
        let (link, fields): (usize, &[Field]) = match keep {
            Keep::TcpAtJoint => match tcp_joint(m) {
                Some(t) => (t, &[Field::Px, Field::Py]),
                None => continue,
            },
            Keep::Parallel => (k, &[Field::Px, Field::Py, Field::Pz]),
            Keep::Triangular => (k, &[Field::A, Field::Theta]),
        };
        for l in class_of(m, c, link) {
            out.extend(fields.iter().map(|&f| (c, l, f)));
        }
    }
    out
}

/// The map from a vector of parameter values to a candidate description.
#[derive(Debug, Clone)]
pub struct Parametrisation {
    base: ManipulatorSpec,
    home: HomeConfiguration,
    parameters: Vec<Parameter>,
    /// For each parameter, the links (from 0) of its arm that it moves.
    classes: Vec<Vec<usize>>,
    keep: Vec<Keep>,
    coupled: (usize, [usize; 2]),
    /// The classes (parallelograms or single links) of the coupled arm's two
    /// independent links.
    coupled_classes: [Vec<usize>; 2],
    tcp_joint: Option<usize>,
    start: Vec<f64>,
}

impl Parametrisation {
    /// Checks the parameters and the kept properties against the start
    /// manipulator.
    ///
    /// ```
    /// use axisym::design::{parameters::{default_parameters, Parametrisation}, Keep};
    /// let m = axisym::presets::get("symmetric-quadrilateral").unwrap();
    /// let free = default_parameters(&m, &[Keep::TcpAtJoint], false);
    /// let p = Parametrisation::new(&m, free, &[Keep::TcpAtJoint]).unwrap();
    /// let spec = p.candidate(p.start()).unwrap();
    /// let c = axisym::Manipulator::new(spec).unwrap();
    /// assert!(c.applicability().applies(axisym::ik::Method::TcpAtJoint).is_ok());
    /// ```
    ///
    /// # Errors
    ///
    /// [`DesignError::NoSuchParameter`], [`DesignError::DuplicateParameter`],
    /// [`DesignError::BadBounds`], [`DesignError::StartOutsideBounds`],
    /// [`DesignError::KeepNotHeld`], [`DesignError::ParameterDerivedByKeep`].
    pub fn new(
        m: &Manipulator,
        parameters: Vec<Parameter>,
        keep: &[Keep],
    ) -> Result<Self, DesignError> {
        for &k in keep {
            m.applicability()
                .applies(k.method())
                .map_err(|why| DesignError::KeepNotHeld { keep: k, why })?;
        }
        let derived = derived_fields(m, keep);
        let mut classes = Vec::with_capacity(parameters.len());
        let mut start = Vec::with_capacity(parameters.len());
        let mut seen: Vec<(usize, usize, Field)> = Vec::new();
        for p in &parameters {
            let id = p.id;
            let link = id
                .arm
                .checked_sub(1)
                .and_then(|a| m.arms().get(a))
                .and_then(|arm| arm.links.get(id.link.wrapping_sub(1)))
                .ok_or_else(|| DesignError::NoSuchParameter {
                    id,
                    clustering: m.structure().clustering(),
                    links: m.arms().iter().map(|a| a.links.len()).collect(),
                })?;
            let (arm, l) = (id.arm - 1, id.link - 1);
            let class = class_of(m, arm, l);
            for &member in &class {
                if seen.contains(&(arm, member, id.field))
                    || (matches!(id.field, Field::L | Field::Pz)
                        && seen.contains(&(
                            arm,
                            member,
                            if id.field == Field::L {
                                Field::Pz
                            } else {
                                Field::L
                            },
                        )))
                {
                    return Err(DesignError::DuplicateParameter { id });
                }
                if derived.contains(&(arm, member, id.field)) {
                    let keep = keep
                        .iter()
                        .copied()
                        .find(|&k| derived_fields(m, &[k]).contains(&(arm, member, id.field)))
                        .unwrap_or(Keep::Parallel);
                    return Err(DesignError::ParameterDerivedByKeep { id, keep });
                }
            }
            seen.extend(class.iter().map(|&member| (arm, member, id.field)));
            let value = id.field.get(link);
            if !(p.lower.is_finite() && p.upper.is_finite() && p.lower < p.upper) {
                return Err(DesignError::BadBounds {
                    id,
                    lower: p.lower,
                    upper: p.upper,
                });
            }
            if !p.contains(value) {
                return Err(DesignError::StartOutsideBounds {
                    id,
                    value,
                    lower: p.lower,
                    upper: p.upper,
                });
            }
            classes.push(class);
            start.push(value);
        }
        let s = m.structure();
        Ok(Parametrisation {
            base: m.spec().clone(),
            home: m.home(),
            parameters,
            classes,
            keep: keep.to_vec(),
            coupled: (s.coupled_arm(), s.coupled_links()),
            coupled_classes: s.coupled_links().map(|l| class_of(m, s.coupled_arm(), l)),
            tcp_joint: tcp_joint(m),
            start,
        })
    }

    /// The free parameters, in the order of the value vectors.
    pub fn parameters(&self) -> &[Parameter] {
        &self.parameters
    }

    /// The kept properties.
    pub fn keep(&self) -> &[Keep] {
        &self.keep
    }

    /// The start manipulator's values.
    pub fn start(&self) -> &[f64] {
        &self.start
    }

    /// The values clamped into the bounds, and how far outside they were (in
    /// units of each bound's width, summed).
    pub fn clamp(&self, x: &[f64]) -> (Vec<f64>, f64) {
        let mut outside = 0.0;
        let clamped = self
            .parameters
            .iter()
            .zip(x)
            .map(|(p, &v)| {
                let v = if v.is_finite() { v } else { p.lower };
                let c = v.clamp(p.lower, p.upper);
                outside += (v - c).abs() / (p.upper - p.lower);
                c
            })
            .collect();
        (clamped, outside)
    }

    /// The candidate description for a vector of values (one per parameter,
    /// within the bounds): the joints moved, the kept properties derived,
    /// every moved link's length from home. Home is the start's, to machine
    /// precision. `None` when a freed length is shorter than its link's
    /// horizontal span at home (no drop gives it).
    pub fn candidate(&self, x: &[f64]) -> Option<ManipulatorSpec> {
        let mut spec = self.base.clone();
        let mut moved: Vec<(usize, usize)> = Vec::new();
        let mut lengths: Vec<(usize, usize, f64)> = Vec::new();
        for ((p, class), &v) in self.parameters.iter().zip(&self.classes).zip(x) {
            let arm = p.id.arm - 1;
            let own = p.id.field.get(&self.base.arms[arm].links[p.id.link - 1]);
            for &l in class {
                let link = &mut spec.arms[arm].links[l];
                match p.id.field {
                    Field::A => link.a = v,
                    Field::Theta => link.theta = v,
                    Field::Px => link.p[0] = v,
                    Field::Py => link.p[1] = v,
                    // shift the whole parallelogram by the same amount
                    Field::H => link.h += v - own,
                    Field::Pz => link.p[2] += v - own,
                    Field::L => lengths.push((arm, l, v)),
                }
                moved.push((arm, l));
            }
        }
        let (c, [j, k]) = self.coupled;
        let (s, co) = self.home.phi.sin_cos();
        let qc = self.home.q[c];
        for keep in &self.keep {
            match keep {
                Keep::TcpAtJoint => {
                    if let Some(t) = self.tcp_joint {
                        for &l in &self.coupled_classes[usize::from(t == k)] {
                            spec.arms[c].links[l].p[0] = 0.0;
                            spec.arms[c].links[l].p[1] = 0.0;
                        }
                    }
                }
                Keep::Triangular => {
                    let (a, theta) = (spec.arms[c].links[j].a, spec.arms[c].links[j].theta);
                    for &l in &self.coupled_classes[1] {
                        spec.arms[c].links[l].a = a;
                        spec.arms[c].links[l].theta = theta;
                        moved.push((c, l));
                    }
                }
                Keep::Parallel => {
                    // P_k − P_j = U_k − U_j at home, in M: the links stay parallel.
                    let lj = spec.arms[c].links[j];
                    let lk = spec.arms[c].links[k];
                    let (uj, uk) = (upper(&lj, qc), upper(&lk, qc));
                    let d = [uk[0] - uj[0], uk[1] - uj[1]];
                    let p = [
                        lj.p[0] + co * d[0] + s * d[1],
                        lj.p[1] - s * d[0] + co * d[1],
                        lj.p[2] + (lk.h - lj.h),
                    ];
                    for &l in &self.coupled_classes[1] {
                        let link = &mut spec.arms[c].links[l];
                        let dz = link.p[2] - lk.p[2];
                        link.p = [p[0], p[1], p[2] + dz];
                        moved.push((c, l));
                    }
                }
            }
        }
        let tcp = self.home.tcp;
        for (arm, l, length) in lengths {
            let link = &mut spec.arms[arm].links[l];
            let d = joint_offset(link, self.home.q[arm], tcp, co, s);
            let horizontal = d[0].hypot(d[1]);
            let drop = (length * length - horizontal * horizontal).sqrt();
            if !drop.is_finite() {
                return None;
            }
            // P_z − U_z keeps its sign
            let sign = if d[2] < 0.0 { -1.0 } else { 1.0 };
            link.p[2] = link.h + sign * drop - tcp[2];
        }
        for (arm, l) in moved {
            let link = &mut spec.arms[arm].links[l];
            let d = joint_offset(link, self.home.q[arm], tcp, co, s);
            link.l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        }
        spec.home.tcp = tcp;
        spec.home.yaw = self.home.phi;
        Some(spec)
    }
}

/// `U_ij` in F at arm angle q.
fn upper(link: &Link, q: f64) -> [f64; 3] {
    let (s, c) = (q + link.theta).sin_cos();
    [link.a * c, link.a * s, link.h]
}

/// `P_ij − U_ij` in F at home.
fn joint_offset(link: &Link, q: f64, tcp: [f64; 3], cos_phi: f64, sin_phi: f64) -> [f64; 3] {
    let [mx, my, mz] = link.p;
    let p = [
        tcp[0] + cos_phi * mx - sin_phi * my,
        tcp[1] + sin_phi * mx + cos_phi * my,
        tcp[2] + mz,
    ];
    let u = upper(link, q);
    [p[0] - u[0], p[1] - u[1], p[2] - u[2]]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::presets;

    #[test]
    fn start_values_reproduce_the_start_manipulator() {
        for name in presets::names() {
            let m = presets::get(name).unwrap();
            let free = default_parameters(&m, &[], true);
            let p = Parametrisation::new(&m, free, &[]).unwrap();
            let spec = p.candidate(p.start()).unwrap();
            for (a, b) in spec.arms.iter().zip(m.arms()) {
                for (x, y) in a.links.iter().zip(&b.links) {
                    assert!((x.l - y.l).abs() < 1e-12, "{name}");
                    assert!(x.p.iter().zip(y.p).all(|(a, b)| (a - b).abs() < 1e-15));
                }
            }
            assert!(Manipulator::new(spec).is_ok(), "{name}");
        }
    }

    #[test]
    fn a_moved_parallelogram_stays_one() {
        let m = presets::get("tau-quadrilateral").unwrap();
        let id: ParameterId = "px21".parse().unwrap();
        let p = Parametrisation::new(&m, vec![default_bounds(&m, id).unwrap()], &[]).unwrap();
        let spec = p.candidate(&[p.start()[0] + 0.05]).unwrap();
        let links = &spec.arms[1].links;
        assert!((links[0].p[0] - links[1].p[0]).abs() < 1e-15);
        assert!((links[0].l - links[1].l).abs() < 1e-12);
        let c = Manipulator::new(spec).unwrap();
        assert_eq!(
            c.structure().parallelograms(),
            m.structure().parallelograms()
        );
    }

    #[test]
    fn kept_parallel_and_triangular_stay_so() {
        for (name, keep) in [
            ("symmetric-parallel", Keep::Parallel),
            ("tau-parallel", Keep::Parallel),
            ("tau-triangular", Keep::Triangular),
            ("triangular-411-a", Keep::Triangular),
        ] {
            let m = presets::get(name).unwrap();
            let free = default_parameters(&m, &[keep], false);
            let p = Parametrisation::new(&m, free, &[keep]).unwrap();
            let x: Vec<f64> = p
                .parameters()
                .iter()
                .zip(p.start())
                .map(|(q, &v)| v + 0.03 * (q.upper - q.lower))
                .collect();
            let c = Manipulator::new(p.candidate(&x).unwrap()).unwrap();
            assert!(c.applicability().applies(keep.method()).is_ok(), "{name}");
            assert!((c.home().tcp[0] - m.home().tcp[0]).abs() < 1e-15);
            assert!((c.home().phi - m.home().phi).abs() < 1e-9, "{name}");
        }
    }

    #[test]
    fn freed_length_derives_the_drop() {
        let m = presets::get("symmetric-parallel").unwrap();
        let id: ParameterId = "l31".parse().unwrap();
        let p = Parametrisation::new(&m, vec![default_bounds(&m, id).unwrap()], &[]).unwrap();
        let spec = p.candidate(&[p.start()[0] * 1.1]).unwrap();
        assert!((spec.arms[2].links[0].l - 1.1 * m.arms()[2].links[0].l).abs() < 1e-12);
        assert!(Manipulator::new(spec).is_ok());
    }

    #[test]
    fn bad_parameters_are_errors() {
        let m = presets::get("symmetric-parallel").unwrap();
        let id: ParameterId = "a33".parse().unwrap();
        let e = Parametrisation::new(&m, vec![Parameter::new(id, 0.0, 1.0)], &[]).unwrap_err();
        assert!(matches!(e, DesignError::NoSuchParameter { .. }), "{e}");
        let id: ParameterId = "a31".parse().unwrap();
        let e = Parametrisation::new(&m, vec![Parameter::new(id, 1.5, 2.0)], &[]).unwrap_err();
        assert!(matches!(e, DesignError::StartOutsideBounds { .. }), "{e}");
        let e = Parametrisation::new(&m, vec![], &[Keep::Triangular]).unwrap_err();
        assert!(matches!(e, DesignError::KeepNotHeld { .. }), "{e}");
        let id: ParameterId = "px32".parse().unwrap();
        let e = Parametrisation::new(&m, vec![default_bounds(&m, id).unwrap()], &[Keep::Parallel])
            .unwrap_err();
        assert!(
            matches!(e, DesignError::ParameterDerivedByKeep { .. }),
            "{e}"
        );
    }
}
