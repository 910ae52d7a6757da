//! The error of reading a `.nl` file: which file, where (line or byte offset), which segment,
//! and what is wrong.

use std::fmt;
use thiserror::Error;

/// Where in a `.nl` file an error was found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Location {
    /// A line of a text file (1-based).
    Line(usize),
    /// A byte offset into a binary file (0-based).
    Offset(usize),
    /// The file as a whole (e.g. a consistency check after all segments were read).
    File,
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Location::Line(l) => write!(f, "line {l}"),
            Location::Offset(o) => write!(f, "byte offset {o}"),
            Location::File => write!(f, "end of file"),
        }
    }
}

/// The class of a `.nl` read error.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorKind {
    /// The file could not be read from disk.
    Io,
    /// The 10-line header is malformed.
    Header,
    /// The file ends in the middle of a segment or an expression.
    Truncated,
    /// A token is not what the format requires there (a non-numeric count, an unknown segment
    /// letter, trailing garbage).
    Token,
    /// A count in the header or a segment does not match what the segments contain.
    Count,
    /// An index (variable, constraint, objective, defined variable) is out of range.
    Index,
    /// An unknown expression opcode.
    Opcode,
    /// A construct the format allows but stride does not solve (integer variables,
    /// complementarity, imported functions, logical constraints, ...).
    Unsupported,
    /// The header asks for more memory than the file could possibly describe.
    TooLarge,
}

/// An error reading a `.nl` file, naming the file, the location, the segment and the fault.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("{file}: {location}: {segment}: {message}")]
pub struct NlError {
    /// The file name (or `<memory>`).
    pub file: String,
    /// Where the fault was found.
    pub location: Location,
    /// The segment being read, e.g. `header line 2` or `segment J (constraint 3)`.
    pub segment: String,
    /// The class of the fault.
    pub kind: ErrorKind,
    /// What is wrong.
    pub message: String,
}

impl NlError {
    /// The error of a file that cannot be read.
    pub fn io(file: &str, reason: impl fmt::Display) -> Self {
        Self {
            file: file.to_string(),
            location: Location::File,
            segment: "file".into(),
            kind: ErrorKind::Io,
            message: format!("cannot read: {reason}"),
        }
    }
}

/// A fault found by a token source before the segment context is attached.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct Fault {
    pub location: Location,
    pub kind: ErrorKind,
    pub message: String,
}

impl Fault {
    pub(crate) fn new(location: Location, kind: ErrorKind, message: impl Into<String>) -> Self {
        Self {
            location,
            kind,
            message: message.into(),
        }
    }
}

pub(crate) type FResult<T> = Result<T, Fault>;
