//! The modal state of LinuxCNC's interpreter, block by block: units,
//! distance modes, the motion mode, the feed, the path-control mode, and the
//! moves and dwells the blocks make.

use super::error::GcodeError;
use super::program::{add, Dwell, Modal, Move, MoveKind, PathMode, SAME_POINT};
use super::words::{g_name, Words};
use alloc::format;
use alloc::string::String;
use alloc::vec::Vec;
use core::f64::consts::{SQRT_2, TAU};
use core::ops::Range;

#[cfg(not(feature = "std"))]
use crate::math::Float as _;

/// The most turns (P) of one arc.
const MAX_TURNS: f64 = 100.0;
/// The longest dwell (s) taken: an hour.
const MAX_DWELL: f64 = 3600.0;

/// LinuxCNC's radius tolerance (metres, 0.00005 inch): the smallest arc
/// radius, and how much an R arc may fall short of reaching its end.
const RADIUS_TOLERANCE: f64 = 0.00005 * 0.0254;

/// What one block adds to the program.
#[derive(Default)]
pub(super) struct Output {
    pub(super) moves: Vec<Move>,
    pub(super) dwells: Vec<Dwell>,
}

/// The modal state of the interpreter.
pub(super) struct State {
    /// Units and distance modes.
    modal: Modal,
    /// The motion mode: 0, 1, 2 or 3 (None after G80 and at the start).
    motion: Option<u32>,
    /// The last F word, in program units per minute.
    feed: Option<f64>,
    /// G61/G64 in force.
    mode: PathMode,
    /// The current point, program coordinates, metres.
    position: [f64; 3],
}

/// The modal group of the supported G-codes (LinuxCNC numbering), for the
/// "two codes of one group in a block" check.
fn modal_group(code: (u32, u32)) -> Option<u32> {
    match code {
        (0 | 1 | 2 | 3 | 80, 0) => Some(1),
        (17, 0) => Some(2),
        (90 | 91, 0) => Some(3),
        (90 | 91, 1) => Some(4),
        (93..=95, 0) => Some(5),
        (20 | 21, 0) => Some(6),
        (61, 0 | 1) | (64, 0) => Some(13),
        _ => None,
    }
}

/// Why a G-code is not supported, `None` for the supported ones.
fn unsupported(code: (u32, u32)) -> Option<&'static str> {
    let reason = match code {
        (0..=4 | 17 | 20 | 21 | 40 | 49 | 54 | 80 | 90 | 91 | 94, 0)
        | (61, 0 | 1)
        | (64, 0)
        | (90 | 91, 1)
        | (92, 1 | 2) => return None,
        (18, 0) => "(plane XZ) is not supported: arcs in G17 only",
        (19, 0) => "(plane YZ) is not supported: arcs in G17 only",
        (17..=19, _) => "(a UVW plane) is not supported: arcs in G17 only",
        (5, _) => "(spline) is not supported",
        (7 | 8, 0) => "(lathe diameter/radius mode) is not supported",
        (10, _) => "(set offsets and tables) is not supported",
        (15 | 16, 0) => "(polar coordinates) is not supported",
        (28 | 30, _) => "(go to a predefined position) is not supported",
        (33, _) => "(spindle-synchronised motion) is not supported",
        (38, _) => "(probing) is not supported",
        (41 | 42, _) => "(cutter radius compensation) is not supported",
        (43, _) => "(tool length offset) is not supported",
        (52, 0) => "(local offset) is not supported",
        (53, 0) => "(move in machine coordinates) is not supported",
        (54, _) | (55..=59, _) => {
            "(work coordinate system) is not supported: the program runs in G54 without offsets; place it with the origin"
        }
        (73 | 76 | 81..=89, 0) => "(canned cycle) is not supported",
        (92, _) => "(coordinate system offset) is not supported: place the program with the origin",
        (93, 0) => "(inverse-time feed) is not supported: feeds in units per minute (G94)",
        (95, 0) => "(feed per revolution) is not supported: feeds in units per minute (G94)",
        (96 | 97, 0) => return None,
        _ => "is not supported",
    };
    Some(reason)
}

/// A block's error: the message with the line.
fn refused(line: usize, message: impl Into<String>) -> GcodeError {
    GcodeError::Block {
        line,
        message: message.into(),
    }
}

impl State {
    /// The state at the start of a program at `position` (program
    /// coordinates, metres): G21, G90, G91.1, G64, no motion mode, no feed.
    pub(super) fn new(position: [f64; 3]) -> Self {
        Self {
            modal: Modal {
                unit: 1e-3,
                incremental: false,
                absolute_centres: false,
            },
            motion: None,
            feed: None,
            mode: PathMode::Blend { tolerance: None },
            position,
        }
    }

    /// Runs one block (LinuxCNC's order of execution); `Ok(true)` when it
    /// ends the program (M2, M30).
    pub(super) fn run(
        &mut self,
        words: &Words,
        line: usize,
        origin: [f64; 3],
        out: &mut Output,
    ) -> Result<bool, GcodeError> {
        let mut groups = Vec::new();
        for code in words.codes() {
            if let Some(reason) = unsupported(code) {
                return Err(GcodeError::Unsupported {
                    line,
                    code: g_name(code),
                    reason,
                });
            }
            if let Some(group) = modal_group(code) {
                if let Some((_, other)) = groups.iter().find(|(g, _)| *g == group) {
                    return Err(refused(
                        line,
                        format!(
                            "{} and {} are in the same modal group",
                            g_name(*other),
                            g_name(code)
                        ),
                    ));
                }
                groups.push((group, code));
            }
        }
        if let Some(f) = words.get('F') {
            if f < 0.0 {
                return Err(refused(line, format!("F {f} is negative")));
            }
            self.feed = Some(f);
        }
        for code in words.codes() {
            match code {
                (20, 0) => self.modal.unit = 0.0254,
                (21, 0) => self.modal.unit = 1e-3,
                (90, 0) => self.modal.incremental = false,
                (91, 0) => self.modal.incremental = true,
                (90, 1) => self.modal.absolute_centres = true,
                (91, 1) => self.modal.absolute_centres = false,
                (0, 0) => self.motion = Some(0),
                (1, 0) => self.motion = Some(1),
                (2, 0) => self.motion = Some(2),
                (3, 0) => self.motion = Some(3),
                (80, 0) => self.motion = None,
                (61, 0 | 1) => self.mode = PathMode::ExactStop,
                (64, 0) => self.mode = self.blend_mode(words, line)?,
                _ => {}
            }
        }
        let dwell = words.has_g(4, 0);
        for &(letter, _, _) in &words.values {
            let allowed = match letter {
                'X' | 'Y' | 'Z' | 'I' | 'J' | 'R' | 'F' | 'S' => true,
                'P' => matches!(self.motion, Some(2 | 3)) || dwell || words.has_g(64, 0),
                'Q' => words.has_g(64, 0),
                'K' => {
                    return Err(refused(
                        line,
                        "K (arc centre in Z) is not used in the XY plane (G17)",
                    ))
                }
                'A' | 'B' | 'C' | 'U' | 'V' | 'W' => {
                    return Err(refused(
                        line,
                        format!("{letter}: only the X, Y and Z axes are supported"),
                    ))
                }
                _ => false,
            };
            if !allowed {
                return Err(refused(
                    line,
                    format!("the {letter} word is not supported here"),
                ));
            }
        }
        let axes = ['X', 'Y', 'Z'].map(|a| words.get(a));
        let arc_words = ['I', 'J', 'R'].map(|a| words.get(a));
        let has_axes = axes.iter().any(Option::is_some);
        let has_arc_words = arc_words.iter().any(Option::is_some);
        if dwell {
            if has_axes {
                return Err(refused(line, "G4 (dwell) with an axis word"));
            }
            let seconds = words.get('P').unwrap_or(0.0);
            if !(0.0..=MAX_DWELL).contains(&seconds) {
                return Err(refused(
                    line,
                    format!("G4 P{seconds}: a dwell of 0 to {MAX_DWELL} s"),
                ));
            }
            out.dwells.push(Dwell {
                line,
                after: 0,
                seconds,
            });
        }
        match self.motion {
            Some(arc @ (2 | 3)) => {
                if has_axes {
                    self.arc(words, line, origin, out)?;
                } else if has_arc_words || words.has_g(arc, 0) {
                    // As LinuxCNC: even a full circle names its end.
                    return Err(refused(line, format!("G{arc} without an axis word (a full circle names its end, the start, with X, Y)")));
                }
            }
            Some(kind @ (0 | 1)) => {
                if has_arc_words {
                    return Err(refused(line, "I, J or R without G2 or G3"));
                }
                if has_axes {
                    let end = self.target(axes);
                    let feed = if kind == 1 {
                        Some(self.feed_rate(1, line)?)
                    } else {
                        None
                    };
                    out.moves.push(Move {
                        line,
                        kind: if kind == 0 {
                            MoveKind::Rapid
                        } else {
                            MoveKind::Feed
                        },
                        start: add(self.position, origin),
                        end: add(end, origin),
                        feed,
                        mode: self.mode,
                        modal: self.modal,
                        words: Self::motion_words(words, "XYZF"),
                    });
                    self.position = end;
                }
            }
            _ => {
                if has_axes || has_arc_words {
                    return Err(refused(
                        line,
                        "axis or arc words without a motion mode (G0, G1, G2 or G3)",
                    ));
                }
            }
        }
        Ok(words.m.iter().any(|&m| m == 2 || m == 30))
    }

    /// G64's tolerance: P in program units (Q, the naive-CAM tolerance, is
    /// taken and has no effect on the path).
    fn blend_mode(&self, words: &Words, line: usize) -> Result<PathMode, GcodeError> {
        match words.get('P') {
            None => Ok(PathMode::Blend { tolerance: None }),
            Some(p) if p >= 0.0 => Ok(PathMode::Blend {
                tolerance: Some(p * self.modal.unit),
            }),
            Some(p) => Err(refused(
                line,
                format!("G64 P{p}: the path tolerance cannot be negative"),
            )),
        }
    }

    /// The byte ranges of the block's motion code and of its `letters`.
    fn motion_words(words: &Words, letters: &str) -> Vec<Range<usize>> {
        let code = words
            .g
            .iter()
            .filter(|(c, _)| matches!(c, (0..=3, 0)))
            .map(|(_, r)| r.clone());
        let values = letters.chars().filter_map(|l| words.span(l));
        code.chain(values).collect()
    }

    /// The end point of a move: the axis words in program units, absolute or
    /// incremental, a missing axis keeping its value.
    fn target(&self, axes: [Option<f64>; 3]) -> [f64; 3] {
        let mut end = self.position;
        for (k, value) in axes.iter().enumerate() {
            if let Some(v) = value {
                end[k] = if self.modal.incremental {
                    self.position[k] + v * self.modal.unit
                } else {
                    v * self.modal.unit
                };
            }
        }
        end
    }

    /// The feed (m/s) for a G`code` move: an error before any F, and for F0.
    fn feed_rate(&self, code: u32, line: usize) -> Result<f64, GcodeError> {
        match self.feed {
            Some(f) if f > 0.0 => Ok(f * self.modal.unit / 60.0),
            Some(_) => Err(refused(line, format!("G{code} with a zero feed rate (F0)"))),
            None => Err(GcodeError::NoFeed { line, code }),
        }
    }

    /// A G2/G3 arc in XY with optional helix: centre by I,J or R.
    fn arc(
        &mut self,
        words: &Words,
        line: usize,
        origin: [f64; 3],
        out: &mut Output,
    ) -> Result<(), GcodeError> {
        let clockwise = self.motion == Some(2);
        let code = if clockwise { 2 } else { 3 };
        let unit = self.modal.unit;
        let start = self.position;
        let end = self.target(['X', 'Y', 'Z'].map(|a| words.get(a)));
        let chord = (end[0] - start[0]).hypot(end[1] - start[1]);
        let (i, j, r) = (words.get('I'), words.get('J'), words.get('R'));
        let center = if let Some(r) = r {
            if i.is_some() || j.is_some() {
                return Err(refused(line, format!("G{code} with both R and I/J")));
            }
            if chord < SAME_POINT {
                return Err(refused(
                    line,
                    format!("G{code} with R cannot make a full circle: give the centre with I, J"),
                ));
            }
            let radius = r.abs() * unit;
            let half = 0.5 * chord;
            let h2 = radius * radius - half * half;
            let h = if h2 >= 0.0 {
                h2.sqrt()
            } else if half - radius <= RADIUS_TOLERANCE {
                0.0
            } else {
                return Err(refused(
                    line,
                    format!(
                        "G{code} radius R{} is smaller than half the distance to the end ({} mm)",
                        r.abs(),
                        half * 1e3
                    ),
                ));
            };
            // Left normal of the chord; a short counter-clockwise arc has its
            // centre on the left, a short clockwise arc on the right, and a
            // negative R (the long arc) swaps the sides.
            let (ux, uy) = ((end[0] - start[0]) / chord, (end[1] - start[1]) / chord);
            let side = if clockwise { -1.0 } else { 1.0 } * if r < 0.0 { -1.0 } else { 1.0 };
            [
                0.5 * (start[0] + end[0]) - uy * h * side,
                0.5 * (start[1] + end[1]) + ux * h * side,
            ]
        } else {
            if i.is_none() && j.is_none() {
                return Err(refused(line, format!("G{code} without I, J or R")));
            }
            let offset = |v: Option<f64>, k: usize| match (v, self.modal.absolute_centres) {
                (Some(v), true) => v * unit,
                (Some(v), false) => start[k] + v * unit,
                (None, true) => 0.0,
                (None, false) => start[k],
            };
            [offset(i, 0), offset(j, 1)]
        };
        let r0 = (start[0] - center[0]).hypot(start[1] - center[1]);
        let r1 = (end[0] - center[0]).hypot(end[1] - center[1]);
        if r0 < RADIUS_TOLERANCE || r1 < RADIUS_TOLERANCE {
            return Err(refused(
                line,
                format!("G{code} with a zero radius (the centre is the start or the end point)"),
            ));
        }
        if !radii_agree(r0, r1, unit > 1e-3) {
            return Err(refused(
                line,
                format!(
                    "G{code} radius to the end ({} mm) differs from the radius to the start ({} mm)",
                    r1 * 1e3,
                    r0 * 1e3
                ),
            ));
        }
        let a0 = (start[1] - center[1]).atan2(start[0] - center[0]);
        let a1 = (end[1] - center[1]).atan2(end[0] - center[0]);
        let mut sweep = if chord < SAME_POINT {
            TAU
        } else {
            // (a1 - a0).rem_euclid(TAU), which `core` lacks
            let ccw = match (a1 - a0) % TAU {
                r if r < 0.0 => r + TAU,
                r => r,
            };
            if clockwise {
                TAU - ccw
            } else {
                ccw
            }
        };
        if let Some(p) = words.get('P') {
            #[allow(clippy::float_cmp)] // a whole number of turns, exactly
            let whole = p == p.floor();
            if !(p >= 1.0 && whole && p <= MAX_TURNS) {
                return Err(refused(
                    line,
                    format!(
                        "G{code} P{p}: the number of turns must be an integer from 1 to {MAX_TURNS}"
                    ),
                ));
            }
            sweep += TAU * (p - 1.0);
        }
        let turns = if clockwise { -sweep } else { sweep };
        let feed = self.feed_rate(code, line)?;
        let start_robot = add(start, origin);
        out.moves.push(Move {
            line,
            kind: MoveKind::Arc {
                clockwise,
                center: [center[0] + origin[0], center[1] + origin[1], start_robot[2]],
                turns,
            },
            start: start_robot,
            end: add(end, origin),
            feed: Some(feed),
            mode: self.mode,
            modal: self.modal,
            words: Self::motion_words(words, "XYZIJRPF"),
        });
        self.position = end;
        Ok(())
    }
}

/// Whether the end radius `r1` of an I,J arc is close enough to its start
/// radius `r0`, by LinuxCNC's rule (`arc_data_ijk`): a mismatch up to `T`, or
/// up to 0.1 % of the radius while at most `100 T`, with `T` its default
/// `CENTER_ARC_RADIUS_TOLERANCE` (2·√2·0.01 mm, or 2·√2·0.001 inch in G20).
fn radii_agree(r0: f64, r1: f64, inch: bool) -> bool {
    let t = if inch {
        2.0 * SQRT_2 * 0.001 * 0.0254
    } else {
        2.0 * SQRT_2 * 0.01 * 1e-3
    };
    let mismatch = (r1 - r0).abs();
    mismatch <= t || (mismatch <= 100.0 * t && mismatch <= 1e-3 * r0.max(r1))
}
