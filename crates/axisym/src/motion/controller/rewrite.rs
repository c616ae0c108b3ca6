//! A post-processed program written out: each move as its pieces, in the
//! program's own units and distance modes, every other word as it was.

use super::post::{Limiter, PostPlan};
use crate::motion::gcode::{Modal, Move, MoveKind};
use alloc::format;
use alloc::string::String;
use alloc::vec::Vec;
use core::fmt::Write;

#[cfg(not(feature = "std"))]
use crate::math::Float as _;

impl PostPlan {
    /// The program `source` (the text the plan was read from) written
    /// again: every line that makes no move as it was; a line that makes a
    /// move as the rest of its words (line number, modal codes, M, S, T
    /// words, comments) on a line of their own, then the move's pieces,
    /// each with its motion code, end point and F in the units and distance
    /// modes in force (a rapid the joints slow down becomes a G1 at the
    /// feed they allow), the first with a comment when the feed changed.
    ///
    /// ```
    /// use axisym::motion::controller::{post, PostOptions};
    /// let mut spec = axisym::presets::spec("tau-triangular").unwrap();
    /// spec.drives.velocity = Some([0.5; 3]);
    /// spec.drives.acceleration = Some([20.0; 3]);
    /// let m = axisym::Manipulator::new(spec).unwrap();
    /// let text = "G21 G90\nN10 G1 X1500 F60000 (out)\nM2\n";
    /// let program = axisym::motion::gcode::read(text, [1.2, 0.0, 0.0], [0.0; 3]).unwrap();
    /// let out = post(&m, &program, &PostOptions::new(1.0, 2.0, 2.0)).unwrap().write(text);
    /// assert!(out.starts_with("G21 G90\nN10 (out)\nG1 X"));
    /// assert!(out.ends_with("M2\n"));
    /// ```
    pub fn write(&self, source: &str) -> String {
        let mut out = String::with_capacity(source.len() * 2);
        let mut offset = 0;
        let mut moves = self.moves.iter().peekable();
        for (k, line) in source.split_inclusive('\n').enumerate() {
            let number = k + 1;
            let range = offset..offset + line.len();
            offset += line.len();
            let mut here = Vec::new();
            while let Some(plan) = moves.next_if(|p| self.program.moves[p.index].line == number) {
                here.push(plan);
            }
            if here.is_empty() {
                out.push_str(line);
                if !line.ends_with('\n') {
                    out.push('\n');
                }
                continue;
            }
            let mv = &self.program.moves[here[0].index];
            let rest = rest_of(source, range, &mv.words);
            if !rest.trim().is_empty() {
                out.push_str(rest.trim_end());
                out.push('\n');
            }
            for plan in here {
                let mv = &self.program.moves[plan.index];
                let changed = !plan.unchanged();
                let mut from = mv.start;
                for (i, piece) in plan.pieces.iter().enumerate() {
                    let to = if piece.t[1] >= 1.0 {
                        mv.end
                    } else {
                        mv.point_at(piece.t[1])
                    };
                    let note = (changed && i == 0).then(|| {
                        let (allowed, limiter) = plan.allowed();
                        let why = match limiter {
                            Limiter::Programmed => String::from("programmed"),
                            Limiter::Velocity { arm } => format!("arm {arm} velocity"),
                            Limiter::Acceleration { arm } => format!("arm {arm} acceleration"),
                        };
                        format!(
                            " (axisym post: line {number}, {} pieces, feed at most {}, {why})",
                            plan.pieces.len(),
                            feed_word(allowed, mv.modal),
                        )
                    });
                    let _ = writeln!(
                        out,
                        "{}{}",
                        self.piece(mv, from, to, piece.feed, changed),
                        note.unwrap_or_default()
                    );
                    from = to;
                }
            }
        }
        out
    }

    /// One piece from `from` to `to` (robot frame, m) at `feed` (m/s).
    fn piece(&self, mv: &Move, from: [f64; 3], to: [f64; 3], feed: f64, changed: bool) -> String {
        let modal = mv.modal;
        let origin = self.options.origin;
        let program = |p: [f64; 3]| [0, 1, 2].map(|k| (p[k] - origin[k]) / modal.unit);
        let decimals = if modal.unit > 1e-3 { 7 } else { 6 };
        let round = |v: f64| {
            let scale = 10f64.powi(decimals);
            (v * scale).round() / scale
        };
        let (a, b) = (program(from).map(round), program(to).map(round));
        let axis = |k: usize| {
            let v = if modal.incremental { b[k] - a[k] } else { b[k] };
            number(round(v), decimals as usize)
        };
        let mut text = String::new();
        let code = match mv.kind {
            MoveKind::Rapid if changed => "G1",
            kind => kind.code(),
        };
        let _ = write!(text, "{code} X{} Y{} Z{}", axis(0), axis(1), axis(2));
        if let MoveKind::Arc { center, .. } = mv.kind {
            // the centre at the piece's start height, in program units
            let c = program([center[0], center[1], from[2]]).map(round);
            let ij = |k: usize| {
                let v = if modal.absolute_centres {
                    c[k]
                } else {
                    c[k] - a[k]
                };
                number(round(v), decimals as usize)
            };
            let _ = write!(text, " I{} J{}", ij(0), ij(1));
        }
        if code != "G0" {
            let _ = write!(text, " {}", feed_word(feed, modal));
        }
        text
    }
}

/// `F…` for a feed (m/s) in the program's units per minute, rounded down
/// to three decimals (never above the feed).
fn feed_word(feed: f64, modal: Modal) -> String {
    let per_minute = feed * 60.0 / modal.unit;
    let f = (per_minute * 1e3).floor() / 1e3;
    format!("F{}", number(f, 3))
}

/// A number with at most `decimals` decimals, without trailing zeros.
fn number(v: f64, decimals: usize) -> String {
    let v = if v == 0.0 { 0.0 } else { v };
    let s = format!("{v:.decimals$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        &s
    };
    if s == "-0" {
        String::from("0")
    } else {
        String::from(s)
    }
}

/// The text of a line without the byte ranges `words` (absolute offsets in
/// `source`), and without its line ending.
fn rest_of(
    source: &str,
    line: core::ops::Range<usize>,
    words: &[core::ops::Range<usize>],
) -> String {
    let mut out = String::new();
    let mut at = line.start;
    let mut sorted: Vec<_> = words
        .iter()
        .filter(|w| w.start >= line.start && w.end <= line.end)
        .collect();
    sorted.sort_by_key(|w| w.start);
    for w in sorted {
        if w.start > at {
            out.push_str(&source[at..w.start]);
        }
        at = at.max(w.end);
    }
    out.push_str(&source[at..line.end]);
    let out = out.trim_end_matches(['\n', '\r']);
    // collapse the blanks the removed words leave
    let mut clean = String::with_capacity(out.len());
    let mut blank = false;
    for c in out.chars() {
        if c == ' ' || c == '\t' {
            if !blank && !clean.is_empty() {
                clean.push(' ');
            }
            blank = true;
        } else {
            clean.push(c);
            blank = false;
        }
    }
    clean
}
