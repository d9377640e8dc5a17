//! The parallel path of `planar ik`: the target file in chunks of whole raw
//! lines, each checked, solved and formatted by one worker thread, the text
//! written in input order by the calling thread.
//!
//! Rows are read as the csv reader reads them (fields split at commas,
//! a line ended by `\n` or `\r\n`, blank lines skipped, the same
//! messages). A line the csv reader would read differently (a `"`, a lone
//! `\r`) or could not read (not UTF-8) is not read here: [`run`] returns
//! `false` before anything is written, and the caller reads the file with
//! the csv reader ([`super::serial`]) instead.
//!
//! Memory stays bounded: a worker takes a chunk only while fewer than
//! [`WINDOW`] chunks per thread wait to be written, and for standard output
//! (which gets nothing before the last row is checked) at most
//! [`BUFFER`] bytes of text wait; past them the workers only check, and a
//! second pass solves the rest.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::{Read, Seek, SeekFrom};
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;
use std::sync::{Condvar, Mutex};

use indicatif::ProgressBar;

use super::spool::{LineTooLong, MAX_LINE};
use super::{BUFFER, Job, header_field, is_blank_field, parse_fields};
use crate::Failure;
use crate::output::Sink;

/// Bytes read per chunk (some 4,000 pose rows).
const BLOCK: usize = 128 << 10;

/// Chunks per worker thread that may be taken ahead of the writer.
const WINDOW: usize = 4;

/// The sizes a run works with (smaller in tests, to cross every border).
#[derive(Debug, Clone, Copy)]
pub(super) struct Sizes {
    /// Bytes read per chunk.
    pub(super) block: usize,
    /// Bytes of text held for standard output before the workers only check.
    pub(super) buffer: usize,
}

impl Default for Sizes {
    fn default() -> Sizes {
        Sizes {
            block: BLOCK,
            buffer: BUFFER,
        }
    }
}

/// Whole lines of the target file.
struct Chunk {
    /// 0-based, in file order.
    index: usize,
    /// File offset of the first byte.
    offset: u64,
    /// The lines, each ended by `\n` but perhaps the file's last.
    bytes: Vec<u8>,
    /// Whether the line after these is longer than [`MAX_LINE`] (reading
    /// stopped there).
    then_too_long: bool,
}

/// Reads a file as [`Chunk`]s of about [`BLOCK`] bytes, never holding
/// more than one line of [`MAX_LINE`] bytes beyond the chunk.
struct Lines {
    file: File,
    /// The start of the next line, read already.
    carry: Vec<u8>,
    /// File offset of `carry`.
    offset: u64,
    index: usize,
    done: bool,
    block: usize,
}

impl Lines {
    /// Opens `path` at byte `offset`, the start of a line.
    fn open(path: &Path, offset: u64, block: usize) -> std::io::Result<Lines> {
        let mut file = File::open(path)?;
        file.seek(SeekFrom::Start(offset))?;
        Ok(Lines {
            file,
            carry: Vec::new(),
            offset,
            index: 0,
            done: false,
            block: block.max(1),
        })
    }

    /// The next chunk; `None` at the end (or after a line too long).
    fn next_chunk(&mut self) -> std::io::Result<Option<Chunk>> {
        if self.done {
            return Ok(None);
        }
        let mut buf = std::mem::take(&mut self.carry);
        loop {
            let old = buf.len();
            buf.resize(old + self.block, 0);
            let n = loop {
                match self.file.read(&mut buf[old..]) {
                    Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
                    Err(e) => {
                        self.done = true;
                        return Err(e);
                    }
                    Ok(n) => break n,
                }
            };
            buf.truncate(old + n);
            if n == 0 {
                self.done = true;
                return Ok((!buf.is_empty()).then(|| self.chunk(buf, false)));
            }
            if let Some(p) = buf[old..].iter().rposition(|&b| b == b'\n') {
                self.carry = buf.split_off(old + p + 1);
                let too_long = self.carry.len() > MAX_LINE;
                self.done = too_long;
                return Ok(Some(self.chunk(buf, too_long)));
            }
            // No line ends in `buf`: it is the start of one line.
            if buf.len() > MAX_LINE {
                self.done = true;
                return Ok(Some(self.chunk(Vec::new(), true)));
            }
        }
    }

    fn chunk(&mut self, bytes: Vec<u8>, then_too_long: bool) -> Chunk {
        let chunk = Chunk {
            index: self.index,
            offset: self.offset,
            bytes,
            then_too_long,
        };
        self.index += 1;
        self.offset += chunk.bytes.len() as u64;
        chunk
    }
}

/// The lines of a chunk: each without its `\n`, and whether it had one.
fn split_lines(bytes: &[u8]) -> impl Iterator<Item = (&[u8], bool)> {
    let mut rest = bytes;
    std::iter::from_fn(move || {
        if rest.is_empty() {
            return None;
        }
        Some(match rest.iter().position(|&b| b == b'\n') {
            Some(p) => {
                let line = &rest[..p];
                rest = &rest[p + 1..];
                (line, true)
            }
            None => (std::mem::take(&mut rest), false),
        })
    })
}

/// What a line is.
enum Line<'a> {
    Blank,
    /// A record: the text of its fields, commas included.
    Record(&'a str),
}

/// Why a line is not read here.
#[derive(Debug, PartialEq)]
enum Flaw {
    /// Longer than [`MAX_LINE`] bytes.
    TooLong,
    /// Read differently by the csv reader: a quote, a lone `\r`, not UTF-8.
    Unusual,
}

/// Classifies one line (without its `\n`).
fn classify(raw: &[u8]) -> Result<Line<'_>, Flaw> {
    if raw.len() > MAX_LINE {
        return Err(Flaw::TooLong);
    }
    let raw = raw.strip_suffix(b"\r").unwrap_or(raw);
    if raw.iter().any(|&b| b == b'"' || b == b'\r') {
        return Err(Flaw::Unusual);
    }
    let text = std::str::from_utf8(raw).map_err(|_| Flaw::Unusual)?;
    if text.is_empty() || (!text.contains(',') && is_blank_field(text)) {
        Ok(Line::Blank)
    } else {
        Ok(Line::Record(text))
    }
}

/// The number of fields of a record and the fields.
fn fields(record: &str) -> (usize, std::str::Split<'_, char>) {
    (
        record.bytes().filter(|&b| b == b',').count() + 1,
        record.split(','),
    )
}

/// A chunk checked (and, `solved`, solved and formatted into `text`).
struct Scanned {
    text: String,
    solved: bool,
    /// Lines ended in the chunk.
    newlines: u64,
}

/// Why a chunk stopped: at its 0-based `line`, the `flaw`.
enum Stop {
    Bad {
        line: u64,
        column: usize,
        message: String,
    },
    Flaw {
        line: u64,
        flaw: Flaw,
    },
}

/// Checks every line of `bytes` and, with `solve`, solves and formats the
/// rows.
fn scan(job: &Job<'_>, bytes: &[u8], solve: bool) -> Result<Scanned, Stop> {
    let mut text = String::new();
    if solve {
        text.reserve(bytes.len() / 32 * (8 + 20 * job.robot.dof()));
    }
    let mut newlines = 0u64;
    let mut buffer = Vec::new();
    for (raw, ended) in split_lines(bytes) {
        let line = newlines;
        match classify(raw).map_err(|flaw| Stop::Flaw { line, flaw })? {
            Line::Blank => {}
            Line::Record(record) => {
                let (count, fields) = fields(record);
                let v = parse_fields(count, fields, job.columns).map_err(|(column, message)| {
                    Stop::Bad {
                        line,
                        column,
                        message,
                    }
                })?;
                if solve {
                    let target = job.target(v);
                    job.solve_into(&target, job.seed.as_deref(), &mut buffer, &mut text);
                }
            }
        }
        newlines += u64::from(ended);
    }
    Ok(Scanned {
        text,
        solved: solve,
        newlines,
    })
}

/// Where a pass's text goes, in input order.
enum Dest<'s> {
    /// Written at once.
    Write(&'s mut Sink),
    /// Held until the pass ends (standard output before the check is done).
    Hold {
        waiting: Vec<String>,
        bytes: usize,
        /// The offset of the first chunk that was only checked.
        resume: Option<u64>,
    },
}

/// How a pass ended.
enum Ended {
    Done,
    /// A line the csv reader must read.
    Unusual,
}

/// What the workers share.
struct Shared<'j> {
    job: &'j Job<'j>,
    feed: Mutex<Feed>,
    /// The index of the next chunk to be written.
    written: Mutex<usize>,
    moved: Condvar,
    /// Cleared once the held text passes `buffer` bytes: the chunks taken
    /// later are only checked.
    solve: AtomicBool,
    stop: AtomicBool,
    window: usize,
    /// [`Sizes::buffer`].
    buffer: usize,
}

/// The chunks not yet taken.
struct Feed {
    first: Option<Chunk>,
    lines: Lines,
}

impl Shared<'_> {
    /// Takes the next chunk and whether to solve it; `None` when there is
    /// none or the pass stopped.
    fn take(&self) -> Option<(Taken, bool)> {
        let (chunk, solve) = {
            let mut feed = self.feed.lock().ok()?;
            if self.stop.load(Ordering::Relaxed) {
                return None;
            }
            let chunk = match feed.first.take() {
                Some(c) => Ok(c),
                None => {
                    let index = feed.lines.index;
                    feed.lines
                        .next_chunk()
                        .map_err(|e| (index, e))
                        .transpose()?
                }
            };
            (chunk, self.solve.load(Ordering::Relaxed))
        };
        if let Ok(c) = &chunk {
            // Wait until the chunk is within the window of the writer.
            let mut written = self.written.lock().ok()?;
            while c.index >= *written + self.window && !self.stop.load(Ordering::Relaxed) {
                written = self.moved.wait(written).ok()?;
            }
        }
        Some((chunk, solve))
    }

    fn halt(&self) {
        self.stop.store(true, Ordering::Relaxed);
        // Under the lock, so that no waiting worker misses it.
        let _guard = self.written.lock();
        self.moved.notify_all();
    }
}

/// A chunk taken, or the error reading chunk `.0`.
type Taken = Result<Chunk, (usize, std::io::Error)>;

/// What a worker sends the writer: chunk `index`, checked, or the error
/// reading it.
struct Done {
    index: usize,
    /// The file offsets of the chunk's first byte and past its last.
    offset: u64,
    end: u64,
    then_too_long: bool,
    scanned: Result<Result<Scanned, Stop>, std::io::Error>,
}

/// One pass over the chunks from `lines` (after `first`), whose first line
/// is line `line` of the file: the workers check (and solve) them, the
/// calling thread hands their text to `dest` in input order.
fn pass(
    job: &Job<'_>,
    lines: Lines,
    first: Option<Chunk>,
    mut line: u64,
    dest: &mut Dest<'_>,
    buffer: usize,
    progress: &ProgressBar,
) -> Result<Ended, Failure> {
    let threads = rayon::current_num_threads().max(1);
    let shared = Shared {
        job,
        feed: Mutex::new(Feed { first, lines }),
        written: Mutex::new(0),
        moved: Condvar::new(),
        solve: AtomicBool::new(true),
        stop: AtomicBool::new(false),
        window: WINDOW * threads,
        buffer,
    };
    let shown = job.shown.display();
    std::thread::scope(|scope| {
        let (sender, done) = mpsc::channel::<Done>();
        for _ in 0..threads {
            let sender = sender.clone();
            let shared = &shared;
            scope.spawn(move || {
                while let Some((chunk, solve)) = shared.take() {
                    let done = match chunk {
                        Ok(c) => Done {
                            index: c.index,
                            offset: c.offset,
                            end: c.offset + c.bytes.len() as u64,
                            then_too_long: c.then_too_long,
                            scanned: Ok(scan(shared.job, &c.bytes, solve)),
                        },
                        Err((index, e)) => Done {
                            index,
                            offset: 0,
                            end: 0,
                            then_too_long: false,
                            scanned: Err(e),
                        },
                    };
                    if sender.send(done).is_err() {
                        break;
                    }
                }
            });
        }
        drop(sender);
        let mut ready: BTreeMap<usize, Done> = BTreeMap::new();
        let mut next = 0usize;
        let result = 'receive: {
            for message in done.iter() {
                ready.insert(message.index, message);
                while let Some(Done {
                    offset,
                    end,
                    then_too_long,
                    scanned,
                    ..
                }) = ready.remove(&next)
                {
                    let scanned = match scanned {
                        Ok(s) => s,
                        Err(e) => {
                            break 'receive Err(Failure::input(format!(
                                "{shown}: cannot read file: {e}"
                            )));
                        }
                    };
                    match scanned {
                        Ok(s) => {
                            line += s.newlines;
                            if let Err(failure) = hand(dest, s, offset, &shared) {
                                break 'receive Err(failure);
                            }
                            if then_too_long {
                                break 'receive Err(Failure::input(format!(
                                    "{shown}: {}",
                                    LineTooLong { line }
                                )));
                            }
                        }
                        Err(Stop::Bad {
                            line: at,
                            column,
                            message,
                        }) => break 'receive Err(job.bad_row(line + at, column, &message)),
                        Err(Stop::Flaw {
                            line: at,
                            flaw: Flaw::TooLong,
                        }) => {
                            break 'receive Err(Failure::input(format!(
                                "{shown}: {}",
                                LineTooLong { line: line + at }
                            )));
                        }
                        Err(Stop::Flaw {
                            flaw: Flaw::Unusual,
                            ..
                        }) => break 'receive Ok(Ended::Unusual),
                    }
                    next += 1;
                    if let Ok(mut written) = shared.written.lock() {
                        *written = next;
                    }
                    shared.moved.notify_all();
                    progress.set_position(end);
                }
            }
            Ok(Ended::Done)
        };
        shared.halt();
        drop(done);
        result
    })
}

/// Hands the text of one checked chunk (at file `offset`) to `dest`.
fn hand(dest: &mut Dest<'_>, s: Scanned, offset: u64, shared: &Shared<'_>) -> Result<(), Failure> {
    match dest {
        Dest::Write(sink) => sink.put(s.text.as_bytes()),
        Dest::Hold {
            waiting,
            bytes,
            resume,
        } => {
            if s.solved {
                *bytes += s.text.len();
                waiting.push(s.text);
                if *bytes > shared.buffer {
                    shared.solve.store(false, Ordering::Relaxed);
                }
            } else if resume.is_none() {
                *resume = Some(offset);
            }
            Ok(())
        }
    }
}

/// The header, found and checked: the first chunk of rows (what follows
/// the header in its chunk) and the line it starts at; `None` for a file
/// the csv reader must read.
fn header(job: &Job<'_>, lines: &mut Lines) -> Result<Option<(Chunk, u64)>, Failure> {
    let shown = job.shown.display();
    let cannot = |e: std::io::Error| Failure::input(format!("{shown}: cannot read file: {e}"));
    let mut line = 1u64;
    loop {
        let Some(chunk) = lines.next_chunk().map_err(cannot)? else {
            return Err(job.bad_header(1, &[]));
        };
        let mut start = 0usize;
        for (raw, ended) in split_lines(&chunk.bytes) {
            match classify(raw) {
                Err(Flaw::TooLong) => {
                    return Err(Failure::input(format!("{shown}: {}", LineTooLong { line })));
                }
                Err(Flaw::Unusual) => return Ok(None),
                Ok(Line::Blank) => {}
                Ok(Line::Record(record)) => {
                    let got: Vec<&str> = record.split(',').map(header_field).collect();
                    if got != job.columns {
                        return Err(job.bad_header(line, &got));
                    }
                    start += raw.len() + usize::from(ended);
                    let rows = Chunk {
                        index: 0,
                        offset: chunk.offset + start as u64,
                        bytes: chunk.bytes[start..].to_vec(),
                        then_too_long: chunk.then_too_long,
                    };
                    lines.index = 1;
                    return Ok(Some((rows, line + u64::from(ended))));
                }
            }
            start += raw.len() + usize::from(ended);
            line += u64::from(ended);
        }
        if chunk.then_too_long {
            return Err(Failure::input(format!("{shown}: {}", LineTooLong { line })));
        }
    }
}

/// Runs `planar ik` on the chunks of the target file at `path` into
/// `sink`; `false` (nothing written) when the file has a line the csv
/// reader must read.
pub(super) fn run(
    job: &Job<'_>,
    path: &Path,
    mut sink: Sink,
    sizes: Sizes,
) -> Result<bool, Failure> {
    let shown = job.shown.display();
    let cannot = |e: std::io::Error| Failure::input(format!("{shown}: cannot read file: {e}"));
    let mut lines = Lines::open(path, 0, sizes.block).map_err(cannot)?;
    let Some((first, line)) = header(job, &mut lines)? else {
        return Ok(false);
    };
    let size = std::fs::metadata(path).map_or(0, |m| m.len());
    let progress = job.progress(size);
    let mut dest = if sink.is_private() {
        sink.put(job.header.as_bytes())?;
        Dest::Write(&mut sink)
    } else {
        Dest::Hold {
            waiting: Vec::new(),
            bytes: 0,
            resume: None,
        }
    };
    if let Ended::Unusual = pass(
        job,
        lines,
        Some(first),
        line,
        &mut dest,
        sizes.buffer,
        &progress,
    )? {
        progress.finish_and_clear();
        return Ok(false);
    }
    if let Dest::Hold {
        waiting, resume, ..
    } = dest
    {
        // The input is valid: write what waited, then solve what was only
        // checked.
        sink.put(job.header.as_bytes())?;
        for text in &waiting {
            sink.put(text.as_bytes())?;
        }
        drop(waiting);
        if let Some(offset) = resume {
            let lines = Lines::open(path, offset, sizes.block).map_err(cannot)?;
            let mut dest = Dest::Write(&mut sink);
            if let Ended::Unusual = pass(job, lines, None, 0, &mut dest, usize::MAX, &progress)? {
                return Err(Failure::input(format!(
                    "{shown}: the file changed while it was read"
                )));
            }
        }
    }
    sink.finish()?;
    progress.finish_and_clear();
    Ok(true)
}
