//! The one error type of the library: every variant carries the offending value and where it
//! came from, so that the command line can print a message that names it.

use std::fmt;
use std::path::PathBuf;

use crate::finger::design::Param;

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

impl Origin {
    /// A value given by a command-line flag (`flag`) whose whole argument was `arg`.
    pub fn flag(flag: &str, arg: &str) -> Origin {
        Origin::Flag {
            flag: flag.into(),
            arg: arg.into(),
        }
    }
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
    /// One design parameter given twice in one file, e.g. by its symbol and by its name.
    #[error(
        "{second}: `{second_key}` sets {param} again (already set by `{first_key}` at {first}); keep one"
    )]
    DuplicateKey {
        /// The parameter.
        param: Param,
        /// The first key as written.
        first_key: String,
        /// Where the first key was written.
        first: Box<Origin>,
        /// The second key as written.
        second_key: String,
        /// Where the second key was written.
        second: Box<Origin>,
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
    /// A figure could not be drawn.
    #[error("cannot draw the figure: {message}")]
    Plot {
        /// What the plotting library said.
        message: String,
    },
    /// An output file could not be written.
    #[error("cannot write {}: {source}", path.display())]
    WriteFile {
        /// The file.
        path: PathBuf,
        /// What the operating system said.
        source: std::io::Error,
    },
    /// A measured-data or manifest file could not be read.
    #[error("cannot read data file {}: {source}", path.display())]
    ReadData {
        /// The file.
        path: PathBuf,
        /// What the operating system said.
        source: std::io::Error,
    },
    /// A CSV file (measured data or manifest) that cannot be parsed as CSV at all.
    #[error("{}:{line}: malformed CSV: {message}", path.display())]
    CsvSyntax {
        /// The file.
        path: PathBuf,
        /// 1-based line of the error.
        line: u64,
        /// What the CSV reader said.
        message: String,
    },
    /// A column the analysis needs is not in the CSV header.
    #[error("{}:{line}: no column `{name}` in the header (columns: {found}){hint}", path.display())]
    CsvMissingColumn {
        /// The file.
        path: PathBuf,
        /// 1-based line of the header.
        line: u64,
        /// The column looked for.
        name: String,
        /// The header's columns, for the message.
        found: String,
        /// How to name another column (e.g. "; choose it with --force-col NAME").
        hint: String,
    },
    /// One cell of a CSV file that cannot be used: not a number, or a row too short to have it.
    #[error("{}:{line}:{column}: column `{name}`: {reason}", path.display())]
    CsvCell {
        /// The file.
        path: PathBuf,
        /// 1-based line of the row.
        line: u64,
        /// 1-based column (field) number.
        column: usize,
        /// The column's header name.
        name: String,
        /// What is wrong with it, quoting the cell.
        reason: String,
    },
    /// A data file without any usable sample (empty, header only, or every row skipped).
    #[error("{}: no data: {reason}", path.display())]
    EmptyData {
        /// The file.
        path: PathBuf,
        /// Why, e.g. "the file is empty".
        reason: String,
    },
    /// Object positions that go back and forth within one run: a pull-out run moves the stage
    /// one way (Section II.D), so the positions must be monotonic.
    #[error(
        "{}:{line}: run `{run}`: position {position} mm goes back after {previous} mm, but the run moves {direction}: positions within a run must be monotonic",
        path.display()
    )]
    NotMonotonic {
        /// The file.
        path: PathBuf,
        /// The run (its id, or the file name for a file without a run column).
        run: String,
        /// 1-based line of the offending sample.
        line: u64,
        /// The previous position (mm).
        previous: f64,
        /// The offending position (mm).
        position: f64,
        /// "forward (increasing Y)" or "backward (decreasing Y)".
        direction: String,
    },
    /// The finger's relaxation (the local minimum of V with the object held) did not converge on a
    /// quasi-static path: the path is not known beyond this object position, so no outcome is
    /// reported.
    #[error(
        "{what}: the finger's relaxation did not converge at Y = {y} mm ({reason}): the quasi-static path cannot be followed beyond it"
    )]
    NotConverged {
        /// Which path, e.g. "the release of the object held at Y0 = 29.1 mm".
        what: String,
        /// The object position (mm).
        y: f64,
        /// How the relaxation stopped.
        reason: String,
    },
    /// Standard output could not be written (a full disk, a closed pipe). A closed pipe
    /// (`stablegrasp ... | head`) is not a failure: the binary ends quietly with exit code 0.
    #[error("cannot write to standard output: {source}")]
    Stdout {
        /// What the operating system said.
        source: std::io::Error,
    },
    /// A grid or range larger than its cap, refused before anything is allocated.
    #[error(
        "{what} would need {needed} ({:e}) {unit}, more than the cap of {cap}: use a coarser grid or raise the cap with --max-cells {needed}",
        *needed as f64
    )]
    TooLarge {
        /// What is too large, with its factors, e.g. "the map (100000 × 100000)".
        what: String,
        /// How many cells (points, samples, designs) it would need (saturating at `u64::MAX`).
        needed: u64,
        /// What one cell is: "cells", "grid points", "samples", "designs".
        unit: String,
        /// The cap in force.
        cap: u64,
    },
    /// Two outputs of one command name the same file.
    #[error("{} is named twice as an output: {first} and {second}", path.display())]
    DuplicateOutput {
        /// The file.
        path: PathBuf,
        /// What the first output is.
        first: String,
        /// What the second output is.
        second: String,
    },
    /// A value of a general finger design (GENERAL.md) that is readable but invalid: a bound
    /// pair with min > max, an unsorted torque table, a linkage that does not assemble, fewer
    /// than two phalanges, an object out of reach.
    #[error("invalid design: {key} = {value} (from {origin}) {reason}")]
    InvalidGeneral {
        /// The value's path in the design file, e.g. `phalanx.2.max`.
        key: Box<str>,
        /// Its value, as a readable string.
        value: Box<str>,
        /// Where it came from.
        origin: Origin,
        /// What it must satisfy.
        reason: String,
    },
}

impl Error {
    /// Whether this is a write to a closed pipe (the reader, e.g. `head`, has had enough):
    /// not a failure of the program.
    pub fn is_broken_pipe(&self) -> bool {
        let Error::Stdout { source } = self else {
            return false;
        };
        // The pipe's error may come wrapped (a CSV or JSON writer's error inside an I/O error).
        let mut cause: Option<&(dyn std::error::Error + 'static)> = Some(source);
        while let Some(e) = cause {
            if let Some(io) = e.downcast_ref::<std::io::Error>() {
                if io.kind() == std::io::ErrorKind::BrokenPipe {
                    return true;
                }
                if let Some(inner) = io.get_ref() {
                    cause = Some(inner);
                    continue;
                }
            }
            if let Some(csv::ErrorKind::Io(io)) =
                e.downcast_ref::<csv::Error>().map(csv::Error::kind)
            {
                cause = Some(io);
                continue;
            }
            cause = e.source();
        }
        false
    }
}

/// The library's result type.
pub type Result<T, E = Error> = std::result::Result<T, E>;
