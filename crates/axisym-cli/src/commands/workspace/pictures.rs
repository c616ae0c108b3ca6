//! The pictures of `axisym workspace`: each map's cell colours and scale,
//! the fixed palettes, the crop around the reachable cells, and the drawing
//! (the map, its colour bar, the worst cell of a stiffness or frequency map).

use super::super::draw::{plot_error, Picture};
use super::ALL_STATUSES;
use anyhow::Result;
use axisym::analysis::workspace::{CellStatus, Workspace};
use axisym::stiffness::StiffnessMap;
use axisym::Manipulator;
use plotters::coord::Shift;
use plotters::prelude::*;
use rayon::prelude::*;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum MapKind {
    Reachability,
    Condition,
    ParasiticYaw,
    Stiffness,
    Frequency,
}

/// A continuous map's colour scale: the values at its ends, and the worst
/// cell's centre `(r, z)` to mark.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(super) struct Scale {
    lo: f64,
    hi: f64,
    worst: Option<(f64, f64)>,
}

impl MapKind {
    pub(super) fn file(self) -> &'static str {
        match self {
            MapKind::Reachability => "reachability",
            MapKind::Condition => "condition",
            MapKind::ParasiticYaw => "parasitic-yaw",
            MapKind::Stiffness => "stiffness",
            MapKind::Frequency => "frequency",
        }
    }
}

pub(super) struct Map<'a> {
    pub(super) w: &'a Workspace,
    pub(super) kind: MapKind,
    pub(super) m: &'a Manipulator,
    /// [`Map::color`] of every cell, row-major.
    pub(super) colors: &'a [Option<RGBColor>],
    /// The colour scale of a stiffness or frequency map.
    pub(super) scale: Scale,
    /// [`crop`] of the workspace.
    pub(super) crop: ([usize; 2], [usize; 2]),
}

/// [`Map::color`] of every cell of a map, row-major (rows in parallel),
/// and its scale.
pub(super) fn cell_colors(
    w: &Workspace,
    smap: Option<&StiffnessMap>,
    kind: MapKind,
) -> (Vec<Option<RGBColor>>, Scale) {
    let n = w.resolution();
    let value = |c: &axisym::stiffness::StiffnessMapCell| log_value(kind, c);
    let scale = smap
        .map(|map| {
            let worst = match kind {
                MapKind::Stiffness => map.softest(),
                _ => map.lowest_frequency(),
            };
            let (lo, hi) = map
                .cells()
                .iter()
                .filter_map(value)
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                    (a.min(v), b.max(v))
                });
            Scale {
                lo,
                hi,
                worst: worst.map(|((i, j), _)| (w.r(i), w.z(j))),
            }
        })
        .unwrap_or_default();
    let map = MapColors {
        w,
        kind,
        smap,
        scale,
    };
    let colors = (0..n)
        .into_par_iter()
        .flat_map_iter(|j| (0..n).map(move |i| (i, j)))
        .map(|(i, j)| map.color(i, j))
        .collect();
    (colors, scale)
}

/// What a stiffness or frequency map colours a cell by: log10 of `k_min`
/// in N/µm, or of `f1` in Hz (both span decades towards a singularity).
fn log_value(kind: MapKind, c: &axisym::stiffness::StiffnessMapCell) -> Option<f64> {
    match kind {
        MapKind::Stiffness => c.k_min.map(|k| (k * 1e-6).log10()),
        MapKind::Frequency => c.f1.filter(|f| *f > 0.0).map(f64::log10),
        _ => None,
    }
}

/// What a cell's colour depends on.
struct MapColors<'a> {
    w: &'a Workspace,
    kind: MapKind,
    smap: Option<&'a StiffnessMap>,
    scale: Scale,
}

/// Colour levels of the continuous maps.
const LEVELS: usize = 24;
/// φ_p colour range (±, degrees).
const PHI_P_RANGE: f64 = 30.0;
/// log10 of the largest condition number on the colour scale.
const COND_RANGE: f64 = 3.0;

fn status_color(s: CellStatus) -> RGBColor {
    match s {
        CellStatus::Reachable => RGBColor(110, 190, 120),
        CellStatus::Unreachable => RGBColor(245, 245, 245),
        CellStatus::Singular => RGBColor(200, 40, 40),
        CellStatus::Collision => RGBColor(240, 160, 60),
        CellStatus::JointLimit => RGBColor(150, 110, 200),
        CellStatus::Disconnected => RGBColor(110, 160, 220),
        _ => RGBColor(0, 0, 0),
    }
}

fn lerp(stops: &[(f64, [u8; 3])], t: f64) -> RGBColor {
    let t = t.clamp(0.0, 1.0);
    for pair in stops.windows(2) {
        let ((t0, c0), (t1, c1)) = (pair[0], pair[1]);
        if t <= t1 {
            let u = if t1 > t0 { (t - t0) / (t1 - t0) } else { 0.0 };
            let mix = |a: u8, b: u8| (a as f64 + u * (b as f64 - a as f64)).round() as u8;
            return RGBColor(mix(c0[0], c1[0]), mix(c0[1], c1[1]), mix(c0[2], c1[2]));
        }
    }
    let c = stops[stops.len() - 1].1;
    RGBColor(c[0], c[1], c[2])
}

/// Viridis, approximately.
fn sequential(t: f64) -> RGBColor {
    lerp(
        &[
            (0.0, [68, 1, 84]),
            (0.25, [59, 82, 139]),
            (0.5, [33, 145, 140]),
            (0.75, [94, 201, 98]),
            (1.0, [253, 231, 37]),
        ],
        t,
    )
}

/// Blue, white, red.
fn diverging(t: f64) -> RGBColor {
    lerp(
        &[
            (0.0, [33, 102, 172]),
            (0.25, [146, 197, 222]),
            (0.5, [247, 247, 247]),
            (0.75, [244, 165, 130]),
            (1.0, [178, 24, 43]),
        ],
        t,
    )
}

impl MapColors<'_> {
    /// The quantised colour level (0..LEVELS) of a cell, or its status colour.
    fn color(&self, i: usize, j: usize) -> Option<RGBColor> {
        let cell = self.w.cell(i, j);
        match self.kind {
            MapKind::Reachability => Some(status_color(cell.status)),
            MapKind::Condition | MapKind::ParasiticYaw => {
                if cell.status != CellStatus::Reachable {
                    return (cell.status != CellStatus::Unreachable)
                        .then_some(RGBColor(215, 215, 215))
                        .or(Some(WHITE));
                }
                let f = cell.figures?;
                let t = self.level(match self.kind {
                    MapKind::Condition => f.condition.log10() / COND_RANGE,
                    _ => 0.5 + f.phi_p.to_degrees() / (2.0 * PHI_P_RANGE),
                });
                Some(palette(self.kind, t))
            }
            MapKind::Stiffness | MapKind::Frequency => {
                let c = self.smap?.cell(i, j);
                match log_value(self.kind, c) {
                    Some(v) => {
                        let Scale { lo, hi, .. } = self.scale;
                        let t = if hi > lo { (v - lo) / (hi - lo) } else { 0.5 };
                        Some(palette(self.kind, self.level(t)))
                    }
                    None if c.singular || cell.status != CellStatus::Unreachable => {
                        Some(RGBColor(215, 215, 215))
                    }
                    None => Some(WHITE),
                }
            }
        }
    }

    fn level(&self, t: f64) -> f64 {
        let k = (t.clamp(0.0, 1.0) * LEVELS as f64)
            .floor()
            .min(LEVELS as f64 - 1.0);
        (k + 0.5) / LEVELS as f64
    }
}

/// A map's colour scale at `t` in [0, 1].
fn palette(kind: MapKind, t: f64) -> RGBColor {
    match kind {
        MapKind::ParasiticYaw => diverging(t),
        _ => sequential(t),
    }
}

impl Map<'_> {
    fn title(&self) -> String {
        let what = match self.kind {
            MapKind::Reachability => "reachable workspace",
            MapKind::Condition => "condition number of ∂q/∂(x, y, z)",
            MapKind::ParasiticYaw => "parasitic yaw φ_p",
            MapKind::Stiffness => "smallest translational stiffness k_min (o worst)",
            MapKind::Frequency => "lowest natural frequency f1 (o lowest)",
        };
        format!("{}: {what}", self.m.name())
    }
}

/// The cell range to show: the reachable cells and those excluded by a
/// limit or a singularity, with a margin.
pub(super) fn crop(w: &Workspace) -> ([usize; 2], [usize; 2]) {
    let n = w.resolution();
    let (mut i0, mut i1, mut j0, mut j1) = (n, 0, n, 0);
    for j in 0..n {
        for i in 0..n {
            let status = w.cell(i, j).status;
            if status != CellStatus::Unreachable && status != CellStatus::Disconnected {
                i0 = i0.min(i);
                i1 = i1.max(i);
                j0 = j0.min(j);
                j1 = j1.max(j);
            }
        }
    }
    if i0 > i1 {
        return ([0, n - 1], [0, n - 1]);
    }
    let pad = n / 40 + 1;
    (
        [0, (i1 + pad).min(n - 1)],
        [j0.saturating_sub(pad), (j1 + pad).min(n - 1)],
    )
}

impl Picture for Map<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        root.fill(&WHITE).map_err(plot_error)?;
        let (width, _) = root.dim_in_pixel();
        let (left, right) = root.split_horizontally(width as i32 - 130);
        let w = self.w;
        let ([i0, i1], [j0, j1]) = self.crop;
        let (dr, dz) = (w.dr(), w.dz());
        let n = w.resolution();
        let r_range = (w.r(i0) - dr / 2.0)..(w.r(i1) + dr / 2.0);
        let z_range = (w.z(j0) - dz / 2.0)..(w.z(j1) + dz / 2.0);
        let mut chart = ChartBuilder::on(&left)
            .caption(self.title(), ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(52)
            .build_cartesian_2d(r_range, z_range)
            .map_err(plot_error)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("r (m)")
            .y_desc("z (m)")
            .label_style(("sans-serif", 13))
            .draw()
            .map_err(plot_error)?;
        // runs of equal colour along each row
        let mut rects = Vec::new();
        for j in j0..=j1 {
            let mut i = i0;
            while i <= i1 {
                let color = self.colors[j * n + i];
                let mut k = i + 1;
                while k <= i1 && self.colors[j * n + k] == color {
                    k += 1;
                }
                if let Some(c) = color.filter(|c| *c != WHITE) {
                    let (ra, rb) = (w.r(i) - dr / 2.0, w.r(k - 1) + dr / 2.0);
                    let (za, zb) = (w.z(j) - dz / 2.0, w.z(j) + dz / 2.0);
                    rects.push(Rectangle::new([(ra, za), (rb, zb)], c.filled()));
                }
                i = k;
            }
        }
        chart.draw_series(rects).map_err(plot_error)?;
        let h = self.m.home().tcp;
        chart
            .draw_series(std::iter::once(Cross::new(
                (h[0].hypot(h[1]), h[2]),
                6,
                BLACK.stroke_width(2),
            )))
            .map_err(plot_error)?;
        if let Some(worst) = self.scale.worst {
            chart
                .draw_series(std::iter::once(Circle::new(
                    worst,
                    8,
                    RGBColor(220, 30, 30).stroke_width(3),
                )))
                .map_err(plot_error)?;
        }
        // the key
        match self.kind {
            MapKind::Reachability => {
                let font = ("sans-serif", 13).into_font();
                right
                    .draw(&Text::new("cells", (8, 40), font.clone()))
                    .map_err(plot_error)?;
                for (k, s) in ALL_STATUSES.iter().enumerate() {
                    let y = 64 + 22 * k as i32;
                    right
                        .draw(&Rectangle::new(
                            [(8, y), (24, y + 14)],
                            status_color(*s).filled(),
                        ))
                        .map_err(plot_error)?;
                    right
                        .draw(&Rectangle::new(
                            [(8, y), (24, y + 14)],
                            BLACK.stroke_width(1),
                        ))
                        .map_err(plot_error)?;
                    right
                        .draw(&Text::new(s.name(), (30, y), font.clone()))
                        .map_err(plot_error)?;
                }
                right
                    .draw(&Text::new("× home", (8, 64 + 22 * 7), font))
                    .map_err(plot_error)?;
            }
            MapKind::Condition
            | MapKind::ParasiticYaw
            | MapKind::Stiffness
            | MapKind::Frequency => {
                let (lo, hi, desc) = match self.kind {
                    MapKind::Condition => (0.0, COND_RANGE, "log10(cond)"),
                    MapKind::ParasiticYaw => (-PHI_P_RANGE, PHI_P_RANGE, "φ_p (°)"),
                    MapKind::Stiffness => (self.scale.lo, self.scale.hi, "log10 k_min (N/um)"),
                    MapKind::Frequency | MapKind::Reachability => {
                        (self.scale.lo, self.scale.hi, "log10 f1 (Hz)")
                    }
                };
                // a map with one value (or none) still gets a bar
                let (lo, hi) = if lo.is_finite() && hi > lo {
                    (lo, hi)
                } else if lo.is_finite() {
                    (lo - 0.5, lo + 0.5)
                } else {
                    (0.0, 1.0)
                };
                let mut bar = ChartBuilder::on(&right)
                    .margin_top(50)
                    .margin_bottom(52)
                    .margin_right(56)
                    .y_label_area_size(0)
                    .right_y_label_area_size(40)
                    .caption(desc, ("sans-serif", 13))
                    .build_cartesian_2d(0.0..1.0, lo..hi)
                    .map_err(plot_error)?;
                bar.configure_mesh()
                    .disable_mesh()
                    .disable_x_axis()
                    .label_style(("sans-serif", 12))
                    .draw()
                    .map_err(plot_error)?;
                let step = (hi - lo) / LEVELS as f64;
                bar.draw_series((0..LEVELS).map(|k| {
                    let t = (k as f64 + 0.5) / LEVELS as f64;
                    let a = lo + k as f64 * step;
                    Rectangle::new([(0.0, a), (1.0, a + step)], palette(self.kind, t).filled())
                }))
                .map_err(plot_error)?;
            }
        }
        Ok(())
    }
}
