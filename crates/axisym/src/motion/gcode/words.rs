//! The words of one block, from the [`gcode`] crate's tokens: G and M
//! codes, and letters with their values at full precision and their place
//! in the text.

use super::error::GcodeError;
use alloc::format;
use alloc::string::{String, ToString};
use alloc::vec::Vec;
use core::ops::Range;

/// The largest size of a word's value (program units): 1 km in mm.
pub(super) const MAX_VALUE: f64 = 1e6;

/// The words of one block.
pub(super) struct Words {
    /// The G codes, (major, minor), with their byte ranges.
    pub(super) g: Vec<((u32, u32), Range<usize>)>,
    /// The M codes (whole numbers only).
    pub(super) m: Vec<u32>,
    /// The letters with values, with their byte ranges.
    pub(super) values: Vec<(char, f64, Range<usize>)>,
}

impl Words {
    /// Collects the words of a block. The parser hangs letters on the code
    /// before them; the axis and arc letters count for the whole block
    /// wherever they are (so `M3 S1000 X10` still moves X), the other
    /// letters after an M or T code belong to it and are ignored.
    pub(super) fn of(text: &str, block: &gcode::Block, line: usize) -> Result<Self, GcodeError> {
        let mut words = Words {
            g: Vec::new(),
            m: Vec::new(),
            values: Vec::new(),
        };
        let mut push = |letter: char,
                        value: &gcode::Value,
                        span: gcode::core::Span,
                        own: bool|
         -> Result<(), GcodeError> {
            let letter = letter.to_ascii_uppercase();
            if !own && !"XYZIJKRFABCUVW".contains(letter) {
                return Ok(());
            }
            let range = span.start..span.end();
            let value = number(text, value, range.clone(), letter, line)?;
            if words.values.iter().any(|(l, _, _)| *l == letter) {
                return Err(GcodeError::Block {
                    line,
                    message: format!("{letter} appears twice"),
                });
            }
            words.values.push((letter, value, range));
            Ok(())
        };
        for w in &block.word_addresses {
            push(w.letter, &w.value, w.span, true)?;
        }
        for code in &block.codes {
            match code {
                gcode::Code::General(g) => {
                    for a in &g.args {
                        push(a.letter, &a.value, a.span, true)?;
                    }
                }
                gcode::Code::Miscellaneous(m) => {
                    for a in &m.args {
                        push(a.letter, &a.value, a.span, false)?;
                    }
                }
                gcode::Code::ToolChange(t) => {
                    for a in &t.args {
                        push(a.letter, &a.value, a.span, false)?;
                    }
                }
                _ => {
                    return Err(GcodeError::Block {
                        line,
                        message: "a code this reader does not know".into(),
                    })
                }
            }
        }
        for code in &block.codes {
            match code {
                gcode::Code::General(g) => {
                    let span = g.span;
                    // the code's own span covers its arguments: keep the
                    // letter and the number alone
                    let name_end = text
                        .get(span.start..span.end())
                        .and_then(|s| {
                            s.get(1..).map(|rest| {
                                1 + rest
                                    .find(|c: char| !(c.is_ascii_digit() || c == '.' || c == ' '))
                                    .unwrap_or(rest.len())
                            })
                        })
                        .unwrap_or(span.end() - span.start);
                    let end = span.start + text[span.start..span.start + name_end].trim_end().len();
                    words.g.push((
                        (g.number.major(), g.number.minor().map_or(0, |n| n.get())),
                        span.start..end,
                    ));
                }
                gcode::Code::Miscellaneous(m) if m.number.minor().is_none() => {
                    words.m.push(m.number.major());
                }
                _ => {}
            }
        }
        Ok(words)
    }

    /// The value of a letter, if the block has it.
    pub(super) fn get(&self, letter: char) -> Option<f64> {
        self.values
            .iter()
            .find(|(l, _, _)| *l == letter)
            .map(|(_, v, _)| *v)
    }

    /// The byte range of a letter's word, if the block has it.
    pub(super) fn span(&self, letter: char) -> Option<Range<usize>> {
        self.values
            .iter()
            .find(|(l, _, _)| *l == letter)
            .map(|(_, _, r)| r.clone())
    }

    /// Whether the block has the code G`major`.`minor`.
    pub(super) fn has_g(&self, major: u32, minor: u32) -> bool {
        self.g.iter().any(|(c, _)| *c == (major, minor))
    }

    /// The G codes alone.
    pub(super) fn codes(&self) -> impl Iterator<Item = (u32, u32)> + '_ {
        self.g.iter().map(|(c, _)| *c)
    }
}

/// The value of a word at full precision: the source text read as `f64`
/// (the parser's literal is an `f32`), which must be finite and within
/// [`MAX_VALUE`]; a number with an exponent (`X1e6`, which the tokenizer
/// reads as `X1 E6`) is refused as itself.
fn number(
    text: &str,
    value: &gcode::Value,
    span: Range<usize>,
    letter: char,
    line: usize,
) -> Result<f64, GcodeError> {
    match value {
        gcode::Value::Literal(v) => {
            let word = text.get(span.clone()).unwrap_or_default();
            if let Some(exponent) = exponent_after(text, span.end) {
                return Err(GcodeError::Exponent {
                    line,
                    word: format!("{}{exponent}", word.trim()),
                });
            }
            let source = word.get(1..).and_then(|s| s.trim().parse::<f64>().ok());
            let v = source.unwrap_or(f64::from(*v));
            if v.abs() <= MAX_VALUE {
                Ok(v)
            } else {
                Err(GcodeError::OutOfRange {
                    line,
                    letter,
                    value: v,
                    max: MAX_VALUE,
                })
            }
        }
        gcode::Value::Variable(_) => Err(GcodeError::Block {
            line,
            message: format!("{letter} is a parameter (#): parameters are not supported"),
        }),
        _ => Err(GcodeError::Block {
            line,
            message: format!("{letter} has a value this reader does not know"),
        }),
    }
}

/// An exponent written straight after a number at `end` (`e6`, `E-3`),
/// which G-code does not have.
fn exponent_after(text: &str, end: usize) -> Option<String> {
    let rest = text.get(end..)?;
    let mut chars = rest.char_indices();
    let (_, e) = chars.next()?;
    if !matches!(e, 'e' | 'E') {
        return None;
    }
    let digits = rest[1..]
        .find(|c: char| !(c.is_ascii_digit() || c == '+' || c == '-' || c == '.'))
        .unwrap_or(rest.len() - 1);
    let exponent = &rest[..1 + digits];
    exponent[1..]
        .chars()
        .any(|c| c.is_ascii_digit())
        .then(|| exponent.to_string())
}

/// `text` with a `/` at the start of a line (after blanks) made a space.
pub(super) fn block_delete_off(text: &str) -> String {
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

/// The name of a G-code: `G2`, `G91.1`.
pub(super) fn g_name((major, minor): (u32, u32)) -> String {
    if minor == 0 {
        format!("G{major}")
    } else {
        format!("G{major}.{minor}")
    }
}
