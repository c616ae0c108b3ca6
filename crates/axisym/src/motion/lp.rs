//! The small linear programs of the time-optimal timing, solved exactly.
//!
//! TOPP-RA's sets are 2-variable LPs in `(u, x) = (s̈, ṡ²)` over a few dozen
//! half-planes `α u + β x ≤ γ`. Each half-plane with `α ≠ 0` bounds `u` by a
//! line in `x` ([`Line`]: `u ≥ a + b x` when `α < 0`, `u ≤ a + b x` when
//! `α > 0`, with `a = γ/α`, `b = −β/α`); one with `α = 0` bounds `x`
//! directly. The projection onto `x`, the only thing the backward pass
//! needs, is an interval that Fourier–Motzkin elimination gives in closed
//! form: `u` can be chosen for a given `x` iff every lower line is below
//! every upper line,
//!
//! ```text
//! a_n + b_n x ≤ a_p + b_p x   ⇔   (b_n − b_p) x ≤ a_p − a_n
//! ```
//!
//! so the interval of `x` is the intersection of these
//! `O(n_lower · n_upper)` half-lines: exact, no iteration, no general LP
//! solver. The forward pass fixes `x` and needs the largest `u`: the lowest
//! upper line there, after checking the lower ones.

use super::binding::Binding;
use alloc::vec::Vec;

/// One half-plane `alpha·u + beta·x ≤ gamma`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Row {
    pub alpha: f64,
    pub beta: f64,
    pub gamma: f64,
    /// What the row stands for (the planner's [`super::binding::Binding`]).
    pub tag: Binding,
}

/// A bound on `u` by a line in `x`: `u ≥ a + b x` (a lower line) or
/// `u ≤ a + b x` (an upper line).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Line {
    pub a: f64,
    pub b: f64,
    /// What the line stands for.
    pub tag: Binding,
}

impl Line {
    /// `u` on the line at `x`.
    #[inline]
    pub(crate) fn at(&self, x: f64) -> f64 {
        self.a + self.b * x
    }
}

/// Below this `|α|` a row is taken as a bound on `x` alone: `γ/α` would
/// overflow (the `α u` it drops is below 1e-8 for any `|u| < 1e290`).
const TINY_ALPHA: f64 = 1e-298;

/// The half-planes of one LP, sorted by what they bound: lower and upper
/// lines on `u`, and rows `β x ≤ γ` on `x` alone.
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct Halfplanes {
    pub lower: Vec<Line>,
    pub upper: Vec<Line>,
    /// `(β, γ)` of the rows with `α = 0`.
    pub on_x: Vec<(f64, f64)>,
}

impl Halfplanes {
    /// Sorts `row` into its list.
    pub(crate) fn push(&mut self, row: Row) {
        if row.alpha.abs() < TINY_ALPHA {
            self.on_x.push((row.beta, row.gamma));
            return;
        }
        let inverse = 1.0 / row.alpha;
        let line = Line {
            a: row.gamma * inverse,
            b: -row.beta * inverse,
            tag: row.tag,
        };
        if row.alpha > 0.0 {
            self.upper.push(line);
        } else {
            self.lower.push(line);
        }
    }

    /// The half-planes of `rows`.
    #[cfg(test)]
    pub(crate) fn of(rows: &[Row]) -> Halfplanes {
        let mut h = Halfplanes::default();
        for r in rows {
            h.push(*r);
        }
        h
    }
}

/// A closed interval `[lo, hi]`, with the row that sets `hi` (if any).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Interval {
    pub lo: f64,
    pub hi: f64,
    pub hi_tag: Option<Binding>,
}

/// The interval of `x` for which some `u` lies between every lower and
/// every upper line and every row on `x` holds, or `None` when there is
/// none. `x` is also kept in `[x_lo, x_hi]` (`x_lo` finite: the timing's
/// 0).
pub(crate) fn project_x(
    lower: &[Line],
    upper: &[Line],
    on_x: &[(f64, f64)],
    x_lo: f64,
    x_hi: f64,
) -> Option<Interval> {
    let mut lo = x_lo;
    let mut hi = x_hi;
    // `κ x ≤ ρ`: a bound above for κ > 0, below for κ < 0, infeasible for
    // κ = 0 and ρ < 0. The quotient only where it moves the bound (`ρ < hi κ`
    // for κ > 0, `ρ < lo κ` for κ < 0: the test without the division, which
    // most pairs fail), and then the bound is the min (max) with it: never
    // looser than the quotient, at most an ulp from the test by quotients
    //
    // The test first, against the bound the sign of κ picks (most pairs
    // fail it, so the sign is looked at again only for the few that pass:
    // 1 % fewer instructions in a long plan). For κ = 0 the test is
    // `ρ < lo · 0 = 0`, the emptiness test; a NaN κ fails it. The same
    // operations as a branch on the sign first, so the same bits.
    let mut empty = false;
    let mut bound = |kappa: f64, rho: f64| {
        let side = if kappa > 0.0 { hi } else { lo };
        if rho < side * kappa {
            if kappa > 0.0 {
                hi = hi.min(rho / kappa);
            } else if kappa < 0.0 {
                lo = lo.max(rho / kappa);
            } else {
                empty = true;
            }
        }
    };
    for &(beta, gamma) in on_x {
        bound(beta, gamma);
    }
    for n in lower {
        for p in upper {
            bound(n.b - p.b, p.a - n.a);
        }
    }
    if empty {
        return None;
    }
    (lo <= hi).then_some(Interval {
        lo,
        hi,
        hi_tag: None,
    })
}

/// The interval of `u` allowed by every line at a fixed `x` (the rows on
/// `x` alone are checked with the slack `slack`), or `None` when it is
/// empty beyond that slack.
pub(crate) fn u_range(
    lower: &[Line],
    upper: &[Line],
    on_x: &[(f64, f64)],
    x: f64,
    slack: f64,
) -> Option<Interval> {
    if on_x.iter().any(|&(beta, gamma)| gamma - beta * x < -slack) {
        return None;
    }
    let lo = lower
        .iter()
        .fold(f64::NEG_INFINITY, |lo, l| lo.max(l.at(x)));
    let mut hi = f64::INFINITY;
    let mut hi_tag = None;
    for l in upper {
        let v = l.at(x);
        if v < hi {
            hi = v;
            hi_tag = Some(l.tag);
        }
    }
    let tolerance = if hi.is_finite() {
        slack * (1.0 + hi.abs())
    } else {
        0.0
    };
    (lo <= hi + tolerance).then_some(Interval {
        lo,
        hi: hi.max(lo),
        hi_tag,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rows(list: &[(f64, f64, f64)]) -> Halfplanes {
        let rows: Vec<Row> = list
            .iter()
            .map(|&(alpha, beta, gamma)| Row {
                alpha,
                beta,
                gamma,
                tag: Binding::Braking,
            })
            .collect();
        Halfplanes::of(&rows)
    }

    /// The projection against a brute-force scan of the (u, x) plane.
    #[test]
    fn projection_matches_a_scan_of_the_plane() {
        let mut state = 12345_u64;
        let mut next = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        };
        for _ in 0..200 {
            let n = 3 + (next().abs() * 8.0) as usize;
            let list: Vec<(f64, f64, f64)> = (0..n)
                .map(|_| (next(), next(), next().abs() + 0.1))
                .collect();
            let h = rows(&list);
            let got = project_x(&h.lower, &h.upper, &h.on_x, 0.0, 2.0);
            // scan x on a fine grid and ask for any u by a 1-D check
            let mut scan_lo = f64::INFINITY;
            let mut scan_hi = f64::NEG_INFINITY;
            for j in 0..=2000 {
                let x = 2.0 * j as f64 / 2000.0;
                if u_range(&h.lower, &h.upper, &h.on_x, x, 0.0).is_some_and(|i| i.lo <= i.hi) {
                    scan_lo = scan_lo.min(x);
                    scan_hi = scan_hi.max(x);
                }
            }
            match got {
                Some(i) => {
                    assert!((i.lo - scan_lo).abs() <= 1e-3 + 1e-9, "{i:?} vs {scan_lo}");
                    assert!((i.hi - scan_hi).abs() <= 1e-3 + 1e-9, "{i:?} vs {scan_hi}");
                }
                None => assert!(scan_lo > scan_hi, "missed a feasible x at {scan_lo}"),
            }
        }
    }

    #[test]
    fn a_box_projects_to_its_side() {
        // |u| ≤ 1, x ≤ 3 − u  → x ≤ 4 (at u = −1)
        let h = rows(&[(1.0, 0.0, 1.0), (-1.0, 0.0, 1.0), (1.0, 1.0, 3.0)]);
        let i = project_x(&h.lower, &h.upper, &h.on_x, 0.0, f64::INFINITY).unwrap();
        assert_eq!((i.lo, i.hi), (0.0, 4.0));
        let u = u_range(&h.lower, &h.upper, &h.on_x, 2.5, 0.0).unwrap();
        assert_eq!((u.lo, u.hi), (-1.0, 0.5));
        let empty = rows(&[(0.0, 1.0, -1.0)]);
        assert!(project_x(&empty.lower, &empty.upper, &empty.on_x, 0.0, 1.0).is_none());
    }

    #[test]
    fn a_row_without_u_bounds_x_alone() {
        // 2x ≤ 3 and −x ≤ −0.5, with |u| ≤ 1: x in [0.5, 1.5]
        let h = rows(&[
            (0.0, 2.0, 3.0),
            (0.0, -1.0, -0.5),
            (1.0, 0.0, 1.0),
            (-1.0, 0.0, 1.0),
        ]);
        let i = project_x(&h.lower, &h.upper, &h.on_x, 0.0, 10.0).unwrap();
        assert_eq!((i.lo, i.hi), (0.5, 1.5));
        assert!(u_range(&h.lower, &h.upper, &h.on_x, 1.6, 1e-9).is_none());
        assert!(u_range(&h.lower, &h.upper, &h.on_x, 1.0, 0.0).is_some());
    }
}
