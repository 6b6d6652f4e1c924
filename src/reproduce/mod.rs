//! `reproduce`: every table and figure of the paper that the model yields, computed into one
//! folder as SVG and CSV, with `report.md` putting the paper's published numbers
//! ([`crate::paper`]) beside the computed ones.
//!
//! One file per section of the paper: `table3` (Table III), `energy` (the landscapes of
//! Figs. 4-6 and the pull-out forces of Figs. 7-9), `design_space` (Figs. 10-12),
//! `gripper` (Sections II.A and IV.B), `beyond` (what the general model and the quality measures
//! add) and `report` (report.md). Every file goes through
//! one writer, `Out::write`, so it can be swapped for an all-or-nothing one.

mod beyond;
mod design_space;
mod energy;
mod gripper;
mod report;
mod table3;

use std::path::{Path, PathBuf};

use crate::error::{Error, Result};
use crate::finger::design::{Design, RawDesign};
use crate::finger::variants::{Variant, expand};
use crate::output::plot::write_file;

/// How finely to compute.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Resolution {
    /// The figures' full resolution.
    Full,
    /// Coarse grids and sweeps, for a quick check (tests).
    Quick,
}

/// The grid sizes of one resolution.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Grids {
    /// Points along each axis of an energy landscape.
    pub landscape: usize,
    /// Distance between pull-out samples (mm).
    pub step: f64,
    /// Points along the abscissa of Figs. 10-12.
    pub over: usize,
}

impl Resolution {
    fn grids(self) -> Grids {
        match self {
            Resolution::Quick => Grids {
                landscape: 41,
                step: 1.0,
                over: 12,
            },
            Resolution::Full => Grids {
                landscape: 201,
                step: 0.25,
                over: 86,
            },
        }
    }
}

/// What was written.
#[derive(Debug, Clone, PartialEq)]
pub struct Reproduction {
    /// Every file written, relative to the output folder, report first.
    pub files: Vec<PathBuf>,
    /// The comparisons of report.md: (what, paper, computed, agrees).
    pub checks: Vec<Check>,
}

/// One published number (or finding) beside the computed one.
#[derive(Debug, Clone, PartialEq)]
pub struct Check {
    /// What is compared.
    pub what: String,
    /// The paper's value.
    pub paper: String,
    /// The computed value.
    pub computed: String,
    /// The difference, where numeric.
    pub difference: Option<f64>,
    /// Whether it agrees within the stated tolerance.
    pub agrees: bool,
}

/// A published number beside the computed one, agreeing within `tol`.
pub(crate) fn check(what: &str, paper: f64, computed: Option<f64>, tol: f64) -> Check {
    match computed {
        Some(c) => Check {
            what: what.to_string(),
            paper: format!("{paper:.1}"),
            computed: format!("{c:.2}"),
            difference: Some(c - paper),
            agrees: (c - paper).abs() <= tol,
        },
        None => Check {
            what: what.to_string(),
            paper: format!("{paper:.1}"),
            computed: "none".to_string(),
            difference: None,
            agrees: false,
        },
    }
}

/// A published finding beside the computed one.
pub(crate) fn finding(what: &str, paper: &str, computed: String, agrees: bool) -> Check {
    Check {
        what: what.to_string(),
        paper: paper.to_string(),
        computed,
        difference: None,
        agrees,
    }
}

/// The output folder and the files written to it, in order.
pub(crate) struct Out {
    dir: PathBuf,
    files: Vec<PathBuf>,
}

impl Out {
    /// Write one file of the reproduction: every file goes through here.
    pub(crate) fn write(&mut self, name: &str, contents: &str) -> Result<()> {
        write_file(&self.dir.join(name), contents)?;
        self.files.push(PathBuf::from(name));
        Ok(())
    }

    /// Write a CSV file with a header row.
    pub(crate) fn csv(&mut self, name: &str, header: &[&str], rows: &[Vec<String>]) -> Result<()> {
        let err = |e: &dyn std::fmt::Display| Error::WriteFile {
            path: self.dir.join(name),
            source: std::io::Error::other(e.to_string()),
        };
        let mut w = csv::Writer::from_writer(Vec::new());
        w.write_record(header).map_err(|e| err(&e))?;
        for r in rows {
            w.write_record(r).map_err(|e| err(&e))?;
        }
        let bytes = w.into_inner().map_err(|e| err(&e))?;
        self.write(name, &String::from_utf8_lossy(&bytes))
    }

    /// The path a file of this name would have (for error messages).
    pub(crate) fn path(&self, name: &str) -> PathBuf {
        self.dir.join(name)
    }
}

/// A number as CSV writes it.
pub(crate) fn num(v: f64) -> String {
    format!("{v}")
}

/// An optional number as CSV writes it (empty for none).
pub(crate) fn opt(v: Option<f64>) -> String {
    v.map_or(String::new(), |v| format!("{v}"))
}

/// The default design with `sets` (KEY=VALUE) applied.
pub(crate) fn design<S: AsRef<str>>(sets: &[S]) -> Result<Design> {
    Design::from_sources(None, sets)
}

/// The labelled variants of the default design with `sets` applied (see
/// [`crate::finger::variants::expand`]).
pub(crate) fn variants<S: AsRef<str>>(
    sets: &[S],
    series: &[String],
    vary: Option<&str>,
) -> Result<Vec<Variant>> {
    let raw = RawDesign::from_sources(None, sets)?;
    expand(&raw, series, vary)
}

/// `KEY=VALUE` for a parameter symbol and a number.
pub(crate) fn set(key: &str, value: f64) -> String {
    format!("{key}={value}")
}

/// Compute everything into `dir` (created if missing). `progress` is told each step's name.
pub fn try_reproduce(
    dir: &Path,
    resolution: Resolution,
    progress: &dyn Fn(&str),
) -> Result<Reproduction> {
    std::fs::create_dir_all(dir).map_err(|source| Error::WriteFile {
        path: dir.to_path_buf(),
        source,
    })?;
    let mut out = Out {
        dir: dir.to_path_buf(),
        files: Vec::new(),
    };
    let mut checks = Vec::new();
    let grids = resolution.grids();

    progress("Table III");
    let table = table3::table_iii(&mut out, &mut checks)?;
    progress("Figs. 4-6: energy landscapes");
    energy::landscapes(&mut out, &mut checks, grids)?;
    progress("Figs. 7-9: pull-out curves");
    energy::pullouts(&mut out, &mut checks, grids)?;
    progress("Fig. 10: stable positions against Rph");
    design_space::fig10(&mut out, grids)?;
    progress("Figs. 11-12: design limits");
    design_space::limits(&mut out, &mut checks, grids)?;
    progress("Section II.A and IV.B: the two-finger gripper");
    gripper::sections(&mut out, &mut checks)?;
    progress("Beyond the paper: other contacts, general fingers, grasp quality");
    let beyond = beyond::beyond(&mut out, &mut checks, grids, resolution == Resolution::Full)?;

    let report = report::report_md(&table, &checks, &beyond, &out.files);
    out.write("report.md", &report)?;
    let mut files = out.files;
    files.rotate_right(1);
    Ok(Reproduction { files, checks })
}
