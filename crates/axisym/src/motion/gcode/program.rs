//! A program read: its moves (lines and arcs in metres, robot frame), its
//! dwells and the path-control mode of each move, and the geometry of a
//! move (length, points along it, the polyline of the whole).

use alloc::vec::Vec;
use core::f64::consts::PI;
use core::ops::Range;

#[cfg(not(feature = "std"))]
use crate::math::Float as _;

/// Points closer than this (metres) are the same point: an arc whose end is
/// its start within it is a full circle, a move shorter than it has no length.
pub(super) const SAME_POINT: f64 = 1e-9;
/// The largest angle (rad) of one chord of an arc in [`Program::polyline`].
pub(super) const MAX_CHORD_ANGLE: f64 = 5.0 * PI / 180.0;
/// The smallest chord tolerance (metres) [`Program::polyline`] works with.
const MIN_CHORD_TOLERANCE: f64 = 1e-7;

/// The kind of a move.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MoveKind {
    /// G0: a straight line at the fastest rate.
    Rapid,
    /// G1: a straight line at the programmed feed.
    Feed,
    /// G2 (clockwise) or G3 (counter-clockwise) seen from +Z: an arc in XY
    /// about `center`, with Z (and the radius, within the arc tolerance)
    /// changing linearly with the angle.
    Arc {
        /// G2: clockwise seen from +Z.
        clockwise: bool,
        /// The centre (metres, robot frame), at the start height.
        center: [f64; 3],
        /// The signed sweep angle (rad): positive counter-clockwise, so
        /// negative for G2; ±2π for a full circle, more with P turns.
        turns: f64,
    },
}

impl MoveKind {
    /// The G-code of the move: `"G0"`, `"G1"`, `"G2"` or `"G3"`.
    ///
    /// ```
    /// assert_eq!(axisym::motion::gcode::MoveKind::Rapid.code(), "G0");
    /// ```
    pub fn code(&self) -> &'static str {
        match self {
            Self::Rapid => "G0",
            Self::Feed => "G1",
            Self::Arc {
                clockwise: true, ..
            } => "G2",
            Self::Arc { .. } => "G3",
        }
    }

    /// Whether the move is an arc (G2 or G3).
    pub fn is_arc(&self) -> bool {
        matches!(self, Self::Arc { .. })
    }
}

/// The path-control mode in force for a move (G61, G61.1, G64): how its
/// end joins the next move.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PathMode {
    /// G61 or G61.1: exact stop, at rest at the end of the move.
    ExactStop,
    /// G64: blend the corner, within `tolerance` metres of it (G64 P…), or
    /// within the planner's default (`None`, G64 alone and at the start).
    Blend {
        /// The P word in metres, `None` without one.
        tolerance: Option<f64>,
    },
}

/// The modal state a move was programmed in: what the post-processor needs
/// to write it back in the program's own terms.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Modal {
    /// Metres per program unit: 1e-3 (G21) or 0.0254 (G20).
    pub unit: f64,
    /// G91: axis words are increments.
    pub incremental: bool,
    /// G90.1: arc centres I, J are absolute.
    pub absolute_centres: bool,
}

/// One move of the program, in metres and m/s, in the robot's frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Move {
    /// The source line (from 1).
    pub line: usize,
    /// Straight line or arc.
    pub kind: MoveKind,
    /// Where the move starts (metres).
    pub start: [f64; 3],
    /// Where the move ends (metres).
    pub end: [f64; 3],
    /// m/s: the programmed F for feed moves and arcs, `None` for rapids
    /// (a feed move before any F is an error, [`super::GcodeError::NoFeed`]).
    pub feed: Option<f64>,
    /// How the move's end joins the next move.
    pub mode: PathMode,
    /// The units and distance modes it was written in.
    pub modal: Modal,
    /// The byte ranges in the source text of the words that made the move:
    /// its motion code (if the block has one), X, Y, Z, I, J, R, P (arc
    /// turns) and F. What the block has besides them is the rest of it.
    pub words: Vec<Range<usize>>,
}

impl Move {
    /// The length of the move (metres): the straight distance, or along an
    /// arc the length of the helix (exact for a circle or a helix; for an
    /// arc whose end radius differs slightly from its start radius, the
    /// mean radius is used).
    pub fn length(&self) -> f64 {
        match self.kind {
            MoveKind::Rapid | MoveKind::Feed => distance(self.start, self.end),
            MoveKind::Arc { center, turns, .. } => {
                let (r0, r1) = self.radii(center);
                let dz = self.end[2] - self.start[2];
                let planar = turns.abs() * 0.5 * (r0 + r1);
                (planar * planar + dz * dz + (r1 - r0) * (r1 - r0)).sqrt()
            }
        }
    }

    /// The radius of an arc at its start (metres), `None` for a line.
    pub fn radius(&self) -> Option<f64> {
        match self.kind {
            MoveKind::Arc { center, .. } => Some(self.radii(center).0),
            _ => None,
        }
    }

    /// The point at the fraction `t` (0 to 1) of the move: along the line,
    /// or at the angle `t · turns` of the arc (radius and height linear in
    /// the angle, as the move is cut into chords).
    ///
    /// ```
    /// let p = axisym::motion::gcode::read("G1 X10 F100\n", [0.0; 3], [0.0; 3])?;
    /// assert_eq!(p.moves[0].point_at(0.5), [0.005, 0.0, 0.0]);
    /// # Ok::<(), axisym::motion::gcode::GcodeError>(())
    /// ```
    pub fn point_at(&self, t: f64) -> [f64; 3] {
        let lerp = |a: f64, b: f64| a + (b - a) * t;
        let MoveKind::Arc { center, turns, .. } = self.kind else {
            return [0, 1, 2].map(|k| lerp(self.start[k], self.end[k]));
        };
        let (r0, r1) = self.radii(center);
        let a0 = (self.start[1] - center[1]).atan2(self.start[0] - center[0]);
        let (sin, cos) = (a0 + turns * t).sin_cos();
        let radius = lerp(r0, r1);
        [
            center[0] + radius * cos,
            center[1] + radius * sin,
            lerp(self.start[2], self.end[2]),
        ]
    }

    /// The unit tangent at the fraction `t` of the move, in the direction of
    /// travel (`[0, 0, 0]` for a move of no length).
    pub fn tangent_at(&self, t: f64) -> [f64; 3] {
        let d = match self.kind {
            MoveKind::Arc { center, turns, .. } => {
                let (r0, r1) = self.radii(center);
                let a0 = (self.start[1] - center[1]).atan2(self.start[0] - center[0]);
                let (sin, cos) = (a0 + turns * t).sin_cos();
                let radius = r0 + (r1 - r0) * t;
                let dr = r1 - r0;
                [
                    dr * cos - radius * sin * turns,
                    dr * sin + radius * cos * turns,
                    self.end[2] - self.start[2],
                ]
            }
            _ => sub(self.end, self.start),
        };
        let n = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        if n > 0.0 {
            [d[0] / n, d[1] / n, d[2] / n]
        } else {
            [0.0; 3]
        }
    }

    /// The XY distances of the start and the end from `center`.
    fn radii(&self, center: [f64; 3]) -> (f64, f64) {
        let r0 = (self.start[0] - center[0]).hypot(self.start[1] - center[1]);
        let r1 = (self.end[0] - center[0]).hypot(self.end[1] - center[1]);
        (r0, r1)
    }

    /// The number of chords an arc is cut into for a sagitta of at most
    /// `tolerance` and at most 5° each; 1 for a line.
    pub fn chords(&self, tolerance: f64) -> usize {
        let MoveKind::Arc { center, turns, .. } = self.kind else {
            return 1;
        };
        let (r0, r1) = self.radii(center);
        let r = r0.max(r1);
        // A chord of angle a on radius r has sagitta r (1 - cos(a/2)).
        let by_tolerance = if tolerance >= r {
            PI
        } else {
            2.0 * (1.0 - tolerance / r).acos()
        };
        let step = by_tolerance.min(MAX_CHORD_ANGLE);
        (turns.abs() / step).ceil().max(1.0) as usize
    }

    /// Appends the points of the move after its start to `points`: the end of
    /// a line, or the chord ends of an arc ([`Move::chords`]), the last one
    /// exactly the end.
    fn push_points(&self, tolerance: f64, points: &mut Vec<[f64; 3]>) {
        let n = self.chords(tolerance);
        for k in 1..n {
            points.push(self.point_at(k as f64 / n as f64));
        }
        points.push(self.end);
    }
}

/// A dwell (G4 P…): the robot at rest for `seconds` after the first
/// `after` moves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dwell {
    /// The source line.
    pub line: usize,
    /// How many moves come before it.
    pub after: usize,
    /// How long (s).
    pub seconds: f64,
}

/// The moves of a program, in order, and its dwells.
#[derive(Debug, Clone, PartialEq)]
pub struct Program {
    /// Every move, each one starting where the previous one ends.
    pub moves: Vec<Move>,
    /// Every dwell, in order.
    pub dwells: Vec<Dwell>,
}

impl Program {
    /// The length of the whole program (metres): the sum of
    /// [`Move::length`].
    pub fn length(&self) -> f64 {
        self.moves.iter().map(Move::length).sum()
    }

    /// The program as a polyline: the points in order (the start, then each
    /// move's end; arcs subdivided into chords whose sagitta is at most
    /// `chord_tolerance` metres, and at most 5° each), with for each segment
    /// between consecutive points the index of the move it comes from.
    /// Zero-length moves are dropped, and consecutive points are at least
    /// 1 nm apart. A tolerance below 0.1 µm (or not a number) is taken as
    /// 0.1 µm.
    pub fn polyline(&self, chord_tolerance: f64) -> (Vec<[f64; 3]>, Vec<usize>) {
        self.polyline_of(0..self.moves.len(), chord_tolerance)
    }

    /// [`Program::polyline`] of the moves in `range` only (segments still
    /// name the moves by their index in the whole program).
    pub fn polyline_of(
        &self,
        range: Range<usize>,
        chord_tolerance: f64,
    ) -> (Vec<[f64; 3]>, Vec<usize>) {
        let tolerance = if chord_tolerance >= MIN_CHORD_TOLERANCE {
            chord_tolerance
        } else {
            MIN_CHORD_TOLERANCE
        };
        let mut points = Vec::new();
        let mut segments = Vec::new();
        let Some(moves) = self.moves.get(range.clone()) else {
            return (points, segments);
        };
        if let Some(first) = moves.first() {
            points.push(first.start);
        }
        let mut chords = Vec::new();
        for (index, m) in range.zip(moves) {
            if m.length() < SAME_POINT {
                continue;
            }
            chords.clear();
            m.push_points(tolerance, &mut chords);
            let before = points.len();
            for (k, &p) in chords.iter().enumerate() {
                let Some(&last) = points.last() else {
                    break;
                };
                if distance(last, p) >= SAME_POINT {
                    points.push(p);
                    segments.push(index);
                } else if k + 1 == chords.len() && points.len() > before {
                    // The end, too close to the move's last chord point: the
                    // end takes its place.
                    let n = points.len();
                    points[n - 1] = p;
                }
            }
        }
        (points, segments)
    }
}

pub(super) fn add(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

pub(super) fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

pub(super) fn distance(a: [f64; 3], b: [f64; 3]) -> f64 {
    let d = sub(b, a);
    (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt()
}
