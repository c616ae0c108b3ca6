//! CSV in and out, streaming: a `csv::Reader` over the input (UTF-8 BOM
//! removed), columns found by name, numbers parsed from bytes, and a buffered
//! writer that formats floats with `ryu` (shortest round-trip).
//!
//! Output fields are numbers and status keywords, which never need quoting,
//! so the writer writes them directly.

use anyhow::{anyhow, bail, Result};
use csv::ByteRecord;
use std::fs::File;
use std::io::{self, BufWriter, Cursor, Read, Write};
use std::path::Path;

const BOM: &[u8] = b"\xEF\xBB\xBF";

/// Whether an error is (caused by) a write to a closed pipe.
pub fn is_broken_pipe(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        c.downcast_ref::<io::Error>()
            .is_some_and(|e| e.kind() == io::ErrorKind::BrokenPipe)
    })
}

/// `None` or `-` is the standard stream.
fn is_std(path: Option<&Path>) -> bool {
    path.is_none_or(|p| p.as_os_str() == "-")
}

/// The name of an input for messages.
pub fn input_name(path: Option<&Path>) -> String {
    match path {
        Some(p) if !is_std(path) => p.display().to_string(),
        _ => "<stdin>".to_string(),
    }
}

/// The name of an output for messages.
pub fn output_name(path: Option<&Path>) -> String {
    match path {
        Some(p) if !is_std(path) => p.display().to_string(),
        _ => "<stdout>".to_string(),
    }
}

/// Opens the input (a file, or standard input) as a CSV reader with a header
/// row; a UTF-8 byte-order mark at the start is dropped.
pub fn reader(path: Option<&Path>) -> Result<csv::Reader<Box<dyn Read>>> {
    let mut raw: Box<dyn Read> = if is_std(path) {
        Box::new(io::stdin().lock())
    } else {
        let name = input_name(path);
        let file = File::open(path.unwrap_or(Path::new("")))
            .map_err(|e| anyhow!("cannot open input `{name}`: {e}"))?;
        Box::new(file)
    };
    // Read up to three bytes to look for the BOM (a pipe may deliver fewer at a time).
    let mut head = [0u8; 3];
    let mut n = 0;
    while n < head.len() {
        match raw.read(&mut head[n..]) {
            Ok(0) => break,
            Ok(k) => n += k,
            Err(e) if e.kind() == io::ErrorKind::Interrupted => {}
            Err(e) => bail!("cannot read input `{}`: {e}", input_name(path)),
        }
    }
    let start = if head[..n] == *BOM { n } else { 0 };
    let prefix = Cursor::new(head[start..n].to_vec());
    Ok(csv::ReaderBuilder::new()
        .has_headers(true)
        .flexible(false)
        .from_reader(Box::new(prefix.chain(raw))))
}

/// Opens the output (a file, or standard output), buffered.
pub fn writer(path: Option<&Path>) -> Result<RowWriter> {
    // Send, so that a writer thread can own it (stdout's lock is taken per
    // 64 KiB flush, not per row).
    let raw: Box<dyn Write + Send> = if is_std(path) {
        Box::new(io::stdout())
    } else {
        let name = output_name(path);
        let file = File::create(path.unwrap_or(Path::new("")))
            .map_err(|e| anyhow!("cannot create output `{name}`: {e}"))?;
        Box::new(file)
    };
    Ok(RowWriter {
        out: BufWriter::with_capacity(64 * 1024, raw),
        ryu: ryu::Buffer::new(),
        at_start: true,
    })
}

/// Turns a CSV reading error into a message naming the file and the line.
pub fn read_error(name: &str, e: csv::Error) -> anyhow::Error {
    let line = e.position().map(csv::Position::line);
    match e.into_kind() {
        csv::ErrorKind::Io(e) => anyhow!("cannot read input `{name}`: {e}"),
        csv::ErrorKind::UnequalLengths {
            pos,
            expected_len,
            len,
        } => {
            let line = pos.as_ref().map(csv::Position::line).or(line).unwrap_or(0);
            anyhow!(
                "{name}, line {line}: the row has {len} field(s) but the header has {expected_len}"
            )
        }
        other => match line {
            Some(line) => anyhow!("{name}, line {line}: malformed CSV: {other:?}"),
            None => anyhow!("{name}: malformed CSV: {other:?}"),
        },
    }
}

/// Finds the required columns in the header by name (surrounding whitespace
/// ignored, case-sensitive). Other columns are ignored.
pub fn find_columns<const N: usize>(
    name: &str,
    header: &ByteRecord,
    wanted: [&str; N],
) -> Result<[usize; N]> {
    if header.is_empty() {
        bail!(
            "{name}: the input is empty; it needs a header row with {}",
            wanted.join(",")
        );
    }
    if std::str::from_utf8(header.as_slice()).is_err() {
        bail!("{name}, line 1: the header is not valid UTF-8");
    }
    let mut found = [None; N];
    for (i, field) in header.iter().enumerate() {
        let field = field.trim_ascii();
        for (slot, w) in found.iter_mut().zip(wanted) {
            if field == w.as_bytes() {
                if slot.is_some() {
                    bail!("{name}, line 1: column `{w}` appears more than once in the header");
                }
                *slot = Some(i);
            }
        }
    }
    let missing: Vec<&str> = wanted
        .iter()
        .zip(&found)
        .filter(|(_, f)| f.is_none())
        .map(|(w, _)| *w)
        .collect();
    if !missing.is_empty() {
        let list = missing
            .iter()
            .map(|m| format!("`{m}`"))
            .collect::<Vec<_>>()
            .join(", ");
        let s = if missing.len() > 1 { "s" } else { "" };
        bail!(
            "{name}, line 1: missing column{s} {list} (the header needs {})",
            wanted.join(",")
        );
    }
    let mut out = [0; N];
    for (o, f) in out.iter_mut().zip(found) {
        *o = f.unwrap_or(0);
    }
    Ok(out)
}

/// Parses a numeric field (surrounding ASCII whitespace allowed). `None` for
/// anything that is not a number; NaN and infinities parse (and are then
/// rejected by the solvers as `invalid`).
#[inline]
pub fn parse_number(field: &[u8]) -> Option<f64> {
    std::str::from_utf8(field.trim_ascii()).ok()?.parse().ok()
}

/// A buffered CSV writer for rows of numbers, empty fields and keywords.
pub struct RowWriter {
    out: BufWriter<Box<dyn Write + Send>>,
    ryu: ryu::Buffer,
    at_start: bool,
}

impl RowWriter {
    fn separator(&mut self) -> io::Result<()> {
        if self.at_start {
            self.at_start = false;
            Ok(())
        } else {
            self.out.write_all(b",")
        }
    }

    /// A field that needs no quoting (a column name, a keyword).
    pub fn text(&mut self, s: &str) -> io::Result<()> {
        self.separator()?;
        self.out.write_all(s.as_bytes())
    }

    /// A number, shortest round-trip (`NaN`, `inf`, `-inf` for non-finite).
    #[inline]
    pub fn number(&mut self, v: f64) -> io::Result<()> {
        self.separator()?;
        let s = self.ryu.format(v);
        self.out.write_all(s.as_bytes())
    }

    /// A number, or an empty field.
    #[inline]
    pub fn maybe(&mut self, v: Option<f64>) -> io::Result<()> {
        match v {
            Some(v) => self.number(v),
            None => self.separator(),
        }
    }

    /// Ends the row.
    pub fn end_row(&mut self) -> io::Result<()> {
        self.at_start = true;
        self.out.write_all(b"\n")
    }

    /// Writes everything buffered.
    pub fn flush(&mut self) -> io::Result<()> {
        self.out.flush()
    }
}
