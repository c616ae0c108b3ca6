//! Why a G-code program was refused, with its line.

use alloc::string::String;

/// Why a G-code program was refused. Every error about a block names its
/// source line (from 1).
///
/// ```
/// use axisym::motion::gcode::{read, GcodeError};
/// let err = read("G18\nG2 X1 Z1 I1\n", [0.0; 3], [0.0; 3]).unwrap_err();
/// assert_eq!(err.line(), Some(1));
/// assert!(matches!(err, GcodeError::Unsupported { .. }));
/// assert_eq!(err.to_string(), "line 1: G18 (plane XZ) is not supported: arcs in G17 only");
/// ```
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum GcodeError {
    /// The text is not G-code that the tokenizer reads.
    #[error("line {line}: cannot parse the G-code: {message}")]
    Parse {
        /// The source line.
        line: usize,
        /// What the tokenizer says.
        message: String,
    },
    /// A G-code that the reader does not model (it would change the
    /// geometry or the timing in a way the path would not show).
    #[error("line {line}: {code} {reason}")]
    Unsupported {
        /// The source line.
        line: usize,
        /// The code, e.g. `G18`.
        code: String,
        /// Why, e.g. `(plane XZ) is not supported: arcs in G17 only`.
        reason: &'static str,
    },
    /// A word's value is larger than any program of this size of robot
    /// means (1 km in millimetres).
    #[error("line {line}: {letter} {value} is out of range: at most {max:e} in size")]
    OutOfRange {
        /// The source line.
        line: usize,
        /// The word's letter.
        letter: char,
        /// Its value, as written.
        value: f64,
        /// The largest size taken.
        max: f64,
    },
    /// A number written with an exponent (`X1e6`): RS-274/NGC numbers have
    /// none, and the tokenizer would read it as `X1 E6`.
    #[error("line {line}: {word}: G-code numbers have no exponent (write the number in full)")]
    Exponent {
        /// The source line.
        line: usize,
        /// The word as written, e.g. `X1e6`.
        word: String,
    },
    /// A feed move (G1, G2, G3) before any F word: LinuxCNC refuses it too.
    #[error("line {line}: G{code} with no feed rate: give F before the first feed move, as LinuxCNC requires")]
    NoFeed {
        /// The source line.
        line: usize,
        /// The motion code: 1, 2 or 3.
        code: u32,
    },
    /// Any other block the reader refuses; the message says why.
    #[error("line {line}: {message}")]
    Block {
        /// The source line.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// The start or the origin given to [`super::read`] is not a finite
    /// point within 1 km.
    #[error("the {what} {point:?} is out of range: each coordinate a finite number of at most {max} m in size")]
    Placement {
        /// `start` or `origin`.
        what: &'static str,
        /// The point given.
        point: [f64; 3],
        /// The largest size taken (m).
        max: f64,
    },
    /// The program has no move.
    #[error("the program has no moves (G0, G1, G2 or G3 with an axis word)")]
    NoMoves,
}

impl GcodeError {
    /// The source line the error is about, if it is about one.
    pub fn line(&self) -> Option<usize> {
        match self {
            Self::Parse { line, .. }
            | Self::Unsupported { line, .. }
            | Self::OutOfRange { line, .. }
            | Self::Exponent { line, .. }
            | Self::NoFeed { line, .. }
            | Self::Block { line, .. } => Some(*line),
            Self::Placement { .. } | Self::NoMoves => None,
        }
    }
}
