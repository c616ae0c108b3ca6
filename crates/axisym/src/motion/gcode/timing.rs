//! A program as the path that [`crate::motion::plan()`] times: its polyline
//! (arcs as chords within a tenth of the blend), each corner blended by the
//! G64 tolerance in force there (or the default), each segment's feed its
//! line's F (rapids: the joints alone), a stop at the end of each move in
//! G61 (exact stop) and a rest of P seconds at each G4 dwell; and per line
//! the feed the joints' velocity limits allow.

use super::program::{MoveKind, PathMode, Program};
use crate::analysis::path_derivatives::path_derivatives;
use crate::analysis::Configuration;
use crate::manipulator::Manipulator;
use crate::motion::error::MotionError;
use crate::motion::path::Path;
use crate::solvers::ik::PathIk;
use alloc::vec::Vec;

#[cfg(not(feature = "std"))]
use crate::math::Float as _;

/// The corner blend of a program (m) where it gives no G64 P and the caller
/// no other: 0.5 mm.
pub const DEFAULT_BLEND: f64 = 0.5e-3;

/// How many points along a line the allowed feed is taken at.
const FEED_SAMPLES: usize = 32;

/// A program as one path, with what each segment of it comes from.
///
/// ```
/// use axisym::motion::gcode::{read, GcodePath, DEFAULT_BLEND};
/// let program = read("G1 X1400 F600\nG1 Y200\n", [1.2, 0.0, 0.0], [0.0; 3])?;
/// let path = GcodePath::new(&program, DEFAULT_BLEND)?;
/// assert_eq!(path.segments, [0, 1]);
/// assert_eq!(path.path.feed_at(0.1), Some(0.01)); // 600 mm/min
/// # Ok::<(), axisym::motion::MotionError>(())
/// ```
#[derive(Debug, Clone)]
pub struct GcodePath {
    /// The path, with each segment's feed.
    pub path: Path,
    /// For each segment between consecutive waypoints, the index of the
    /// move it comes from (in [`Program::moves`]).
    pub segments: Vec<usize>,
}

/// Per G-code line: the programmed feed and the largest TCP speed the
/// joints' velocity limits allow all along it, and whether the robot stops
/// at its end (a dwell after it, exact stop).
#[derive(Debug, Clone, PartialEq)]
pub struct LineFeed {
    /// The source line.
    pub line: usize,
    /// `G0`, `G1`, `G2` or `G3`.
    pub code: &'static str,
    /// The programmed feed (m/s), `None` for a rapid.
    pub programmed: Option<f64>,
    /// The smallest, over the line, of the TCP speed at which the first arm
    /// reaches its velocity limit (m/s); `None` without velocity limits.
    pub allowed: Option<f64>,
    /// The arm (from 1) that sets `allowed`.
    pub limiting_arm: Option<usize>,
    /// Where the line starts and ends on the path (m of `s`).
    pub from: f64,
    /// Where the line ends on the path.
    pub to: f64,
    /// The dwell (G4 P…, s) right after the line, the robot at rest at its
    /// end; `None` for none (two dwells in a row add up).
    pub dwell: Option<f64>,
    /// Whether the line was programmed in exact stop (G61/G61.1): the
    /// robot at rest at its end.
    pub exact_stop: bool,
}

impl GcodePath {
    /// The path of `program`, each corner blended within `blend` metres, or
    /// within the G64 P tolerance in force at it; the corner at the end of
    /// a move programmed in G61/G61.1 sharp, the robot at rest there (the
    /// chord corners within an arc keep their blend); the robot at rest for
    /// P seconds at each G4 dwell ([`Path::dwells`]), the corner there
    /// sharp too (a dwell before the first move or after the last is a rest
    /// at the start or the end).
    ///
    /// ```
    /// use axisym::motion::gcode::{read, GcodePath, DEFAULT_BLEND};
    /// let text = "G1 X1300 F600\nG4 P0.5\nG61 G1 Y100\nG64 G1 X1200\nG1 Y0\n";
    /// let program = read(text, [1.2, 0.0, 0.0], [0.0; 3])?;
    /// let path = GcodePath::new(&program, DEFAULT_BLEND)?;
    /// let s = path.path.waypoint_s();
    /// assert_eq!(path.path.dwells(), [(s[1], 0.5), (s[2], 0.0)]);
    /// assert_eq!(path.path.stops(), [s[1], s[2]]); // the corner after G64 is blended
    /// # Ok::<(), axisym::motion::MotionError>(())
    /// ```
    ///
    /// # Errors
    ///
    /// As [`Path::blended_each`] and [`Path::with_dwells`].
    pub fn new(program: &Program, blend: f64) -> Result<GcodePath, MotionError> {
        let tolerance_of = |index: usize| match program.moves.get(index).map(|m| m.mode) {
            Some(PathMode::Blend { tolerance: Some(p) }) if p > 0.0 => p,
            _ => blend,
        };
        let chord = (0.1 * blend).max(1e-6);
        let (points, segments) = program.polyline(chord);
        // corner i joins segment i - 1 and segment i: the tolerance of the
        // move that ends there (within an arc, the arc's own)
        let mut tolerances: Vec<f64> = (0..points.len())
            .map(|i| match i.checked_sub(1).and_then(|k| segments.get(k)) {
                Some(&index) => tolerance_of(index),
                None => blend,
            })
            .collect();
        // the waypoint where the first `moves` moves end (zero-length
        // moves have no segment)
        let after = |moves: usize| segments.partition_point(|&i| i < moves);
        let mut dwells: Vec<(usize, f64)> = program
            .dwells
            .iter()
            .map(|d| (after(d.after), d.seconds))
            .collect();
        for (index, mv) in program.moves.iter().enumerate() {
            if mv.mode == PathMode::ExactStop {
                dwells.push((after(index + 1), 0.0));
            }
        }
        for &(i, _) in &dwells {
            if let Some(t) = tolerances.get_mut(i) {
                *t = 0.0;
            }
        }
        let feeds = segments
            .iter()
            .map(|&i| program.moves[i].feed.unwrap_or(f64::INFINITY))
            .collect();
        let path = Path::blended_each(&points, &tolerances)?
            .with_feeds(feeds)?
            .with_dwells(&dwells)?;
        Ok(GcodePath { path, segments })
    }

    /// Where move `index` starts and ends on the path (m of `s`), `None`
    /// for a move of no length.
    pub fn span_of(&self, index: usize) -> Option<(f64, f64)> {
        let first = self.segments.iter().position(|&i| i == index)?;
        let last = self.segments.iter().rposition(|&i| i == index)?;
        let s = self.path.waypoint_s();
        Some((s[first], s[last + 1]))
    }

    /// Per line of `program` (this path's), the feed the joints' velocity
    /// limits allow all along it ([`LineFeed`]): the smallest over 33 points
    /// of the line of `velocity[k] / |q_k'(s)|`, the TCP speed at which arm
    /// `k` reaches its limit there.
    pub fn line_feeds(
        &self,
        m: &Manipulator,
        program: &Program,
        velocity: Option<[f64; 3]>,
    ) -> Vec<LineFeed> {
        let mut out = Vec::new();
        let mut ik = PathIk::new(m);
        for (index, mv) in program.moves.iter().enumerate() {
            let Some((from, to)) = self.span_of(index) else {
                continue;
            };
            let mut allowed = f64::INFINITY;
            let mut arm = None;
            if let Some(v) = velocity {
                for j in 0..=FEED_SAMPLES {
                    let s = from + (to - from) * j as f64 / FEED_SAMPLES as f64;
                    let p = self.path.at(s);
                    let Ok(sol) = ik.solve(p.p) else { continue };
                    let c = Configuration::new(p.p, sol);
                    let Ok(d) = path_derivatives(m, &c, p.dp, p.ddp) else {
                        continue;
                    };
                    let speed = (p.dp[0] * p.dp[0] + p.dp[1] * p.dp[1] + p.dp[2] * p.dp[2]).sqrt();
                    for (k, (limit, dq)) in v.iter().zip(d.dq).enumerate() {
                        let bound = limit / dq.abs() * speed;
                        if bound < allowed {
                            allowed = bound;
                            arm = Some(k + 1);
                        }
                    }
                }
            }
            out.push(LineFeed {
                line: mv.line,
                code: mv.kind.code(),
                programmed: mv.feed.filter(|_| !matches!(mv.kind, MoveKind::Rapid)),
                allowed: allowed.is_finite().then_some(allowed),
                limiting_arm: arm,
                from,
                to,
                dwell: program
                    .dwells
                    .iter()
                    .filter(|d| d.after == index + 1)
                    .map(|d| d.seconds)
                    .reduce(|a, b| a + b),
                exact_stop: mv.mode == PathMode::ExactStop,
            });
        }
        out
    }
}
