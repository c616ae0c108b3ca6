//! G-code: the moves of a LinuxCNC-style program (RS-274/NGC), in metres
//! and m/s, in the robot's frame; what `axisym trajectory --gcode`, the
//! Python package, the explorer and the LinuxCNC post-processor all read.
//!
//! | file | what |
//! |---|---|
//! | `mod.rs` | [`read`]: a program's text to its [`Program`] |
//! | `words` | one block's words from the [`gcode`] crate's tokens, at full precision, with their place in the text |
//! | `interpreter` | LinuxCNC's modal state block by block: units, distance modes, motion mode, feed, G61/G64 |
//! | `program` | [`Program`], [`Move`], [`Dwell`], [`PathMode`]: the moves and their geometry |
//! | `timing` | [`GcodePath`]: a program as the [`crate::motion::Path`]s that [`crate::motion::plan()`] times, with each segment's feed and line; its dwells and exact stops |
//! | `error` | [`GcodeError`] |
//!
//! The text is tokenised by the [`gcode`] crate; this module interprets the
//! words with the modal state of LinuxCNC: G0 rapids, G1 feeds, G2/G3 arcs in
//! the XY plane (centre by I,J or by R, optional helix in Z, P turns), F feed
//! (units per minute), G20/G21 units, G90/G91 and G90.1/G91.1 distance modes,
//! G4 dwells, G61/G61.1 exact stop and G64 blending with its P tolerance.
//! Codes that would change the geometry and that it does not model (other
//! planes, cutter and tool-length compensation, work offsets, G92, canned
//! cycles, splines, ...) are errors naming the line, never silently ignored.
//! M-codes, S and T words are taken and have no effect on the path; M2 and
//! M30 end the program.
//!
//! F is kept as written and read in the units in force at each move (so
//! `F100` means 100 inch/min after a G20); a G1/G2/G3 before any F is an
//! error ([`GcodeError::NoFeed`]), as in LinuxCNC, and so is one after F0.
//! A `/` at the start of a line (block delete) is off: the line runs.
//! Parameters (`#1`), O-word subroutines and extra axes (A, B, C, U, V, W)
//! are errors.
//!
//! Positions: the program runs in its own coordinates, placed in the robot's
//! frame by `origin` (metres): a robot point `p` is the program point
//! `p - origin`. The first move starts from `start` (robot frame, metres), so
//! an axis that the first move does not name keeps its start value.
//!
//! ```
//! let text = "G21 G90\nG1 X1210 Y0 F600\nG3 X1200 Y10 I-10 J0\nG4 P0.5\nG0 X1200 Y0\n";
//! let p = axisym::motion::gcode::read(text, [1.2, 0.0, 0.0], [0.0; 3])?;
//! assert_eq!(p.moves.len(), 3);
//! assert_eq!(p.moves[1].kind.code(), "G3");
//! assert_eq!(p.dwells[0].after, 2);
//! assert!((p.moves[0].feed.unwrap() - 0.01).abs() < 1e-15); // 600 mm/min
//! # Ok::<(), axisym::motion::gcode::GcodeError>(())
//! ```

mod error;
mod interpreter;
mod program;
mod timing;
mod words;

pub use error::GcodeError;
pub use program::{Dwell, Modal, Move, MoveKind, PathMode, Program};
pub use timing::{GcodePath, LineFeed, DEFAULT_BLEND};

use alloc::string::ToString;
use interpreter::{Output, State};
use program::sub;
use words::{block_delete_off, Words, MAX_VALUE};

/// Reads a program: `start` is where the robot is when it begins (metres,
/// robot frame), `origin` where the program's zero is in the robot frame
/// (metres).
///
/// # Errors
///
/// A [`GcodeError`] naming the source line, e.g. `line 12: G18 (plane XZ)
/// is not supported: arcs in G17 only`; a program without moves is an
/// error too.
pub fn read(text: &str, start: [f64; 3], origin: [f64; 3]) -> Result<Program, GcodeError> {
    // Block delete (`/` at the start of a line) is off, as in LinuxCNC by
    // default: the line runs. The parser does not take the `/`, so it becomes
    // a space (the byte offsets stay those of the source).
    let text = &block_delete_off(text);
    let parsed = gcode::parse(text).map_err(|diagnostics| match diagnostics.iter().next() {
        Some(d) => GcodeError::Parse {
            line: d.span.line + 1,
            message: d.kind.to_string(),
        },
        None => GcodeError::Parse {
            line: 1,
            message: "the tokenizer gave no reason".into(),
        },
    })?;
    // (beyond 1 km, a program's millimetres vanish in the rounding of the
    // robot frame's metres, and its arcs would be refused for a later cause)
    let far = MAX_VALUE * 1e-3;
    for (what, point) in [("start", start), ("origin", origin)] {
        if !point.iter().all(|v| v.is_finite() && v.abs() <= far) {
            return Err(GcodeError::Placement {
                what,
                point,
                max: far,
            });
        }
    }
    let mut state = State::new(sub(start, origin));
    let mut out = Output::default();
    for block in &parsed.blocks {
        let line = block.span.line + 1;
        let words = Words::of(text, block, line)?;
        let dwells = out.dwells.len();
        let end = state.run(&words, line, origin, &mut out)?;
        let moves = out.moves.len();
        for d in &mut out.dwells[dwells..] {
            d.after = moves;
        }
        if end {
            break;
        }
    }
    if out.moves.is_empty() {
        return Err(GcodeError::NoMoves);
    }
    for m in &out.moves {
        let numbers = m.start.iter().chain(&m.end).chain(&m.feed);
        let arc = match &m.kind {
            MoveKind::Arc { center, turns, .. } => {
                center.iter().chain([turns]).all(|v| v.is_finite())
            }
            _ => true,
        };
        if !(arc && numbers.into_iter().all(|v| v.is_finite())) {
            return Err(GcodeError::Block {
                line: m.line,
                message: "the move is out of range".into(),
            });
        }
    }
    Ok(Program {
        moves: out.moves,
        dwells: out.dwells,
    })
}

#[cfg(test)]
mod tests;
