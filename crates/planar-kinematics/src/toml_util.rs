//! Helpers shared by the project's TOML loaders (robot files here, scene
//! files in `planar-collision`): reading a file within a size limit,
//! one-line syntax errors with line and column, TOML type names for
//! messages, numbers from integers or floats, user values clipped for
//! messages.

use std::io::Read;
use std::path::Path;

use toml::{Table, Value};

/// Why a file could not be read as text within its size limit.
#[non_exhaustive]
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    /// The file could not be opened or read, or is not UTF-8.
    #[error("cannot read file: {0}")]
    Io(#[from] std::io::Error),
    /// The file holds more than `limit` bytes (or never ends, as
    /// `/dev/zero` or a pipe that keeps writing).
    #[error("the file is larger than {}, the limit", size_text(*.limit))]
    TooLarge {
        /// The limit, bytes.
        limit: u64,
    },
}

/// Reads the UTF-8 text of `path`, refusing a file of more than `limit`
/// bytes after reading at most `limit + 1` of them, so that an endless
/// input (`/dev/zero`, a pipe) is refused at once and in bounded memory.
///
/// # Errors
/// [`ReadError::Io`] when the file cannot be read or is not UTF-8;
/// [`ReadError::TooLarge`] beyond `limit` bytes.
pub fn read_to_string_capped(path: &Path, limit: u64) -> Result<String, ReadError> {
    let file = std::fs::File::open(path)?;
    let mut bytes = Vec::new();
    file.take(limit.saturating_add(1)).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(ReadError::TooLarge { limit });
    }
    String::from_utf8(bytes).map_err(|_| {
        ReadError::Io(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            "the file is not UTF-8 text",
        ))
    })
}

/// A size in bytes for messages: `1 MiB`, `4 KiB`, `100 bytes`.
pub fn size_text(bytes: u64) -> String {
    const KIB: u64 = 1024;
    const MIB: u64 = 1024 * KIB;
    const GIB: u64 = 1024 * MIB;
    match bytes {
        b if b >= GIB && b % GIB == 0 => format!("{} GiB", b / GIB),
        b if b >= MIB && b % MIB == 0 => format!("{} MiB", b / MIB),
        b if b >= KIB && b % KIB == 0 => format!("{} KiB", b / KIB),
        b => format!("{b} bytes"),
    }
}

/// Characters of a user's value echoed in a message, at most.
pub const CLIP_CHARS: usize = 60;

/// A user's value for a message: at most [`CLIP_CHARS`] characters, cut
/// with an ellipsis (`…`) when longer, so that a huge bad value does not
/// flood the terminal.
pub fn clip(text: &str) -> String {
    match text.char_indices().nth(CLIP_CHARS) {
        None => text.to_string(),
        Some((end, _)) => format!("{}…", &text[..end]),
    }
}

/// A number for a message, in its shortest form, in exponent notation from
/// 1e15 on (`1e300`, not 301 digits).
pub fn number_text(value: f64) -> String {
    if value.is_finite() && value != 0.0 && !(1e-6..1e15).contains(&value.abs()) {
        format!("{value:e}")
    } else {
        format!("{value}")
    }
}

/// A TOML syntax error, on one line, with its 1-based line and column.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SyntaxError {
    /// 1-based line.
    pub line: usize,
    /// 1-based column (characters).
    pub column: usize,
    /// The parser's message, on one line.
    pub message: String,
}

/// Parses TOML text into a table.
///
/// # Errors
/// [`SyntaxError`] with the line and column of the problem.
pub fn parse_table(text: &str) -> Result<Table, SyntaxError> {
    text.parse::<Table>().map_err(|e| {
        let (line, column) = e
            .span()
            .map(|span| line_column(text, span.start))
            .unwrap_or((1, 1));
        SyntaxError {
            line,
            column,
            message: e.message().trim().replace('\n', " "),
        }
    })
}

/// The 1-based line and column of byte `offset` of `text`.
fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let before = text.get(..offset.min(text.len())).unwrap_or(text);
    let line = before.matches('\n').count() + 1;
    let column = before
        .rfind('\n')
        .map_or(before.chars().count(), |i| before[i + 1..].chars().count())
        + 1;
    (line, column)
}

/// The TOML type of a value, with an article, for messages ("a string").
pub fn type_name(value: &Value) -> &'static str {
    match value {
        Value::String(_) => "a string",
        Value::Integer(_) => "an integer",
        Value::Float(_) => "a float",
        Value::Boolean(_) => "a boolean",
        Value::Datetime(_) => "a datetime",
        Value::Array(_) => "an array",
        Value::Table(_) => "a table",
    }
}

/// A TOML number (integer or float) as f64.
pub fn as_number(value: &Value) -> Option<f64> {
    match value {
        Value::Integer(i) => Some(*i as f64),
        Value::Float(f) => Some(*f),
        _ => None,
    }
}
