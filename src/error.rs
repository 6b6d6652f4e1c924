//! The one error type of the library: every variant carries the offending value and where it
//! came from, so that the command line can print a message that names it.

use std::fmt;
use std::path::PathBuf;

use crate::design::Param;

/// Where a design value came from, so that an error can point back at it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Origin {
    /// The embedded default design (the finger of the paper's Fig. 5).
    Default,
    /// A line of a TOML design file.
    File {
        /// The design file.
        path: PathBuf,
        /// 1-based line of the key.
        line: usize,
    },
    /// A `--set KEY=VALUE` argument, as typed.
    Set {
        /// The whole argument.
        arg: String,
    },
    /// Set by a program through the library (a sweep, a preset).
    Program,
    /// A per-finger override such as `--left-set KEY=VALUE`, as typed.
    Flag {
        /// The flag, e.g. `--left-set`.
        flag: String,
        /// The whole argument.
        arg: String,
    },
}

impl fmt::Display for Origin {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Origin::Default => write!(f, "the default design"),
            Origin::File { path, line } => write!(f, "{}:{line}", path.display()),
            Origin::Set { arg } => write!(f, "--set {arg}"),
            Origin::Program => write!(f, "a program-set value"),
            Origin::Flag { flag, arg } => write!(f, "{flag} {arg}"),
        }
    }
}

/// Everything that can go wrong on user data. The library never panics on user data; it returns
/// one of these instead, and the binary maps every variant to exit code 2.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The design file could not be read.
    #[error("cannot read design file {}: {source}", path.display())]
    ReadFile {
        /// The file.
        path: PathBuf,
        /// What the operating system said.
        source: std::io::Error,
    },
    /// The design file is not valid TOML.
    #[error("{}:{line}:{column}: malformed TOML: {message}", path.display())]
    Toml {
        /// The file.
        path: PathBuf,
        /// 1-based line of the error.
        line: usize,
        /// 1-based column of the error.
        column: usize,
        /// What the TOML parser said.
        message: String,
    },
    /// A key that names no design parameter.
    #[error("{origin}: unknown design parameter `{key}` (known: {known})")]
    UnknownKey {
        /// The key as written.
        key: String,
        /// Where it was written.
        origin: Origin,
        /// The accepted keys, for the message.
        known: String,
    },
    /// A value that cannot be read as the parameter's kind of value.
    #[error("{origin}: cannot read `{key}` = {value}: {reason}")]
    BadValue {
        /// The key as written.
        key: String,
        /// The value as written.
        value: String,
        /// Where it was written.
        origin: Origin,
        /// What is wrong with it.
        reason: String,
    },
    /// A `--set` argument without `=`.
    #[error("--set {arg}: expected KEY=VALUE, e.g. --set Rph=inf")]
    MalformedSet {
        /// The whole argument.
        arg: String,
    },
    /// A design value that is readable but physically invalid.
    #[error("invalid design: {param} = {value} (from {origin}) {reason}")]
    InvalidDesign {
        /// The parameter.
        param: Param,
        /// Its value, as a readable string (`inf`, `NaN`, `none` included).
        value: String,
        /// Where it came from.
        origin: Origin,
        /// What it must satisfy.
        reason: String,
    },
    /// An option of a command (a range, a resolution, a count) that is out of its domain.
    #[error("invalid option {option} = {value}: {reason}")]
    InvalidOption {
        /// The option's name as typed on the command line.
        option: String,
        /// Its value.
        value: String,
        /// What it must satisfy.
        reason: String,
    },
    /// An output file could not be written.
    #[error("cannot write {}: {source}", path.display())]
    WriteFile {
        /// The file.
        path: PathBuf,
        /// What the operating system said.
        source: std::io::Error,
    },
}

/// The library's result type.
pub type Result<T, E = Error> = std::result::Result<T, E>;
