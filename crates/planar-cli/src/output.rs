//! Writing a command's result: to standard output or to `--out FILE`, all at
//! once, so that a failed command leaves no partial result behind.

use std::io::Write;
use std::path::Path;

use crate::{Failure, Outcome};

/// Writes the outcome's text and hands back its exit code.
pub(crate) fn emit(out: Option<&Path>, outcome: Outcome) -> Result<u8, Failure> {
    let Some(text) = outcome.text else {
        return Ok(outcome.code);
    };
    match out {
        Some(path) => std::fs::write(path, &text)
            .map_err(|e| Failure::io(format!("{}: cannot write output: {e}", path.display())))?,
        None => {
            let mut stdout = std::io::stdout().lock();
            match stdout
                .write_all(text.as_bytes())
                .and_then(|()| stdout.flush())
            {
                Ok(()) => {}
                // A closed pipe (`planar ... | head`) is not an error.
                Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => {}
                Err(e) => return Err(Failure::io(format!("cannot write output: {e}"))),
            }
        }
    }
    Ok(outcome.code)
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
