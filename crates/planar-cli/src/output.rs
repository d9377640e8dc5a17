//! Writing a command's result: to standard output or to `--out FILE`, so
//! that a failed command leaves no partial result behind.
//!
//! * `--out FILE` is written to a temporary file in FILE's directory
//!   (`.NAME.PID.N.tmp`), renamed over FILE only once the whole result is
//!   written and flushed ([`AtomicFile`]): a failure, a full disk or a
//!   signal never leaves a truncated FILE, and never destroys what FILE
//!   held. A FILE that is a device or a pipe (`/dev/null`, a FIFO) is
//!   written directly; a symbolic link is followed and its target replaced.
//! * An `--out` that is one of the command's input files (same device and
//!   inode) is refused (exit 2) before anything is read or written
//!   ([`refuse_overwriting_inputs`]).
//! * Standard output that is closed (`>&-`) is exit 2 before anything is
//!   done ([`check_stdout`]); any write error (`/dev/full`) is exit 2 too,
//!   naming the destination, except a reader that closed its pipe
//!   (`| head`), which ends the command quietly (exit 0): the reader chose
//!   to stop, as `yes | head` does.
//! * Every temporary file (these, and the spool of `ik`'s piped targets) is
//!   registered ([`Temporary`]) and removed on SIGINT, SIGTERM or SIGHUP
//!   before the process ends by that signal. The handler is installed
//!   before any command runs ([`install_signal_cleanup`]), so every command
//!   ends at once on those signals, even where they were inherited ignored
//!   (SIGHUP under `nohup` excepted).

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use crate::{Failure, Outcome};

/// Buffer of every output writer.
const BUFFER: usize = 1 << 16;

/// The temporary files alive now, to remove on a signal.
static TEMPORARY: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn registry() -> std::sync::MutexGuard<'static, Vec<PathBuf>> {
    TEMPORARY
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// Starts, once, the thread that removes the registered temporary files
/// when a terminating signal arrives, then ends the process by that signal
/// (so a shell sees "killed by SIGINT", as without the handler).
///
/// `main` calls it before any command runs, so that every command ends on
/// SIGINT and SIGTERM at once and alike, also where the process inherited
/// them ignored (a background job of a script, `trap '' INT`): `plan`,
/// which writes nothing until its answer, ran to its timeout and wrote it,
/// while `ik` and `workspace` stopped as soon as they had a temporary file.
/// SIGHUP inherited ignored (`nohup`) stays ignored, as `nohup` asks
/// (known on Linux; elsewhere it is caught like the others).
pub(crate) fn install_signal_cleanup() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        #[cfg(unix)]
        {
            use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
            let mut caught = vec![SIGINT, SIGTERM];
            if !inherited_ignored(SIGHUP) {
                caught.push(SIGHUP);
            }
            let Ok(mut signals) = signal_hook::iterator::Signals::new(caught) else {
                return;
            };
            let _ = std::thread::Builder::new()
                .name("planar-signals".into())
                .spawn(move || {
                    if let Some(signal) = signals.forever().next() {
                        // Held to the end: no new temporary file is made, and
                        // no rename completes, after these are removed.
                        let files = registry();
                        for path in files.iter() {
                            let _ = std::fs::remove_file(path);
                        }
                        let _ = signal_hook::low_level::emulate_default_handler(signal);
                        std::process::exit(128 + signal);
                    }
                });
        }
    });
}

/// Whether the process started with `signal` ignored: bit `signal - 1` of
/// the `SigIgn` mask in `/proc/self/status` (read before any handler is
/// installed). Off Linux, `false`.
#[cfg(all(unix, target_os = "linux"))]
fn inherited_ignored(signal: i32) -> bool {
    let Ok(status) = std::fs::read_to_string("/proc/self/status") else {
        return false;
    };
    status
        .lines()
        .find_map(|l| l.strip_prefix("SigIgn:"))
        .and_then(|mask| u64::from_str_radix(mask.trim(), 16).ok())
        .is_some_and(|mask| (1..=64).contains(&signal) && mask >> (signal - 1) & 1 == 1)
}

#[cfg(all(unix, not(target_os = "linux")))]
fn inherited_ignored(_: i32) -> bool {
    false
}

/// A temporary file's path, registered for removal on a signal while this
/// lives; the file is removed on drop unless it was renamed into place.
pub(crate) struct Temporary {
    path: PathBuf,
    armed: bool,
}

impl Temporary {
    /// Registers `path` (before the file is made, so that no signal can
    /// leave it behind) and creates it, new, for writing.
    pub(crate) fn create(path: PathBuf) -> std::io::Result<(Temporary, File)> {
        install_signal_cleanup();
        registry().push(path.clone());
        let temporary = Temporary { path, armed: true };
        let file = std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&temporary.path)?;
        Ok((temporary, file))
    }

    /// A fresh name `.{stem}.{pid}.{n}.tmp` in `dir`.
    pub(crate) fn name_in(dir: &Path, stem: &str) -> PathBuf {
        use std::sync::atomic::{AtomicU64, Ordering};
        static COUNTER: AtomicU64 = AtomicU64::new(0);
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        dir.join(format!(".{stem}.{}.{n}.tmp", std::process::id()))
    }

    pub(crate) fn path(&self) -> &Path {
        &self.path
    }

    /// Renames the file to `target` and forgets it (under the registry's
    /// lock, so that a signal sees it either before or after).
    fn rename_to(&mut self, target: &Path) -> std::io::Result<()> {
        let mut files = registry();
        std::fs::rename(&self.path, target)?;
        files.retain(|p| p != &self.path);
        self.armed = false;
        Ok(())
    }
}

impl Drop for Temporary {
    fn drop(&mut self) {
        if self.armed {
            let mut files = registry();
            let _ = std::fs::remove_file(&self.path);
            files.retain(|p| p != &self.path);
        }
    }
}

/// `--out FILE` written to a temporary file beside FILE and renamed into
/// place by [`AtomicFile::commit`]; dropped without it, the temporary file
/// is removed and FILE is untouched.
pub(crate) struct AtomicFile {
    writer: BufWriter<File>,
    temporary: Temporary,
    target: PathBuf,
}

/// The directory `target` is written in (its temporary file goes there).
fn directory_of(target: &Path) -> PathBuf {
    match target.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// Why the temporary file `temporary` for an output in `dir` could not be
/// created, in the user's terms: the directory is missing, is not a
/// directory, refuses new files (`/proc`, `/sys`), or the system's reason.
fn cannot_create_in(dir: &Path, temporary: &Path, e: &std::io::Error) -> String {
    use std::io::ErrorKind;
    let name = temporary
        .file_name()
        .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
    let shown = if dir == Path::new(".") {
        "the current directory".to_string()
    } else {
        format!("the directory {}", dir.display())
    };
    match std::fs::metadata(dir) {
        Err(m) if m.kind() == ErrorKind::NotFound => format!("{shown} does not exist"),
        Ok(m) if !m.is_dir() => format!("{} is not a directory", dir.display()),
        _ => {
            let why = match e.kind() {
                // The directory exists, yet creating a file in it is "not
                // found": a file system that holds no new files (procfs).
                ErrorKind::NotFound => "does not accept new files",
                ErrorKind::PermissionDenied => "does not let planar create files",
                ErrorKind::ReadOnlyFilesystem => "is on a read-only file system",
                _ => "refuses the temporary file",
            };
            format!(
                "{shown} {why} (creating the temporary file {name} there: {e}); --out writes a temporary file in the output's directory and renames it into place"
            )
        }
    }
}

impl AtomicFile {
    /// Creates the temporary file beside `target`; the error is the reason
    /// in the user's terms ([`cannot_create_in`]).
    fn create(target: PathBuf) -> Result<AtomicFile, String> {
        let dir = directory_of(&target);
        let stem = target
            .file_name()
            .map_or_else(|| "out".into(), |n| n.to_string_lossy().into_owned());
        let name = Temporary::name_in(&dir, &stem);
        let (temporary, file) =
            Temporary::create(name.clone()).map_err(|e| cannot_create_in(&dir, &name, &e))?;
        // Keep an existing file's permissions.
        if let Ok(meta) = std::fs::metadata(&target) {
            let _ = file.set_permissions(meta.permissions());
        }
        Ok(AtomicFile {
            writer: BufWriter::with_capacity(BUFFER, file),
            temporary,
            target,
        })
    }

    fn commit(mut self) -> std::io::Result<()> {
        self.writer.flush()?;
        self.writer.get_ref().sync_data()?;
        self.temporary.rename_to(&self.target)
    }
}

/// The failure for an `--out` file that cannot be written, and why.
fn cannot_write(path: &Path, why: String) -> Failure {
    Failure::io(format!("{}: cannot write output: {why}", path.display()))
}

/// Where a command's output goes, as a writer.
pub(crate) enum Sink {
    /// Standard output (checked open by [`check_stdout`]).
    Stdout(BufWriter<std::io::Stdout>),
    /// A regular `--out` file, written atomically.
    File(AtomicFile),
    /// An `--out` device or pipe, written directly.
    Direct(BufWriter<File>, PathBuf),
}

impl Sink {
    /// Opens the destination: `out`, or standard output.
    pub(crate) fn open(out: Option<&Path>) -> Result<Sink, Failure> {
        let Some(path) = out else {
            return Ok(Sink::Stdout(BufWriter::with_capacity(
                BUFFER,
                std::io::stdout(),
            )));
        };
        let cannot = |e: std::io::Error| {
            Failure::io(format!("{}: cannot write output: {e}", path.display()))
        };
        match std::fs::metadata(path) {
            Ok(meta) if meta.is_dir() => Err(Failure::io(format!(
                "{}: cannot write output: it is a directory",
                path.display()
            ))),
            Ok(meta) if !meta.is_file() => {
                let file = std::fs::OpenOptions::new()
                    .write(true)
                    .open(path)
                    .map_err(cannot)?;
                Ok(Sink::Direct(
                    BufWriter::with_capacity(BUFFER, file),
                    path.to_path_buf(),
                ))
            }
            Ok(_) => {
                // Through a symbolic link to the file it names.
                let target = std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf());
                AtomicFile::create(target)
                    .map(Sink::File)
                    .map_err(|why| cannot_write(path, why))
            }
            Err(_) => AtomicFile::create(path.to_path_buf())
                .map(Sink::File)
                .map_err(|why| cannot_write(path, why)),
        }
    }

    /// Whether nothing written reaches anyone before [`Sink::finish`] (a
    /// temporary file renamed into place then).
    pub(crate) fn is_private(&self) -> bool {
        matches!(self, Sink::File(_))
    }

    /// What the destination is called in messages.
    fn name(&self) -> String {
        match self {
            Sink::Stdout(_) => "standard output".to_string(),
            Sink::File(f) => f.target.display().to_string(),
            Sink::Direct(_, path) => path.display().to_string(),
        }
    }

    /// The failure for a write error: quiet for a reader that closed its
    /// pipe, exit 2 naming the destination otherwise.
    pub(crate) fn failure(&self, e: &std::io::Error) -> Failure {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            Failure::quiet()
        } else {
            Failure::io(format!("{}: cannot write output: {e}", self.name()))
        }
    }

    /// Writes `bytes`, mapping an error to its failure.
    pub(crate) fn put(&mut self, bytes: &[u8]) -> Result<(), Failure> {
        self.write_all(bytes).map_err(|e| self.failure(&e))
    }

    /// Flushes everything and, for a file, renames it into place.
    pub(crate) fn finish(mut self) -> Result<(), Failure> {
        self.flush().map_err(|e| self.failure(&e))?;
        let name = self.name();
        match self {
            Sink::File(f) => f
                .commit()
                .map_err(|e| Failure::io(format!("{name}: cannot write output: {e}"))),
            Sink::Stdout(_) | Sink::Direct(..) => Ok(()),
        }
    }
}

impl Write for Sink {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        match self {
            Sink::Stdout(w) => w.write(buf),
            Sink::File(f) => f.writer.write(buf),
            Sink::Direct(w, _) => w.write(buf),
        }
    }

    fn write_all(&mut self, buf: &[u8]) -> std::io::Result<()> {
        match self {
            Sink::Stdout(w) => w.write_all(buf),
            Sink::File(f) => f.writer.write_all(buf),
            Sink::Direct(w, _) => w.write_all(buf),
        }
    }

    fn flush(&mut self) -> std::io::Result<()> {
        match self {
            Sink::Stdout(w) => w.flush(),
            Sink::File(f) => f.writer.flush(),
            Sink::Direct(w, _) => w.flush(),
        }
    }
}

/// Fails (exit 2) when standard output is closed (`>&-`).
///
/// Rust's runtime reopens a closed standard descriptor on `/dev/null`
/// (read-write) before `main`, so writes to it would vanish with exit 0. On
/// Linux that descriptor is recognised by `/proc/self/fd/1` naming
/// `/dev/null` opened read-write, which a shell's `>/dev/null` (write-only)
/// never is. Elsewhere the check passes.
pub(crate) fn check_stdout() -> Result<(), Failure> {
    if stdout_was_closed() {
        return Err(Failure::io(
            "standard output: cannot write output: it is closed",
        ));
    }
    Ok(())
}

#[cfg(target_os = "linux")]
fn stdout_was_closed() -> bool {
    let Ok(target) = std::fs::read_link("/proc/self/fd/1") else {
        return false;
    };
    if target != Path::new("/dev/null") {
        return false;
    }
    let Ok(info) = std::fs::read_to_string("/proc/self/fdinfo/1") else {
        return false;
    };
    // `flags:\t0100002`, octal; the access mode is the low two bits.
    info.lines()
        .find_map(|l| l.strip_prefix("flags:"))
        .and_then(|f| u32::from_str_radix(f.trim(), 8).ok())
        .is_some_and(|flags| flags & 0o3 == 0o2)
}

#[cfg(not(target_os = "linux"))]
fn stdout_was_closed() -> bool {
    false
}

/// Refuses (exit 2) an `--out` that is one of `inputs`, the same file by
/// device and inode (or by canonical path off Unix), so that the output
/// never replaces what the command reads. Devices and pipes are never
/// refused (`--targets /dev/stdin --out /dev/stdout` on one terminal).
pub(crate) fn refuse_overwriting_inputs(
    out: Option<&Path>,
    inputs: &[&Path],
) -> Result<(), Failure> {
    let Some(out) = out else { return Ok(()) };
    let Ok(out_meta) = std::fs::metadata(out) else {
        return Ok(());
    };
    if !out_meta.is_file() {
        return Ok(());
    }
    for input in inputs {
        let Ok(meta) = std::fs::metadata(input) else {
            continue;
        };
        if meta.is_file() && same_file(out, &out_meta, input, &meta) {
            return Err(Failure::input(format!(
                "{}: the output file is the input file {}; it would be overwritten (write the output to another file)",
                out.display(),
                input.display()
            )));
        }
    }
    Ok(())
}

#[cfg(unix)]
fn same_file(_: &Path, a: &std::fs::Metadata, _: &Path, b: &std::fs::Metadata) -> bool {
    use std::os::unix::fs::MetadataExt;
    a.dev() == b.dev() && a.ino() == b.ino()
}

#[cfg(not(unix))]
fn same_file(a: &Path, _: &std::fs::Metadata, b: &Path, _: &std::fs::Metadata) -> bool {
    matches!(
        (std::fs::canonicalize(a), std::fs::canonicalize(b)),
        (Ok(x), Ok(y)) if x == y
    )
}

/// Writes the outcome's text and hands back its exit code.
pub(crate) fn emit(out: Option<&Path>, outcome: Outcome) -> Result<u8, Failure> {
    let Some(text) = outcome.text else {
        return Ok(outcome.code);
    };
    let mut sink = Sink::open(out)?;
    sink.put(text.as_bytes())?;
    sink.finish()?;
    Ok(outcome.code)
}

/// Writes `text` to `path` atomically (temporary file, then rename).
pub(crate) fn write_file(path: &Path, text: &str) -> Result<(), Failure> {
    emit(Some(path), Outcome::ok(text.to_string())).map(|_| ())
}

/// Formats a number for text output with `digits` decimals, without `-0`.
pub(crate) fn fixed(value: f64, digits: usize) -> String {
    let s = format!("{value:.digits$}");
    if s.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        s.trim_start_matches('-').to_string()
    } else {
        s
    }
}

/// Formats a number in its shortest form after rounding to 1e-9 (so that
/// degrees converted back from radians print as given: `-90`, `0.7`).
pub(crate) fn short(value: f64) -> String {
    if !value.is_finite() || value.abs() >= 1e15 {
        return format!("{value:e}");
    }
    let rounded = (value * 1e9).round() / 1e9;
    if rounded == 0.0 {
        "0".to_string()
    } else {
        format!("{rounded}")
    }
}
