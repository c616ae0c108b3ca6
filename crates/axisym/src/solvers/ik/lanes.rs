//! The semi-numerical method on four independent poses at once, in SIMD
//! lanes (`wide::f64x4`: one AVX register, or two SSE2/NEON registers).
//!
//! Every pose starts from the reference seed ([`YawSeed::Reference`]), as
//! [`semi_numerical::solve`] does for a cold pose. The lanes run together:
//!
//! 1. the TCP checks (finite, within the crude reach of every link);
//! 2. the seed from the manipulator's seed table (its cells are read per
//!    lane; the radius and azimuth are computed in the lanes);
//! 3. Newton on the eliminated equation `E(φ)` of eq. (14)/(15), with masks:
//!    a lane stops when its step is at rounding level or in the quadratic
//!    regime, exactly as the scalar iteration does;
//! 4. the arm angle of the coupled arm, the closure of both its links and the
//!    verdict of home's branch (DESIGN §2);
//! 5. the other arms (eq. 10–12 in vector form) and the assembly check
//!    (DESIGN §3).
//!
//! A lane is finished on the scalar path ([`semi_numerical::solve`], from the
//! start) whenever it needs anything else: a non-finite or unreachable TCP,
//! a Newton iteration that does not settle, an ill-conditioned root φ
//! ([`YAW_NOISE`]) or arm angle ([`CONDITIONED`], [`CRAMER_CONDITIONED`]), a
//! verdict other than valid, a singular or out-of-reach arm, another
//! assembly mode. So every error, and
//! every branch rule, is the scalar solver's own.
//!
//! # Accuracy
//!
//! The lanes compute the same formulas as the scalar solver, in the same
//! order; `sin_cos` and `atan2` come from `wide` (Cephes / VCL polynomials
//! with Cody–Waite reduction, within an ulp or two of the platform's libm),
//! `sqrt` is the hardware's. So a lane's φ and q agree with the scalar
//! solver's to rounding (the property test `tests/simd.rs` checks ≤ 1e-12
//! rad). A lane is accepted only when each of its tests passes with a
//! relative margin of [`MARGIN`] past its threshold: within that margin, a
//! rounding-level difference could flip the scalar solver's decision, and the
//! lane is redone on the scalar path instead. The statuses are therefore the
//! scalar solver's.
//!
//! # Determinism
//!
//! The result of a pose depends only on the pose, its position in its group
//! of four (which lanes it shares is irrelevant: lanes do not mix), and the
//! build's target features: the same on every run and thread count.
//!
//! ```
//! use axisym::ik::{lanes, semi_numerical, YawSeed};
//! let m = axisym::presets::get("tau-triangular").unwrap();
//! let tcps = [[1.0, 0.2, 0.1], [1.3, -0.4, 0.0], [f64::NAN, 0.0, 0.0], [0.9, 0.5, -0.1]];
//! let out = lanes::solve4(&m, &tcps);
//! for (tcp, r) in tcps.iter().zip(&out) {
//!     let scalar = semi_numerical::solve(&m, *tcp, YawSeed::Reference);
//!     match (r, &scalar) {
//!         (Ok(a), Ok(b)) => assert!((a.phi - b.phi).abs() < 1e-12),
//!         (Err(a), Err(b)) => assert_eq!(a, b),
//!         _ => panic!("statuses differ"),
//!     }
//! }
//! ```

use super::semi_numerical;
use crate::formulas::arm::ACOS_ROUNDING;
use crate::formulas::coupled::{MAX_STEP, NEWTON_ITERATIONS};
use crate::formulas::determinant::det4;
use crate::formulas::length_equation::LinkConstants;
use crate::manipulator::Manipulator;
#[cfg(not(feature = "std"))]
use crate::math::Float as _;
use crate::model::error::IkError;
use crate::model::link::WorkingMode;
use crate::model::singularity::{ARM_LINK_SINGULAR, DIRECT_SINGULAR, YAW_MERGE_SINGULAR};
use crate::model::solution::{IkSolution, YawSeed};
use wide::{f64x4, CmpEq, CmpGe, CmpGt, CmpLe, CmpLt};

/// Number of lanes.
pub const LANES: usize = 4;

/// Relative margin past each threshold (closure, `|sin q_d|`, `|df/dφ|`,
/// `|det J|`) a lane must clear to be accepted; closer lanes are redone on
/// the scalar path.
pub const MARGIN: f64 = 1e-6;

/// Smallest `|sin q_d|` of a link the lanes accept. Near an arm–link
/// singularity an arm angle is ill-conditioned (a rounding-level change of
/// φ moves it by about `ε / |sin q_d|`), and there the lanes could differ
/// from the scalar solver by more than 1e-12 rad; such poses (rare) run on
/// the scalar path.
pub const CONDITIONED: f64 = 1e-2;

/// Smallest ratio the lanes accept of the Cramer numerator `hypot(N_s, N_c)`
/// of the coupled arm's angle to the sum of the magnitudes of its terms.
/// Two nearly parallel links of the coupled arm make the elimination cancel:
/// the arm angle then carries a rounding error of about `ε / ratio`, and
/// such poses run on the scalar path (which is the reference there). At
/// 1e-3 the worst lane seen in a sweep of 1.4 M poses was 3.5e-13 rad off
/// (the coupled arm's angle); at 3e-3, 1.3e-13 rad, for 0.5% more poses on
/// the scalar path.
pub const CRAMER_CONDITIONED: f64 = 3e-3;

/// Largest rounding error of φ, in units of ε (the bound of `yaw_noise`),
/// the lanes accept. Where the eliminated equation `E(φ)` is flat against
/// the rounding of its terms (near a double root, or with large cancelling
/// terms), the root is ill-conditioned: an ulp of difference in `sin_cos`
/// moves it by `ε · noise`, and the lanes could land further than 1e-12 rad
/// from the scalar solver's root. Such poses run on the scalar path.
pub const YAW_NOISE: f64 = 1e3;

type V = f64x4;

#[inline]
fn splat(v: f64) -> V {
    V::from(v)
}

/// `atan2` lane by lane.
#[inline]
fn atan2(y: V, x: V) -> V {
    if ATAN2_IN_LANES {
        y.atan2(x)
    } else {
        let (y, x) = (y.to_array(), x.to_array());
        V::new(core::array::from_fn(|i| y[i].atan2(x[i])))
    }
}

/// `sin_cos` lane by lane.
#[inline]
fn sin_cos(phi: V) -> (V, V) {
    if SIN_COS_IN_LANES {
        phi.sin_cos()
    } else {
        let phi = phi.to_array();
        let sc: [(f64, f64); LANES] = core::array::from_fn(|i| phi[i].sin_cos());
        (
            V::new(core::array::from_fn(|i| sc[i].0)),
            V::new(core::array::from_fn(|i| sc[i].1)),
        )
    }
}

/// Profiling switches: `false` computes `atan2` (resp. `sin_cos`) with the
/// scalar libm lane by lane instead of `wide`'s vector polynomials, to see
/// what the vector versions save (`examples/lanes_profile.rs`). Both `true`
/// in every build; the property tests cover that setting only.
const ATAN2_IN_LANES: bool = true;
/// See [`ATAN2_IN_LANES`].
const SIN_COS_IN_LANES: bool = true;

/// All-ones lanes where `m` is true (as a bit mask of the lanes).
#[inline]
fn bits(m: V) -> u32 {
    m.move_mask() as u32
}

/// `A`, `B`, `C` of one link's length equation (or their φ-derivatives) in
/// the lanes.
#[derive(Clone, Copy)]
struct AbcV {
    a: V,
    b: V,
    c: V,
}

impl AbcV {
    #[inline]
    fn g(&self, sin_q: V, cos_q: V) -> V {
        self.a + self.b * sin_q + self.c * cos_q
    }

    #[inline]
    fn g_q(&self, sin_q: V, cos_q: V) -> V {
        self.b * cos_q - self.c * sin_q
    }
}

/// One link's `g(q, φ)` coefficients (`X0 + X1 cos φ + X2 sin φ` for X = A,
/// B, C), in the lanes.
#[derive(Clone, Copy)]
struct EquationV {
    a: [V; 3],
    b: [V; 3],
    c: [V; 3],
}

#[inline]
fn affine(x: &[V; 3], c: V, s: V) -> V {
    x[0] + x[1] * c + x[2] * s
}

/// `|x0| + |x1 c| + |x2 s|`: the size of the terms of [`affine`], to which
/// its rounding error is proportional.
#[inline]
fn affine_magnitude(x: &[V; 3], c: V, s: V) -> V {
    x[0].abs() + (x[1] * c).abs() + (x[2] * s).abs()
}

#[inline]
fn affine_derivative(x: &[V; 3], c: V, s: V) -> V {
    -x[1] * s + x[2] * c
}

impl EquationV {
    /// `LinkConstants::equation`, lane by lane.
    #[inline]
    fn new(k: &LinkConstants, x: V, y: V, z: V) -> Self {
        let [mx, my, _] = k.m;
        let vz = z + splat(k.dz);
        let two_a = 2.0 * k.a;
        let tx = splat(k.cos_theta) * x + splat(k.sin_theta) * y;
        let ty = splat(-k.sin_theta) * x + splat(k.cos_theta) * y;
        let [mrx, mry] = k.m_rot;
        EquationV {
            a: [
                splat(k.k0) + x * x + y * y + vz * vz,
                splat(2.0) * (x * splat(mx) + y * splat(my)),
                splat(2.0) * (y * splat(mx) - x * splat(my)),
            ],
            b: [splat(-two_a) * ty, splat(-two_a * mry), splat(-two_a * mrx)],
            c: [splat(-two_a) * tx, splat(-two_a * mrx), splat(two_a * mry)],
        }
    }

    #[inline]
    fn at(&self, c: V, s: V) -> AbcV {
        AbcV {
            a: affine(&self.a, c, s),
            b: affine(&self.b, c, s),
            c: affine(&self.c, c, s),
        }
    }

    /// The sizes of the terms of [`EquationV::at`] (see [`affine_magnitude`]).
    #[inline]
    fn magnitude_at(&self, c: V, s: V) -> AbcV {
        AbcV {
            a: affine_magnitude(&self.a, c, s),
            b: affine_magnitude(&self.b, c, s),
            c: affine_magnitude(&self.c, c, s),
        }
    }

    #[inline]
    fn derivative_at(&self, c: V, s: V) -> AbcV {
        AbcV {
            a: affine_derivative(&self.a, c, s),
            b: affine_derivative(&self.b, c, s),
            c: affine_derivative(&self.c, c, s),
        }
    }
}

/// `CoupledValue` in the lanes.
struct ValueV {
    e: V,
    de: V,
    ns: V,
    nc: V,
    d: V,
    j: AbcV,
    k: AbcV,
    dj: AbcV,
    dk: AbcV,
}

/// `Coupled::value`, lane by lane (same formulas, same order).
#[inline]
fn value(ej: &EquationV, ek: &EquationV, c: V, s: V) -> ValueV {
    let j = ej.at(c, s);
    let k = ek.at(c, s);
    let dj = ej.derivative_at(c, s);
    let dk = ek.derivative_at(c, s);
    let ns = k.a * j.c - j.a * k.c;
    let nc = j.a * k.b - k.a * j.b;
    let d = j.b * k.c - k.b * j.c;
    let dns = dk.a * j.c + k.a * dj.c - dj.a * k.c - j.a * dk.c;
    let dnc = dj.a * k.b + j.a * dk.b - dk.a * j.b - k.a * dj.b;
    let dd = dj.b * k.c + j.b * dk.c - dk.b * j.c - k.b * dj.c;
    ValueV {
        e: ns * ns + nc * nc - d * d,
        de: splat(2.0) * (ns * dns + nc * dnc - d * dd),
        ns,
        nc,
        d,
        j,
        k,
        dj,
        dk,
    }
}

/// A first-order bound, in units of ε, of the rounding error of φ at a root
/// `v` of `E` at (cos φ, sin φ) = (`c`, `s`): the rounding error of `E`
/// (from the sizes of the terms of `A`, `B`, `C` of both links, through the
/// Cramer numerators and the determinant) over `|dE/dφ|`.
#[inline]
fn yaw_noise(ej: &EquationV, ek: &EquationV, v: &ValueV, c: V, s: V) -> V {
    let j = ej.magnitude_at(c, s);
    let k = ek.magnitude_at(c, s);
    let ns = k.a * j.c + j.a * k.c;
    let nc = j.a * k.b + k.a * j.b;
    let d = j.b * k.c + k.b * j.c;
    let e = v.ns.abs() * ns + v.nc.abs() * nc + v.d.abs() * d;
    splat(2.0) * e / v.de.abs()
}

/// `arm::wrap`, lane by lane: the angle in (−π, π].
#[inline]
fn wrap(angle: V) -> V {
    use core::f64::consts::{PI, TAU};
    let inside = angle.cmp_gt(splat(-PI)) & angle.cmp_le(splat(PI));
    if bits(inside) == 0b1111 {
        return angle;
    }
    // round half away from zero, as f64::round
    let t = angle / splat(TAU);
    let r = (t.abs() + splat(0.5)).floor().copysign(t);
    let w = angle - splat(TAU) * r;
    let w = w.cmp_le(splat(-PI)).blend(w + splat(TAU), w);
    let w = w.cmp_gt(splat(PI)).blend(w - splat(TAU), w);
    inside.blend(angle, w)
}

/// The seed table's yaw (`SeedTable::yaw`, else `Manipulator::reference_yaw`)
/// for the four TCPs: radius and azimuth in the lanes, cells per lane.
#[inline]
fn seeds(m: &Manipulator, x: V, y: V, z: V) -> V {
    let azimuth = atan2(y, x);
    let t = &m.table;
    let reference = wrap(azimuth + splat(m.yaw_offset));
    if t.nr == 0 {
        return reference;
    }
    let r = (x * x + y * y).sqrt();
    let u = ((r - splat(t.r0)) / splat(t.dr)).to_array();
    let v = ((z - splat(t.z0)) / splat(t.dz)).round().to_array();
    let rows = t.cells.len() / t.nr;
    let (az, mut phi) = (azimuth.to_array(), reference.to_array());
    for lane in 0..LANES {
        let (u, v) = (u[lane], v[lane]);
        if !(u >= 0.0 && v >= 0.0 && u < t.nr as f64 && v < rows as f64) {
            continue;
        }
        let (k, j) = (u.floor() as usize, v as usize);
        let Some(row) = t.cells.get(j * t.nr..(j + 1) * t.nr) else {
            continue;
        };
        let seed = match (
            row.get(k).copied().flatten(),
            row.get(k + 1).copied().flatten(),
        ) {
            (Some(a), Some(b)) => {
                let f = u - k as f64;
                Some(az[lane] + a.phi + f * crate::formulas::arm::wrap(b.phi - a.phi))
            }
            (Some(a), None) => Some(az[lane] + a.phi),
            (None, Some(b)) => Some(az[lane] + b.phi),
            (None, None) => None,
        };
        if let Some(s) = seed {
            phi[lane] = s;
        }
    }
    V::new(phi)
}

/// `newton_at` in the lanes, from `phi`: the lanes that settled (bit mask),
/// and φ, cos φ, sin φ.
#[inline]
fn newton(ej: &EquationV, ek: &EquationV, mut phi: V, mut active: u32) -> (u32, V, V, V) {
    let (mut s, mut c) = sin_cos(phi);
    let mut previous = splat(f64::INFINITY);
    // lanes still iterating / settled on a root
    let mut settled = 0u32;
    for _ in 0..NEWTON_ITERATIONS {
        if active == 0 {
            break;
        }
        let v = value(ej, ek, c, s);
        let zero = bits(v.e.cmp_eq(splat(0.0))) & active;
        settled |= zero;
        active &= !zero;
        let bad = !bits(v.de.cmp_ne_finite_nonzero() & v.e.is_finite());
        active &= !bad;
        if active == 0 {
            break;
        }
        let step = (-v.e / v.de).max(splat(-MAX_STEP)).min(splat(MAX_STEP));
        let on = mask_of(active);
        let step = on.blend(step, splat(0.0));
        phi += step;
        let small = step.abs().cmp_lt(splat(1e-2));
        let d2 = step * step;
        let cd = splat(1.0) - d2 * (splat(0.5) - d2 * (splat(1.0 / 24.0) - d2 / splat(720.0)));
        let sd = step
            * (splat(1.0)
                - d2 * (splat(1.0 / 6.0) - d2 * (splat(1.0 / 120.0) - d2 / splat(5040.0))));
        let (c1, s1) = (c * cd - s * sd, s * cd + c * sd);
        if bits(small) & active == active {
            c = on.blend(c1, c);
            s = on.blend(s1, s);
        } else {
            let (s2, c2) = sin_cos(phi);
            c = on.blend(small.blend(c1, c2), c);
            s = on.blend(small.blend(s1, s2), s);
        }
        let a = step.abs();
        let stop = a.cmp_le(splat(1e-14) * (splat(1.0) + phi.abs()))
            | (a.cmp_le(splat(1e-8)) & a.cmp_le(splat(1e-3) * previous));
        let stop = bits(stop) & active;
        settled |= stop;
        active &= !stop;
        previous = on.blend(a, previous);
    }
    // A lane that spent the budget (a near-double root, where convergence is
    // only linear) is left to the scalar path.
    (settled, phi, c, s)
}

/// Lanes of `bits` as an all-ones/all-zeros mask.
#[inline]
fn mask_of(bits: u32) -> V {
    let lane = |i: u32| {
        if bits & (1 << i) != 0 {
            f64::from_bits(u64::MAX)
        } else {
            0.0
        }
    };
    V::new([lane(0), lane(1), lane(2), lane(3)])
}

trait FiniteNonZero {
    /// Lanes that are finite and not zero.
    fn cmp_ne_finite_nonzero(self) -> Self;
}

impl FiniteNonZero for V {
    #[inline]
    fn cmp_ne_finite_nonzero(self) -> V {
        self.is_finite() & !self.cmp_eq(splat(0.0))
    }
}

/// `arm_direction` in the lanes for constraint `k`: `(cos ψ, sin ψ)` and the
/// lanes where it is regular with margin (the others go to the scalar path).
#[inline]
fn arm_direction(k: &LinkConstants, p: [V; 3], vertical: V, scale: f64) -> (V, V, V) {
    let r2 = p[0] * p[0] + p[1] * p[1];
    let r = r2.sqrt();
    let (a, l) = (k.a, k.l);
    let mut ok = r.cmp_gt(splat(f64::EPSILON * scale));
    let cos_qd = (r2 + vertical * vertical + splat(a * a - l * l)) / (splat(2.0 * a) * r);
    // |cos q_d| ≤ 1 (the clamp within rounding is left to the scalar path)
    ok &= cos_qd.abs().cmp_le(splat(1.0 - ACOS_ROUNDING));
    let sin_qd = (splat(1.0) - cos_qd * cos_qd).max(splat(0.0)).sqrt();
    ok &= sin_qd.cmp_ge(splat(CONDITIONED));
    let (cm, sm) = (p[0] / r, p[1] / r);
    let (cp, sp) = match k.mode {
        WorkingMode::Right => (cm * cos_qd + sm * sin_qd, sm * cos_qd - cm * sin_qd),
        WorkingMode::Left => (cm * cos_qd - sm * sin_qd, sm * cos_qd + cm * sin_qd),
    };
    (cp, sp, ok)
}

/// The lanes' solutions (valid where the returned mask is set).
struct LaneSolutions {
    ok: u32,
    phi: [f64; LANES],
    q: [[f64; LANES]; 3],
}

/// Steps 1–5 of the module docs on four TCPs.
#[inline]
fn lanes(m: &Manipulator, tcps: &[[f64; 3]; LANES]) -> LaneSolutions {
    let x = V::new([tcps[0][0], tcps[1][0], tcps[2][0], tcps[3][0]]);
    let y = V::new([tcps[0][1], tcps[1][1], tcps[2][1], tcps[3][1]]);
    let z = V::new([tcps[0][2], tcps[1][2], tcps[2][2], tcps[3][2]]);
    let none = LaneSolutions {
        ok: 0,
        phi: [0.0; LANES],
        q: [[0.0; LANES]; 3],
    };
    // 1. check_tcp, with the shortfall strictly negative by a margin
    let mut ok = x.is_finite() & y.is_finite() & z.is_finite();
    let r = (x * x + y * y).sqrt();
    for k in &m.constraints {
        let horizontal = r - splat(k.reach);
        let vertical = (z + splat(k.dz)).abs() - splat(k.l);
        let shortfall = horizontal.max(vertical);
        ok &= shortfall.cmp_lt(splat(-MARGIN * m.scale));
    }
    let active = bits(ok);
    if active == 0 {
        return none;
    }
    // 2. seed; 3. Newton
    let phi0 = seeds(m, x, y, z);
    let ej = EquationV::new(&m.constraints[0], x, y, z);
    let ek = EquationV::new(&m.constraints[1], x, y, z);
    let (settled, phi, cos_phi, sin_phi) = newton(&ej, &ek, phi0, active);
    if settled == 0 {
        return none;
    }
    // 4. candidate_at: arm angle, closure, verdict
    let v = value(&ej, &ek, cos_phi, sin_phi);
    let n = (v.ns * v.ns + v.nc * v.nc).sqrt();
    let magnitude = (v.k.a * v.j.c).abs()
        + (v.j.a * v.k.c).abs()
        + (v.j.a * v.k.b).abs()
        + (v.k.a * v.j.b).abs();
    let mut ok = mask_of(settled)
        & n.cmp_gt(splat(0.0))
        & !v.d.cmp_eq(splat(0.0))
        & n.cmp_ge(splat(CRAMER_CONDITIONED) * magnitude);
    ok &= yaw_noise(&ej, &ek, &v, cos_phi, sin_phi).cmp_le(splat(YAW_NOISE));
    let sign = splat(1.0).copysign(v.d);
    let sin_q = sign * v.ns / n;
    let cos_q = sign * v.nc / n;
    let tol = splat(1e-9 * m.scale * (1.0 - MARGIN));
    let cj = &m.constraints[0];
    let ck = &m.constraints[1];
    let e_j = v.j.g(sin_q, cos_q).abs() / splat(2.0 * cj.l);
    let e_k = v.k.g(sin_q, cos_q).abs() / splat(2.0 * ck.l);
    ok &= e_j.cmp_le(tol) & e_k.cmp_le(tol);
    let gq_j = v.j.g_q(sin_q, cos_q);
    let gq_k = v.k.g_q(sin_q, cos_q);
    let gphi_j = v.dj.g(sin_q, cos_q);
    let gphi_k = v.dk.g(sin_q, cos_q);
    let slope = -gphi_j / gq_j + gphi_k / gq_k;
    let sqd_j = (gq_j / (v.j.b * v.j.b + v.j.c * v.j.c).sqrt()).abs();
    let sqd_k = (gq_k / (v.k.b * v.k.b + v.k.c * v.k.c).sqrt()).abs();
    let singular = splat(CONDITIONED.max(ARM_LINK_SINGULAR * (1.0 + MARGIN)));
    ok &= sqd_j.cmp_ge(singular) & sqd_k.cmp_ge(singular);
    ok &= match cj.mode {
        WorkingMode::Right => gq_j.cmp_lt(splat(0.0)) & gq_k.cmp_lt(splat(0.0)),
        WorkingMode::Left => gq_j.cmp_gt(splat(0.0)) & gq_k.cmp_gt(splat(0.0)),
    };
    ok &= slope
        .abs()
        .cmp_ge(splat(YAW_MERGE_SINGULAR * (1.0 + MARGIN)));
    ok &= if m.branch {
        slope.cmp_gt(splat(0.0))
    } else {
        slope.cmp_lt(splat(0.0))
    };
    if bits(ok) == 0 {
        return none;
    }
    // 5. complete_at
    let tcp = [x, y, z];
    let mut rows = [[splat(0.0); 4]; 4];
    let mut q = [splat(0.0); 3];
    for (row, k) in m.constraints.iter().enumerate() {
        let [mx, my, mz] = k.m;
        let p = [
            x + cos_phi * splat(mx) - sin_phi * splat(my),
            y + sin_phi * splat(mx) + cos_phi * splat(my),
            z + splat(mz),
        ];
        let vertical = z + splat(k.dz);
        let (ct, st) = (splat(k.cos_theta), splat(k.sin_theta));
        let (cp, sp) = if row < 2 {
            (cos_q * ct - sin_q * st, sin_q * ct + cos_q * st)
        } else {
            let (cp, sp, regular) = arm_direction(k, p, vertical, m.scale);
            ok &= regular;
            q[k.arm] = wrap(atan2(sp * ct - cp * st, cp * ct + sp * st));
            (cp, sp)
        };
        let d = [p[0] - splat(k.a) * cp, p[1] - splat(k.a) * sp, vertical];
        let (rx, ry) = (p[0] - tcp[0], p[1] - tcp[1]);
        let inv_l = splat(1.0 / k.l);
        rows[row] = [
            d[0] * inv_l,
            d[1] * inv_l,
            d[2] * inv_l,
            (d[1] * rx - d[0] * ry) * inv_l / splat(m.scale),
        ];
    }
    q[cj.arm] = wrap(atan2(sin_q, cos_q));
    let det = det4(&rows);
    ok &= det.abs().cmp_ge(splat(DIRECT_SINGULAR * (1.0 + MARGIN)));
    ok &= if m.assembly {
        det.cmp_gt(splat(0.0))
    } else {
        det.cmp_lt(splat(0.0))
    };
    LaneSolutions {
        ok: bits(ok),
        phi: wrap(phi).to_array(),
        q: [q[0].to_array(), q[1].to_array(), q[2].to_array()],
    }
}

/// The lanes alone on four poses: `Some` where a lane solved its pose,
/// `None` where the pose needs the scalar path (see the module docs).
/// Every `Some` agrees with [`semi_numerical::solve`] from the reference
/// seed to rounding.
///
/// ```
/// let m = axisym::presets::get("tau-triangular").unwrap();
/// let h = m.home().tcp;
/// let out = axisym::ik::lanes::try4(&m, &[h, h, [f64::NAN; 3], h]);
/// assert!(out[0].is_some() && out[2].is_none());
/// ```
pub fn try4(m: &Manipulator, tcps: &[[f64; 3]; LANES]) -> [Option<IkSolution>; LANES] {
    let s = lanes(m, tcps);
    core::array::from_fn(|lane| {
        (s.ok & (1 << lane) != 0).then(|| IkSolution {
            q: [s.q[0][lane], s.q[1][lane], s.q[2][lane]],
            phi: s.phi[lane],
        })
    })
}

/// Solves four independent poses, each from the reference seed: the lanes
/// where they can, the scalar [`semi_numerical::solve`] for the others.
///
/// ```
/// let m = axisym::presets::get("symmetric-quadrilateral").unwrap();
/// let tcps = [[1.4, -0.3, 0.2], [1.2, 0.1, 0.0], [1e300, 0.0, 0.0], [1.3, 0.3, 0.1]];
/// let out = axisym::ik::lanes::solve4(&m, &tcps);
/// assert!(out[0].is_ok() && out[1].is_ok() && out[3].is_ok());
/// assert!(matches!(out[2], Err(axisym::IkError::OutOfReach { .. })));
/// ```
pub fn solve4(m: &Manipulator, tcps: &[[f64; 3]; LANES]) -> [Result<IkSolution, IkError>; LANES] {
    let lanes = try4(m, tcps);
    core::array::from_fn(|lane| match lanes[lane] {
        Some(solution) => Ok(solution),
        None => semi_numerical::solve(m, tcps[lane], YawSeed::Reference),
    })
}

/// Solves independent poses into `out` (as many slots as `tcps`; extra
/// slots on either side are left alone), four at a time with
/// [`solve4`]; a last group of fewer than four runs on the scalar path.
/// Allocates nothing.
///
/// ```
/// let m = axisym::presets::get("tau-triangular").unwrap();
/// let tcps: Vec<[f64; 3]> = (0..10).map(|i| [0.8 + 0.05 * i as f64, 0.1, 0.0]).collect();
/// let mut out = vec![Err(axisym::IkError::NoYaw { arm: 1 }); tcps.len()];
/// axisym::ik::lanes::solve_slice(&m, &tcps, &mut out);
/// assert!(out.iter().all(|r| r.is_ok()));
/// ```
pub fn solve_slice(m: &Manipulator, tcps: &[[f64; 3]], out: &mut [Result<IkSolution, IkError>]) {
    let mut groups = tcps.chunks_exact(LANES);
    let mut slots = out.chunks_exact_mut(LANES);
    for (group, slot) in (&mut groups).zip(&mut slots) {
        let mut four = [[0.0; 3]; LANES];
        four.copy_from_slice(group);
        for (o, r) in slot.iter_mut().zip(solve4(m, &four)) {
            *o = r;
        }
    }
    let done = tcps.len().min(out.len()) / LANES * LANES;
    for (o, &tcp) in out.iter_mut().zip(tcps).skip(done) {
        *o = semi_numerical::solve(m, tcp, YawSeed::Reference);
    }
}

#[cfg(all(test, feature = "std"))]
mod tests {
    use super::*;

    /// splitmix64, for reproducible random inputs.
    fn rng(state: &mut u64) -> f64 {
        *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = *state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }

    fn ulps(a: f64, b: f64) -> f64 {
        (a - b).abs() / (f64::EPSILON * b.abs().max(f64::MIN_POSITIVE))
    }

    /// The lanes' `sin_cos` and `atan2` against the platform's libm, over the
    /// arguments the solver meets (|φ| up to a few turns; any direction):
    /// within an absolute 2 ε (sin_cos) and 2 ulp (atan2).
    #[test]
    fn lane_trigonometry_matches_libm() {
        let mut state = 1;
        let (mut worst_sc, mut worst_at) = (0.0_f64, 0.0_f64);
        for _ in 0..50_000 {
            let phi: [f64; 4] = core::array::from_fn(|_| (rng(&mut state) - 0.5) * 40.0);
            let (s, c) = V::new(phi).sin_cos();
            let (s, c) = (s.to_array(), c.to_array());
            for lane in 0..4 {
                let (s0, c0) = phi[lane].sin_cos();
                worst_sc = worst_sc.max((s[lane] - s0).abs().max((c[lane] - c0).abs()));
            }
            let y: [f64; 4] = core::array::from_fn(|_| (rng(&mut state) - 0.5) * 1e3);
            let x: [f64; 4] = core::array::from_fn(|_| (rng(&mut state) - 0.5) * 1e-3);
            for (y, x) in [(y, x), (x, y)] {
                let a = V::new(y).atan2(V::new(x)).to_array();
                for lane in 0..4 {
                    worst_at = worst_at.max(ulps(a[lane], y[lane].atan2(x[lane])));
                }
            }
        }
        assert!(
            worst_sc <= 2.0 * f64::EPSILON,
            "sin_cos off by {worst_sc:e}"
        );
        assert!(worst_at <= 2.0, "atan2 off by {worst_at} ulp");
    }

    #[test]
    fn lane_wrap_matches_scalar_wrap() {
        let mut state = 5;
        for _ in 0..10_000 {
            let a: [f64; 4] = core::array::from_fn(|_| (rng(&mut state) - 0.5) * 100.0);
            let w = wrap(V::new(a)).to_array();
            for lane in 0..4 {
                assert_eq!(
                    w[lane].to_bits(),
                    crate::formulas::arm::wrap(a[lane]).to_bits()
                );
            }
        }
    }
}
