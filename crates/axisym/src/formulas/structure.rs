//! Structure detection (DESIGN §1): vertical parallelograms, the coupled arm,
//! the link clustering.
//!
//! Links of one arm whose upper-arm joints and platform joints have the same
//! horizontal positions (same `a`, `θ` and `Mp_xy`) must form a vertical
//! parallelogram: upper joints `d` apart in height, platform joints `d` apart
//! in height, equal lengths. Their length equations are then identical, so
//! the pair counts as one constraint. After collapsing, one arm (the coupled
//! arm) must carry two constraints and the others one each.

use crate::formulas::length_equation::LinkConstants;
#[cfg(not(feature = "std"))]
use crate::math::Float as _;
use crate::model::error::ModelError;
use crate::model::link::Link;
use crate::model::spec::{Arm, HomeConfiguration};
use alloc::string::String;
use alloc::vec::Vec;
use alloc::{format, vec};

/// The structure of a valid manipulator, found from its geometry alone:
/// nothing depends on arm order, link order or `h_11 = 0`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Structure {
    /// For each arm, its links grouped into classes of identical length
    /// equations (a class of two or more is a vertical parallelogram).
    classes: [Vec<Vec<usize>>; 3],
    coupled_arm: usize,
}

impl Structure {
    /// The arm (from 0) with two independent constraints.
    pub fn coupled_arm(&self) -> usize {
        self.coupled_arm
    }

    /// The clustering of links over the arms, largest first, as the paper
    /// writes it: `"3/2/1"`, `"2/2/2"` or `"4/1/1"`.
    ///
    /// ```
    /// let m = axisym::presets::get("triangular-411-a").unwrap();
    /// assert_eq!(m.structure().clustering(), "4/1/1");
    /// ```
    pub fn clustering(&self) -> String {
        let mut counts: Vec<usize> = self
            .classes
            .iter()
            .map(|c| c.iter().map(Vec::len).sum())
            .collect();
        counts.sort_unstable_by(|a, b| b.cmp(a));
        format!("{}/{}/{}", counts[0], counts[1], counts[2])
    }

    /// The vertical parallelograms as (arm, links), from 0.
    pub fn parallelograms(&self) -> Vec<(usize, Vec<usize>)> {
        self.classes
            .iter()
            .enumerate()
            .flat_map(|(arm, classes)| {
                classes
                    .iter()
                    .filter(|c| c.len() >= 2)
                    .map(move |c| (arm, c.clone()))
            })
            .collect()
    }

    /// The two links (from 0) of the coupled arm whose length equations are
    /// independent: one representative of each class.
    pub fn coupled_links(&self) -> [usize; 2] {
        let c = &self.classes[self.coupled_arm];
        [c[0][0], c[1][0]]
    }

    /// The other two arms (from 0), in arm order, with one representative link each.
    pub fn single_arms(&self) -> [(usize, usize); 2] {
        let mut out = [(0, 0); 2];
        let mut n = 0;
        for (arm, classes) in self.classes.iter().enumerate() {
            if arm != self.coupled_arm {
                out[n] = (arm, classes[0][0]);
                n += 1;
            }
        }
        out
    }

    pub(crate) fn constraints(&self, arms: &[Arm]) -> [LinkConstants; 4] {
        let c = self.coupled_arm;
        let [j, k] = self.coupled_links();
        let [(s1, l1), (s2, l2)] = self.single_arms();
        let make = |arm: usize, link: usize| {
            LinkConstants::new(arm, link, arms[arm].mode, &arms[arm].links[link])
        };
        [make(c, j), make(c, k), make(s1, l1), make(s2, l2)]
    }
}

fn same_horizontal(a: &Link, b: &Link, tol: f64) -> bool {
    let (sa, ca) = a.theta.sin_cos();
    let (sb, cb) = b.theta.sin_cos();
    let du = (a.a * ca - b.a * cb).hypot(a.a * sa - b.a * sb);
    let dp = (a.p[0] - b.p[0]).hypot(a.p[1] - b.p[1]);
    du <= tol && dp <= tol
}

/// Finds the parallelograms and the coupled arm, or says which rule fails.
pub(crate) fn detect(arms: &[Arm], tol: f64) -> Result<Structure, ModelError> {
    let mut classes: [Vec<Vec<usize>>; 3] = Default::default();
    for (i, arm) in arms.iter().enumerate() {
        for (k, link) in arm.links.iter().enumerate() {
            let mut placed = false;
            for class in classes[i].iter_mut() {
                let first = class[0];
                let other = &arm.links[first];
                if !same_horizontal(other, link, tol) {
                    continue;
                }
                let dh = link.h - other.h;
                let dp = link.p[2] - other.p[2];
                if dh.abs() <= tol && dp.abs() <= tol {
                    if (link.l - other.l).abs() <= tol {
                        return Err(ModelError::DuplicateLink {
                            arm: i + 1,
                            first: first + 1,
                            second: k + 1,
                        });
                    }
                    return Err(ModelError::NotAParallelogram {
                        arm: i + 1,
                        first: first + 1,
                        second: k + 1,
                        reason: format!("same joints but lengths {} and {} m", other.l, link.l),
                    });
                }
                if (dh - dp).abs() > tol {
                    return Err(ModelError::NotAParallelogram {
                        arm: i + 1,
                        first: first + 1,
                        second: k + 1,
                        reason: format!(
                            "upper joints {dh} m apart in height but platform joints {dp} m"
                        ),
                    });
                }
                if (link.l - other.l).abs() > tol {
                    return Err(ModelError::NotAParallelogram {
                        arm: i + 1,
                        first: first + 1,
                        second: k + 1,
                        reason: format!("lengths {} and {} m differ", other.l, link.l),
                    });
                }
                class.push(k);
                placed = true;
                break;
            }
            if !placed {
                classes[i].push(vec![k]);
            }
        }
    }
    let counts = [classes[0].len(), classes[1].len(), classes[2].len()];
    let mut sorted = counts;
    sorted.sort_unstable();
    if sorted != [1, 1, 2] {
        return Err(ModelError::ConstraintCount { counts });
    }
    let coupled_arm = counts.iter().position(|&n| n == 2).unwrap_or(0);
    let parallelograms: usize = classes
        .iter()
        .map(|c| c.iter().filter(|class| class.len() >= 2).count())
        .sum();
    if parallelograms < 2 {
        return Err(ModelError::TooFewParallelograms {
            found: parallelograms,
        });
    }
    Ok(Structure {
        classes,
        coupled_arm,
    })
}

/// At least two parallelograms must lie in non-parallel vertical planes at
/// home; a plane's horizontal direction is that of its links' projection.
pub(crate) fn check_parallelogram_planes(
    structure: &Structure,
    arms: &[Arm],
    home: &HomeConfiguration,
) -> Result<(), ModelError> {
    let (s, c) = home.phi.sin_cos();
    let mut directions: Vec<(usize, [f64; 2])> = Vec::new();
    for (arm, links) in structure.parallelograms() {
        let link = &arms[arm].links[links[0]];
        let [mx, my, _] = link.p;
        let p = [home.tcp[0] + c * mx - s * my, home.tcp[1] + s * mx + c * my];
        let psi = home.q[arm] + link.theta;
        let d = [p[0] - link.a * psi.cos(), p[1] - link.a * psi.sin()];
        let n = d[0].hypot(d[1]);
        if n > 0.0 {
            directions.push((arm, [d[0] / n, d[1] / n]));
        }
    }
    for (i, (_, u)) in directions.iter().enumerate() {
        for (_, v) in &directions[i + 1..] {
            if (u[0] * v[1] - u[1] * v[0]).abs() > 1e-6 {
                return Ok(());
            }
        }
    }
    let first_arm = directions.first().map_or(0, |d| d.0) + 1;
    let second_arm = directions.get(1).map_or(0, |d| d.0) + 1;
    Err(ModelError::ParallelParallelograms {
        first_arm,
        second_arm,
    })
}
