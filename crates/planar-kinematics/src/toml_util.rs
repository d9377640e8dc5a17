//! Helpers shared by the project's TOML loaders (robot files here, scene
//! files in `planar-collision`): one-line syntax errors with line and
//! column, TOML type names for messages, numbers from integers or floats.

use toml::{Table, Value};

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
