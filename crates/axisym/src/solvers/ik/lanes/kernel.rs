//! The lane kernel: steps 1–5 of the [module docs](super) on four TCPs, in
//! any [`Lane`] type. Every function is `#[inline(always)]`, so that the
//! whole kernel is compiled inside its caller, with the caller's target
//! features (see `avx2.rs`). For the same reason no vector operation sits
//! in a closure (a closure is a function of its own, compiled without the
//! caller's features: a kernel built that way ran 20× slower).

use super::super::semi_numerical;
use super::lane::Lane;
use crate::formulas::arm::ACOS_ROUNDING;
use crate::formulas::coupled::{MAX_STEP, NEWTON_ITERATIONS};
use crate::formulas::determinant::det4;
use crate::formulas::length_equation::LinkConstants;
use crate::manipulator::Manipulator;
use crate::model::error::IkError;
use crate::model::link::WorkingMode;
use crate::model::singularity::{ARM_LINK_SINGULAR, DIRECT_SINGULAR, YAW_MERGE_SINGULAR};
use crate::model::solution::{IkSolution, PoseTrig, YawSeed};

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

pub use crate::formulas::coupled::CRAMER_CONDITIONED;

/// Largest rounding error of φ, in units of ε (the bound `yaw_conditioned`
/// computes), the lanes accept. Where the eliminated equation `E(φ)` is flat against
/// the rounding of its terms (near a double root, or with large cancelling
/// terms), the root is ill-conditioned: an ulp of difference in `sin_cos`
/// moves it by `ε · noise`, and the lanes could land further than 1e-12 rad
/// from the scalar solver's root. Such poses run on the scalar path.
pub const YAW_NOISE: f64 = 1e3;

/// The lanes set in mask `m`, as bits.
#[inline(always)]
fn bits<V: Lane>(m: V) -> u32 {
    m.move_mask()
}

/// Lanes that are finite and not zero.
#[inline(always)]
fn finite_nonzero<V: Lane>(v: V) -> V {
    v.is_finite() & !v.cmp_eq(V::splat(0.0))
}

/// `A`, `B`, `C` of one link's length equation (or their φ-derivatives) in
/// the lanes.
#[derive(Clone, Copy)]
struct AbcV<V> {
    a: V,
    b: V,
    c: V,
}

impl<V: Lane> AbcV<V> {
    #[inline(always)]
    fn g(&self, sin_q: V, cos_q: V) -> V {
        self.c.mul_add(cos_q, self.b.mul_add(sin_q, self.a))
    }

    #[inline(always)]
    fn g_q(&self, sin_q: V, cos_q: V) -> V {
        self.c.mul_neg_add(sin_q, self.b * cos_q)
    }
}

/// One link's `g(q, φ)` coefficients (`X0 + X1 cos φ + X2 sin φ` for X = A,
/// B, C), in the lanes.
#[derive(Clone, Copy)]
struct EquationV<V> {
    a: [V; 3],
    b: [V; 3],
    c: [V; 3],
}

#[inline(always)]
fn affine<V: Lane>(x: &[V; 3], c: V, s: V) -> V {
    x[2].mul_add(s, x[1].mul_add(c, x[0]))
}

/// `|x0| + |x1 c| + |x2 s|`: the size of the terms of [`affine`], to which
/// its rounding error is proportional.
#[inline(always)]
fn affine_magnitude<V: Lane>(x: &[V; 3], c: V, s: V) -> V {
    x[0].abs() + (x[1] * c).abs() + (x[2] * s).abs()
}

#[inline(always)]
fn affine_derivative<V: Lane>(x: &[V; 3], c: V, s: V) -> V {
    x[1].mul_neg_add(s, x[2] * c)
}

impl<V: Lane> EquationV<V> {
    /// `LinkConstants::equation`, lane by lane.
    #[inline(always)]
    fn new(k: &LinkConstants, x: V, y: V, z: V) -> Self {
        let [mx, my, _] = k.m;
        let vz = z + V::splat(k.dz);
        let two_a = 2.0 * k.a;
        let tx = V::splat(k.cos_theta) * x + V::splat(k.sin_theta) * y;
        let ty = V::splat(-k.sin_theta) * x + V::splat(k.cos_theta) * y;
        let [mrx, mry] = k.m_rot;
        EquationV {
            a: [
                V::splat(k.k0) + x * x + y * y + vz * vz,
                V::splat(2.0) * (x * V::splat(mx) + y * V::splat(my)),
                V::splat(2.0) * (y * V::splat(mx) - x * V::splat(my)),
            ],
            b: [
                V::splat(-two_a) * ty,
                V::splat(-two_a * mry),
                V::splat(-two_a * mrx),
            ],
            c: [
                V::splat(-two_a) * tx,
                V::splat(-two_a * mrx),
                V::splat(two_a * mry),
            ],
        }
    }

    #[inline(always)]
    fn at(&self, c: V, s: V) -> AbcV<V> {
        AbcV {
            a: affine(&self.a, c, s),
            b: affine(&self.b, c, s),
            c: affine(&self.c, c, s),
        }
    }

    /// The sizes of the terms of [`EquationV<V>::at`] (see [`affine_magnitude`]).
    #[inline(always)]
    fn magnitude_at(&self, c: V, s: V) -> AbcV<V> {
        AbcV {
            a: affine_magnitude(&self.a, c, s),
            b: affine_magnitude(&self.b, c, s),
            c: affine_magnitude(&self.c, c, s),
        }
    }

    #[inline(always)]
    fn derivative_at(&self, c: V, s: V) -> AbcV<V> {
        AbcV {
            a: affine_derivative(&self.a, c, s),
            b: affine_derivative(&self.b, c, s),
            c: affine_derivative(&self.c, c, s),
        }
    }
}

/// `CoupledValue` in the lanes.
struct ValueV<V> {
    e: V,
    de: V,
    ns: V,
    nc: V,
    d: V,
    j: AbcV<V>,
    k: AbcV<V>,
    dj: AbcV<V>,
    dk: AbcV<V>,
}

/// `Coupled::value`, lane by lane: the same formulas in the same order (on a
/// lane type with FMA, a product meeting a sum is fused).
#[inline(always)]
fn value<V: Lane>(ej: &EquationV<V>, ek: &EquationV<V>, c: V, s: V) -> ValueV<V> {
    let j = ej.at(c, s);
    let k = ek.at(c, s);
    let dj = ej.derivative_at(c, s);
    let dk = ek.derivative_at(c, s);
    // a·b − c·d as one product and one fused multiply-add (where the lane
    // type has them), the sums of four products likewise
    let ns = j.a.mul_neg_add(k.c, k.a * j.c);
    let nc = k.a.mul_neg_add(j.b, j.a * k.b);
    let d = k.b.mul_neg_add(j.c, j.b * k.c);
    let dns =
        j.a.mul_neg_add(dk.c, dj.a.mul_neg_add(k.c, k.a.mul_add(dj.c, dk.a * j.c)));
    let dnc =
        k.a.mul_neg_add(dj.b, dk.a.mul_neg_add(j.b, j.a.mul_add(dk.b, dj.a * k.b)));
    let dd =
        k.b.mul_neg_add(dj.c, dk.b.mul_neg_add(j.c, j.b.mul_add(dk.c, dj.b * k.c)));
    ValueV {
        e: d.mul_neg_add(d, nc.mul_add(nc, ns * ns)),
        de: V::splat(2.0) * d.mul_neg_add(dd, nc.mul_add(dnc, ns * dns)),
        ns,
        nc,
        d,
        j,
        k,
        dj,
        dk,
    }
}

/// The lanes where a first-order bound, in units of ε, of the rounding error
/// of φ at a root `v` of `E` at (cos φ, sin φ) = (`c`, `s`) is at most
/// [`YAW_NOISE`]: the rounding error of `E` (from the sizes of the terms of
/// `A`, `B`, `C` of both links, through the Cramer numerators and the
/// determinant) over `|dE/dφ|`, compared without dividing.
#[inline(always)]
fn yaw_conditioned<V: Lane>(ej: &EquationV<V>, ek: &EquationV<V>, v: &ValueV<V>, c: V, s: V) -> V {
    let j = ej.magnitude_at(c, s);
    let k = ek.magnitude_at(c, s);
    let ns = k.a * j.c + j.a * k.c;
    let nc = j.a * k.b + k.a * j.b;
    let d = j.b * k.c + k.b * j.c;
    let e = v.ns.abs() * ns + v.nc.abs() * nc + v.d.abs() * d;
    (V::splat(2.0) * e).cmp_le(V::splat(YAW_NOISE) * v.de.abs()) & finite_nonzero(v.de)
}

/// `arm::wrap`, lane by lane: the angle in (−π, π].
#[inline(always)]
fn wrap<V: Lane>(angle: V) -> V {
    use core::f64::consts::{PI, TAU};
    let inside = angle.cmp_gt(V::splat(-PI)) & angle.cmp_le(V::splat(PI));
    if bits(inside) == 0b1111 {
        return angle;
    }
    // round half away from zero, as f64::round
    let t = angle / V::splat(TAU);
    let r = (t.abs() + V::splat(0.5)).floor().copysign(t);
    let w = angle - V::splat(TAU) * r;
    let w = w.cmp_le(V::splat(-PI)).blend(w + V::splat(TAU), w);
    let w = w.cmp_gt(V::splat(PI)).blend(w - V::splat(TAU), w);
    inside.blend(angle, w)
}

/// The seed table's yaw (`SeedTable::yaw`, else `Manipulator::reference_yaw`)
/// for the four TCPs at radius `r` from the axis: the cell's index and radial fraction in the lanes,
/// its line (`SeedTable::lines`) read per lane.
#[inline(always)]
fn seeds<V: Lane>(m: &Manipulator, x: V, y: V, z: V, r: V) -> V {
    let azimuth = y.atan2(x);
    let t = &m.table;
    let reference = wrap(azimuth + V::splat(m.yaw_offset));
    if t.nr == 0 {
        return reference;
    }
    let u = (r - V::splat(t.r0)) / V::splat(t.dr);
    let v = ((z - V::splat(t.z0)) / V::splat(t.dz)).round();
    let rows = (t.lines.len() / t.nr) as f64;
    let zero = V::splat(0.0);
    // beyond the table (or NaN): no entry
    let inside = u.cmp_ge(zero)
        & v.cmp_ge(zero)
        & u.cmp_lt(V::splat(t.nr as f64))
        & v.cmp_lt(V::splat(rows));
    let k = u.floor();
    // an integer below the table's size, exact in f64
    let index = inside.blend(v * V::splat(t.nr as f64) + k, zero).to_array();
    let line: [[f64; 2]; LANES] = core::array::from_fn(|lane| {
        t.lines
            .get(index[lane] as usize)
            .copied()
            .unwrap_or([f64::NAN, 0.0])
    });
    let base = V::new(core::array::from_fn(|lane| line[lane][0]));
    let slope = V::new(core::array::from_fn(|lane| line[lane][1]));
    let seed = azimuth + base + (u - k) * slope;
    (inside & base.cmp_eq(base)).blend(seed, reference)
}

/// `newton_at` in the lanes: the iteration's state between steps.
struct Newton<V> {
    phi: V,
    c: V,
    s: V,
    /// The previous step's size.
    previous: V,
    /// Lanes still iterating (a mask).
    on: V,
    /// Lanes settled on a root (a mask).
    settled: V,
}

impl<V: Lane> Newton<V> {
    /// The iteration from `phi` on the lanes in `active` (bits).
    #[inline(always)]
    fn new(phi: V, active: u32) -> Self {
        let (s, c) = phi.sin_cos();
        Newton {
            phi,
            c,
            s,
            previous: V::splat(f64::INFINITY),
            on: V::mask_of(active),
            settled: V::splat(0.0),
        }
    }

    /// One step of the lanes still iterating; `false` once none is. A lane
    /// stops when its step is at rounding level or in the quadratic regime,
    /// as in the scalar iteration.
    #[inline(always)]
    fn step(&mut self, ej: &EquationV<V>, ek: &EquationV<V>) -> bool {
        let zero = V::splat(0.0);
        let (c, s) = (self.c, self.s);
        let v = value(ej, ek, c, s);
        let root = v.e.cmp_eq(zero) & self.on;
        self.settled = self.settled | root;
        let on = self.on & !root & finite_nonzero(v.de) & v.e.is_finite();
        self.on = on;
        if bits(on) == 0 {
            return false;
        }
        let step = (-v.e / v.de)
            .max(V::splat(-MAX_STEP))
            .min(V::splat(MAX_STEP));
        // the other lanes stand still: a zero step leaves φ, cos φ and
        // sin φ exactly as they are
        let step = on.blend(step, zero);
        self.phi += step;
        let small = step.abs().cmp_lt(V::splat(1e-2));
        let d2 = step * step;
        let cd = V::splat(1.0)
            - d2 * (V::splat(0.5) - d2 * (V::splat(1.0 / 24.0) - d2 * V::splat(1.0 / 720.0)));
        let sd = step
            * (V::splat(1.0)
                - d2 * (V::splat(1.0 / 6.0)
                    - d2 * (V::splat(1.0 / 120.0) - d2 * V::splat(1.0 / 5040.0))));
        let (c1, s1) = (c * cd - s * sd, s * cd + c * sd);
        if bits(small) == 0b1111 {
            self.c = c1;
            self.s = s1;
        } else {
            let (s2, c2) = self.phi.sin_cos();
            self.c = small.blend(c1, c2);
            self.s = small.blend(s1, s2);
        }
        let a = step.abs();
        let stop = (a.cmp_le(V::splat(1e-14) * (V::splat(1.0) + self.phi.abs()))
            | (a.cmp_le(V::splat(1e-8)) & a.cmp_le(V::splat(1e-3) * self.previous)))
            & on;
        self.settled = self.settled | stop;
        self.on = on & !stop;
        self.previous = a;
        bits(self.on) != 0
    }
}

/// `arm_direction` in the lanes for constraint `k`: `(cos ψ, sin ψ)` and the
/// lanes where it is regular with margin (the others go to the scalar path).
#[inline(always)]
fn arm_direction<V: Lane>(k: &LinkConstants, p: [V; 3], vertical: V, scale: f64) -> (V, V, V) {
    let r2 = p[0] * p[0] + p[1] * p[1];
    let r = r2.sqrt();
    let (a, l) = (k.a, k.l);
    let mut ok = r.cmp_gt(V::splat(f64::EPSILON * scale));
    let inv_r = V::splat(1.0) / r;
    let cos_qd = (r2 + vertical * vertical + V::splat(a * a - l * l)) * (inv_r * V::splat(0.5 / a));
    // |cos q_d| ≤ 1 (the clamp within rounding is left to the scalar path)
    ok &= cos_qd.abs().cmp_le(V::splat(1.0 - ACOS_ROUNDING));
    let sin_qd = (V::splat(1.0) - cos_qd * cos_qd).max(V::splat(0.0)).sqrt();
    ok &= sin_qd.cmp_ge(V::splat(CONDITIONED));
    let (cm, sm) = (p[0] * inv_r, p[1] * inv_r);
    let (cp, sp) = match k.mode {
        WorkingMode::Right => (cm * cos_qd + sm * sin_qd, sm * cos_qd - cm * sin_qd),
        WorkingMode::Left => (cm * cos_qd - sm * sin_qd, sm * cos_qd + cm * sin_qd),
    };
    (cp, sp, ok)
}

/// The lanes' solutions (valid where the returned mask is set).
pub(super) struct LaneSolutions {
    pub(super) ok: u32,
    pub(super) phi: [f64; LANES],
    pub(super) q: [[f64; LANES]; 3],
    /// `cos φ`, `sin φ` of each lane.
    pub(super) phi_trig: [[f64; LANES]; 2],
    /// `cos ψ`, `sin ψ` of each constraint link (row), each lane.
    pub(super) psi_trig: [[[f64; LANES]; 2]; 4],
}

/// Four TCPs after steps 1–2, and their Newton iteration (step 3).
struct Group<V> {
    x: V,
    y: V,
    z: V,
    ej: EquationV<V>,
    ek: EquationV<V>,
    newton: Newton<V>,
}

/// Groups of four whose Newton iterations [`solve_slice`] interleaves.
const INTERLEAVED: usize = 2;

/// No lane solved.
const NONE: LaneSolutions = LaneSolutions {
    ok: 0,
    phi: [0.0; LANES],
    q: [[0.0; LANES]; 3],
    phi_trig: [[0.0; LANES]; 2],
    psi_trig: [[[0.0; LANES]; 2]; 4],
};

/// Steps 1–2 on four TCPs: `None` when no lane passes the TCP checks. The
/// yaw starts from `near` where given (a continuation's predicted yaw, as
/// `YawSeed::Near`), else from the seed table.
#[inline(always)]
fn start<V: Lane>(
    m: &Manipulator,
    tcps: &[[f64; 3]],
    near: Option<&[f64; LANES]>,
) -> Option<Group<V>> {
    let tcp = |i: usize, c: usize| tcps.get(i).map_or(f64::NAN, |t| t[c]);
    let x = V::new(core::array::from_fn(|i| tcp(i, 0)));
    let y = V::new(core::array::from_fn(|i| tcp(i, 1)));
    let z = V::new(core::array::from_fn(|i| tcp(i, 2)));
    // 1. check_tcp, with the shortfall strictly negative by a margin
    let mut ok = x.is_finite() & y.is_finite() & z.is_finite();
    let r = (x * x + y * y).sqrt();
    for k in &m.constraints {
        let horizontal = r - V::splat(k.reach);
        let vertical = (z + V::splat(k.dz)).abs() - V::splat(k.l);
        let shortfall = horizontal.max(vertical);
        ok &= shortfall.cmp_lt(V::splat(-MARGIN * m.scale));
    }
    let active = bits(ok);
    if active == 0 {
        return None;
    }
    // 2. seed
    let phi0 = match near {
        Some(near) => V::new(*near),
        None => seeds(m, x, y, z, r),
    };
    Some(Group {
        x,
        y,
        z,
        ej: EquationV::new(&m.constraints[0], x, y, z),
        ek: EquationV::new(&m.constraints[1], x, y, z),
        newton: Newton::new(phi0, active),
    })
}

/// Steps 1–5 of the module docs on up to four TCPs (missing ones are NaN
/// lanes).
#[inline(always)]
pub(super) fn lanes<V: Lane>(m: &Manipulator, tcps: &[[f64; 3]]) -> LaneSolutions {
    let [solved] = lanes_interleaved::<V, 1>(m, tcps, None);
    solved
}

/// [`lanes`] with each lane's yaw started from `near` (finite), as
/// `semi_numerical::solve` with `YawSeed::Near` starts it.
#[inline(always)]
pub(super) fn lanes_near<V: Lane>(
    m: &Manipulator,
    tcps: &[[f64; 3]],
    near: &[f64; LANES],
) -> LaneSolutions {
    let [solved] = lanes_interleaved::<V, 1>(m, tcps, Some(&[*near]));
    solved
}

/// A lane's result, or the scalar solver's from the reference seed where
/// the lane left its pose: the one rule by which every lane path finishes.
#[inline(always)]
pub(super) fn or_scalar(
    m: &Manipulator,
    tcp: [f64; 3],
    lane: Option<IkSolution>,
) -> Result<IkSolution, IkError> {
    match lane {
        Some(solution) => Ok(solution),
        None => semi_numerical::solve(m, tcp, YawSeed::Reference),
    }
}

/// [`lanes`] on `G` groups of four TCPs at once (`4 G` TCPs; missing ones
/// are NaN lanes): their Newton iterations (a chain of dependent operations
/// each) interleaved, so that one group's latency hides another's (two
/// groups: 81.4 against 85.5 ns per pose, BENCHMARKS.md). Every lane's
/// result is the one [`lanes`] gives it.
#[inline(always)]
pub(super) fn lanes_interleaved<V: Lane, const G: usize>(
    m: &Manipulator,
    tcps: &[[f64; 3]],
    near: Option<&[[f64; LANES]; G]>,
) -> [LaneSolutions; G] {
    // no closures around vector code: a closure is a function of its own,
    // compiled without the caller's target features (see `avx2.rs`)
    let mut groups: [Option<Group<V>>; G] = [const { None }; G];
    let mut more = [false; G];
    for g in 0..G {
        groups[g] = start::<V>(m, tcps.get(g * LANES..).unwrap_or(&[]), near.map(|n| &n[g]));
        more[g] = groups[g].is_some();
    }
    for _ in 0..NEWTON_ITERATIONS {
        let mut any = false;
        for (group, more) in groups.iter_mut().zip(&mut more) {
            if let (Some(g), true) = (group.as_mut(), *more) {
                *more = g.newton.step(&g.ej, &g.ek);
                any |= *more;
            }
        }
        if !any {
            break;
        }
    }
    let mut solved = [NONE; G];
    for (solved, group) in solved.iter_mut().zip(&groups) {
        if let Some(g) = group {
            *solved = finish(m, g);
        }
    }
    solved
}

/// Steps 4–5 on a group whose Newton iteration has ended. A lane that spent
/// the budget (a near-double root, where convergence is only linear) is
/// left to the scalar path.
#[inline(always)]
fn finish<V: Lane>(m: &Manipulator, g: &Group<V>) -> LaneSolutions {
    if bits(g.newton.settled) == 0 {
        return NONE;
    }
    let (x, y, z, ej, ek) = (g.x, g.y, g.z, &g.ej, &g.ek);
    let (phi, cos_phi, sin_phi) = (g.newton.phi, g.newton.c, g.newton.s);
    // 4. candidate_at: arm angle, closure, verdict
    let v = value(ej, ek, cos_phi, sin_phi);
    let n = (v.ns * v.ns + v.nc * v.nc).sqrt();
    let magnitude = (v.k.a * v.j.c).abs()
        + (v.j.a * v.k.c).abs()
        + (v.j.a * v.k.b).abs()
        + (v.k.a * v.j.b).abs();
    let mut ok = g.newton.settled
        & n.cmp_gt(V::splat(0.0))
        & !v.d.cmp_eq(V::splat(0.0))
        & n.cmp_ge(V::splat(CRAMER_CONDITIONED) * magnitude);
    ok &= yaw_conditioned(ej, ek, &v, cos_phi, sin_phi);
    let inv_n = V::splat(1.0).copysign(v.d) / n;
    let sin_q = v.ns * inv_n;
    let cos_q = v.nc * inv_n;
    // closure |g| / 2l within the tolerance
    let tol = 1e-9 * m.scale * (1.0 - MARGIN);
    let cj = &m.constraints[0];
    let ck = &m.constraints[1];
    ok &= v.j.g(sin_q, cos_q).abs().cmp_le(V::splat(tol * 2.0 * cj.l))
        & v.k.g(sin_q, cos_q).abs().cmp_le(V::splat(tol * 2.0 * ck.l));
    let gq_j = v.j.g_q(sin_q, cos_q);
    let gq_k = v.k.g_q(sin_q, cos_q);
    let gphi_j = v.dj.g(sin_q, cos_q);
    let gphi_k = v.dk.g(sin_q, cos_q);
    // |sin q_d| = |g_q| / hypot(B, C) of each link, squared
    let singular = CONDITIONED.max(ARM_LINK_SINGULAR * (1.0 + MARGIN));
    let singular = V::splat(singular * singular);
    ok &= (gq_j * gq_j).cmp_ge(singular * (v.j.b * v.j.b + v.j.c * v.j.c))
        & (gq_k * gq_k).cmp_ge(singular * (v.k.b * v.k.b + v.k.c * v.k.c));
    ok &= match cj.mode {
        WorkingMode::Right => gq_j.cmp_lt(V::splat(0.0)) & gq_k.cmp_lt(V::splat(0.0)),
        WorkingMode::Left => gq_j.cmp_gt(V::splat(0.0)) & gq_k.cmp_gt(V::splat(0.0)),
    };
    // dq/dφ of the two links, −g_φj/g_qj + g_φk/g_qk, as a quotient over
    // g_qj · g_qk, which is positive wherever the working modes passed
    let slope_times_den = gphi_k * gq_j - gphi_j * gq_k;
    let den = gq_j * gq_k;
    ok &= slope_times_den
        .abs()
        .cmp_ge(V::splat(YAW_MERGE_SINGULAR * (1.0 + MARGIN)) * den);
    ok &= if m.branch {
        slope_times_den.cmp_gt(V::splat(0.0))
    } else {
        slope_times_den.cmp_lt(V::splat(0.0))
    };
    if bits(ok) == 0 {
        return NONE;
    }
    // 5. complete_at
    let tcp = [x, y, z];
    let mut rows = [[V::splat(0.0); 4]; 4];
    let mut q = [V::splat(0.0); 3];
    let mut psi_trig = [[[0.0; LANES]; 2]; 4];
    for (row, k) in m.constraints.iter().enumerate() {
        let [mx, my, mz] = k.m;
        let p = [
            x + cos_phi * V::splat(mx) - sin_phi * V::splat(my),
            y + sin_phi * V::splat(mx) + cos_phi * V::splat(my),
            z + V::splat(mz),
        ];
        let vertical = z + V::splat(k.dz);
        let (ct, st) = (V::splat(k.cos_theta), V::splat(k.sin_theta));
        let (cp, sp) = if row < 2 {
            (cos_q * ct - sin_q * st, sin_q * ct + cos_q * st)
        } else {
            let (cp, sp, regular) = arm_direction(k, p, vertical, m.scale);
            ok &= regular;
            q[k.arm] = wrap((sp * ct - cp * st).atan2(cp * ct + sp * st));
            (cp, sp)
        };
        psi_trig[row] = [cp.to_array(), sp.to_array()];
        let d = [
            p[0] - V::splat(k.a) * cp,
            p[1] - V::splat(k.a) * sp,
            vertical,
        ];
        let (rx, ry) = (p[0] - tcp[0], p[1] - tcp[1]);
        let inv_l = V::splat(1.0 / k.l);
        rows[row] = [
            d[0] * inv_l,
            d[1] * inv_l,
            d[2] * inv_l,
            (d[1] * rx - d[0] * ry) * V::splat(1.0 / (k.l * m.scale)),
        ];
    }
    q[cj.arm] = wrap(sin_q.atan2(cos_q));
    let det = det4(&rows);
    ok &= det.abs().cmp_ge(V::splat(DIRECT_SINGULAR * (1.0 + MARGIN)));
    ok &= if m.assembly {
        det.cmp_gt(V::splat(0.0))
    } else {
        det.cmp_lt(V::splat(0.0))
    };
    LaneSolutions {
        ok: bits(ok),
        phi: wrap(phi).to_array(),
        q: [q[0].to_array(), q[1].to_array(), q[2].to_array()],
        phi_trig: [cos_phi.to_array(), sin_phi.to_array()],
        psi_trig,
    }
}

impl LaneSolutions {
    /// The lanes' solutions: `Some` where a lane solved its pose.
    #[inline(always)]
    pub(super) fn solutions(&self) -> [Option<IkSolution>; LANES] {
        core::array::from_fn(|lane| {
            (self.ok & (1 << lane) != 0).then(|| IkSolution {
                q: [self.q[0][lane], self.q[1][lane], self.q[2][lane]],
                phi: self.phi[lane],
            })
        })
    }

    /// [`Self::solutions`] with each one's sines and cosines.
    #[inline(always)]
    pub(super) fn solutions_with_trig(&self) -> [Option<(IkSolution, PoseTrig)>; LANES] {
        let solutions = self.solutions();
        core::array::from_fn(|lane| {
            solutions[lane].map(|sol| {
                let trig = PoseTrig {
                    phi: [self.phi_trig[0][lane], self.phi_trig[1][lane]],
                    psi: core::array::from_fn(|row| {
                        [self.psi_trig[row][0][lane], self.psi_trig[row][1][lane]]
                    }),
                };
                (sol, trig)
            })
        })
    }
}

/// `solve_slice` in lanes of type `V`: groups of four through
/// [`lanes_interleaved`], the lanes it leaves on the scalar path.
#[inline(always)]
pub(super) fn solve_slice<V: Lane>(
    m: &Manipulator,
    tcps: &[[f64; 3]],
    out: &mut [Result<IkSolution, IkError>],
) {
    let n = tcps.len().min(out.len());
    let (tcps, out) = (&tcps[..n], &mut out[..n]);
    let write =
        |slot: &mut [Result<IkSolution, IkError>], group: &[[f64; 3]], s: &LaneSolutions| {
            for ((o, s), &tcp) in slot.iter_mut().zip(s.solutions()).zip(group) {
                *o = or_scalar(m, tcp, s);
            }
        };
    // INTERLEAVED groups at a time, then the groups left one by one
    let mut blocks = tcps.chunks_exact(INTERLEAVED * LANES);
    let mut slots = out.chunks_exact_mut(INTERLEAVED * LANES);
    for (block, slot) in (&mut blocks).zip(&mut slots) {
        let solved = lanes_interleaved::<V, INTERLEAVED>(m, block, None);
        for ((slot, group), s) in slot
            .chunks_exact_mut(LANES)
            .zip(block.chunks_exact(LANES))
            .zip(&solved)
        {
            write(slot, group, s);
        }
    }
    let (rest, rest_out) = (blocks.remainder(), slots.into_remainder());
    // the groups left one by one, the last padded with NaN lanes (they
    // fail the TCP checks at once): so every pose goes through the lanes,
    // and its result does not depend on where it sits in the slice
    for (slot, group) in rest_out.chunks_mut(LANES).zip(rest.chunks(LANES)) {
        write(slot, group, &lanes::<V>(m, group));
    }
}

#[cfg(all(test, feature = "std"))]
pub(super) mod tests {
    use super::*;
    use crate::solvers::ik::lanes::lane::tests::rng;

    /// The lanes' `wrap` against the scalar `arm::wrap`, to the bit.
    #[inline(always)]
    pub(in super::super) fn check_wrap<V: Lane>() {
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

    #[test]
    fn portable_wrap_matches_scalar_wrap() {
        check_wrap::<wide::f64x4>();
    }
}
