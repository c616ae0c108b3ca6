//! The small linear programs of the time-optimal timing, solved exactly.
//!
//! TOPP-RA's sets are 2-variable LPs in `(u, x) = (s̈, ṡ²)` over a few dozen
//! half-planes `α u + β x ≤ γ`. Their projection onto `x`, the only thing
//! the backward pass needs, is an interval that Fourier–Motzkin elimination
//! gives in closed form: `u` can be chosen for a given `x` iff every lower
//! bound on `u` is below every upper bound. For a row `n` with `α_n < 0`
//! (a lower bound on `u`) and a row `p` with `α_p > 0` (an upper bound):
//!
//! ```text
//! (β_n x − γ_n)/(−α_n) ≤ (γ_p − β_p x)/α_p
//!   ⇔  (α_p β_n − α_n β_p) x ≤ α_p γ_n − α_n γ_p
//! ```
//!
//! and a row with `α = 0` bounds `x` directly. The interval of `x` is the
//! intersection of these `O(n_lower · n_upper)` half-lines: exact, no
//! iteration, no general LP solver. The forward pass fixes `x` and needs the
//! largest `u`: the smallest upper bound, after checking the lower ones.

/// One half-plane `alpha·u + beta·x ≤ gamma`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Row {
    pub alpha: f64,
    pub beta: f64,
    pub gamma: f64,
    /// What the row stands for (the planner's [`super::binding::Binding`]).
    pub tag: super::binding::Binding,
}

/// A closed interval `[lo, hi]`, with the row that sets `hi` (if any).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Interval {
    pub lo: f64,
    pub hi: f64,
    pub hi_tag: Option<super::binding::Binding>,
}

/// The interval of `x` for which some `u` satisfies every row, or `None`
/// when there is none. `x` is also kept in `[x_lo, x_hi]`.
pub(crate) fn project_x(rows: &[Row], x_lo: f64, x_hi: f64) -> Option<Interval> {
    let mut lo = x_lo;
    let mut hi = x_hi;
    let mut bound = |kappa: f64, rho: f64| -> bool {
        if kappa > 0.0 {
            hi = hi.min(rho / kappa);
        } else if kappa < 0.0 {
            lo = lo.max(rho / kappa);
        } else if rho < 0.0 {
            return false;
        }
        true
    };
    for r in rows {
        if r.alpha == 0.0 && !bound(r.beta, r.gamma) {
            return None;
        }
    }
    for n in rows.iter().filter(|r| r.alpha < 0.0) {
        for p in rows.iter().filter(|r| r.alpha > 0.0) {
            let kappa = p.alpha * n.beta - n.alpha * p.beta;
            let rho = p.alpha * n.gamma - n.alpha * p.gamma;
            if !bound(kappa, rho) {
                return None;
            }
        }
    }
    (lo <= hi).then_some(Interval {
        lo,
        hi,
        hi_tag: None,
    })
}

/// The interval of `u` allowed by every row at a fixed `x` (empty rows with
/// `α = 0` are checked with the slack `slack`), or `None` when it is empty
/// beyond that slack.
pub(crate) fn u_range(rows: &[Row], x: f64, slack: f64) -> Option<Interval> {
    let mut lo = f64::NEG_INFINITY;
    let mut hi = f64::INFINITY;
    let mut hi_tag = None;
    for r in rows {
        let rhs = r.gamma - r.beta * x;
        if r.alpha > 0.0 {
            let v = rhs / r.alpha;
            if v < hi {
                hi = v;
                hi_tag = Some(r.tag);
            }
        } else if r.alpha < 0.0 {
            lo = lo.max(rhs / r.alpha);
        } else if rhs < -slack {
            return None;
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

    fn rows(list: &[(f64, f64, f64)]) -> Vec<Row> {
        list.iter()
            .map(|&(alpha, beta, gamma)| Row {
                alpha,
                beta,
                gamma,
                tag: crate::motion::binding::Binding::Braking,
            })
            .collect()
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
            let r = rows(&list);
            let got = project_x(&r, 0.0, 2.0);
            // scan x on a fine grid and ask for any u by a 1-D check
            let mut scan_lo = f64::INFINITY;
            let mut scan_hi = f64::NEG_INFINITY;
            for j in 0..=2000 {
                let x = 2.0 * j as f64 / 2000.0;
                if u_range(&r, x, 0.0).is_some_and(|i| i.lo <= i.hi) {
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
        let r = rows(&[(1.0, 0.0, 1.0), (-1.0, 0.0, 1.0), (1.0, 1.0, 3.0)]);
        let i = project_x(&r, 0.0, f64::INFINITY).unwrap();
        assert_eq!((i.lo, i.hi), (0.0, 4.0));
        let u = u_range(&r, 2.5, 0.0).unwrap();
        assert_eq!((u.lo, u.hi), (-1.0, 0.5));
        assert!(project_x(&rows(&[(0.0, 1.0, -1.0)]), 0.0, 1.0).is_none());
    }
}
