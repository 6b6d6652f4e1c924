//! Reading measured pull-out data: CSV with a header row, one row per sample.
//!
//! Columns (names configurable, matched case-insensitively, a trailing unit such as `y [mm]` or
//! `force (N)` ignored):
//! - `y`: object position Yobj (mm), required;
//! - `force`: the sensor's reading of Fobj,y (N), required. The sign convention is the model's:
//!   positive when the finger pulls the object back toward the palm (the paper's Figs. 7-9 plot
//!   -Fobj,y; such data is read with `--negate`);
//! - `run`: a repetition id, optional: rows with the same id form one run (in file order, need
//!   not be contiguous); without the column the whole file is one run;
//! - `t`: time (s), optional, only used to report the stage speed of each run.
//!
//! Skipped, and counted: blank lines, comment lines (first cell starting with `#`), and rows
//! whose position, force (or time, or run id) is missing: an empty cell, `NaN`, `NA`, `null`,
//! or a non-finite number. Anything else that is not a number is an error naming the file, the
//! line and the column. Within a run the positions must be monotonic (the stage moves one way);
//! equal neighbouring positions (a stage at rest) are allowed and merged by the analysis.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::error::{Error, Result};

/// Default name of the object-position column (mm).
pub const POSITION_COLUMN: &str = "y";
/// Default name of the force column (N).
pub const FORCE_COLUMN: &str = "force";
/// Default name of the optional run (repetition) column.
pub const RUN_COLUMN: &str = "run";
/// Default name of the optional time column (s).
pub const TIME_COLUMN: &str = "t";

/// Which columns hold what. `run` and `time` are optional: `None` uses the default name when
/// the header has it; `Some(name)` requires that column.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Columns {
    /// Object position Yobj (mm).
    pub position: String,
    /// Sensor reading of Fobj,y (N).
    pub force: String,
    /// Repetition id; `None`: the column `run` if present.
    pub run: Option<String>,
    /// Time (s); `None`: the column `t` if present.
    pub time: Option<String>,
}

impl Default for Columns {
    /// `y`, `force`, and `run`, `t` when present: the format `simulate-experiment` writes.
    fn default() -> Self {
        Columns {
            position: POSITION_COLUMN.to_string(),
            force: FORCE_COLUMN.to_string(),
            run: None,
            time: None,
        }
    }
}

/// One run (repetition) of a pull-out experiment as read: the samples in file order.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Run {
    /// `FILE` or `FILE#ID`: names the run in output.
    pub label: String,
    /// The file it came from.
    pub file: PathBuf,
    /// The run id from the run column, if the file has one.
    pub id: Option<String>,
    /// Object positions Yobj (mm), monotonic.
    pub y: Vec<f64>,
    /// Sensor readings of Fobj,y (N), as in the file.
    pub force: Vec<f64>,
    /// Times (s), if the file has a time column.
    pub time: Option<Vec<f64>>,
    /// 1-based line of each sample in its file.
    pub lines: Vec<u64>,
}

/// Lines that were not used as samples, by reason. Every line of a file is either the header,
/// a sample, or counted here.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
pub struct Skipped {
    /// Empty or whitespace-only lines (or rows of empty cells).
    pub blank: usize,
    /// Lines whose first cell starts with `#`.
    pub comment: usize,
    /// Rows with a missing value (empty cell, NaN, NA, null, non-finite) in a used column.
    pub missing: usize,
}

impl Skipped {
    /// All skipped lines.
    pub fn total(&self) -> usize {
        self.blank + self.comment + self.missing
    }

    /// Add another file's counts.
    pub fn add(&mut self, other: &Skipped) {
        self.blank += other.blank;
        self.comment += other.comment;
        self.missing += other.missing;
    }
}

/// The runs of one or more files: the repetitions of one experiment.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Dataset {
    /// The runs, in the order of their files and of their first row.
    pub runs: Vec<Run>,
    /// The lines skipped in all files.
    pub skipped: Skipped,
}

/// The header name without surrounding blanks and without a trailing unit (`y [mm]` → `y`).
fn bare(name: &str) -> &str {
    let t = name.trim();
    for (open, close) in [('[', ']'), ('(', ')')] {
        if t.ends_with(close)
            && let Some(i) = t.rfind(open)
        {
            let head = t[..i].trim_end();
            if !head.is_empty() {
                return head;
            }
        }
    }
    t
}

fn find_column(header: &[String], name: &str) -> Option<usize> {
    let want = bare(name);
    header.iter().position(|h| bare(h) == want).or_else(|| {
        header
            .iter()
            .position(|h| bare(h).eq_ignore_ascii_case(want))
    })
}

/// A cell's value: a finite number, missing (skip the row), or not a number (an error).
enum Cell {
    Number(f64),
    Missing,
    Bad,
}

fn cell(text: &[u8]) -> Cell {
    let Ok(s) = std::str::from_utf8(text) else {
        return Cell::Bad;
    };
    let s = s.trim();
    if s.is_empty() {
        return Cell::Missing;
    }
    match s.parse::<f64>() {
        Ok(x) if x.is_finite() => Cell::Number(x),
        Ok(_) => Cell::Missing,
        Err(_) => match s.to_ascii_lowercase().as_str() {
            "na" | "n/a" | "nan" | "null" | "none" | "-nan" => Cell::Missing,
            _ => Cell::Bad,
        },
    }
}

fn quote(text: &[u8]) -> String {
    let s = String::from_utf8_lossy(text);
    let s = s.trim();
    if s.chars().count() > 40 {
        format!("`{}…`", s.chars().take(40).collect::<String>())
    } else {
        format!("`{s}`")
    }
}

/// The lines of `text` as the CSV reader sees them: the number of lines (a final newline ends
/// the last line, it does not start a new one).
fn line_count(text: &[u8]) -> u64 {
    let n = text.iter().filter(|&&b| b == b'\n').count() as u64;
    if text.last().is_some_and(|&b| b != b'\n') {
        n + 1
    } else {
        n
    }
}

/// Newlines inside a record's fields (quoted multi-line cells): the lines it spans beyond one.
fn newlines_in(rec: &csv::ByteRecord) -> u64 {
    let bytes = rec.as_slice();
    if bytes.contains(&b'\n') {
        bytes.iter().filter(|&&b| b == b'\n').count() as u64
    } else {
        0
    }
}

/// Parse one CSV file's text into runs. `path` names the file in runs and errors. A large
/// text is parsed in pieces on every core.
pub fn parse_runs(text: &[u8], path: &Path, columns: &Columns) -> Result<Dataset> {
    let chunks = if text.len() > 1 << 20 {
        4 * rayon::current_num_threads()
    } else {
        1
    };
    parse_runs_in(text, path, columns, chunks)
}

/// [`parse_runs`] with the rows parsed in `chunks` pieces (1: in one). The result does not
/// depend on it.
pub fn parse_runs_in(
    text: &[u8],
    path: &Path,
    columns: &Columns,
    chunks: usize,
) -> Result<Dataset> {
    let text = text.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(text);
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .from_reader(text);
    let mut skipped = Skipped::default();
    // The next line a record would start on if no line were skipped in between.
    let mut expected: u64 = 1;
    let mut header_lines = Lines::new(text, 1);
    let mut rec = csv::ByteRecord::new();
    let syntax = |e: csv::Error| Error::CsvSyntax {
        path: path.to_path_buf(),
        line: e.position().map_or(0, |p| Lines::of(text, 1, p.byte())),
        message: e.to_string(),
    };
    let is_blank = |r: &csv::ByteRecord| r.as_slice().iter().all(u8::is_ascii_whitespace);
    let is_comment = |r: &csv::ByteRecord| {
        r.get(0)
            .is_some_and(|f| f.iter().find(|b| !b.is_ascii_whitespace()) == Some(&b'#'))
    };
    // The header: the first line that is neither blank nor a comment.
    let header_line = loop {
        if !reader.read_byte_record(&mut rec).map_err(syntax)? {
            let reason = if text.iter().all(u8::is_ascii_whitespace) {
                "the file is empty".to_string()
            } else {
                "no header row (only comments and blank lines)".to_string()
            };
            return Err(Error::EmptyData {
                path: path.to_path_buf(),
                reason,
            });
        }
        let line = rec
            .position()
            .map_or(expected, |p| header_lines.at(p.byte()));
        skipped.blank += line.saturating_sub(expected) as usize;
        expected = line + 1 + newlines_in(&rec);
        if is_blank(&rec) {
            skipped.blank += 1;
        } else if is_comment(&rec) {
            skipped.comment += 1;
        } else {
            break line;
        }
    };
    let header: Vec<String> = rec
        .iter()
        .map(|f| String::from_utf8_lossy(f).trim().to_string())
        .collect();
    let found = header.join(", ");
    let missing = |name: &str, option: &str| Error::CsvMissingColumn {
        path: path.to_path_buf(),
        line: header_line,
        name: name.to_string(),
        found: found.clone(),
        hint: format!("; choose it with {option} NAME"),
    };
    let y_col = find_column(&header, &columns.position)
        .ok_or_else(|| missing(&columns.position, "--position-col"))?;
    let f_col = find_column(&header, &columns.force)
        .ok_or_else(|| missing(&columns.force, "--force-col"))?;
    let run_col = match &columns.run {
        Some(name) => Some(find_column(&header, name).ok_or_else(|| missing(name, "--run-col"))?),
        None => find_column(&header, RUN_COLUMN),
    };
    let t_col = match &columns.time {
        Some(name) => Some(find_column(&header, name).ok_or_else(|| missing(name, "--time-col"))?),
        None => find_column(&header, TIME_COLUMN),
    };
    let context = Rows {
        path,
        header: &header,
        y_col,
        f_col,
        run_col,
        t_col,
        file_name: path.display().to_string(),
    };
    // The rows after the header, parsed in pieces split at line ends (in parallel), then joined
    // in order: a run's samples may start in one piece and go on in the next. A text with
    // quotes is parsed in one piece (a quoted cell may hold a line end).
    let body_start = (reader.position().byte() as usize).min(text.len());
    let body = &text[body_start..];
    let pieces = split_lines(
        body,
        if body.contains(&b'"') {
            1
        } else {
            chunks.max(1)
        },
    );
    let mut first_lines = Vec::with_capacity(pieces.len());
    let mut line = expected;
    for r in &pieces {
        first_lines.push(line);
        line += body[r.clone()].iter().filter(|&&b| b == b'\n').count() as u64;
    }
    let parts: Vec<Result<(Vec<Run>, Skipped)>> = {
        use rayon::prelude::*;
        pieces
            .par_iter()
            .zip(first_lines.par_iter())
            .map(|(r, &first)| parse_rows(&body[r.clone()], first, &context))
            .collect()
    };
    let mut runs: Vec<Run> = Vec::new();
    for part in parts {
        let (part_runs, part_skipped) = part?;
        skipped.add(&part_skipped);
        for run in part_runs {
            match runs.iter_mut().find(|r| r.id == run.id) {
                Some(r) => {
                    r.y.extend(run.y);
                    r.force.extend(run.force);
                    if let (Some(a), Some(b)) = (r.time.as_mut(), run.time) {
                        a.extend(b);
                    }
                    r.lines.extend(run.lines);
                }
                None => runs.push(run),
            }
        }
    }
    if runs.is_empty() {
        let reason = if skipped.total() == 0 {
            "the header is not followed by any row".to_string()
        } else {
            format!(
                "every row was skipped ({} blank, {} comment, {} with a missing value)",
                skipped.blank, skipped.comment, skipped.missing
            )
        };
        return Err(Error::EmptyData {
            path: path.to_path_buf(),
            reason,
        });
    }
    for run in &runs {
        check_monotonic(run)?;
    }
    Ok(Dataset { runs, skipped })
}

/// The 1-based line of byte offsets in a text, counted forward from the last one asked for
/// (the CSV reader's own line numbers leave out the blank lines it skips).
struct Lines<'a> {
    text: &'a [u8],
    byte: usize,
    line: u64,
}

impl<'a> Lines<'a> {
    fn new(text: &'a [u8], first_line: u64) -> Self {
        Lines {
            text,
            byte: 0,
            line: first_line,
        }
    }

    /// The line of the record that the reader places at byte `at` (at or after the last one
    /// asked for): the reader's position lies before the empty lines it skips, so they are
    /// stepped over first.
    fn at(&mut self, at: u64) -> u64 {
        let mut at = (at as usize).clamp(self.byte, self.text.len());
        while at < self.text.len() && matches!(self.text[at], b'\n' | b'\r') {
            at += 1;
        }
        self.line += self.text[self.byte..at]
            .iter()
            .filter(|&&b| b == b'\n')
            .count() as u64;
        self.byte = at;
        self.line
    }

    /// The line of byte `at` anywhere in the text (for an error: counted from the start).
    fn of(text: &[u8], first_line: u64, at: u64) -> u64 {
        Lines::new(text, first_line).at(at)
    }
}

/// What the rows of one file are read with: its columns and names for messages.
struct Rows<'a> {
    path: &'a Path,
    header: &'a [String],
    y_col: usize,
    f_col: usize,
    run_col: Option<usize>,
    t_col: Option<usize>,
    file_name: String,
}

/// Split `text` into about `n` pieces of whole lines.
fn split_lines(text: &[u8], n: usize) -> Vec<std::ops::Range<usize>> {
    let mut out = Vec::with_capacity(n);
    let mut start = 0;
    for k in 1..n {
        let target = (text.len() * k / n).max(start);
        let Some(nl) = text[target..].iter().position(|&b| b == b'\n') else {
            break;
        };
        let end = target + nl + 1;
        if end > start {
            out.push(start..end);
            start = end;
        }
    }
    out.push(start..text.len());
    out
}

/// Parse rows of data, the first of them on line `first_line` of the file: the samples of each
/// run in order, and the lines skipped (blank, comment, missing value).
fn parse_rows(text: &[u8], first_line: u64, ctx: &Rows) -> Result<(Vec<Run>, Skipped)> {
    let Rows {
        path,
        header,
        y_col,
        f_col,
        run_col,
        t_col,
        ref file_name,
    } = *ctx;
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .from_reader(text);
    let mut lines = Lines::new(text, first_line);
    let mut skipped = Skipped::default();
    let mut expected = first_line;
    let mut rec = csv::ByteRecord::new();
    let syntax = |e: csv::Error| Error::CsvSyntax {
        path: path.to_path_buf(),
        line: e
            .position()
            .map_or(0, |p| Lines::of(text, first_line, p.byte())),
        message: e.to_string(),
    };
    let is_blank = |r: &csv::ByteRecord| r.as_slice().iter().all(u8::is_ascii_whitespace);
    let is_comment = |r: &csv::ByteRecord| {
        r.get(0)
            .is_some_and(|f| f.iter().find(|b| !b.is_ascii_whitespace()) == Some(&b'#'))
    };
    let mut runs: Vec<Run> = Vec::new();
    let mut index: HashMap<Vec<u8>, usize> = HashMap::new();
    let mut last: Option<(Vec<u8>, usize)> = None;
    while reader.read_byte_record(&mut rec).map_err(syntax)? {
        let line = rec.position().map_or(expected, |p| lines.at(p.byte()));
        skipped.blank += line.saturating_sub(expected) as usize;
        expected = line + 1 + newlines_in(&rec);
        if is_blank(&rec) {
            skipped.blank += 1;
            continue;
        }
        if is_comment(&rec) {
            skipped.comment += 1;
            continue;
        }
        let get = |col: usize| -> Result<&[u8]> {
            rec.get(col).ok_or_else(|| Error::CsvCell {
                path: path.to_path_buf(),
                line,
                column: col + 1,
                name: header[col].clone(),
                reason: format!(
                    "the row has {} field(s), the column is field {}",
                    rec.len(),
                    col + 1
                ),
            })
        };
        let number = |col: usize| -> Result<Option<f64>> {
            let text = get(col)?;
            match cell(text) {
                Cell::Number(x) => Ok(Some(x)),
                Cell::Missing => Ok(None),
                Cell::Bad => Err(Error::CsvCell {
                    path: path.to_path_buf(),
                    line,
                    column: col + 1,
                    name: header[col].clone(),
                    reason: format!("{} is not a number", quote(text)),
                }),
            }
        };
        let y = number(y_col)?;
        let f = number(f_col)?;
        let t = t_col.map(number).transpose()?.map(|t| t.ok_or(()));
        let id: Option<&[u8]> = run_col.map(get).transpose()?;
        let id_missing = id.is_some_and(|id| id.iter().all(u8::is_ascii_whitespace));
        let (Some(y), Some(f)) = (y, f) else {
            skipped.missing += 1;
            continue;
        };
        if id_missing || matches!(t, Some(Err(()))) {
            skipped.missing += 1;
            continue;
        }
        let id_bytes: &[u8] = id.map_or(&[], |id| id.trim_ascii());
        // Rows of a run usually follow each other: look the run up only when the id changes.
        let cached = last
            .as_ref()
            .filter(|(bytes, _)| bytes.as_slice() == id_bytes);
        let k = match cached.map(|c| c.1).or_else(|| index.get(id_bytes).copied()) {
            Some(k) => k,
            None => {
                let key = id_bytes.to_vec();
                let id = id.map(|_| String::from_utf8_lossy(&key).into_owned());
                let label = match &id {
                    Some(id) => format!("{file_name}#{id}"),
                    None => file_name.clone(),
                };
                runs.push(Run {
                    label,
                    file: path.to_path_buf(),
                    id,
                    y: Vec::new(),
                    force: Vec::new(),
                    time: t_col.map(|_| Vec::new()),
                    lines: Vec::new(),
                });
                index.insert(key, runs.len() - 1);
                runs.len() - 1
            }
        };
        if cached.is_none() {
            last = Some((id_bytes.to_vec(), k));
        }
        let run = &mut runs[k];
        run.y.push(y);
        run.force.push(f);
        if let (Some(times), Some(Ok(t))) = (run.time.as_mut(), t) {
            times.push(t);
        }
        run.lines.push(line);
    }
    skipped.blank += (first_line + line_count(text)).saturating_sub(expected) as usize;
    Ok((runs, skipped))
}

/// The positions of a run go one way: never decreasing, or never increasing.
fn check_monotonic(run: &Run) -> Result<()> {
    let mut direction = 0.0_f64;
    for i in 1..run.y.len() {
        let step = run.y[i] - run.y[i - 1];
        // Exactly equal positions (a stage at rest) go neither way: deliberate exact check.
        if step == 0.0 {
            continue;
        }
        if direction == 0.0 {
            direction = step.signum();
        } else if step.signum() != direction {
            // signum is exactly ±1 here: an exact comparison.
            let direction = if direction > 0.0 {
                "forward (increasing Y)"
            } else {
                "backward (decreasing Y)"
            };
            return Err(Error::NotMonotonic {
                path: run.file.clone(),
                run: run.id.clone().unwrap_or_else(|| run.label.clone()),
                line: run.lines[i],
                previous: run.y[i - 1],
                position: run.y[i],
                direction: direction.to_string(),
            });
        }
    }
    Ok(())
}

/// Read one CSV file of measured data.
pub fn read_runs(path: &Path, columns: &Columns) -> Result<Dataset> {
    let text = std::fs::read(path).map_err(|source| Error::ReadData {
        path: path.to_path_buf(),
        source,
    })?;
    parse_runs(&text, path, columns)
}

/// Read several files, in parallel: all their runs are repetitions of one experiment, kept in
/// the order of the files (the first file's error, in that order, is the one reported).
pub fn read_files<P: AsRef<Path> + Sync>(paths: &[P], columns: &Columns) -> Result<Dataset> {
    use rayon::prelude::*;
    let read: Vec<Result<Dataset>> = paths
        .par_iter()
        .map(|p| read_runs(p.as_ref(), columns))
        .collect();
    let mut all = Dataset::default();
    for d in read {
        let d = d?;
        all.runs.extend(d.runs);
        all.skipped.add(&d.skipped);
    }
    Ok(all)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Dataset> {
        parse_runs(text.as_bytes(), Path::new("m.csv"), &Columns::default())
    }

    #[test]
    fn counts_every_line() {
        let text =
            "\n# a comment\ny [mm],force (N),run\n1,0.5,a\n\n2,NaN,a\n3,,b\n# x\n4,1,b\n\n\n";
        let d = parse(text).unwrap();
        assert_eq!(d.runs.len(), 2);
        assert_eq!(d.runs[0].y, [1.0]);
        assert_eq!(d.runs[1].y, [4.0]);
        assert_eq!(d.runs[1].lines, [9]);
        // Lines: 11 in all = header + 2 samples + 8 skipped.
        assert_eq!(
            d.skipped,
            Skipped {
                blank: 4,
                comment: 2,
                missing: 2
            }
        );
    }

    #[test]
    fn bad_cells_name_line_and_column() {
        let e = parse("force,y\n1,2\n1,abc\n").unwrap_err().to_string();
        assert!(
            e.contains("m.csv:3:2") && e.contains("`y`") && e.contains("abc"),
            "{e}"
        );
        let e = parse("y,force\n1\n").unwrap_err().to_string();
        assert!(e.contains("m.csv:2:2") && e.contains("field"), "{e}");
        let e = parse("").unwrap_err().to_string();
        assert!(e.contains("empty"), "{e}");
        let e = parse("y,force\n").unwrap_err().to_string();
        assert!(e.contains("not followed"), "{e}");
        let e = parse("pos,force\n1,2\n").unwrap_err().to_string();
        assert!(e.contains("`y`") && e.contains("--position-col"), "{e}");
        let e = parse("y,force,run\n1,0,a\n2,0,b\n1.5,0,a\n0.5,0,a\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("m.csv:5") && e.contains("run `a`"), "{e}");
    }
}
