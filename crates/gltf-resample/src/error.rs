//! Typed errors of the library.
//!
//! Every error says *which file* and *where in it* (animation, channel, accessor, buffer...),
//! so that the binary can print one line `error: FILE: PLACE: WHAT` and exit 1. The
//! [`ErrorKind`] is the part callers match on; the file and place are context.

use std::fmt;
use std::path::{Path, PathBuf};

/// What went wrong, independent of where.
#[derive(Debug, thiserror::Error)]
pub enum ErrorKind {
    /// Reading or writing a file failed.
    #[error("{0}")]
    Io(#[from] std::io::Error),
    /// The bytes are not a glTF 2.0 document (bad JSON, bad GLB framing).
    #[error("{0}")]
    Format(String),
    /// The document is well-formed but breaks a rule of the glTF specification.
    #[error("{0}")]
    Invalid(String),
    /// The document uses something this tool does not handle.
    #[error("{0}")]
    Unsupported(String),
    /// The chosen method cannot be applied to this channel (for example `hermite` on a
    /// channel without tangents).
    #[error("{0}")]
    Method(String),
    /// The request itself is wrong (for example the output path is the input).
    #[error("{0}")]
    Request(String),
}

/// An error with its file and place.
#[derive(Debug)]
pub struct Error {
    /// The file the error is about, if any.
    pub file: Option<PathBuf>,
    /// Where in it: `animation 0 "Walk", channel 3 (...), accessor 7`.
    pub place: Option<String>,
    /// What went wrong.
    pub kind: ErrorKind,
}

/// A result with this crate's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

impl Error {
    /// An error of `kind`, with no file or place yet.
    pub fn new(kind: ErrorKind) -> Self {
        Error {
            file: None,
            place: None,
            kind,
        }
    }

    /// [`ErrorKind::Format`].
    pub fn format(msg: impl Into<String>) -> Self {
        Self::new(ErrorKind::Format(msg.into()))
    }

    /// [`ErrorKind::Invalid`].
    pub fn invalid(msg: impl Into<String>) -> Self {
        Self::new(ErrorKind::Invalid(msg.into()))
    }

    /// [`ErrorKind::Unsupported`].
    pub fn unsupported(msg: impl Into<String>) -> Self {
        Self::new(ErrorKind::Unsupported(msg.into()))
    }

    /// [`ErrorKind::Method`].
    pub fn method(msg: impl Into<String>) -> Self {
        Self::new(ErrorKind::Method(msg.into()))
    }

    /// [`ErrorKind::Request`].
    pub fn request(msg: impl Into<String>) -> Self {
        Self::new(ErrorKind::Request(msg.into()))
    }

    /// An I/O error on `path`.
    pub fn io(path: &Path, err: std::io::Error) -> Self {
        Self::new(ErrorKind::Io(err)).in_file(path)
    }

    /// Sets the file, unless an inner layer already named a more precise one (an external
    /// `.bin`, say).
    pub fn in_file(mut self, path: &Path) -> Self {
        if self.file.is_none() {
            self.file = Some(path.to_path_buf());
        }
        self
    }

    /// Prefixes a place: `at("animation 0")` on an error at `accessor 3` gives
    /// `animation 0, accessor 3`.
    pub fn at(mut self, place: impl fmt::Display) -> Self {
        self.place = Some(match self.place.take() {
            Some(inner) => format!("{place}, {inner}"),
            None => place.to_string(),
        });
        self
    }
}

impl fmt::Display for Error {
    /// `FILE: PLACE: WHAT` on one line: control characters from names and paths escaped,
    /// and a message longer than 600 characters cut in the middle.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut text = String::new();
        if let Some(file) = &self.file {
            text.push_str(&format!("{}: ", file.display()));
        }
        if let Some(place) = &self.place {
            text.push_str(&format!("{place}: "));
        }
        text.push_str(&self.kind.to_string());
        f.write_str(&printable(&text))
    }
}

/// `text` with every line made [`printable`]: names from the file cannot move the cursor
/// or split a row.
pub(crate) fn printable_lines(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for line in text.split_inclusive('\n') {
        let (body, end) = line.strip_suffix('\n').map_or((line, ""), |b| (b, "\n"));
        out.push_str(&printable(body));
        out.push_str(end);
    }
    out
}

/// The most characters of one message or value the tool prints: past it, the middle is
/// left out (a name or value of megabytes is not worth a terminal's screenfuls).
pub(crate) const MAX_PRINTED: usize = 600;

/// `text` fit for one line of a terminal: control characters (newlines, escapes, carriage
/// returns, ...) shown as escapes (`\n`, `\u{1b}`), so that nothing a file names can move
/// the cursor, split a line or change colours; longer than 600 characters, cut
/// in the middle, saying how much was left out.
pub fn printable(text: &str) -> std::borrow::Cow<'_, str> {
    let long = text.len() > MAX_PRINTED && text.chars().count() > MAX_PRINTED;
    if !long && !text.chars().any(char::is_control) {
        return std::borrow::Cow::Borrowed(text);
    }
    let escape = |out: &mut String, c: char| {
        if c.is_control() {
            out.extend(c.escape_default());
        } else {
            out.push(c);
        }
    };
    let mut out = String::new();
    if long {
        let count = text.chars().count();
        let (head, tail) = (MAX_PRINTED * 2 / 3, MAX_PRINTED / 3);
        text.chars().take(head).for_each(|c| escape(&mut out, c));
        out.push_str(&format!(" [... {} characters ...] ", count - head - tail));
        text.chars()
            .skip(count - tail)
            .for_each(|c| escape(&mut out, c));
    } else {
        text.chars().for_each(|c| escape(&mut out, c));
    }
    std::borrow::Cow::Owned(out)
}

impl std::error::Error for Error {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        self.kind.source()
    }
}

/// Adds a place to the error of a `Result`.
pub(crate) trait Context<T> {
    fn at(self, place: impl fmt::Display) -> Result<T>;
}

impl<T> Context<T> for Result<T> {
    fn at(self, place: impl fmt::Display) -> Result<T> {
        self.map_err(|e| e.at(place))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn display_names_file_and_nested_place() {
        let e = Error::invalid("count 3 does not match input count 4")
            .at("accessor 7")
            .at("animation 0 \"Walk\", channel 2")
            .in_file(Path::new("a.glb"));
        assert_eq!(
            e.to_string(),
            "a.glb: animation 0 \"Walk\", channel 2, accessor 7: count 3 does not match input count 4"
        );
    }
}
