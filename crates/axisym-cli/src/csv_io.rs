//! CSV in and out, streaming: a `csv::Reader` over the input (UTF-8 BOM
//! removed), columns found by name, numbers parsed from bytes, and a buffered
//! writer that formats floats with `ryu` (shortest round-trip).
//!
//! Output fields are numbers and status keywords, which never need quoting,
//! so the writer writes them directly.

use anyhow::{anyhow, bail, Result};
use csv::ByteRecord;
use std::cell::RefCell;
use std::collections::VecDeque;
use std::fs::File;
use std::io::{self, BufWriter, Cursor, Read, Write};
use std::path::Path;
use std::rc::Rc;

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

/// The file's line numbers of records, from their byte offsets: the
/// newlines read so far that the records have not passed yet (at most a
/// read buffer's worth), and how many they passed. The CSV reader's own
/// line count skips blank lines.
#[derive(Clone, Default)]
pub struct Lines(Rc<RefCell<LineState>>);

#[derive(Default)]
struct LineState {
    read: u64,
    /// Line terminators not passed yet: where each starts (its `\r` for
    /// `\r\n`) and where the next line starts.
    ahead: VecDeque<(u64, u64)>,
    passed: u64,
    /// Offset of a `\r` just read, which may start a `\r\n`.
    cr: Option<u64>,
}

impl Lines {
    /// The line (from 1) of a record starting at offset `byte` (blank lines
    /// at its start, which the CSV reader skips as part of it, passed);
    /// offsets must not decrease from one call to the next.
    pub fn line_of(&self, byte: u64) -> u64 {
        let mut state = self.0.borrow_mut();
        let mut byte = byte;
        while let Some(&(start, end)) = state.ahead.front() {
            if start < byte {
                state.ahead.pop_front();
                state.passed += 1;
                // the `\n` of a `\r\n` the reader ended the last record on
                byte = byte.max(end);
            } else if start == byte {
                // a blank line before the record
                state.ahead.pop_front();
                state.passed += 1;
                byte = end;
            } else {
                break;
            }
        }
        state.passed + 1
    }

    /// The line of a record.
    pub fn of(&self, record: &ByteRecord) -> u64 {
        record.position().map_or(0, |p| self.line_of(p.byte()))
    }
}

/// A reader that notes where the newlines are, for [`Lines`].
struct Counting {
    inner: Box<dyn Read>,
    lines: Lines,
}

impl Read for Counting {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        let n = self.inner.read(buf)?;
        let mut state = self.lines.0.borrow_mut();
        let base = state.read;
        for (i, &b) in buf[..n].iter().enumerate() {
            let at = base + i as u64;
            match b {
                b'\n' => {
                    let start = match state.cr {
                        Some(cr) if cr + 1 == at => cr,
                        _ => at,
                    };
                    state.ahead.push_back((start, at + 1));
                    state.cr = None;
                }
                b'\r' => state.cr = Some(at),
                _ => state.cr = None,
            }
        }
        state.read += n as u64;
        Ok(n)
    }
}

/// [`reader`], with the file's line numbers of its records.
pub fn reader_with_lines(path: Option<&Path>) -> Result<(csv::Reader<Box<dyn Read>>, Lines)> {
    let lines = Lines::default();
    let raw = open_raw(path)?;
    let counting: Box<dyn Read> = Box::new(Counting {
        inner: raw,
        lines: lines.clone(),
    });
    Ok((csv_reader(counting), lines))
}

/// Opens the input (a file, or standard input) as a CSV reader with a header
/// row; a UTF-8 byte-order mark at the start is dropped.
pub fn reader(path: Option<&Path>) -> Result<csv::Reader<Box<dyn Read>>> {
    Ok(csv_reader(open_raw(path)?))
}

fn csv_reader(raw: Box<dyn Read>) -> csv::Reader<Box<dyn Read>> {
    csv::ReaderBuilder::new()
        .has_headers(true)
        .flexible(false)
        .from_reader(raw)
}

/// The input's bytes, without a UTF-8 byte-order mark at the start.
fn open_raw(path: Option<&Path>) -> Result<Box<dyn Read>> {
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
    Ok(Box::new(prefix.chain(raw)))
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
        suffix: Vec::new(),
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
/// ignored, ASCII case ignored: `X` is `x`). Other columns are ignored here
/// ([`other_columns`] lists them, for `--keep-columns`).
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
            if field.eq_ignore_ascii_case(w.as_bytes()) {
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

/// The columns of a header that are none of `found`, in order.
pub fn other_columns(header: &ByteRecord, found: &[usize]) -> Vec<usize> {
    (0..header.len()).filter(|i| !found.contains(i)).collect()
}

/// Appends `,field` to `buf`, quoted as CSV where it needs it.
pub fn push_field(buf: &mut Vec<u8>, field: &[u8]) {
    buf.push(b',');
    if field
        .iter()
        .any(|b| matches!(b, b',' | b'"' | b'\n' | b'\r'))
    {
        buf.push(b'"');
        for &b in field {
            if b == b'"' {
                buf.push(b'"');
            }
            buf.push(b);
        }
        buf.push(b'"');
    } else {
        buf.extend_from_slice(field);
    }
}

/// Names the numeric cells of a row that are not numbers on standard error
/// (file, line, column and its name), the first [`Self::LIMIT`] of them,
/// then how many more at the end: the row itself still goes out, `invalid`.
pub struct BadCells<'a> {
    name: &'a str,
    columns: [(&'static str, usize); 3],
    count: u64,
}

impl<'a> BadCells<'a> {
    /// Cells named one by one; the rest are counted.
    pub const LIMIT: u64 = 10;

    /// For the input `name` and its three numeric columns (names, indexes).
    pub fn new(name: &'a str, columns: [(&'static str, usize); 3]) -> Self {
        BadCells {
            name,
            columns,
            count: 0,
        }
    }

    /// Checks a row (at `line`) whose parsed cells are `fields`: a cell
    /// that is not a number, or a finite number beyond [`MAX_MAGNITUDE`].
    pub fn check(&mut self, line: u64, record: &ByteRecord, fields: &[Option<f64>; 3]) {
        for ((column, index), value) in self.columns.iter().zip(fields) {
            let too_large = value.is_some_and(|v| v.is_finite() && v.abs() > MAX_MAGNITUDE);
            if value.is_some() && !too_large {
                continue;
            }
            self.count += 1;
            if self.count > Self::LIMIT {
                continue;
            }
            let cell = record.get(*index).unwrap_or_default();
            let what = if too_large {
                format!(
                    "`{}` is out of range (a length or angle of at most {MAX_MAGNITUDE:e} in \
                     magnitude, m or rad, as the API takes)",
                    String::from_utf8_lossy(cell).trim()
                )
            } else if cell.trim_ascii().is_empty() {
                "is empty".to_string()
            } else {
                format!("`{}` is not a number", String::from_utf8_lossy(cell))
            };
            let _ = writeln!(
                io::stderr(),
                "error: {}, line {line}, column {} (`{column}`): {what}; the row goes out `invalid`",
                self.name,
                index + 1
            );
        }
    }

    /// Reports the cells not named one by one.
    pub fn finish(&self) {
        if self.count > Self::LIMIT {
            let _ = writeln!(
                io::stderr(),
                "error: {}: {} more cells are not numbers (not listed)",
                self.name,
                self.count - Self::LIMIT
            );
        }
    }
}

/// The largest magnitude of a pose's coordinate (m) or a joint reading
/// (rad) the solvers are given, as the server's API (`MAX_MAGNITUDE` there):
/// far beyond any robot, small enough that the angle keeps its meaning
/// (at 1e308 rad a turn is below the rounding). A larger cell goes out
/// `invalid`, named on standard error by [`BadCells`].
pub const MAX_MAGNITUDE: f64 = 1e6;

/// The value a solver gets for a parsed cell: NaN (the row goes out
/// `invalid`) for a cell that is not a number or beyond [`MAX_MAGNITUDE`].
#[inline]
pub fn solver_value(v: Option<f64>) -> f64 {
    match v {
        Some(v) if !(v.abs() > MAX_MAGNITUDE) => v,
        _ => f64::NAN,
    }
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
    /// Written at the end of every row (`--keep-columns`: the input row's
    /// other fields, each with its leading comma).
    suffix: Vec<u8>,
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

    /// Sets what every row ends with until it is set again (CSV fields, each
    /// with its leading comma, as [`push_field`] writes them).
    pub fn set_suffix(&mut self, suffix: &[u8]) {
        self.suffix.clear();
        self.suffix.extend_from_slice(suffix);
    }

    /// Ends the row.
    pub fn end_row(&mut self) -> io::Result<()> {
        self.at_start = true;
        self.out.write_all(&self.suffix)?;
        self.out.write_all(b"\n")
    }

    /// Writes everything buffered.
    pub fn flush(&mut self) -> io::Result<()> {
        self.out.flush()
    }
}
