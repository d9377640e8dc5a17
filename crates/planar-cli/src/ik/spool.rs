//! The target file as something that can be read twice: a regular file in
//! place, a pipe spooled to a temporary file, lines limited to
//! [`MAX_LINE`] bytes either way.

use std::fs::File;
use std::io::{BufWriter, Read, Write};
use std::path::{Path, PathBuf};

use planar_kinematics::toml_util::size_text;

use crate::Failure;
use crate::output::Temporary;

/// The longest line of a target file, in bytes (a row is three numbers; 4
/// KiB leaves room for any spacing). A longer line (a 20 MB field, or
/// `/dev/zero`, which never ends a line) is refused naming its line.
pub(super) const MAX_LINE: usize = 4 << 10;

/// The most that is spooled from a pipe, in bytes (1 GiB, some 15 million
/// targets, hours of solving). A regular file is read in place, twice, with
/// no limit but the line length.
pub(super) const SPOOL_LIMIT: u64 = 1 << 30;

/// A line longer than [`MAX_LINE`], found by [`LineLimit`].
#[derive(Debug)]
pub(super) struct LineTooLong {
    pub(super) line: u64,
}

impl std::fmt::Display for LineTooLong {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "line {}: longer than {}, the limit of a target line",
            self.line,
            size_text(MAX_LINE as u64)
        )
    }
}

impl std::error::Error for LineTooLong {}

/// A reader that fails (with [`LineTooLong`]) on a line longer than
/// [`MAX_LINE`] bytes, so that no line is buffered whole beyond it. The
/// bytes before the offending one are read first, so that a reader of
/// lines meets every flaw before it in file order.
pub(super) struct LineLimit<R> {
    inner: R,
    run: usize,
    line: u64,
    /// The line found too long, reported by the next read.
    too_long: Option<u64>,
}

impl<R> LineLimit<R> {
    pub(super) fn new(inner: R) -> LineLimit<R> {
        LineLimit {
            inner,
            run: 0,
            line: 1,
            too_long: None,
        }
    }
}

impl<R: Read> Read for LineLimit<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        if let Some(line) = self.too_long {
            return Err(std::io::Error::new(
                std::io::ErrorKind::InvalidData,
                LineTooLong { line },
            ));
        }
        let n = self.inner.read(buf)?;
        for (i, &b) in buf[..n].iter().enumerate() {
            if b == b'\n' {
                self.line += 1;
                self.run = 0;
            } else {
                self.run += 1;
                if self.run > MAX_LINE {
                    self.too_long = Some(self.line);
                    return if i == 0 { self.read(buf) } else { Ok(i) };
                }
            }
        }
        Ok(n)
    }
}

/// The line-length error inside an I/O error, if that is what it is.
pub(super) fn line_too_long(e: &std::io::Error) -> Option<&LineTooLong> {
    e.get_ref()
        .and_then(|inner| inner.downcast_ref::<LineTooLong>())
}

/// Why spooling stopped.
#[derive(Debug)]
enum SpoolError {
    Read(std::io::Error),
    Write(std::io::Error),
    TooLarge,
}

/// Copies `source` to `sink` through [`LineLimit`], at most `limit` bytes.
fn spool(source: impl Read, sink: &mut impl Write, limit: u64) -> Result<(), SpoolError> {
    let mut source = LineLimit::new(source);
    let mut buf = vec![0u8; 1 << 16];
    let mut total = 0u64;
    loop {
        let n = match source.read(&mut buf) {
            Ok(0) => break,
            Ok(n) => n,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(SpoolError::Read(e)),
        };
        total += n as u64;
        if total > limit {
            return Err(SpoolError::TooLarge);
        }
        sink.write_all(&buf[..n]).map_err(SpoolError::Write)?;
    }
    sink.flush().map_err(SpoolError::Write)
}

/// The target file as a path that can be read twice: the file itself, or,
/// for a pipe (`--targets /dev/stdin`, `<(...)`), a temporary copy of at
/// most [`SPOOL_LIMIT`] bytes in the temporary directory (removed on drop
/// and on SIGINT/SIGTERM), so that memory stays bounded either way.
pub(super) struct Replayable {
    pub(super) path: PathBuf,
    _spool: Option<Temporary>,
}

impl Replayable {
    pub(super) fn new(path: &Path) -> Result<Replayable, Failure> {
        let shown = path.display();
        let meta = std::fs::metadata(path)
            .map_err(|e| Failure::input(format!("{shown}: cannot read file: {e}")))?;
        if meta.is_file() {
            return Ok(Replayable {
                path: path.to_path_buf(),
                _spool: None,
            });
        }
        if meta.is_dir() {
            return Err(Failure::input(format!(
                "{shown}: is a directory, not a CSV file"
            )));
        }
        let source = File::open(path)
            .map_err(|e| Failure::input(format!("{shown}: cannot read file: {e}")))?;
        let name = Temporary::name_in(&std::env::temp_dir(), "planar-ik-targets");
        let (temporary, file) = Temporary::create(name).map_err(|e| {
            Failure::io(format!(
                "{}: cannot spool the targets: {e}",
                std::env::temp_dir().display()
            ))
        })?;
        let mut sink = BufWriter::new(file);
        match spool(source, &mut sink, SPOOL_LIMIT) {
            Ok(()) => {}
            Err(SpoolError::Read(e)) => {
                return Err(Failure::input(match line_too_long(&e) {
                    Some(t) => format!("{shown}: {t}"),
                    None => format!("{shown}: cannot read file: {e}"),
                }));
            }
            Err(SpoolError::Write(e)) => {
                return Err(Failure::io(format!(
                    "{}: cannot spool the targets: {e}",
                    temporary.path().display()
                )));
            }
            Err(SpoolError::TooLarge) => {
                return Err(Failure::input(format!(
                    "{shown}: more than {} of targets from a pipe, the limit of what is spooled (give a regular file instead)",
                    size_text(SPOOL_LIMIT)
                )));
            }
        }
        Ok(Replayable {
            path: temporary.path().to_path_buf(),
            _spool: Some(temporary),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spool_stops_at_its_limit() {
        let rows = "1,2,3\n".repeat(2000);
        let mut sink = Vec::new();
        assert!(matches!(
            spool(rows.as_bytes(), &mut sink, 1024),
            Err(SpoolError::TooLarge)
        ));
        assert!(sink.len() <= 1024);
        let mut sink = Vec::new();
        assert!(spool(rows.as_bytes(), &mut sink, 1 << 20).is_ok());
        assert_eq!(sink, rows.as_bytes());
    }

    #[test]
    fn spool_stops_at_a_long_line() {
        let text = format!("x,y,phi_deg\n1,2,3\n{}\n", "9".repeat(MAX_LINE + 1));
        let mut sink = Vec::new();
        match spool(text.as_bytes(), &mut sink, 1 << 20) {
            Err(SpoolError::Read(e)) => {
                assert_eq!(line_too_long(&e).map(|t| t.line), Some(3));
            }
            other => panic!("{other:?}"),
        }
        // A line of exactly the limit passes.
        let text = format!("{}\n", "9".repeat(MAX_LINE));
        assert!(spool(text.as_bytes(), &mut Vec::new(), 1 << 20).is_ok());
    }
}
