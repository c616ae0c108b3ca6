//! The reachable workspace in the radial half-plane (r, z).
//!
//! The three upper arms turn about one axis, so the manipulator is the same
//! in every radial half-plane: a TCP at (r cos α, r sin α, z) has the arm
//! angles of (r, 0, z) plus α and the yaw plus α. One half-plane y = 0,
//! x = r ≥ 0 describes the whole workspace.
//!
//! A cell of the grid is **reachable** when
//!
//! 1. the inverse kinematics solves its centre (cold, from the paper's seed)
//!    on home's branch and away from singularities (the links are long
//!    enough: [`CellStatus::Unreachable`], [`CellStatus::Singular`]);
//! 2. no link meets the base column ([`Limits::column_radius`],
//!    [`CellStatus::Collision`]) and every joint is inside its cone
//!    ([`Limits::joint_cone`], [`CellStatus::JointLimit`]);
//! 3. it is connected to home's cell through reachable cells (4-neighbours),
//!    so the robot can get there from home ([`CellStatus::Disconnected`]
//!    otherwise). If home's own cell is not reachable by 1–2 (a robot file
//!    whose limits exclude home), this step is skipped.
//!
//! The rows of the grid are evaluated in parallel (rayon).

use super::configuration::Configuration;
use super::differentials::{differentials, relative_distance, relative_distance_lower_bound};
use super::jacobian::{ik_from, JACOBIAN_SINGULAR};
use super::merit::Conditioning;
use super::merit::{yaw_offset, ParasiticYaw};
#[cfg(any(doc, test))]
use super::pose::analyze_configuration;
use crate::formulas::arm::wrap;
use crate::manipulator::Manipulator;
use crate::model::error::IkError;
use crate::model::spec::Limits;
use crate::solvers::ik;
use rayon::prelude::*;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Where a link comes closest to violating a limit.
///
/// ```
/// let m = axisym::presets::get("tau-triangular").unwrap();
/// let c = axisym::analysis::Configuration::from(m.home());
/// let limits = axisym::Limits { column_radius: Some(0.1), joint_cone: Some(1.5) };
/// let check = axisym::analysis::workspace::check_limits(&m, &c, &limits);
/// let column = check.column.unwrap();
/// assert!(column.margin > 0.0 && column.arm >= 1);
/// assert!(check.violated().is_none());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LimitMargin {
    /// The arm (from 1).
    pub arm: usize,
    /// The link (from 1, in the robot file's order).
    pub link: usize,
    /// How far inside the limit (m for the column, rad for the joint cone);
    /// negative when violated.
    pub margin: f64,
}

/// The worst link for each limit that is set.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LimitCheck {
    /// Smallest distance of a link segment `U–P` from the axis minus the
    /// column radius (m), when a column radius is set.
    pub column: Option<LimitMargin>,
    /// Smallest `joint_cone − ∠(P − U, −z)` (rad), when a cone is set.
    pub joint_cone: Option<LimitMargin>,
}

/// A violated limit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum LimitViolation {
    /// A link meets the base column.
    Column,
    /// A link leaves its joints' cone.
    JointCone,
}

impl LimitCheck {
    /// The first violated limit (column before cone), if any.
    pub fn violated(&self) -> Option<LimitViolation> {
        if self.column.is_some_and(|c| c.margin < 0.0) {
            Some(LimitViolation::Column)
        } else if self.joint_cone.is_some_and(|c| c.margin < 0.0) {
            Some(LimitViolation::JointCone)
        } else {
            None
        }
    }
}

/// Checks every link (all six, parallelogram partners included) against the
/// limits at a configuration. See [`Limits`] for the definitions.
pub fn check_limits(m: &Manipulator, c: &Configuration, limits: &Limits) -> LimitCheck {
    let mut out = LimitCheck::default();
    if limits.is_unlimited() {
        return out;
    }
    let (sin_phi, cos_phi) = c.phi.sin_cos();
    for (i, arm) in m.arms().iter().enumerate() {
        for (j, link) in arm.links.iter().enumerate() {
            let [mx, my, mz] = link.p;
            let p = [
                c.tcp[0] + cos_phi * mx - sin_phi * my,
                c.tcp[1] + sin_phi * mx + cos_phi * my,
                c.tcp[2] + mz,
            ];
            let (sp, cp) = (c.q[i] + link.theta).sin_cos();
            let u = [link.a * cp, link.a * sp, link.h];
            let d = [p[0] - u[0], p[1] - u[1], p[2] - u[2]];
            if let Some(radius) = limits.column_radius {
                // distance of the horizontal projection of the segment from the axis
                let dd = d[0] * d[0] + d[1] * d[1];
                let t = if dd > 0.0 {
                    (-(u[0] * d[0] + u[1] * d[1]) / dd).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                let closest = (u[0] + t * d[0]).hypot(u[1] + t * d[1]);
                update(&mut out.column, i, j, closest - radius);
            }
            if let Some(cone) = limits.joint_cone {
                let len = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
                let cos_angle = if len > 0.0 {
                    (-d[2] / len).clamp(-1.0, 1.0)
                } else {
                    1.0
                };
                update(&mut out.joint_cone, i, j, cone - cos_angle.acos());
            }
        }
    }
    out
}

fn update(slot: &mut Option<LimitMargin>, arm: usize, link: usize, margin: f64) {
    let margin = if margin.is_nan() {
        -f64::INFINITY
    } else {
        margin
    };
    if slot.is_none_or(|s| margin < s.margin) {
        *slot = Some(LimitMargin {
            arm: arm + 1,
            link: link + 1,
            margin,
        });
    }
}

/// A rectangle of the half-plane (r, z), in metres.
///
/// ```
/// let m = axisym::presets::get("tau-triangular").unwrap();
/// let b = axisym::analysis::workspace::Bounds::of(&m);
/// assert_eq!(b.r[0], 0.0);
/// assert!(b.r[1] > m.home().tcp[0] && b.z[0] < 0.0 && b.z[1] > 0.0);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    /// `[r_min, r_max]`, r ≥ 0 the TCP's distance from the axis.
    pub r: [f64; 2],
    /// `[z_min, z_max]`.
    pub z: [f64; 2],
}

impl Bounds {
    /// A rectangle that contains every reachable TCP, from the link lengths:
    /// `r ≤ a + l + |Mp_xy|` and `|z + Mp_z − h| ≤ l` for every link, with a
    /// margin of 2% of the manipulator's scale.
    pub fn of(m: &Manipulator) -> Self {
        let mut r_max = f64::INFINITY;
        let mut z = [-f64::INFINITY, f64::INFINITY];
        for k in &m.constraints {
            r_max = r_max.min(k.a + k.l + k.m[0].hypot(k.m[1]));
            z[0] = z[0].max(-k.dz - k.l);
            z[1] = z[1].min(-k.dz + k.l);
        }
        let margin = 0.02 * m.scale;
        if !(z[0] <= z[1]) {
            // no height satisfies every link: an empty-looking but valid box
            let mid = 0.5 * (z[0] + z[1]);
            z = [mid, mid];
        }
        Bounds {
            r: [0.0, r_max + margin],
            z: [z[0] - margin, z[1] + margin],
        }
    }
}

/// The most cells per side of a scan: 2000² cells are about 0.4 GB
/// ([`Cell`] is 96 bytes).
pub const MAX_RESOLUTION: usize = 2000;

/// How to scan.
///
/// ```
/// let o = axisym::analysis::workspace::WorkspaceOptions::default();
/// assert_eq!(o.resolution, 200);
/// assert!(o.bounds.is_none());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorkspaceOptions {
    /// Cells along r and along z, 2 to [`MAX_RESOLUTION`] (values outside
    /// are brought to the nearer end; the command line and Python refuse
    /// them instead).
    pub resolution: usize,
    /// The rectangle; `None`: [`Bounds::of`] the manipulator.
    pub bounds: Option<Bounds>,
    /// The limits; `None`: the manipulator's own (its robot file's `[limits]`).
    pub limits: Option<Limits>,
}

impl Default for WorkspaceOptions {
    fn default() -> Self {
        WorkspaceOptions {
            resolution: 200,
            bounds: None,
            limits: None,
        }
    }
}

/// What a cell is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum CellStatus {
    /// Reachable: solvable, within the limits, connected to home.
    Reachable,
    /// The IK has no solution on home's branch (links too short, another
    /// assembly mode).
    Unreachable,
    /// The IK meets a singularity.
    Singular,
    /// Solvable, but a link meets the base column.
    Collision,
    /// Solvable, but a joint is outside its cone.
    JointLimit,
    /// Solvable and within the limits, but not connected to home's cell.
    Disconnected,
}

impl CellStatus {
    /// The keyword used in CSV files: `reachable`, `unreachable`, `singular`,
    /// `collision`, `joint-limit`, `disconnected`.
    ///
    /// ```
    /// use axisym::analysis::workspace::CellStatus;
    /// assert_eq!(CellStatus::JointLimit.name(), "joint-limit");
    /// ```
    pub fn name(self) -> &'static str {
        match self {
            CellStatus::Reachable => "reachable",
            CellStatus::Unreachable => "unreachable",
            CellStatus::Singular => "singular",
            CellStatus::Collision => "collision",
            CellStatus::JointLimit => "joint-limit",
            CellStatus::Disconnected => "disconnected",
        }
    }
}

/// The figures of a cell whose centre the IK solves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CellFigures {
    /// The arm angles (rad).
    pub q: [f64; 3],
    /// The yaw φ (rad); in the half-plane y = 0, `φ − atan2(y, x) = φ`.
    pub phi: f64,
    /// `φ_p` of eq. (13) (rad) with the scan's `φ_m`.
    pub phi_p: f64,
    /// Condition number of the IK Jacobian ∂q/∂(x, y, z).
    pub condition: f64,
    /// Its singular values σ1 ≥ σ2 ≥ σ3 (rad/m).
    pub singular_values: [f64; 3],
    /// Scaled distance to the nearest singularity (see
    /// [`SingularityReport::nearest`](super::singularities::SingularityReport::nearest)).
    pub singularity: f64,
}

/// One cell.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cell {
    /// What the cell is.
    pub status: CellStatus,
    /// The figures, when the IK solves the cell's centre (status
    /// `Reachable`, `Collision`, `JointLimit` or `Disconnected`).
    pub figures: Option<CellFigures>,
}

/// The smallest and largest value of a figure.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    /// Smallest value.
    pub min: f64,
    /// Largest value.
    pub max: f64,
}

impl Range {
    fn of(values: impl Iterator<Item = f64>) -> Option<Range> {
        values.fold(None, |acc, v| {
            Some(match acc {
                None => Range { min: v, max: v },
                Some(r) => Range {
                    min: r.min.min(v),
                    max: r.max.max(v),
                },
            })
        })
    }
}

/// The summary of a scan, over the reachable cells.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Summary {
    /// Cells in the grid.
    pub cells: usize,
    /// Reachable cells.
    pub reachable: usize,
    /// Area of the reachable region of the half-plane (m²).
    pub area: f64,
    /// `φ_m` of eq. (13) (rad).
    pub phi_m: Option<f64>,
    /// Condition number of the IK Jacobian.
    pub condition: Option<Range>,
    /// `φ_p` (rad).
    pub phi_p: Option<Range>,
    /// Scaled distance to the nearest singularity.
    pub singularity: Option<Range>,
}

/// A scanned grid over the half-plane (r, z): `resolution` cells along each
/// axis, cell `(i, j)` centred at `(r(i), z(j))`.
///
/// ```
/// use axisym::analysis::workspace::{CellStatus, Workspace, WorkspaceOptions};
/// let m = axisym::presets::get("tau-triangular").unwrap();
/// let w = Workspace::scan(&m, &WorkspaceOptions { resolution: 30, ..Default::default() });
/// let s = w.summary();
/// assert!(s.reachable > 0 && s.area > 0.0);
/// let range = s.condition.unwrap();
/// assert!(range.min >= 1.0 && range.max >= range.min);
/// // home's cell is reachable
/// let h = m.home().tcp;
/// let (i, j) = w.index_of(h[0].hypot(h[1]), h[2]).unwrap();
/// assert_eq!(w.cell(i, j).status, CellStatus::Reachable);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Workspace {
    bounds: Bounds,
    resolution: usize,
    /// Row-major: z rows, r columns.
    cells: Vec<Cell>,
    phi_m: Option<f64>,
}

impl Workspace {
    /// Scans a manipulator's workspace.
    pub fn scan(m: &Manipulator, options: &WorkspaceOptions) -> Workspace {
        Self::scan_with_progress(m, options, |_| {})
    }

    /// Scans, calling `progress(rows_done)` after each row of the grid
    /// (from several threads, in no particular order; the count only grows).
    pub fn scan_with_progress<P>(
        m: &Manipulator,
        options: &WorkspaceOptions,
        progress: P,
    ) -> Workspace
    where
        P: Fn(usize) + Sync,
    {
        let n = options.resolution.clamp(2, MAX_RESOLUTION);
        let bounds = options.bounds.unwrap_or_else(|| Bounds::of(m));
        let limits = options.limits.unwrap_or(m.spec().limits);
        let mut w = Workspace {
            bounds,
            resolution: n,
            cells: Vec::new(),
            phi_m: None,
        };
        let done = AtomicUsize::new(0);
        // every row written in place (no per-row vectors to gather)
        // (filled on every core: 15 MB at 400 × 400)
        let mut cells = Vec::with_capacity(n * n);
        cells.par_extend(rayon::iter::repeat_n(
            Cell {
                status: CellStatus::Unreachable,
                figures: None,
            },
            n * n,
        ));
        cells.par_chunks_mut(n).enumerate().for_each(|(j, row)| {
            let z = w.z(j);
            // Out-of-reach cells come in runs: after one whose IK found no
            // yaw, try the cheap proof first (exact, so the order changes
            // no result).
            let mut no_yaw = false;
            for (i, cell) in row.iter_mut().enumerate() {
                (*cell, no_yaw) = evaluate(m, [w.r(i), 0.0, z], &limits, no_yaw);
            }
            progress(done.fetch_add(1, Ordering::Relaxed) + 1);
        });
        w.cells = cells;
        w.connect(m);
        // φ_m: the mean of φ − atan2(y, x) = φ over the reachable cells,
        // taken relative to home's offset so that wrapping cannot bias it.
        let reference = m.yaw_offset;
        let (sum, count) = w
            .cells
            .iter()
            .filter(|c| c.status == CellStatus::Reachable)
            .filter_map(|c| c.figures)
            .fold((0.0, 0usize), |(s, k), f| {
                (s + wrap(f.phi - reference), k + 1)
            });
        w.phi_m = (count > 0).then(|| wrap(reference + sum / count as f64));
        let phi_m = w.phi_m.unwrap_or(reference);
        w.cells.par_iter_mut().for_each(|cell| {
            if let Some(f) = cell.figures.as_mut() {
                f.phi_p = wrap(f.phi - phi_m);
            }
        });
        w
    }

    /// Marks solvable, limit-respecting cells not connected to home's cell.
    fn connect(&mut self, m: &Manipulator) {
        let h = m.home().tcp;
        let Some((i0, j0)) = self.index_of(h[0].hypot(h[1]), h[2]) else {
            return;
        };
        let n = self.resolution;
        if self.cells[j0 * n + i0].status != CellStatus::Reachable {
            return;
        }
        let mut seen = vec![false; n * n];
        let mut stack = vec![j0 * n + i0];
        seen[j0 * n + i0] = true;
        while let Some(k) = stack.pop() {
            let (i, j) = (k % n, k / n);
            let neighbours = [
                (i > 0).then(|| k - 1),
                (i + 1 < n).then(|| k + 1),
                (j > 0).then(|| k - n),
                (j + 1 < n).then(|| k + n),
            ];
            for next in neighbours.into_iter().flatten() {
                if !seen[next] && self.cells[next].status == CellStatus::Reachable {
                    seen[next] = true;
                    stack.push(next);
                }
            }
        }
        for (cell, seen) in self.cells.iter_mut().zip(seen) {
            if cell.status == CellStatus::Reachable && !seen {
                cell.status = CellStatus::Disconnected;
            }
        }
    }

    /// The scanned rectangle.
    pub fn bounds(&self) -> Bounds {
        self.bounds
    }

    /// Cells along each axis.
    pub fn resolution(&self) -> usize {
        self.resolution
    }

    /// Cell size along r (m).
    pub fn dr(&self) -> f64 {
        (self.bounds.r[1] - self.bounds.r[0]) / self.resolution as f64
    }

    /// Cell size along z (m).
    pub fn dz(&self) -> f64 {
        (self.bounds.z[1] - self.bounds.z[0]) / self.resolution as f64
    }

    /// The r of column `i`'s centres (m).
    pub fn r(&self, i: usize) -> f64 {
        self.bounds.r[0] + (i as f64 + 0.5) * self.dr()
    }

    /// The z of row `j`'s centres (m).
    pub fn z(&self, j: usize) -> f64 {
        self.bounds.z[0] + (j as f64 + 0.5) * self.dz()
    }

    /// The cell containing (r, z), if inside the rectangle.
    pub fn index_of(&self, r: f64, z: f64) -> Option<(usize, usize)> {
        let fi = (r - self.bounds.r[0]) / self.dr();
        let fj = (z - self.bounds.z[0]) / self.dz();
        let n = self.resolution as f64;
        if !(fi >= 0.0 && fi < n && fj >= 0.0 && fj < n) {
            return None;
        }
        Some((fi as usize, fj as usize))
    }

    /// Cell `(i, j)`: column `i` (r), row `j` (z). Indices past the grid are
    /// clamped to its edge.
    pub fn cell(&self, i: usize, j: usize) -> &Cell {
        let n = self.resolution;
        &self.cells[j.min(n - 1) * n + i.min(n - 1)]
    }

    /// All cells, row-major: row `j` (z) holds columns `i` (r) = 0, 1, …
    pub fn cells(&self) -> &[Cell] {
        &self.cells
    }

    /// `φ_m` of eq. (13): the mean yaw over the reachable cells (rad);
    /// `None` if none is reachable.
    pub fn phi_m(&self) -> Option<f64> {
        self.phi_m
    }

    /// Area, `φ_m` and the range of each figure over the reachable cells.
    pub fn summary(&self) -> Summary {
        let reachable = || {
            self.cells
                .iter()
                .filter(|c| c.status == CellStatus::Reachable)
                .filter_map(|c| c.figures)
        };
        let count = reachable().count();
        Summary {
            cells: self.cells.len(),
            reachable: count,
            area: count as f64 * self.dr() * self.dz(),
            phi_m: self.phi_m,
            condition: Range::of(reachable().map(|f| f.condition)),
            phi_p: Range::of(reachable().map(|f| f.phi_p)),
            singularity: Range::of(reachable().map(|f| f.singularity)),
        }
    }
}

/// One cell: IK at its centre, the figures, the limits; and whether to try
/// the cheap proof on the next cell: the proof held, or (not tried) the IK
/// found no yaw. `precheck`: first try
/// [`ik::semi_numerical::provably_unreachable`], which holds only where the
/// IK fails as unreachable.
fn evaluate(m: &Manipulator, tcp: [f64; 3], limits: &Limits, precheck: bool) -> (Cell, bool) {
    let unreachable = |status| Cell {
        status,
        figures: None,
    };
    if precheck {
        // after a failed proof, stop trying until the IK again finds no yaw
        let proven = ik::semi_numerical::provably_unreachable(m, tcp);
        if proven {
            return (unreachable(CellStatus::Unreachable), true);
        }
        return (solve_cell(m, tcp, limits).0, false);
    }
    solve_cell(m, tcp, limits)
}

/// [`evaluate`] without the proof.
fn solve_cell(m: &Manipulator, tcp: [f64; 3], limits: &Limits) -> (Cell, bool) {
    let unreachable = |status| Cell {
        status,
        figures: None,
    };
    let sol = match ik::solve(m, tcp) {
        Ok(sol) => sol,
        Err(e) if e.status() == "singular" => return (unreachable(CellStatus::Singular), false),
        Err(e) => {
            let no_yaw = matches!(e, IkError::NoYaw { .. });
            return (unreachable(CellStatus::Unreachable), no_yaw);
        }
    };
    let c = Configuration::new(tcp, sol);
    let Some((conditioning, singularity)) = figures(m, &c) else {
        return (unreachable(CellStatus::Singular), false);
    };
    let status = match check_limits(m, &c, limits).violated() {
        Some(LimitViolation::Column) => CellStatus::Collision,
        Some(LimitViolation::JointCone) => CellStatus::JointLimit,
        None => CellStatus::Reachable,
    };
    let cell = Cell {
        status,
        figures: Some(CellFigures {
            q: sol.q,
            phi: yaw_offset(tcp, sol.phi),
            phi_p: 0.0,
            condition: conditioning.condition,
            singular_values: conditioning.singular_values,
            singularity,
        }),
    };
    (cell, false)
}

/// What a cell needs of [`analyze_configuration`]: the conditioning of the
/// IK Jacobian and [`SingularityReport::nearest`](super::singularities::SingularityReport::nearest),
/// the same values to the bit, `None` where it fails (a singular cell).
///
/// Less work: no forward Jacobian, no singularity detail, and the SVD of
/// `C` (the inverse distance) only where it can be the nearer one. Where
/// [`relative_distance_lower_bound`] of `C` is above the direct distance,
/// `min(inverse, direct)` is the direct one, and the bound (above the
/// direct distance ≥ 0 plus the slack, so above [`JACOBIAN_SINGULAR`]) stands
/// in for the inverse distance in the IK Jacobian's singularity test.
fn figures(m: &Manipulator, c: &Configuration) -> Option<(Conditioning, f64)> {
    c.check().ok()?;
    let d = differentials(m, c);
    let direct = relative_distance(&d.scaled_pose(m.scale));
    let matrix = d.inverse_matrix();
    let bound = relative_distance_lower_bound(&matrix);
    let (inverse, nearest) = if direct < bound && bound >= JACOBIAN_SINGULAR {
        (bound, direct)
    } else {
        let inverse = relative_distance(&matrix);
        (inverse, inverse.min(direct))
    };
    let ik = ik_from(m, c, &d, inverse).ok()?;
    Some((Conditioning::of(&ik)?, nearest))
}

/// `φ_m` from a workspace scan (needs the `std` feature: the scan runs on
/// rayon).
impl ParasiticYaw {
    /// `φ_m` from a workspace scan at `resolution` × `resolution` cells of
    /// the half-plane (r, z) with the manipulator's limits; `None` if no
    /// cell is reachable. Cost: one IK per cell, in parallel.
    pub fn of(m: &Manipulator, resolution: usize) -> Option<Self> {
        let options = WorkspaceOptions {
            resolution,
            ..WorkspaceOptions::default()
        };
        Self::from_workspace(&Workspace::scan(m, &options))
    }

    /// `φ_m` of a scanned workspace; `None` if no cell is reachable.
    pub fn from_workspace(w: &Workspace) -> Option<Self> {
        w.phi_m().map(ParasiticYaw::new)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn column_clearance_is_the_segment_distance_from_the_axis() {
        let m = crate::presets::get("tau-triangular").unwrap();
        let c = Configuration::from(m.home());
        let limits = Limits {
            column_radius: Some(0.0),
            joint_cone: None,
        };
        let check = check_limits(&m, &c, &limits).column.unwrap();
        // brute force over the six links
        let (s, co) = c.phi.sin_cos();
        let mut best = f64::INFINITY;
        for (i, arm) in m.arms().iter().enumerate() {
            for link in &arm.links {
                let psi = c.q[i] + link.theta;
                let u = [link.a * psi.cos(), link.a * psi.sin()];
                let p = [
                    c.tcp[0] + co * link.p[0] - s * link.p[1],
                    c.tcp[1] + s * link.p[0] + co * link.p[1],
                ];
                for k in 0..=10_000 {
                    let t = k as f64 / 10_000.0;
                    let x = u[0] + t * (p[0] - u[0]);
                    let y = u[1] + t * (p[1] - u[1]);
                    best = best.min(x.hypot(y));
                }
            }
        }
        assert!(
            (check.margin - best).abs() < 1e-6,
            "{} vs {best}",
            check.margin
        );
    }

    #[test]
    fn joint_cone_of_a_quarter_turn_forbids_links_rising() {
        let m = crate::presets::get("tau-triangular").unwrap();
        let c = Configuration::from(m.home());
        let limits = Limits {
            column_radius: None,
            joint_cone: Some(core::f64::consts::FRAC_PI_2),
        };
        // at home every platform joint is 0.6 m below its upper joint
        let ok = check_limits(&m, &c, &limits).joint_cone.unwrap();
        assert!(ok.margin > 0.0);
        // lift the TCP by 0.7 m (no need to close for the check)
        let lifted = Configuration {
            tcp: [c.tcp[0], c.tcp[1], c.tcp[2] + 0.7],
            ..c
        };
        let bad = check_limits(&m, &lifted, &limits);
        assert_eq!(bad.violated(), Some(LimitViolation::JointCone));
    }

    /// The cell's figures are [`analyze_configuration`]'s to the bit, and
    /// singular exactly where it fails, over every preset's box; and the
    /// inverse distance's SVD is skipped in most cells (else the test
    /// would not exercise the bound).
    #[test]
    fn figures_are_those_of_the_full_analysis() {
        let (mut cells, mut skipped) = (0, 0);
        for name in crate::presets::names() {
            let m = crate::presets::get(name).unwrap();
            let b = Bounds::of(&m);
            let n = 60;
            for j in 0..n {
                for i in 0..n {
                    let r = b.r[0] + (i as f64 + 0.5) * (b.r[1] - b.r[0]) / n as f64;
                    let z = b.z[0] + (j as f64 + 0.5) * (b.z[1] - b.z[0]) / n as f64;
                    let tcp = [r, 0.0, z];
                    let Ok(sol) = ik::solve(&m, tcp) else {
                        continue;
                    };
                    let c = Configuration::new(tcp, sol);
                    let full = analyze_configuration(&m, &c);
                    let fast = figures(&m, &c);
                    match (full, fast) {
                        (Ok(a), Some((conditioning, nearest))) => {
                            assert_eq!(a.conditioning, conditioning, "{name} {tcp:?}");
                            assert_eq!(
                                a.singularity.nearest().to_bits(),
                                nearest.to_bits(),
                                "{name} {tcp:?}"
                            );
                            cells += 1;
                            let d = differentials(&m, &c);
                            if a.singularity.direct
                                < relative_distance_lower_bound(&d.inverse_matrix())
                            {
                                skipped += 1;
                            }
                        }
                        (Err(_), None) => {}
                        (full, fast) => panic!("{name} {tcp:?}: {full:?} vs {fast:?}"),
                    }
                }
            }
        }
        assert!(cells > 5000 && skipped > cells / 2, "{skipped} of {cells}");
    }

    /// The SVD-free bound is below the SVD's ratio, on random matrices of
    /// every conditioning.
    #[test]
    fn relative_distance_bound_is_below_the_svd() {
        let mut uniform = crate::test_support::Uniform::new(0x2545_f491_4f6c_dd1d);
        let mut next = || 2.0 * uniform.next() - 1.0;
        for _ in 0..20_000 {
            let mut a = nalgebra::Matrix4::from_fn(|_, _| next());
            // squeeze a random direction to make it nearly singular
            let squeeze = 10f64.powf(-8.0 * next().abs());
            let k = (next().abs() * 3.99) as usize;
            for row in 0..4 {
                a[(row, k)] *= squeeze;
            }
            let bound = relative_distance_lower_bound(&a);
            let exact = relative_distance(&a);
            assert!(bound <= exact, "{bound} > {exact} for {a}");
        }
    }
}
