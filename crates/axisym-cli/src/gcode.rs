//! The G-code reader of `axisym trajectory --gcode prog.ngc`: the moves of a
//! LinuxCNC-style program (RS-274/NGC), in metres and m/s, in the robot's
//! frame.
//!
//! The text is tokenised by the [`gcode`] crate; this module interprets the
//! words with the modal state of LinuxCNC: G0 rapids, G1 feeds, G2/G3 arcs in
//! the XY plane (centre by I,J or by R, optional helix in Z, P turns), F feed
//! (units per minute), G20/G21 units, G90/G91 and G90.1/G91.1 distance modes.
//! Codes that would change the geometry and that it does not model (other
//! planes, cutter and tool-length compensation, work offsets, G92, canned
//! cycles, splines, ...) are errors naming the line, never silently ignored.
//! M-codes, S and T words, dwells (G4) and path-control modes are ignored;
//! M2 and M30 end the program.
//!
//! F is kept as written and read in the units in force at each move (so
//! `F100` means 100 inch/min after a G20); a G1/G2/G3 before any F has no
//! feed (`None`), one after F0 is an error. A `/` at the start of a line
//! (block delete) is off: the line runs. Parameters (`#1`), O-word
//! subroutines and extra axes (A, B, C, U, V, W) are errors.
//!
//! Positions: the program runs in its own coordinates, placed in the robot's
//! frame by `origin` (metres): a robot point `p` is the program point
//! `p - origin`. The first move starts from `start` (robot frame, metres), so
//! an axis that the first move does not name keeps its start value.

use anyhow::{anyhow, bail, Result};
use std::f64::consts::{PI, SQRT_2, TAU};

/// Points closer than this (metres) are the same point: an arc whose end is
/// its start within it is a full circle, a move shorter than it has no length.
const SAME_POINT: f64 = 1e-9;
/// The largest angle (rad) of one chord of an arc in [`Program::polyline`].
const MAX_CHORD_ANGLE: f64 = 5.0 * PI / 180.0;
/// The smallest chord tolerance (metres) [`Program::polyline`] works with.
const MIN_CHORD_TOLERANCE: f64 = 1e-7;
/// The largest size of a word's value (program units): 1 km in mm.
const MAX_VALUE: f64 = 1e6;
/// The most turns (P) of one arc.
const MAX_TURNS: f64 = 100.0;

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
    #[cfg(test)]
    pub fn is_arc(&self) -> bool {
        matches!(self, Self::Arc { .. })
    }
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
    /// m/s: the programmed F for feed moves and arcs (`None` for rapids, and
    /// before any F).
    pub feed: Option<f64>,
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
    #[cfg(test)]
    pub fn radius(&self) -> Option<f64> {
        match self.kind {
            MoveKind::Arc { center, .. } => Some(self.radii(center).0),
            _ => None,
        }
    }

    /// The XY distances of the start and the end from `center`.
    fn radii(&self, center: [f64; 3]) -> (f64, f64) {
        let r0 = (self.start[0] - center[0]).hypot(self.start[1] - center[1]);
        let r1 = (self.end[0] - center[0]).hypot(self.end[1] - center[1]);
        (r0, r1)
    }

    /// Appends the points of the move after its start to `points`: the end of
    /// a line, or the chord ends of an arc (sagitta at most `tolerance`, at
    /// most [`MAX_CHORD_ANGLE`] each), the last one exactly the end.
    fn push_points(&self, tolerance: f64, points: &mut Vec<[f64; 3]>) {
        let MoveKind::Arc { center, turns, .. } = self.kind else {
            points.push(self.end);
            return;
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
        let n = (turns.abs() / step).ceil().max(1.0) as usize;
        let a0 = (self.start[1] - center[1]).atan2(self.start[0] - center[0]);
        for k in 1..n {
            let t = k as f64 / n as f64;
            let a = a0 + turns * t;
            let radius = r0 + (r1 - r0) * t;
            points.push([
                center[0] + radius * a.cos(),
                center[1] + radius * a.sin(),
                self.start[2] + (self.end[2] - self.start[2]) * t,
            ]);
        }
        points.push(self.end);
    }
}

/// The moves of a program, in order.
#[derive(Debug, Clone, PartialEq)]
pub struct Program {
    /// Every move, each one starting where the previous one ends.
    pub moves: Vec<Move>,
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
        let tolerance = if chord_tolerance >= MIN_CHORD_TOLERANCE {
            chord_tolerance
        } else {
            MIN_CHORD_TOLERANCE
        };
        let mut points = Vec::new();
        let mut segments = Vec::new();
        if let Some(first) = self.moves.first() {
            points.push(first.start);
        }
        let mut chords = Vec::new();
        for (index, m) in self.moves.iter().enumerate() {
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

/// Reads a program: `start` is where the robot is when it begins (metres,
/// robot frame), `origin` where the program's zero is in the robot frame
/// (metres). Errors name the source line, e.g. `line 12: G18 (plane XZ) is
/// not supported: arcs in G17 only`; a program without moves is an error.
pub fn read(text: &str, start: [f64; 3], origin: [f64; 3]) -> Result<Program> {
    // Block delete (`/` at the start of a line) is off, as in LinuxCNC by
    // default: the line runs. The parser does not take the `/`, so it becomes
    // a space (the byte offsets stay those of the source).
    let text = &block_delete_off(text);
    let parsed = ::gcode::parse(text).map_err(|diagnostics| match diagnostics.iter().next() {
        Some(d) => anyhow!(
            "line {}: cannot parse the G-code: {}",
            d.span.line + 1,
            d.kind
        ),
        None => anyhow!("cannot parse the G-code"),
    })?;
    // (beyond 1 km, a program's millimetres vanish in the rounding of the
    // robot frame's metres, and its arcs would be refused for a later cause)
    let far = MAX_VALUE * 1e-3;
    for (what, point) in [("start", start), ("origin", origin)] {
        if !point.iter().all(|v| v.is_finite() && v.abs() <= far) {
            bail!("the {what} {point:?} is out of range: each coordinate a finite number of at most {far} m in size");
        }
    }
    let mut state = State::new(sub(start, origin));
    let mut moves = Vec::new();
    for block in &parsed.blocks {
        let line = block.span.line + 1;
        let words = Words::of(text, block, line)?;
        let end = state
            .run(&words, line, origin, &mut moves)
            .map_err(|e| anyhow!("line {line}: {e}"))?;
        if end {
            break;
        }
    }
    if moves.is_empty() {
        bail!("the program has no moves (G0, G1, G2 or G3 with an axis word)");
    }
    for m in &moves {
        let numbers = m.start.iter().chain(&m.end).chain(&m.feed);
        let arc = match &m.kind {
            MoveKind::Arc { center, turns, .. } => {
                center.iter().chain([turns]).all(|v| v.is_finite())
            }
            _ => true,
        };
        if !(arc && numbers.into_iter().all(|v| v.is_finite())) {
            bail!("line {}: the move is out of range", m.line);
        }
    }
    Ok(Program { moves })
}

/// `text` with a `/` at the start of a line (after blanks) made a space.
fn block_delete_off(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for line in text.split_inclusive('\n') {
        let blanks = line.len() - line.trim_start_matches([' ', '\t']).len();
        match line[blanks..].strip_prefix('/') {
            Some(rest) => {
                out.push_str(&line[..blanks]);
                out.push(' ');
                out.push_str(rest);
            }
            None => out.push_str(line),
        }
    }
    out
}

/// The modal state of the interpreter.
struct State {
    /// Metres per program unit: 1e-3 (G21) or 0.0254 (G20).
    unit: f64,
    /// G91: axis words are increments.
    incremental: bool,
    /// G90.1: arc centres I,J are absolute (default G91.1, incremental).
    absolute_centres: bool,
    /// The motion mode: 0, 1, 2 or 3 (None after G80 and at the start).
    motion: Option<u32>,
    /// The last F word, in program units per minute.
    feed: Option<f64>,
    /// The current point, program coordinates, metres.
    position: [f64; 3],
}

/// The words of one block: G and M codes, and letters with values.
struct Words {
    g: Vec<(u32, u32)>,
    m: Vec<u32>,
    values: Vec<(char, f64)>,
}

impl Words {
    /// Collects the words of a block. The parser hangs letters on the code
    /// before them; the axis and arc letters count for the whole block
    /// wherever they are (so `M3 S1000 X10` still moves X), the other
    /// letters after an M or T code belong to it and are ignored.
    fn of(text: &str, block: &::gcode::Block, line: usize) -> Result<Self> {
        let mut words = Words {
            g: Vec::new(),
            m: Vec::new(),
            values: Vec::new(),
        };
        let mut push = |letter: char,
                        value: &::gcode::Value,
                        span: ::gcode::core::Span,
                        own: bool|
         -> Result<()> {
            let letter = letter.to_ascii_uppercase();
            if !own && !"XYZIJKRFABCUVW".contains(letter) {
                return Ok(());
            }
            let value =
                number(text, value, span).map_err(|e| anyhow!("line {line}: {letter} {e}"))?;
            if words.values.iter().any(|(l, _)| *l == letter) {
                bail!("line {line}: {letter} appears twice");
            }
            words.values.push((letter, value));
            Ok(())
        };
        for w in &block.word_addresses {
            push(w.letter, &w.value, w.span, true)?;
        }
        for code in &block.codes {
            match code {
                ::gcode::Code::General(g) => {
                    for a in &g.args {
                        push(a.letter, &a.value, a.span, true)?;
                    }
                }
                ::gcode::Code::Miscellaneous(m) => {
                    for a in &m.args {
                        push(a.letter, &a.value, a.span, false)?;
                    }
                }
                ::gcode::Code::ToolChange(t) => {
                    for a in &t.args {
                        push(a.letter, &a.value, a.span, false)?;
                    }
                }
                _ => bail!("line {line}: a code this reader does not know"),
            }
        }
        for code in &block.codes {
            match code {
                ::gcode::Code::General(g) => {
                    words
                        .g
                        .push((g.number.major(), g.number.minor().map_or(0, |n| n.get())));
                }
                ::gcode::Code::Miscellaneous(m) if m.number.minor().is_none() => {
                    words.m.push(m.number.major());
                }
                _ => {}
            }
        }
        Ok(words)
    }

    fn get(&self, letter: char) -> Option<f64> {
        self.values
            .iter()
            .find(|(l, _)| *l == letter)
            .map(|(_, v)| *v)
    }

    fn has_g(&self, major: u32, minor: u32) -> bool {
        self.g.contains(&(major, minor))
    }
}

/// The value of a word at full precision: the source text read as `f64`
/// (the parser's literal is an `f32`), which must be finite.
fn number(text: &str, value: &::gcode::Value, span: ::gcode::core::Span) -> Result<f64> {
    match value {
        ::gcode::Value::Literal(v) => {
            let source = text
                .get(span.start..span.end())
                .and_then(|s| s.get(1..))
                .and_then(|s| s.trim().parse::<f64>().ok());
            let v = source.unwrap_or(f64::from(*v));
            if v.abs() <= MAX_VALUE {
                Ok(v)
            } else {
                bail!("{v} is out of range: at most {MAX_VALUE:e} in size")
            }
        }
        ::gcode::Value::Variable(_) => bail!("is a parameter (#): parameters are not supported"),
        _ => bail!("has a value this reader does not know"),
    }
}

/// The name of a G-code: `G2`, `G91.1`.
fn g_name((major, minor): (u32, u32)) -> String {
    if minor == 0 {
        format!("G{major}")
    } else {
        format!("G{major}.{minor}")
    }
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

impl State {
    fn new(position: [f64; 3]) -> Self {
        Self {
            unit: 1e-3,
            incremental: false,
            absolute_centres: false,
            motion: None,
            feed: None,
            position,
        }
    }

    /// Runs one block (LinuxCNC's order of execution); `Ok(true)` when it
    /// ends the program (M2, M30).
    fn run(
        &mut self,
        words: &Words,
        line: usize,
        origin: [f64; 3],
        moves: &mut Vec<Move>,
    ) -> Result<bool> {
        let mut groups = Vec::new();
        for &code in &words.g {
            if let Some(reason) = unsupported(code) {
                bail!("{} {reason}", g_name(code));
            }
            if let Some(group) = modal_group(code) {
                if let Some((_, other)) = groups.iter().find(|(g, _)| *g == group) {
                    bail!(
                        "{} and {} are in the same modal group",
                        g_name(*other),
                        g_name(code)
                    );
                }
                groups.push((group, code));
            }
        }
        if let Some(f) = words.get('F') {
            if f < 0.0 {
                bail!("F {f} is negative");
            }
            self.feed = Some(f);
        }
        for &code in &words.g {
            match code {
                (20, 0) => self.unit = 0.0254,
                (21, 0) => self.unit = 1e-3,
                (90, 0) => self.incremental = false,
                (91, 0) => self.incremental = true,
                (90, 1) => self.absolute_centres = true,
                (91, 1) => self.absolute_centres = false,
                (0, 0) => self.motion = Some(0),
                (1, 0) => self.motion = Some(1),
                (2, 0) => self.motion = Some(2),
                (3, 0) => self.motion = Some(3),
                (80, 0) => self.motion = None,
                _ => {}
            }
        }
        for &(letter, _) in &words.values {
            let allowed = match letter {
                'X' | 'Y' | 'Z' | 'I' | 'J' | 'R' | 'F' | 'S' => true,
                'P' => {
                    matches!(self.motion, Some(2 | 3)) || words.has_g(4, 0) || words.has_g(64, 0)
                }
                'Q' => words.has_g(64, 0),
                'K' => bail!("K (arc centre in Z) is not used in the XY plane (G17)"),
                'A' | 'B' | 'C' | 'U' | 'V' | 'W' => {
                    bail!("{letter}: only the X, Y and Z axes are supported")
                }
                _ => false,
            };
            if !allowed {
                bail!("the {letter} word is not supported here");
            }
        }
        let axes = ['X', 'Y', 'Z'].map(|a| words.get(a));
        let arc_words = ['I', 'J', 'R'].map(|a| words.get(a));
        let has_axes = axes.iter().any(Option::is_some);
        let has_arc_words = arc_words.iter().any(Option::is_some);
        let dwell = words.has_g(4, 0);
        match self.motion {
            _ if dwell && has_axes => bail!("G4 (dwell) with an axis word"),
            Some(arc @ (2 | 3)) => {
                if has_axes {
                    self.arc(words, line, origin, moves)?;
                } else if has_arc_words || words.has_g(arc, 0) {
                    // As LinuxCNC: even a full circle names its end.
                    bail!("G{arc} without an axis word (a full circle names its end, the start, with X, Y)");
                }
            }
            Some(kind @ (0 | 1)) => {
                if has_arc_words {
                    bail!("I, J or R without G2 or G3");
                }
                if has_axes {
                    let end = self.target(axes);
                    let feed = if kind == 1 { self.feed_rate(1)? } else { None };
                    moves.push(Move {
                        line,
                        kind: if kind == 0 {
                            MoveKind::Rapid
                        } else {
                            MoveKind::Feed
                        },
                        start: add(self.position, origin),
                        end: add(end, origin),
                        feed,
                    });
                    self.position = end;
                }
            }
            _ => {
                if has_axes || has_arc_words {
                    bail!("axis or arc words without a motion mode (G0, G1, G2 or G3)");
                }
            }
        }
        Ok(words.m.iter().any(|&m| m == 2 || m == 30))
    }

    /// The end point of a move: the axis words in program units, absolute or
    /// incremental, a missing axis keeping its value.
    fn target(&self, axes: [Option<f64>; 3]) -> [f64; 3] {
        let mut end = self.position;
        for (k, value) in axes.iter().enumerate() {
            if let Some(v) = value {
                end[k] = if self.incremental {
                    self.position[k] + v * self.unit
                } else {
                    v * self.unit
                };
            }
        }
        end
    }

    /// The feed (m/s) for a G`code` move: `None` before any F, an error for F0.
    fn feed_rate(&self, code: u32) -> Result<Option<f64>> {
        match self.feed {
            Some(f) if f > 0.0 => Ok(Some(f * self.unit / 60.0)),
            Some(_) => bail!("G{code} with a zero feed rate (F0)"),
            None => Ok(None),
        }
    }

    /// A G2/G3 arc in XY with optional helix: centre by I,J or R.
    fn arc(
        &mut self,
        words: &Words,
        line: usize,
        origin: [f64; 3],
        moves: &mut Vec<Move>,
    ) -> Result<()> {
        let clockwise = self.motion == Some(2);
        let code = if clockwise { 2 } else { 3 };
        let start = self.position;
        let end = self.target(['X', 'Y', 'Z'].map(|a| words.get(a)));
        let chord = (end[0] - start[0]).hypot(end[1] - start[1]);
        let (i, j, r) = (words.get('I'), words.get('J'), words.get('R'));
        let center = if let Some(r) = r {
            if i.is_some() || j.is_some() {
                bail!("G{code} with both R and I/J");
            }
            if chord < SAME_POINT {
                bail!("G{code} with R cannot make a full circle: give the centre with I, J");
            }
            let radius = r.abs() * self.unit;
            let half = 0.5 * chord;
            let h2 = radius * radius - half * half;
            let h = if h2 >= 0.0 {
                h2.sqrt()
            } else if half - radius <= RADIUS_TOLERANCE {
                0.0
            } else {
                bail!(
                    "G{code} radius R{} is smaller than half the distance to the end ({} mm)",
                    r.abs(),
                    half * 1e3
                );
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
                bail!("G{code} without I, J or R");
            }
            let offset = |v: Option<f64>, k: usize| match (v, self.absolute_centres) {
                (Some(v), true) => v * self.unit,
                (Some(v), false) => start[k] + v * self.unit,
                (None, true) => 0.0,
                (None, false) => start[k],
            };
            [offset(i, 0), offset(j, 1)]
        };
        let r0 = (start[0] - center[0]).hypot(start[1] - center[1]);
        let r1 = (end[0] - center[0]).hypot(end[1] - center[1]);
        if r0 < RADIUS_TOLERANCE || r1 < RADIUS_TOLERANCE {
            bail!("G{code} with a zero radius (the centre is the start or the end point)");
        }
        if !radii_agree(r0, r1, self.unit > 1e-3) {
            bail!(
                "G{code} radius to the end ({} mm) differs from the radius to the start ({} mm)",
                r1 * 1e3,
                r0 * 1e3
            );
        }
        let a0 = (start[1] - center[1]).atan2(start[0] - center[0]);
        let a1 = (end[1] - center[1]).atan2(end[0] - center[0]);
        let mut sweep = if chord < SAME_POINT {
            TAU
        } else {
            let ccw = (a1 - a0).rem_euclid(TAU);
            if clockwise {
                TAU - ccw
            } else {
                ccw
            }
        };
        if let Some(p) = words.get('P') {
            if !(p >= 1.0 && p.fract() == 0.0 && p <= MAX_TURNS) {
                bail!("G{code} P{p}: the number of turns must be an integer from 1 to {MAX_TURNS}");
            }
            sweep += TAU * (p - 1.0);
        }
        let turns = if clockwise { -sweep } else { sweep };
        let feed = self.feed_rate(code)?;
        let start_robot = add(start, origin);
        moves.push(Move {
            line,
            kind: MoveKind::Arc {
                clockwise,
                center: [center[0] + origin[0], center[1] + origin[1], start_robot[2]],
                turns,
            },
            start: start_robot,
            end: add(end, origin),
            feed,
        });
        self.position = end;
        Ok(())
    }
}

/// LinuxCNC's radius tolerance (metres, 0.00005 inch): the smallest arc
/// radius, and how much an R arc may fall short of reaching its end.
const RADIUS_TOLERANCE: f64 = 0.00005 * 0.0254;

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

fn add(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn distance(a: [f64; 3], b: [f64; 3]) -> f64 {
    let d = sub(b, a);
    (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use proptest::prelude::*;

    const ZERO: [f64; 3] = [0.0; 3];

    fn assert_point(a: [f64; 3], b: [f64; 3]) {
        for k in 0..3 {
            assert_relative_eq!(a[k], b[k], epsilon = 1e-12);
        }
    }

    fn error(text: &str) -> String {
        format!("{:#}", read(text, ZERO, ZERO).unwrap_err())
    }

    /// The polyline of the program's single arc, checked on its circle
    /// (radius from the centre within `1e-12`) and swept monotonically in
    /// the sign of `turns`.
    fn check_arc(m: &Move, tolerance: f64) {
        let MoveKind::Arc { center, turns, .. } = m.kind else {
            panic!("not an arc: {m:?}");
        };
        let program = Program {
            moves: vec![m.clone()],
        };
        let (points, segments) = program.polyline(tolerance);
        assert_eq!(segments.len(), points.len() - 1);
        let r = m.radius().unwrap();
        let mut swept = 0.0;
        for pair in points.windows(2) {
            let [a, b] = [pair[0], pair[1]].map(|p| (p[1] - center[1]).atan2(p[0] - center[0]));
            let step = (b - a + PI).rem_euclid(TAU) - PI;
            assert!(step * turns > 0.0, "the points go the wrong way");
            assert!(step.abs() <= MAX_CHORD_ANGLE + 1e-12);
            swept += step;
            let rb = (pair[1][0] - center[0]).hypot(pair[1][1] - center[1]);
            assert_relative_eq!(rb, r, epsilon = 1e-12);
        }
        assert_relative_eq!(swept, turns, epsilon = 1e-9);
        assert_point(*points.last().unwrap(), m.end);
    }

    #[test]
    fn square_in_g1_with_feed() {
        let text = "G21 G90\nG1 X10 Y0 F600\nY10\nX0\nY0\nM2\n";
        let p = read(text, ZERO, ZERO).unwrap();
        assert_eq!(p.moves.len(), 4);
        let corners = [[0.01, 0.0, 0.0], [0.01, 0.01, 0.0], [0.0, 0.01, 0.0], ZERO];
        let mut from = ZERO;
        for (m, corner) in p.moves.iter().zip(corners) {
            assert_eq!(m.kind, MoveKind::Feed);
            assert_point(m.start, from);
            assert_point(m.end, corner);
            assert_relative_eq!(m.feed.unwrap(), 0.01, epsilon = 1e-15);
            assert_relative_eq!(m.length(), 0.01, epsilon = 1e-15);
            from = corner;
        }
        assert_eq!(
            p.moves.iter().map(|m| m.line).collect::<Vec<_>>(),
            [2, 3, 4, 5]
        );
        assert_relative_eq!(p.length(), 0.04, epsilon = 1e-15);
        let (points, segments) = p.polyline(1e-5);
        assert_eq!(points.len(), 5);
        assert_eq!(segments, [0, 1, 2, 3]);
    }

    #[test]
    fn start_and_origin_place_the_program() {
        // The robot is at (1.3, 0.1, -0.2); the program's zero at (1.2, 0, -0.1).
        let start = [1.3, 0.1, -0.2];
        let origin = [1.2, 0.0, -0.1];
        let p = read("G1 X50 F1000\nG0 Z10\n", start, origin).unwrap();
        assert_point(p.moves[0].start, start);
        // Y and Z keep the start's values: 0.1 m and -0.1 m in program coordinates.
        assert_point(p.moves[0].end, [1.25, 0.1, -0.2]);
        assert_point(p.moves[1].end, [1.25, 0.1, -0.09]);
        assert_eq!(p.moves[1].kind, MoveKind::Rapid);
        assert_eq!(p.moves[1].feed, None);
    }

    #[test]
    fn incremental_moves() {
        let p = read("G91 G1 X10 F100\nX10 Y-5\nG90 X0\n", [0.0, 0.0, 0.5], ZERO).unwrap();
        assert_point(p.moves[0].end, [0.01, 0.0, 0.5]);
        assert_point(p.moves[1].end, [0.02, -0.005, 0.5]);
        assert_point(p.moves[2].end, [0.0, -0.005, 0.5]);
    }

    #[test]
    fn inches_are_converted() {
        let p = read("G20\nG1 X1 Y-2 F10\nG21 X25.4\n", ZERO, ZERO).unwrap();
        assert_point(p.moves[0].end, [0.0254, -0.0508, 0.0]);
        assert_relative_eq!(p.moves[0].feed.unwrap(), 0.254 / 60.0, epsilon = 1e-15);
        // Back in mm: the same F is now 10 mm/min.
        assert_point(p.moves[1].end, [0.0254, -0.0508, 0.0]);
        assert_relative_eq!(p.moves[1].feed.unwrap(), 0.01 / 60.0, epsilon = 1e-15);
    }

    #[test]
    fn arcs_by_centre_turn_the_programmed_way() {
        // From (10, 0) to (0, 10) about the origin: G3 a quarter, G2 three quarters.
        for (code, clockwise, sweep) in [("G3", false, PI / 2.0), ("G2", true, -1.5 * PI)] {
            let text = format!("G0 X10 Y0\n{code} X0 Y10 I-10 J0 F1200\n");
            let p = read(&text, ZERO, ZERO).unwrap();
            let arc = &p.moves[1];
            let MoveKind::Arc {
                clockwise: cw,
                center,
                turns,
            } = arc.kind
            else {
                panic!("not an arc");
            };
            assert_eq!(cw, clockwise);
            assert_eq!(arc.kind.code(), code);
            assert_point(center, ZERO);
            assert_relative_eq!(turns, sweep, epsilon = 1e-12);
            assert_relative_eq!(arc.length(), 0.01 * sweep.abs(), epsilon = 1e-12);
            assert_relative_eq!(arc.feed.unwrap(), 0.02, epsilon = 1e-15);
            check_arc(arc, 1e-6);
        }
    }

    #[test]
    fn arcs_by_radius_take_the_short_or_the_long_way() {
        // From (10, 0) to (0, 10), radius 10: the two centres are (0, 0) and (10, 10).
        let cases = [
            ("G3 R10", [0.0, 0.0], PI / 2.0),
            ("G3 R-10", [0.01, 0.01], 1.5 * PI),
            ("G2 R10", [0.01, 0.01], -PI / 2.0),
            ("G2 R-10", [0.0, 0.0], -1.5 * PI),
        ];
        for (words, c, sweep) in cases {
            let text = format!("G0 X10 Y0 Z0\n{words} X0 Y10\n");
            let p = read(&text, ZERO, ZERO).unwrap();
            let MoveKind::Arc { center, turns, .. } = p.moves[1].kind else {
                panic!("not an arc");
            };
            assert_point(center, [c[0], c[1], 0.0]);
            assert_relative_eq!(turns, sweep, epsilon = 1e-12);
            assert_eq!(p.moves[1].feed, None, "no F yet");
            check_arc(&p.moves[1], 1e-6);
        }
        assert!(error("G0 X10 Y0\nG2 X0 Y10 R5\n").starts_with("line 2: G2 radius R5"));
        assert!(
            error("G0 X10\nG2 X10 R5\n").starts_with("line 2: G2 with R cannot make a full circle")
        );
    }

    #[test]
    fn helix_and_full_circle() {
        let p = read(
            "G0 X10 Y0 Z0\nG2 I-10 Z-5 F3000\nG3 X10 Y0 I-10\nX10 I-10 P2\n",
            ZERO,
            ZERO,
        )
        .unwrap();
        let helix = &p.moves[1];
        assert_point(helix.end, [0.01, 0.0, -0.005]);
        let MoveKind::Arc { center, turns, .. } = helix.kind else {
            panic!("not an arc");
        };
        assert_point(center, [0.0, 0.0, 0.0]);
        assert_relative_eq!(turns, -TAU, epsilon = 1e-12);
        let expected = (0.01 * TAU).hypot(0.005);
        assert_relative_eq!(helix.length(), expected, epsilon = 1e-12);
        check_arc(helix, 1e-6);
        // Z goes down linearly with the angle.
        let (points, _) = Program {
            moves: vec![helix.clone()],
        }
        .polyline(1e-6);
        for (k, point) in points.iter().enumerate() {
            let t = k as f64 / (points.len() - 1) as f64;
            assert_relative_eq!(point[2], -0.005 * t, epsilon = 1e-12);
        }
        // A full circle at the helix's end height, then (G3 modal) two with P2.
        for (m, circles) in [(&p.moves[2], 1.0), (&p.moves[3], 2.0)] {
            let MoveKind::Arc { center, turns, .. } = m.kind else {
                panic!("not an arc");
            };
            assert_point(center, [0.0, 0.0, -0.005]);
            assert_relative_eq!(turns, circles * TAU, epsilon = 1e-12);
            check_arc(m, 1e-6);
        }
    }

    #[test]
    fn arc_end_radius_tolerance_is_linuxcnc_s() {
        // From (r, 0) about the origin to a quarter turn, the end radius off by `d` mm.
        let arc = |r: f64, d: f64, units: &str| {
            read(
                &format!("{units}\nG0 X{r}\nG3 X0 Y{} I-{r}\n", r + d),
                ZERO,
                ZERO,
            )
        };
        assert!(arc(10.0, 0.02, "G21").is_ok(), "within 2√2·0.01 mm");
        assert!(arc(10.0, 0.03, "G21").is_err(), "0.3 % of 10 mm");
        assert!(arc(200.0, 0.15, "G21").is_ok(), "0.075 % of 200 mm");
        assert!(arc(2000.0, 3.0, "G21").is_err(), "0.15 % of 2000 mm");
        assert!(arc(2.0, 0.0025, "G20").is_ok(), "within 2√2·0.001 inch");
        assert!(arc(2.0, 0.003, "G20").is_err(), "0.15 % of 2 inch");
        // The polyline goes from the start radius to the end radius.
        let p = arc(200.0, 0.15, "G21").unwrap();
        let (points, _) = p.polyline(1e-6);
        let radii: Vec<f64> = points[1..].iter().map(|q| q[0].hypot(q[1])).collect();
        assert!(radii.windows(2).all(|w| w[1] > w[0]));
        assert_relative_eq!(radii[radii.len() - 1], 0.20015, epsilon = 1e-12);
    }

    #[test]
    fn a_start_or_origin_out_of_range_is_named_as_itself() {
        let arc = "G3 X0 Y20 I-10 J10\n";
        let e = read(arc, ZERO, [1e300, 0.0, 0.0]).unwrap_err().to_string();
        assert!(
            e.starts_with("the origin [1e300, 0.0, 0.0] is out of range"),
            "{e}"
        );
        let e = read(arc, [0.0, f64::NAN, 0.0], ZERO)
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("the start [0.0, NaN, 0.0] is out of range"),
            "{e}"
        );
        assert!(read("G1 X10\n", [1.2, 0.0, -0.1], [999.0, 0.0, 0.0]).is_ok());
    }

    #[test]
    fn absolute_arc_centres() {
        let p = read("G90.1\nG0 X20 Y10\nG3 X10 Y20 I10 J10\n", ZERO, ZERO).unwrap();
        let MoveKind::Arc { center, turns, .. } = p.moves[1].kind else {
            panic!("not an arc");
        };
        assert_point(center, [0.01, 0.01, 0.0]);
        assert_relative_eq!(turns, PI / 2.0, epsilon = 1e-12);
    }

    #[test]
    fn comments_line_numbers_and_ignored_codes() {
        let text = "%\n(pick and place)\nN10 G17 G21 G40 G49 G54 G80 G90 G94 ; preamble\nN20 T1 M6\nN30 M3 S1000\n\n\
                    n40 g1 x1.5 (inline) y-2.25 f300\nN50 G4 P0.5\nN60 M64 P0\nN70 X3\nM30\nG1 X99\n%\n";
        let p = read(text, ZERO, ZERO).unwrap();
        assert_eq!(p.moves.len(), 2, "M30 ends the program");
        assert_eq!(p.moves[0].line, 7);
        assert_point(p.moves[0].end, [0.0015, -0.00225, 0.0]);
        assert_relative_eq!(p.moves[0].feed.unwrap(), 0.005, epsilon = 1e-15);
        assert_eq!(p.moves[1].line, 10);
        assert_point(p.moves[1].end, [0.003, -0.00225, 0.0]);
    }

    #[test]
    fn words_after_comments_and_m_codes_still_count() {
        let text = "G1\tX1 (a) (b) Y2 F60\r\nM3 S100 X3 (c) Z4\r\n";
        let p = read(text, ZERO, ZERO).unwrap();
        assert_point(p.moves[0].end, [0.001, 0.002, 0.0]);
        assert_point(p.moves[1].end, [0.003, 0.002, 0.004]);
        assert_eq!(p.moves[1].line, 2);
    }

    #[test]
    fn values_at_full_precision() {
        let p = read("G1 X1234.5678\n", ZERO, ZERO).unwrap();
        // 1234.5678 as an f32 is 1234.5677490234375.
        assert_relative_eq!(p.moves[0].end[0], 1.2345678, epsilon = 1e-15);
    }

    #[test]
    fn feed_before_and_after_the_first_f() {
        let p = read(
            "G1 X1\nG0 X2 F6000\nG1 X3\nF3000\nG2 X4 R0.5\nG0 X5\n",
            ZERO,
            ZERO,
        )
        .unwrap();
        let feeds: Vec<_> = p.moves.iter().map(|m| m.feed).collect();
        assert_eq!(feeds, [None, None, Some(0.1), Some(0.05), None]);
        assert!(error("G1 X1 F0\n").starts_with("line 1: G1 with a zero feed rate"));
    }

    #[test]
    fn unsupported_codes_name_their_line() {
        let cases = [
            (
                "G1 X1\nG18\n",
                "line 2: G18 (plane XZ) is not supported: arcs in G17 only",
            ),
            ("G19 G2 X1 I1\n", "line 1: G19 (plane YZ) is not supported"),
            (
                "G1 X1\n\nG41 D1\n",
                "line 3: G41 (cutter radius compensation)",
            ),
            ("G43 H1\n", "line 1: G43 (tool length offset)"),
            ("G1 X0\nG55\n", "line 2: G55 (work coordinate system)"),
            ("G92 X0 Y0\n", "line 1: G92 (coordinate system offset)"),
            ("G81 X1 Y1 Z-1 R1\n", "line 1: G81 (canned cycle)"),
            ("G5 X1 Y1 I1 J1 P1 Q1\n", "line 1: G5 (spline)"),
            ("G93 G1 X1 F1\n", "line 1: G93 (inverse-time feed)"),
            ("G0 X1 A90\n", "line 1: A: only the X, Y and Z axes"),
            ("G2 X1 I1 K1\n", "line 1: K (arc centre in Z)"),
            (
                "G1 X1 G0 Y1\n",
                "line 1: G1 and G0 are in the same modal group",
            ),
            ("G1 X1 X2\n", "line 1: X appears twice"),
            ("X1\n", "line 1: axis or arc words without a motion mode"),
            ("G1 X1 I1\n", "line 1: I, J or R without G2 or G3"),
            ("G1 X#1\n", "line 1: cannot parse the G-code"),
            ("G0 X10\nG2 X0 Y5 I-10\n", "line 2: G2 radius to the end"),
            ("G2 X1 I0 J0\n", "line 1: G2 with a zero radius"),
            ("G2 X1\n", "line 1: G2 without I, J or R"),
            ("G0 X10\nG2 I-10\n", "line 2: G2 without an axis word"),
            (
                "G0 X10\nG3 X10 Y0 I-10 F100\nI-10 J0\n",
                "line 3: G3 without an axis word",
            ),
            ("G2 X10 Y0 I5 P0\n", "line 1: G2 P0: the number of turns"),
            ("G1 X1 P2\n", "line 1: the P word is not supported here"),
            ("G1 X1 H2\n", "line 1: the H word is not supported here"),
        ];
        for (text, message) in cases {
            let e = error(text);
            assert!(e.starts_with(message), "{text:?}: {e:?}");
        }
    }

    #[test]
    fn a_program_without_moves_is_an_error() {
        for text in ["", "%\n(nothing)\nG21 G90\nM3 S100\nM2\n", "M30\nG1 X1\n"] {
            assert!(error(text).contains("no moves"), "{text:?}");
        }
    }

    #[test]
    fn polyline_keeps_the_chord_tolerance_and_drops_zero_length_moves() {
        let text = "G1 X100 F1000\nX100\nG3 X-100 Y0 I-100 J0\nG1 Z0\nG2 X100 Y0 R100\n";
        let p = read(text, ZERO, ZERO).unwrap();
        assert_eq!(p.moves.len(), 5);
        for tolerance in [1e-3, 1e-5, 1e-6] {
            let (points, segments) = p.polyline(tolerance);
            assert_eq!(segments.len(), points.len() - 1);
            assert!(
                !segments.contains(&1) && !segments.contains(&3),
                "zero-length moves"
            );
            assert!(segments.windows(2).all(|w| w[0] <= w[1]));
            for pair in points.windows(2) {
                assert!(distance(pair[0], pair[1]) > SAME_POINT, "a repeated point");
            }
            for (k, pair) in points.windows(2).enumerate() {
                if !p.moves[segments[k]].kind.is_arc() {
                    continue;
                }
                // The sagitta: the radius 0.1 m less the distance of the chord's middle.
                let middle = [
                    0.5 * (pair[0][0] + pair[1][0]),
                    0.5 * (pair[0][1] + pair[1][1]),
                ];
                let sagitta = 0.1 - middle[0].hypot(middle[1]);
                assert!(
                    sagitta <= tolerance * (1.0 + 1e-9),
                    "{sagitta} > {tolerance}"
                );
                assert!(sagitta > 0.0);
            }
            let arc_chords = segments.iter().filter(|&&s| s == 2).count();
            let by_tolerance = (PI / (2.0 * (1.0 - tolerance / 0.1).acos())).ceil() as usize;
            assert_eq!(arc_chords, by_tolerance.max(36));
        }
        // Nonsense tolerances do not panic nor loop forever.
        for tolerance in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            let (points, segments) = p.polyline(tolerance);
            assert_eq!(segments.len(), points.len() - 1);
        }
    }

    #[test]
    fn the_example_program_fits_the_workspace() {
        let text = include_str!("../../../examples/pick-place.ngc");
        let origin = [1.2, 0.0, -0.1];
        let p = read(text, origin, origin).unwrap();
        let codes: Vec<_> = p.moves.iter().map(|m| m.kind.code()).collect();
        assert_eq!(codes.iter().filter(|&&c| c == "G2").count(), 1);
        assert_eq!(codes.iter().filter(|&&c| c == "G3").count(), 1);
        for m in &p.moves {
            if let Some(feed) = m.feed {
                assert!((0.05..=0.2).contains(&feed), "3000-12000 mm/min: {feed}");
            }
        }
        let (points, _) = p.polyline(1e-4);
        for q in points {
            assert!((0.9..=1.6).contains(&q[0]) && (-0.5..=0.5).contains(&q[1]));
            assert!((-0.3..=0.1).contains(&q[2]), "{q:?}");
        }
    }

    #[test]
    fn block_delete_is_off() {
        let p = read("G1 X1 F100\n  /G1 X2\n/ X3 (still runs)\n", ZERO, ZERO).unwrap();
        assert_eq!(p.moves.len(), 3);
        assert_eq!(p.moves[2].line, 3);
        assert_point(p.moves[2].end, [0.003, 0.0, 0.0]);
    }

    /// One line of a program in G91: a line, an arc by I,J (consistent, or
    /// a full circle), by R, a modal code, or now and then something the
    /// reader refuses or a zero-length move.
    fn random_line() -> impl Strategy<Value = String> {
        let v = || -200.0..200.0f64;
        let arc = prop::sample::select(vec!["G2", "G3"]);
        prop_oneof![
            4 => (prop::sample::select(vec!["G0", "G1", ""]), v(), v(), v())
                .prop_map(|(g, x, y, z)| format!("{g} X{x:.3} Y{y:.3} Z{z:.3}")),
            1 => Just("G1 X0".to_string()),
            3 => (arc.clone(), v(), v(), -PI..PI, v()).prop_map(|(g, i, j, a, z)| {
                // The end: the start turned by `a` about the centre (i, j).
                let (x, y) = (i - (i * a.cos() - j * a.sin()), j - (i * a.sin() + j * a.cos()));
                format!("{g} X{x:.3} Y{y:.3} Z{z:.3} I{i:.3} J{j:.3}")
            }),
            2 => (arc.clone(), v(), v(), v(), 1..3u32)
                .prop_map(|(g, i, j, z, p)| format!("{g} Z{z:.3} I{i:.3} J{j:.3} P{p}")),
            2 => (arc, v(), v(), 50.0..400.0f64, prop::bool::ANY).prop_map(|(g, x, y, r, long)| {
                format!("{g} X{x:.3} Y{y:.3} R{}{r:.3}", if long { "-" } else { "" })
            }),
            2 => prop::sample::select(vec!["G20", "G21", "F500", "F3000", "(comment) ; more", "N5 M3 S100"])
                .prop_map(String::from),
            1 => prop::sample::select(vec!["G18", "G17 K1", "G1 X#1", "G2 X1 I0 J0", "G92 X0"])
                .prop_map(String::from),
        ]
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(512))]

        /// Any text: an error or moves that join up, finite, with a polyline
        /// of distinct consecutive points.
        #[test]
        fn random_programs_read_or_fail_cleanly(lines in prop::collection::vec(random_line(), 1..12)) {
            let text = format!("G91 G1 F1000\n{}", lines.join("\n"));
            let start = [1.2, 0.1, -0.1];
            if let Ok(p) = read(&text, start, [1.0, 0.0, 0.0]) {
                prop_assert!(!p.moves.is_empty());
                assert_point(p.moves[0].start, start);
                for pair in p.moves.windows(2) {
                    assert_point(pair[1].start, pair[0].end);
                }
                for m in &p.moves {
                    prop_assert!(m.length().is_finite());
                    prop_assert!(m.feed.is_none_or(|f| f > 0.0));
                }
                let (points, segments) = p.polyline(1e-4);
                prop_assert_eq!(segments.len() + 1, points.len());
                for pair in points.windows(2) {
                    prop_assert!(distance(pair[0], pair[1]) >= SAME_POINT);
                }
            }
        }
    }
}
