//! The row loop shared by `ik` and `fk`: three numeric input columns, three
//! echoed input fields plus four result fields and a status per output row,
//! one output row per input row, in order, in constant memory.

use crate::csv_io::{self, RowWriter};
use anyhow::{bail, Result};
use csv::ByteRecord;
use std::io::{self, Write};
use std::path::Path;
use std::process::ExitCode;

/// Where to read and write, and the angle unit.
pub struct Io<'a> {
    /// Input file; `None` or `-` for standard input.
    pub input: Option<&'a Path>,
    /// Output file; `None` or `-` for standard output.
    pub output: Option<&'a Path>,
    /// Angles in degrees on input and output.
    pub degrees: bool,
    /// Pass the input's other columns through, after `status`.
    pub keep_columns: bool,
}

/// What one command reads and writes.
pub struct Columns {
    /// The three input columns, looked up by name and echoed first.
    pub input: [&'static str; 3],
    /// The four result columns.
    pub output: [&'static str; 4],
}

/// Per-status counts and the first failing line.
#[derive(Default)]
struct Stats {
    rows: u64,
    /// Counts per failure keyword; a handful of entries at most.
    failures: Vec<(&'static str, u64)>,
    first_failure: Option<u64>,
}

impl Stats {
    fn fail(&mut self, status: &'static str, line: u64) {
        self.first_failure.get_or_insert(line);
        match self.failures.iter_mut().find(|(s, _)| *s == status) {
            Some((_, n)) => *n += 1,
            None => self.failures.push((status, 1)),
        }
    }

    fn code(&self) -> ExitCode {
        if self.failures.is_empty() {
            ExitCode::SUCCESS
        } else {
            ExitCode::from(1)
        }
    }

    fn report(&self, input: &str) {
        let Some(line) = self.first_failure else {
            return;
        };
        let failed: u64 = self.failures.iter().map(|(_, n)| n).sum();
        let counts = self
            .failures
            .iter()
            .map(|(s, n)| format!("{n} {s}"))
            .collect::<Vec<_>>()
            .join(", ");
        let _ = writeln!(
            io::stderr(),
            "error: {failed} of {} rows not ok ({} ok, {counts}); first failing row: {input}, line {line}",
            self.rows,
            self.rows - failed,
        );
    }
}

/// Reads the input, calls `solve` on each row's three numbers (NaN for a
/// field that is not a number) and writes the results. `solve` returns the
/// four result values or the status keyword of the failure.
///
/// Two threads: this one reads, parses and solves, in order (a path's
/// continuation stays sequential); a second one formats and writes. Rows
/// travel between them in blocks that are recycled, so memory stays
/// constant and nothing is allocated per row.
///
/// Exit code 0 when every row is ok, 1 otherwise (with a summary on
/// stderr). Malformed CSV and I/O errors are `Err` (exit 2). A closed output
/// pipe ends the loop quietly with the status so far.
pub fn run<F>(io: &Io<'_>, columns: &Columns, mut solve: F) -> Result<ExitCode>
where
    F: FnMut([f64; 3]) -> Result<[f64; 4], &'static str>,
{
    run_blocks(io, columns, |inputs, results| {
        for (result, &input) in results.iter_mut().zip(inputs) {
            *result = solve(input);
        }
    })
}

/// The result of a row, as `solve` gives it.
pub type RowResult = Result<[f64; 4], &'static str>;

/// [`run`] with a solver of whole blocks of rows at once (up to 4096, in
/// input order): `solve` fills the results of a block's inputs (rows whose
/// results do not depend on each other can be solved together, e.g. by
/// `axisym::batch::ik`).
pub fn run_blocks<F>(io: &Io<'_>, columns: &Columns, mut solve: F) -> Result<ExitCode>
where
    F: FnMut(&[[f64; 3]], &mut [RowResult]),
{
    /// The row's fields, its result, and where its kept columns end in the
    /// block's `extra` bytes.
    type Row = ([Option<f64>; 3], RowResult, usize);
    /// A block of rows, with the kept columns of all its rows.
    #[derive(Default)]
    struct Block {
        rows: Vec<Row>,
        extra: Vec<u8>,
    }
    const BLOCK: usize = 4096;
    let in_name = csv_io::input_name(io.input);
    let out_name = csv_io::output_name(io.output);
    let input = open_input(io, &in_name, &out_name, columns.input)?;
    let (mut reader, index, line_numbers) = (input.reader, input.index, input.lines);
    let mut out = csv_io::writer(io.output)?;
    let mut stats = Stats::default();
    let mut bad = csv_io::BadCells::new(&in_name, named(columns.input, index));
    let (full_tx, full_rx) = std::sync::mpsc::sync_channel::<Block>(2);
    let (empty_tx, empty_rx) = std::sync::mpsc::channel::<Block>();
    for _ in 0..3 {
        let _ = empty_tx.send(Block {
            rows: Vec::with_capacity(BLOCK),
            extra: Vec::new(),
        });
    }
    let kept_header = input.kept_header;
    let kept = input.kept;
    let (read_result, write_result) = std::thread::scope(|scope| {
        let writer = scope.spawn(move || -> io::Result<()> {
            for name in columns.input.iter().chain(&columns.output) {
                out.text(name)?;
            }
            out.text("status")?;
            out.set_suffix(&kept_header);
            out.end_row()?;
            for mut block in full_rx {
                let mut start = 0;
                for &(fields, result, end) in &block.rows {
                    out.set_suffix(&block.extra[start..end]);
                    start = end;
                    write_row(&mut out, fields, result)?;
                }
                block.rows.clear();
                block.extra.clear();
                // the reader may have stopped already
                let _ = empty_tx.send(block);
            }
            out.flush()
        });
        let read = (|| -> Result<()> {
            let mut record = ByteRecord::new();
            let mut block = empty_rx.recv().unwrap_or_default();
            // the block's inputs, results and line numbers, solved together
            let mut inputs: Vec<[f64; 3]> = Vec::with_capacity(BLOCK);
            let mut results: Vec<RowResult> = Vec::with_capacity(BLOCK);
            let mut lines: Vec<u64> = Vec::with_capacity(BLOCK);
            let mut flush = |block: &mut Block,
                             inputs: &mut Vec<[f64; 3]>,
                             results: &mut Vec<RowResult>,
                             lines: &mut Vec<u64>| {
                results.clear();
                results.resize(inputs.len(), Err("not-solved"));
                solve(inputs, results);
                for ((row, result), &line) in
                    block.rows.iter_mut().zip(results.iter()).zip(lines.iter())
                {
                    row.1 = *result;
                    stats.rows += 1;
                    if let Err(status) = result {
                        stats.fail(status, line);
                    }
                }
                inputs.clear();
                lines.clear();
            };
            loop {
                let more = reader
                    .read_byte_record(&mut record)
                    .map_err(|e| csv_io::read_error(&in_name, e));
                let more = match more {
                    Ok(more) => more,
                    Err(e) => {
                        // keep the rows solved so far
                        flush(&mut block, &mut inputs, &mut results, &mut lines);
                        let _ = full_tx.send(block);
                        return Err(e);
                    }
                };
                if more {
                    let line = line_numbers.of(&record);
                    if std::str::from_utf8(record.as_slice()).is_err() {
                        flush(&mut block, &mut inputs, &mut results, &mut lines);
                        let _ = full_tx.send(block);
                        bail!("{in_name}, line {line}: the row is not valid UTF-8");
                    }
                    let fields = index.map(|i| record.get(i).and_then(csv_io::parse_number));
                    bad.check(line, &record, &fields);
                    inputs.push(fields.map(csv_io::solver_value));
                    lines.push(line);
                    for &i in &kept {
                        csv_io::push_field(&mut block.extra, record.get(i).unwrap_or_default());
                    }
                    block
                        .rows
                        .push((fields, Err("not-solved"), block.extra.len()));
                }
                if block.rows.len() == BLOCK || (!more && !block.rows.is_empty()) {
                    flush(&mut block, &mut inputs, &mut results, &mut lines);
                    if full_tx.send(block).is_err() {
                        // the writer stopped on an error: it reports it
                        return Ok(());
                    }
                    block = empty_rx.recv().unwrap_or_default();
                }
                if !more {
                    return Ok(());
                }
            }
        })();
        drop(full_tx);
        let written = writer
            .join()
            .unwrap_or_else(|_| Err(io::Error::other("the output thread panicked")));
        (read, written)
    });
    let write_result = write_result
        .map_err(|e| anyhow::Error::new(e).context(format!("cannot write `{out_name}`")));
    match (read_result, write_result) {
        (Ok(()), Ok(())) => {
            bad.finish();
            stats.report(&in_name);
            Ok(stats.code())
        }
        (_, Err(e)) if csv_io::is_broken_pipe(&e) => Ok(stats.code()),
        (Err(e), _) | (Ok(()), Err(e)) => Err(e),
    }
}

/// The CSV reader of the input.
type InputReader = csv::Reader<Box<dyn std::io::Read>>;

/// An opened input: its reader, the numeric columns, and the columns kept
/// (`--keep-columns`) with their header, CSV-encoded.
struct Input {
    reader: InputReader,
    lines: csv_io::Lines,
    index: [usize; 3],
    kept: Vec<usize>,
    kept_header: Vec<u8>,
}

/// The numeric columns' names with their indexes.
fn named(names: [&'static str; 3], index: [usize; 3]) -> [(&'static str, usize); 3] {
    [0, 1, 2].map(|k| (names[k], index[k]))
}

/// Opens the input, reads its header and finds the columns; refuses an
/// output that is the input file.
fn open_input(
    io: &Io<'_>,
    in_name: &str,
    out_name: &str,
    input: [&'static str; 3],
) -> Result<Input> {
    let (mut reader, lines) = csv_io::reader_with_lines(io.input)?;
    let header_record = reader
        .byte_headers()
        .map_err(|e| csv_io::read_error(in_name, e))?
        .clone();
    let index = csv_io::find_columns(in_name, &header_record, input)?;
    if let (Some(i), Some(o)) = (io.input, io.output) {
        if let (Ok(a), Ok(b)) = (std::fs::canonicalize(i), std::fs::canonicalize(o)) {
            if a == b {
                bail!(
                    "the output `{out_name}` is the input file; writing it would destroy the input"
                );
            }
        }
    }
    let kept = if io.keep_columns {
        csv_io::other_columns(&header_record, &index)
    } else {
        Vec::new()
    };
    let mut kept_header = Vec::new();
    for &i in &kept {
        csv_io::push_field(&mut kept_header, header_record[i].trim_ascii());
    }
    Ok(Input {
        reader,
        lines,
        index,
        kept,
        kept_header,
    })
}

/// The general row loop: reads the three `input` columns of every row and
/// calls `rows(fields, values, out)`, which writes one or more output rows
/// (under `header`) and returns `Ok(())` or the failure's status keyword for
/// the summary. Exit codes and error handling as [`run`].
pub fn run_rows<F>(
    io: &Io<'_>,
    input: [&'static str; 3],
    header: &[&str],
    mut rows: F,
) -> Result<ExitCode>
where
    F: FnMut([Option<f64>; 3], [f64; 3], &mut RowWriter) -> io::Result<Result<(), &'static str>>,
{
    let in_name = csv_io::input_name(io.input);
    let out_name = csv_io::output_name(io.output);
    let opened = open_input(io, &in_name, &out_name, input)?;
    let (mut reader, index) = (opened.reader, opened.index);
    let mut out = csv_io::writer(io.output)?;
    let mut stats = Stats::default();
    let mut bad = csv_io::BadCells::new(&in_name, named(input, index));
    let mut suffix = Vec::new();

    // Keep the io::Error as the source: a closed pipe is recognised by its kind.
    let write_error =
        |e: io::Error| anyhow::Error::new(e).context(format!("cannot write `{out_name}`"));
    let result = (|| -> Result<()> {
        for name in header {
            out.text(name).map_err(write_error)?;
        }
        out.set_suffix(&opened.kept_header);
        out.end_row().map_err(write_error)?;
        let mut record = ByteRecord::new();
        while reader
            .read_byte_record(&mut record)
            .map_err(|e| csv_io::read_error(&in_name, e))?
        {
            let line = opened.lines.of(&record);
            if std::str::from_utf8(record.as_slice()).is_err() {
                bail!("{in_name}, line {line}: the row is not valid UTF-8");
            }
            let fields = index.map(|i| record.get(i).and_then(csv_io::parse_number));
            bad.check(line, &record, &fields);
            if !opened.kept.is_empty() {
                suffix.clear();
                for &i in &opened.kept {
                    csv_io::push_field(&mut suffix, record.get(i).unwrap_or_default());
                }
                out.set_suffix(&suffix);
            }
            let values = fields.map(csv_io::solver_value);
            stats.rows += 1;
            if let Err(status) = rows(fields, values, &mut out).map_err(write_error)? {
                stats.fail(status, line);
            }
        }
        out.flush().map_err(write_error)
    })();
    match result {
        Ok(()) => {
            bad.finish();
            stats.report(&in_name);
            Ok(stats.code())
        }
        Err(e) if csv_io::is_broken_pipe(&e) => Ok(stats.code()),
        Err(e) => {
            // Keep the rows solved so far; the error decides the exit code.
            let _ = out.flush();
            Err(e)
        }
    }
}

#[inline]
fn write_row(
    out: &mut RowWriter,
    fields: [Option<f64>; 3],
    result: Result<[f64; 4], &'static str>,
) -> io::Result<()> {
    for v in fields {
        out.maybe(v)?;
    }
    match result {
        Ok(values) => {
            for v in values {
                out.number(v)?;
            }
            out.text("ok")?;
        }
        Err(status) => {
            for _ in 0..4 {
                out.maybe(None)?;
            }
            out.text(status)?;
        }
    }
    out.end_row()
}
