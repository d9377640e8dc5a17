//! The csv reader's path of `planar ik`: one thread checks every row with
//! the csv reader (quoted fields, any line terminator) and feeds them,
//! chunk by chunk, to the worker threads (rayon), which solve and format
//! them. It reads the files the chunks of [`super::chunks`] leave to it and
//! runs `--continuous` (each row seeded by the one before, so one after the
//! other); the messages and the output are those of the chunks.

use std::fs::File;
use std::path::Path;
use std::sync::mpsc::SyncSender;

use planar_ik_projection::Target;
use rayon::prelude::*;

use super::spool::{LineLimit, line_too_long};
use super::{BUFFER, Job, header_field, is_blank_field, parse_fields};
use crate::Failure;
use crate::output::Sink;

/// Targets solved per parallel chunk.
const CHUNK: usize = 8192;

/// Consecutive targets one worker solves and formats into one string.
const RUN: usize = 256;

/// Opens the target file as a CSV reader, lines limited to
/// [`MAX_LINE`](super::spool::MAX_LINE),
/// without a header row (the first non-blank record is the header).
pub(super) fn reader(path: &Path) -> Result<csv::Reader<LineLimit<File>>, Failure> {
    let file = File::open(path)
        .map_err(|e| Failure::input(format!("{}: cannot read file: {e}", path.display())))?;
    // Fields are trimmed in `parse_row`, not by the reader: a trimmed record
    // loses its position, which the error messages need.
    Ok(csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .from_reader(LineLimit::new(file)))
}

/// Whether a record is a blank line: a line of spaces or tabs (the csv
/// reader itself skips empty lines), a lone BOM included.
fn is_blank(record: &csv::StringRecord) -> bool {
    record.len() == 1 && is_blank_field(&record[0])
}

/// Reads the next record that is not blank; `false` at the end.
pub(super) fn next_record(
    rdr: &mut csv::Reader<LineLimit<File>>,
    record: &mut csv::StringRecord,
) -> Result<bool, csv::Error> {
    loop {
        if !rdr.read_record(record)? {
            return Ok(false);
        }
        if !is_blank(record) {
            return Ok(true);
        }
    }
}

/// The message for a reading error of the csv reader.
fn read_failure(shown: &Path, e: &csv::Error, line: impl FnOnce() -> u64) -> Failure {
    if let csv::ErrorKind::Io(io) = e.kind()
        && let Some(t) = line_too_long(io)
    {
        return Failure::input(format!("{}: {t}", shown.display()));
    }
    Failure::input(format!("{}: line {}: {e}", shown.display(), line()))
}

/// The 1-based line of the record that starts reading at byte `offset` of
/// `path`. The csv reader's positions point where it started reading, before
/// any blank lines it skipped, and its line count skips blank lines: count
/// them here (only on an error, so the extra read does not matter).
fn line_of(path: &Path, offset: u64) -> u64 {
    use std::io::{BufRead, BufReader};
    let Ok(file) = File::open(path) else {
        return 0;
    };
    let mut reader = BufReader::new(file);
    // Count the newlines before `offset`, a buffer at a time.
    let mut line = 1u64;
    let mut left = offset;
    while left > 0 {
        let Ok(buf) = reader.fill_buf() else { break };
        if buf.is_empty() {
            break;
        }
        let take = buf.len().min(usize::try_from(left).unwrap_or(usize::MAX));
        line += buf[..take].iter().filter(|&&b| b == b'\n').count() as u64;
        reader.consume(take);
        left -= take as u64;
    }
    // Skip the blank lines before the record.
    while let Ok(buf) = reader.fill_buf() {
        let Some(&b) = buf.first() else { break };
        match b {
            b'\n' => line += 1,
            b'\r' => {}
            _ => break,
        }
        reader.consume(1);
    }
    line
}

/// Checks the header and every row; returns the number of rows. With a
/// `sender`, also sends the rows as targets, chunk by chunk, until the
/// receiver hangs up (then it only checks the rest).
fn validate(
    job: &Job<'_>,
    path: &Path,
    mut sender: Option<SyncSender<Vec<Target>>>,
) -> Result<u64, Failure> {
    let shown_as = job.shown;
    let mut rdr = reader(path)?;
    let mut record = csv::StringRecord::new();
    let line_at = |record: &csv::StringRecord, fallback: u64| {
        record
            .position()
            .map_or(fallback, |p| line_of(path, p.byte()))
    };
    let has_header = next_record(&mut rdr, &mut record).map_err(|e| {
        read_failure(shown_as, &e, || {
            e.position().map_or(1, |p| line_of(path, p.byte()))
        })
    })?;
    let got: Vec<&str> = if has_header {
        record.iter().map(header_field).collect()
    } else {
        Vec::new()
    };
    if got != job.columns {
        let line = if has_header { line_at(&record, 1) } else { 1 };
        return Err(job.bad_header(line, &got));
    }
    let mut rows = 0u64;
    let mut chunk: Vec<Target> = Vec::new();
    loop {
        match next_record(&mut rdr, &mut record) {
            Ok(false) => break,
            Ok(true) => {}
            Err(e) => {
                return Err(read_failure(shown_as, &e, || {
                    e.position().map_or(rows + 2, |p| line_of(path, p.byte()))
                }));
            }
        }
        let v = parse_fields(record.len(), record.iter(), job.columns).map_err(|(col, msg)| {
            // Only on error: find the line of the record's first byte.
            job.bad_row(line_at(&record, rows + 2), col, &msg)
        })?;
        rows += 1;
        if let Some(to) = &sender {
            chunk.push(job.target(v));
            if chunk.len() == CHUNK {
                if to.send(std::mem::take(&mut chunk)).is_err() {
                    sender = None;
                }
                chunk.reserve(CHUNK);
            }
        }
    }
    if let Some(to) = &sender
        && !chunk.is_empty()
    {
        let _ = to.send(chunk);
    }
    Ok(rows)
}

/// Solves and formats `chunk`: in parallel runs, or, `continuous`, each
/// target seeded by the solution before it (`previous`).
fn solve_chunk(
    job: &Job<'_>,
    chunk: &[Target],
    continuous: bool,
    previous: &mut Option<Vec<f64>>,
) -> String {
    let mut text = String::new();
    if continuous {
        let mut buffer = Vec::new();
        for t in chunk {
            if job.solve_into(t, previous.as_deref(), &mut buffer, &mut text) {
                // The answer seeds the next row; the old seed's allocation
                // serves the next answer.
                let seed = previous.get_or_insert_with(Vec::new);
                std::mem::swap(seed, &mut buffer);
            }
        }
        return text;
    }
    let parts: Vec<String> = chunk
        .par_chunks(RUN)
        .map(|run| {
            let mut part = String::with_capacity(run.len() * 96);
            let mut buffer = Vec::new();
            for t in run {
                job.solve_into(t, job.seed.as_deref(), &mut buffer, &mut part);
            }
            part
        })
        .collect();
    for part in &parts {
        text.push_str(part);
    }
    text
}

/// Runs `planar ik` through the csv reader: one pass checks every row (a
/// malformed one is exit 2 before any output) and feeds the rows, chunk by
/// chunk (at most two ahead), to the solvers. An `--out` file gets the
/// text at once (a temporary file until the end); for standard output it
/// waits in memory until the pass has checked the last row; past
/// [`BUFFER`] bytes of it the pass goes on checking alone, and a second
/// pass solves the rows that were not fed. Chunks are written in input
/// order.
pub(super) fn run(
    job: &Job<'_>,
    path: &Path,
    continuous: bool,
    mut sink: Sink,
) -> Result<(), Failure> {
    let mut previous = job.seed.clone();
    let mut waiting: Vec<String> = Vec::new();
    let mut fed = 0u64;
    let private = sink.is_private();
    if private {
        sink.put(job.header.as_bytes())?;
    }
    let total = std::thread::scope(|scope| -> Result<u64, Failure> {
        let (sender, chunks) = std::sync::mpsc::sync_channel::<Vec<Target>>(2);
        let pass = scope.spawn(|| validate(job, path, Some(sender)));
        let mut waiting_bytes = 0usize;
        for chunk in chunks.iter() {
            let text = solve_chunk(job, &chunk, continuous, &mut previous);
            fed += chunk.len() as u64;
            if private {
                sink.put(text.as_bytes())?;
                continue;
            }
            waiting_bytes += text.len();
            waiting.push(text);
            if waiting_bytes > BUFFER {
                // Hang up: the pass checks the rest alone.
                break;
            }
        }
        drop(chunks);
        pass.join()
            .unwrap_or_else(|_| Err(Failure::io("the check of the targets stopped")))
    })?;
    // The input is valid: write what waited, then solve the rows the
    // first pass did not feed.
    if !private {
        sink.put(job.header.as_bytes())?;
        for text in &waiting {
            sink.put(text.as_bytes())?;
        }
    }
    if fed == total {
        return sink.finish();
    }
    let progress = job.progress(std::fs::metadata(path).map_or(0, |m| m.len()));
    let mut rdr = reader(path)?;
    let mut record = csv::StringRecord::new();
    let shown = job.shown.display();
    // The header and the rows already solved.
    for _ in 0..=fed {
        next_record(&mut rdr, &mut record).map_err(|e| Failure::input(format!("{shown}: {e}")))?;
    }
    progress.set_position(record.position().map_or(0, csv::Position::byte));
    let mut chunk = Vec::with_capacity(CHUNK);
    loop {
        chunk.clear();
        while chunk.len() < CHUNK
            && next_record(&mut rdr, &mut record)
                .map_err(|e| Failure::input(format!("{shown}: {e}")))?
        {
            let v = parse_fields(record.len(), record.iter(), job.columns)
                .map_err(|(_, msg)| Failure::input(msg))?;
            chunk.push(job.target(v));
        }
        if chunk.is_empty() {
            break;
        }
        let text = solve_chunk(job, &chunk, continuous, &mut previous);
        sink.put(text.as_bytes())?;
        progress.set_position(record.position().map_or(0, csv::Position::byte));
    }
    sink.finish()?;
    progress.finish_and_clear();
    Ok(())
}
