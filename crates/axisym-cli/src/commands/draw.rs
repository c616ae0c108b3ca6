//! `axisym draw`: a 3D view of the manipulator at a pose, like the paper's
//! Fig. 1, as SVG or PNG.
//!
//! A fixed orthographic camera (azimuth −60°, elevation 25°) looks at the
//! base column (a cylinder on the axis: the robot's `column_radius`, or a
//! tenth of the smallest upper-arm distance), the upper arms (from the axis
//! to every upper-arm joint `U_ij`, one colour per arm), the links
//! (`U_ij`–`P_ij`) and the platform (the polygon of its joints, the TCP
//! marked). Text uses the DejaVu Sans subset bundled in `assets/`, so no
//! system font library is needed.

use anyhow::{anyhow, bail, Result};
use axisym::{ik, Manipulator};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::FontStyle;
use std::path::Path;
use std::process::ExitCode;
use std::sync::Once;

static FONT: &[u8] = include_bytes!("../../assets/DejaVuSans-subset.ttf");

/// Registers the bundled font as plotters' `sans-serif` (once).
pub fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The bytes are a valid TrueType font, checked by the tests.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// The picture formats, by file extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// `.svg`
    Svg,
    /// `.png`
    Png,
}

impl Format {
    /// From the output's extension (case-insensitive).
    pub fn of(path: &Path) -> Result<Format> {
        match path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase)
            .as_deref()
        {
            Some("svg") => Ok(Format::Svg),
            Some("png") => Ok(Format::Png),
            _ => bail!(
                "`{}`: the picture format is chosen by the extension, .svg or .png",
                path.display()
            ),
        }
    }
}

/// Something that draws itself on any plotters backend.
pub trait Picture {
    /// Draws into `root`.
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()>;
}

/// Draws a picture of `size` pixels into `path` (SVG or PNG by extension).
pub fn render(path: &Path, size: (u32, u32), picture: &impl Picture) -> Result<()> {
    register_font();
    let name = path.display().to_string();
    match Format::of(path)? {
        Format::Svg => {
            let root = SVGBackend::new(path, size).into_drawing_area();
            picture.draw(&root)?;
            root.present()
                .map_err(|e| anyhow!("cannot write `{name}`: {e}"))?;
        }
        Format::Png => {
            let root = BitMapBackend::new(path, size).into_drawing_area();
            picture.draw(&root)?;
            root.present()
                .map_err(|e| anyhow!("cannot write `{name}`: {e}"))?;
        }
    }
    Ok(())
}

/// Turns a plotters error into anyhow's.
pub fn plot_error<E: std::fmt::Display>(e: E) -> anyhow::Error {
    anyhow!("drawing failed: {e}")
}

/// The camera: screen coordinates (right, up) and depth (towards the viewer).
struct Camera {
    right: [f64; 3],
    up: [f64; 3],
    toward: [f64; 3],
}

impl Camera {
    fn new(azimuth: f64, elevation: f64) -> Self {
        let (sa, ca) = azimuth.sin_cos();
        let (se, ce) = elevation.sin_cos();
        Camera {
            right: [-sa, ca, 0.0],
            up: [-se * ca, -se * sa, ce],
            toward: [ce * ca, ce * sa, se],
        }
    }

    fn project(&self, p: [f64; 3]) -> (f64, f64, f64) {
        let dot = |a: [f64; 3]| a[0] * p[0] + a[1] * p[1] + a[2] * p[2];
        (dot(self.right), dot(self.up), dot(self.toward))
    }
}

/// What is drawn, in 3D.
enum Item {
    /// A thick segment (an upper arm) or a thin one (a link).
    Segment {
        a: [f64; 3],
        b: [f64; 3],
        color: RGBColor,
        width: u32,
    },
    /// A filled polygon (the platform, the column).
    Polygon {
        points: Vec<[f64; 3]>,
        color: RGBColor,
        alpha: f64,
    },
    /// A joint.
    Joint { at: [f64; 3], color: RGBColor },
}

const ARM_COLORS: [RGBColor; 3] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
];

/// The scene of a configuration.
fn scene(m: &Manipulator, q: [f64; 3], tcp: [f64; 3], phi: f64) -> (Vec<Item>, [f64; 3]) {
    let mut items = Vec::new();
    let mut platform = Vec::new();
    let mut heights = Vec::new();
    for (i, arm) in m.arms().iter().enumerate() {
        for link in &arm.links {
            let u = link.upper_joint(q[i]);
            let p = link.platform_joint(tcp, phi);
            items.push(Item::Segment {
                a: [0.0, 0.0, link.h],
                b: u,
                color: ARM_COLORS[i],
                width: 5,
            });
            items.push(Item::Segment {
                a: u,
                b: p,
                color: RGBColor(60, 60, 60),
                width: 2,
            });
            items.push(Item::Joint {
                at: u,
                color: ARM_COLORS[i],
            });
            items.push(Item::Joint {
                at: p,
                color: RGBColor(60, 60, 60),
            });
            platform.push((link.p[1].atan2(link.p[0]), p));
            heights.push(link.h);
            heights.push(p[2]);
        }
    }
    // the platform: a level plate at the TCP's height through its joints'
    // horizontal positions (in angular order around the TCP), with a post
    // from the plate to every joint
    platform.sort_by(|a, b| a.0.total_cmp(&b.0));
    let plate: Vec<[f64; 3]> = platform.iter().map(|(_, p)| [p[0], p[1], tcp[2]]).collect();
    for ((_, p), on_plate) in platform.iter().zip(&plate) {
        items.push(Item::Segment {
            a: *on_plate,
            b: *p,
            color: RGBColor(120, 120, 120),
            width: 1,
        });
    }
    items.push(Item::Polygon {
        points: plate,
        color: RGBColor(120, 120, 120),
        alpha: 0.35,
    });
    // the base column
    let radius = m.spec().limits.column_radius.unwrap_or_else(|| {
        0.1 * m
            .arms()
            .iter()
            .flat_map(|a| a.links.iter())
            .map(|l| l.a)
            .fold(f64::INFINITY, f64::min)
    });
    let top = heights.iter().copied().fold(f64::NEG_INFINITY, f64::max) + 0.1 * m.scale();
    let bottom = heights.iter().copied().fold(f64::INFINITY, f64::min) - 0.2 * m.scale();
    (items, [radius, bottom, top])
}

/// The manipulator at a pose.
struct View<'m> {
    m: &'m Manipulator,
    q: [f64; 3],
    tcp: [f64; 3],
    phi: f64,
}

impl Picture for View<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        draw_scene(root, self.m, self.q, self.tcp, self.phi)
    }
}

/// Draws the manipulator at a pose into a drawing area.
fn draw_scene<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    m: &Manipulator,
    q: [f64; 3],
    tcp: [f64; 3],
    phi: f64,
) -> Result<()> {
    root.fill(&WHITE).map_err(plot_error)?;
    let camera = Camera::new((-60.0_f64).to_radians(), 25.0_f64.to_radians());
    let (items, [radius, bottom, top]) = scene(m, q, tcp, phi);
    // the column's outline: its top and bottom circles and the silhouette
    let circle = |z: f64| -> Vec<[f64; 3]> {
        (0..=48)
            .map(|k| {
                let a = k as f64 / 48.0 * std::f64::consts::TAU;
                [radius * a.cos(), radius * a.sin(), z]
            })
            .collect()
    };
    let side = |sign: f64| {
        let r = camera.right;
        [sign * radius * r[0], sign * radius * r[1]]
    };
    let (l, r) = (side(-1.0), side(1.0));
    let column = vec![
        [l[0], l[1], bottom],
        [r[0], r[1], bottom],
        [r[0], r[1], top],
        [l[0], l[1], top],
    ];
    // fit everything in the picture
    let mut points: Vec<[f64; 3]> = column.clone();
    points.extend(circle(bottom));
    points.push(tcp);
    for item in &items {
        match item {
            Item::Segment { a, b, .. } => points.extend([*a, *b]),
            Item::Polygon { points: p, .. } => points.extend(p.iter().copied()),
            Item::Joint { at, .. } => points.push(*at),
        }
    }
    let (w, h) = root.dim_in_pixel();
    let (mut u0, mut u1, mut v0, mut v1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for p in &points {
        let (u, v, _) = camera.project(*p);
        u0 = u0.min(u);
        u1 = u1.max(u);
        v0 = v0.min(v);
        v1 = v1.max(v);
    }
    let margin = 40.0;
    let title_height = 30.0;
    let scale = ((w as f64 - 2.0 * margin) / (u1 - u0))
        .min((h as f64 - 2.0 * margin - title_height) / (v1 - v0));
    let cu = 0.5 * (u0 + u1);
    let cv = 0.5 * (v0 + v1);
    let px = |p: [f64; 3]| -> (i32, i32) {
        let (u, v, _) = camera.project(p);
        (
            (w as f64 / 2.0 + (u - cu) * scale).round() as i32,
            ((h as f64 + title_height) / 2.0 - (v - cv) * scale).round() as i32,
        )
    };
    // column, back to front: bottom circle, body, top circle
    let gray = RGBColor(200, 200, 205);
    root.draw(&Polygon::new(
        circle(bottom).into_iter().map(px).collect::<Vec<_>>(),
        gray.filled(),
    ))
    .map_err(plot_error)?;
    root.draw(&Polygon::new(
        column.iter().copied().map(px).collect::<Vec<_>>(),
        gray.filled(),
    ))
    .map_err(plot_error)?;
    root.draw(&Polygon::new(
        circle(top).into_iter().map(px).collect::<Vec<_>>(),
        RGBColor(225, 225, 230).filled(),
    ))
    .map_err(plot_error)?;
    for z in [bottom, top] {
        root.draw(&PathElement::new(
            circle(z).into_iter().map(px).collect::<Vec<_>>(),
            RGBColor(140, 140, 150).stroke_width(1),
        ))
        .map_err(plot_error)?;
    }
    // the rest, far to near
    let depth = |item: &Item| match item {
        Item::Segment { a, b, .. } => 0.5 * (camera.project(*a).2 + camera.project(*b).2),
        Item::Polygon { points, .. } => {
            points.iter().map(|p| camera.project(*p).2).sum::<f64>() / points.len().max(1) as f64
        }
        Item::Joint { at, .. } => camera.project(*at).2 + 1e-3,
    };
    let mut order: Vec<&Item> = items.iter().collect();
    order.sort_by(|a, b| depth(a).total_cmp(&depth(b)));
    for item in order {
        match item {
            Item::Segment { a, b, color, width } => root
                .draw(&PathElement::new(
                    vec![px(*a), px(*b)],
                    color.stroke_width(*width),
                ))
                .map_err(plot_error)?,
            Item::Polygon {
                points,
                color,
                alpha,
            } => {
                let pts: Vec<(i32, i32)> = points.iter().copied().map(px).collect();
                root.draw(&Polygon::new(pts.clone(), color.mix(*alpha).filled()))
                    .map_err(plot_error)?;
                let mut closed = pts;
                if let Some(first) = closed.first().copied() {
                    closed.push(first);
                }
                root.draw(&PathElement::new(closed, color.stroke_width(1)))
                    .map_err(plot_error)?;
            }
            Item::Joint { at, color } => root
                .draw(&Circle::new(px(*at), 4, color.filled()))
                .map_err(plot_error)?,
        }
    }
    let t = px(tcp);
    root.draw(&Cross::new(t, 6, RED.stroke_width(2)))
        .map_err(plot_error)?;
    let title = format!(
        "{}  ({})   TCP ({:.3}, {:.3}, {:.3}) m   φ = {:.2}°",
        m.name(),
        m.structure().clustering(),
        tcp[0],
        tcp[1],
        tcp[2],
        phi.to_degrees()
    );
    root.draw(&Text::new(title, (12, 10), ("sans-serif", 18).into_font()))
        .map_err(plot_error)?;
    let legend = [
        ("arm 1", ARM_COLORS[0]),
        ("arm 2", ARM_COLORS[1]),
        ("arm 3", ARM_COLORS[2]),
    ];
    for (k, (label, color)) in legend.iter().enumerate() {
        let y = h as i32 - 20 * (3 - k as i32) - 6;
        root.draw(&PathElement::new(
            vec![(12, y), (36, y)],
            color.stroke_width(5),
        ))
        .map_err(plot_error)?;
        root.draw(&Text::new(
            *label,
            (42, y - 7),
            ("sans-serif", 14).into_font(),
        ))
        .map_err(plot_error)?;
    }
    Ok(())
}

/// Runs `axisym draw`.
pub fn run(m: &Manipulator, tcp: Option<[f64; 3]>, output: &Path) -> Result<ExitCode> {
    Format::of(output)?;
    let (tcp, sol) = match tcp {
        None => {
            let h = m.home();
            (h.tcp, ik::IkSolution { q: h.q, phi: h.phi })
        }
        Some(tcp) => match ik::solve(m, tcp) {
            Ok(sol) => (tcp, sol),
            Err(e) => {
                eprintln!(
                    "error: cannot draw {} at TCP ({}, {}, {}): {} ({e})",
                    m.name(),
                    tcp[0],
                    tcp[1],
                    tcp[2],
                    e.status()
                );
                return Ok(ExitCode::from(1));
            }
        },
    };
    let view = View {
        m,
        q: sol.q,
        tcp,
        phi: sol.phi,
    };
    render(output, (900, 700), &view)?;
    Ok(ExitCode::SUCCESS)
}

/// Parses `--tcp x,y,z`.
pub fn parse_tcp(s: &str) -> Result<[f64; 3], String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    if parts.len() != 3 {
        return Err(format!("`{s}`: give the TCP as x,y,z (metres)"));
    }
    let mut out = [0.0; 3];
    for (o, p) in out.iter_mut().zip(&parts) {
        *o = p
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| format!("`{p}` is not a finite number"))?;
    }
    Ok(out)
}
