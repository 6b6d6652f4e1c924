//! The paper's experiment plan (Section II.D, Table II), the manifest that lists the files of a
//! set of experiments with their designs, and Table III rebuilt from their analysis.
//!
//! The plan, 90 experiments on the Table I finger (L0 = 40, L1 = 80, L2 = 85, r2 = 4.7,
//! Fa = 12.8, d = 8.5):
//! - `limit` (30): r1 ∈ {15.5, 10.0} (r2/r1 = 0.30, 0.47) × Rph ∈ {80, 90, 140, 200, ∞} with the
//!   mechanical limit θ2ML = 0.78 rad (1.22 rad for the straight phalanx) × Robj ∈ {20, 40, 55}:
//!   Table III;
//! - `curved` (30): the same without the limit: "only curving" (no stable grasp expected);
//! - `spring` (30): the torsion spring K = 55 N·mm/rad, θ20 = -0.52 rad (MODEL.md: only the
//!   negative sign gives the paper's "no stable precision grasp"), no limit, on the five
//!   phalanges × the three objects × both pulleys r1: 5 × 3 × 2 = 30. (Fig. 9 shows the subset
//!   r1 = 15.5, Robj = 20; the paper's "another 30 experiments" needs both pulleys.)
//!
//! The manifest is CSV with a header. `file` (required) is the data file, relative to the
//! manifest's folder; `series` (optional) groups experiments into tables; any design parameter
//! by symbol or name (`r1`, `Rph`, `theta2_ml`, ... — the keys of `--set`) sets it over the base
//! design (an empty cell keeps the base value); `window_from`, `window_to` (mm, optional) give
//! the positions where only the distal phalanx touches the object; `notes` is ignored.
//! `simulate-experiment --plan paper` writes every parameter of every experiment.

use std::collections::HashMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use rayon::prelude::*;
use serde::Serialize;

use super::analysis::{Analysis, AnalysisJson, AnalyzeOptions, Window, analyze};
use super::data::{Columns, read_runs};
use super::simulate::{Protocol, simulate};
use crate::error::{Error, Origin, Result};
use crate::finger::design::{Design, DesignJson, Param, RawDesign, Value};
use crate::output::write::OutputSet;

/// The name of the paper's plan for `--plan`.
pub const PAPER: &str = "paper";

/// The name of the manifest file a plan writes.
pub const MANIFEST: &str = "manifest.csv";

/// One experiment of a plan.
#[derive(Debug, Clone, PartialEq)]
pub struct PlannedExperiment {
    /// File name of its data (no folder).
    pub file: String,
    /// Its series: `limit`, `curved` or `spring`.
    pub series: String,
    /// The finger and the object.
    pub design: Design,
}

/// The 90 experiments of the paper's Section II.D on the base design (see the module docs), in
/// Table III's order: series, then r1 (r2/r1 = 0.30 first), then Rph, then Robj.
pub fn paper_plan(base: &RawDesign) -> Result<Vec<PlannedExperiment>> {
    let mut out = Vec::new();
    for series in ["limit", "curved", "spring"] {
        for r1 in [15.5, 10.0] {
            for rph in [80.0, 90.0, 140.0, 200.0, f64::INFINITY] {
                for robj in [20.0, 40.0, 55.0] {
                    let limit = match series {
                        "limit" if rph.is_infinite() => Value::Number(1.22),
                        "limit" => Value::Number(0.78),
                        _ => Value::None,
                    };
                    let (k, t0) = if series == "spring" {
                        (55.0, -0.52)
                    } else {
                        (0.0, 0.0)
                    };
                    let mut raw = base.clone();
                    for (p, v) in [
                        (Param::R1, Value::Number(r1)),
                        (Param::Rph, Value::Number(rph)),
                        (Param::Theta2Ml, limit),
                        (Param::K, Value::Number(k)),
                        (Param::Theta20, Value::Number(t0)),
                        (Param::Robj, Value::Number(robj)),
                    ] {
                        raw.set(p, v, Origin::Program);
                    }
                    let rph_name = if rph.is_infinite() {
                        "inf".to_string()
                    } else {
                        rph.to_string()
                    };
                    out.push(PlannedExperiment {
                        file: format!("{series}_r1-{r1}_Rph-{rph_name}_Robj-{robj}.csv"),
                        series: series.to_string(),
                        design: Design::try_from(&raw)?,
                    });
                }
            }
        }
    }
    Ok(out)
}

/// One line of a manifest: a data file and the design of its experiment.
#[derive(Debug, Clone, PartialEq)]
pub struct ManifestEntry {
    /// The data file as written in the manifest.
    pub file: String,
    /// The data file's path (relative to the manifest's folder).
    pub path: PathBuf,
    /// The series it belongs to (empty if the manifest has none).
    pub series: String,
    /// The finger and the object.
    pub design: Design,
    /// Where only the distal phalanx touches the object (mm), if given.
    pub window: Option<Window>,
    /// 1-based line in the manifest.
    pub line: u64,
}

fn value_text(v: Value) -> String {
    v.to_string()
}

/// Write a manifest listing `entries` (every design parameter by symbol).
pub fn write_manifest<W: std::io::Write>(out: W, entries: &[ManifestEntry]) -> Result<()> {
    let mut w = csv::Writer::from_writer(out);
    let io = |e: csv::Error| Error::WriteFile {
        path: PathBuf::from(MANIFEST),
        source: std::io::Error::other(e.to_string()),
    };
    let mut header = vec!["file".to_string(), "series".to_string()];
    header.extend(Param::ALL.iter().map(|p| p.symbol().to_string()));
    header.extend(["window_from".to_string(), "window_to".to_string()]);
    w.write_record(&header).map_err(io)?;
    for e in entries {
        let mut row = vec![e.file.clone(), e.series.clone()];
        row.extend(Param::ALL.iter().map(|&p| value_text(e.design.value(p))));
        match e.window {
            Some(win) => row.extend([win.from.to_string(), win.to.to_string()]),
            None => row.extend([String::new(), String::new()]),
        }
        w.write_record(&row).map_err(io)?;
    }
    w.flush().map_err(|source| Error::WriteFile {
        path: PathBuf::from(MANIFEST),
        source,
    })
}

/// Read a manifest; each row's design is `base` with the row's parameter cells applied.
pub fn read_manifest(path: &Path, base: &RawDesign) -> Result<Vec<ManifestEntry>> {
    let text = std::fs::read(path).map_err(|source| Error::ReadData {
        path: path.to_path_buf(),
        source,
    })?;
    parse_manifest(&text, path, base)
}

/// Parse a manifest's text (`path` names it in errors and anchors relative file names).
pub fn parse_manifest(text: &[u8], path: &Path, base: &RawDesign) -> Result<Vec<ManifestEntry>> {
    let dir = path.parent().unwrap_or(Path::new(""));
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .from_reader(text);
    let syntax = |e: csv::Error| Error::CsvSyntax {
        path: path.to_path_buf(),
        line: e.position().map_or(0, |p| p.line()),
        message: e.to_string(),
    };
    let mut records = reader.records().filter(|r| match r {
        Ok(r) => {
            let first = r.get(0).unwrap_or("").trim();
            !(r.iter().all(|f| f.trim().is_empty()) || first.starts_with('#'))
        }
        Err(_) => true,
    });
    let header = match records.next() {
        Some(r) => r.map_err(syntax)?,
        None => {
            return Err(Error::EmptyData {
                path: path.to_path_buf(),
                reason: "the manifest is empty".to_string(),
            });
        }
    };
    let header_line = header.position().map_or(1, |p| p.line());
    let names: Vec<String> = header.iter().map(|h| h.trim().to_string()).collect();
    let col = |n: &str| names.iter().position(|h| h == n);
    let file_col = col("file").ok_or_else(|| Error::CsvMissingColumn {
        path: path.to_path_buf(),
        line: header_line,
        name: "file".to_string(),
        found: names.join(", "),
        hint: "; a manifest needs the data file of each experiment".to_string(),
    })?;
    let series_col = col("series");
    let from_col = col("window_from");
    let to_col = col("window_to");
    let mut params: Vec<(usize, Param)> = Vec::new();
    for (i, n) in names.iter().enumerate() {
        if let Some(p) = Param::from_key(n) {
            params.push((i, p));
        } else if !["file", "series", "window_from", "window_to", "notes"].contains(&n.as_str()) {
            return Err(Error::CsvCell {
                path: path.to_path_buf(),
                line: header_line,
                column: i + 1,
                name: n.clone(),
                reason: format!(
                    "unknown manifest column (known: file, series, window_from, window_to, notes, {})",
                    Param::known_keys()
                ),
            });
        }
    }
    let mut out = Vec::new();
    for rec in records {
        let rec = rec.map_err(syntax)?;
        let line = rec.position().map_or(0, |p| p.line());
        let cell = |c: usize| rec.get(c).unwrap_or("").trim();
        let file = cell(file_col).to_string();
        if file.is_empty() {
            return Err(Error::CsvCell {
                path: path.to_path_buf(),
                line,
                column: file_col + 1,
                name: "file".to_string(),
                reason: "is empty: every row names its data file".to_string(),
            });
        }
        let mut raw = base.clone();
        for &(c, p) in &params {
            let text = cell(c);
            if text.is_empty() {
                continue;
            }
            let origin = Origin::File {
                path: path.to_path_buf(),
                line: line as usize,
            };
            let value = Value::parse(text).map_err(|reason| Error::BadValue {
                key: names[c].clone(),
                value: text.to_string(),
                origin: origin.clone(),
                reason,
            })?;
            raw.set(p, value, origin);
        }
        let design = Design::try_from(&raw)?;
        let number = |c: Option<usize>| -> Result<Option<f64>> {
            let Some(c) = c else { return Ok(None) };
            let text = cell(c);
            if text.is_empty() {
                return Ok(None);
            }
            text.parse::<f64>().map(Some).map_err(|_| Error::CsvCell {
                path: path.to_path_buf(),
                line,
                column: c + 1,
                name: names[c].clone(),
                reason: format!("`{text}` is not a number"),
            })
        };
        let window = match (number(from_col)?, number(to_col)?) {
            (Some(from), Some(to)) => {
                let w = Window { from, to };
                Window::parse("window_from:window_to", &format!("{from}:{to}")).map_err(|e| {
                    Error::CsvCell {
                        path: path.to_path_buf(),
                        line,
                        column: from_col.map_or(0, |c| c + 1),
                        name: "window_from".to_string(),
                        reason: e.to_string(),
                    }
                })?;
                Some(w)
            }
            (None, None) => None,
            _ => {
                return Err(Error::CsvCell {
                    path: path.to_path_buf(),
                    line,
                    column: from_col.or(to_col).map_or(0, |c| c + 1),
                    name: "window_from".to_string(),
                    reason: "window_from and window_to go together".to_string(),
                });
            }
        };
        out.push(ManifestEntry {
            path: dir.join(&file),
            file,
            series: series_col.map(|c| cell(c).to_string()).unwrap_or_default(),
            design,
            window,
            line,
        });
    }
    if out.is_empty() {
        return Err(Error::EmptyData {
            path: path.to_path_buf(),
            reason: "the manifest lists no experiment".to_string(),
        });
    }
    Ok(out)
}

/// Simulate every experiment of `plan` with `protocol` and stage one data file each plus
/// [`MANIFEST`] into `dir` (created if needed) in `set`: nothing appears until the caller
/// commits the set, and nothing is left if anything fails. Experiment i (from 0) uses the noise
/// seed `protocol.seed + i`, so experiments are independent and the whole plan is reproducible.
/// Each manifest row carries the model's window: the positions where the contact is on the
/// distal phalanx.
pub fn write_plan(
    set: &OutputSet,
    dir: &Path,
    plan: &[PlannedExperiment],
    protocol: &Protocol,
) -> Result<Vec<ManifestEntry>> {
    set.create_dir(dir)?;
    let entries: Vec<ManifestEntry> = plan
        .par_iter()
        .enumerate()
        .map(|(i, p)| {
            let proto = Protocol {
                seed: protocol.seed.wrapping_add(i as u64),
                ..*protocol
            };
            let sim = simulate(&p.design, &proto)?;
            let path = dir.join(&p.file);
            set.write(&path, &p.file, |w| sim.write_csv(w))?;
            Ok(ManifestEntry {
                file: p.file.clone(),
                path,
                series: p.series.clone(),
                design: p.design.clone(),
                window: sim.window,
                line: i as u64 + 2,
            })
        })
        .collect::<Result<_>>()?;
    let mut manifest = Vec::new();
    write_manifest(&mut manifest, &entries)?;
    set.write(&dir.join(MANIFEST), MANIFEST, |w| w.write_all(&manifest))?;
    Ok(entries)
}

/// One experiment of a manifest, analysed.
#[derive(Debug, Clone, PartialEq)]
pub struct ExperimentResult {
    /// Its manifest line.
    pub entry: ManifestEntry,
    /// Its analysis (always with the model comparison).
    pub analysis: Analysis,
}

/// Analyse every experiment of a manifest: each with its own design and window (a window in
/// `opts` overrides the manifest's), always compared with the model.
pub fn analyze_manifest(
    entries: &[ManifestEntry],
    columns: &Columns,
    opts: &AnalyzeOptions,
) -> Result<Vec<ExperimentResult>> {
    entries
        .par_iter()
        .map(|e| {
            let data = read_runs(&e.path, columns)?;
            let o = AnalyzeOptions {
                window: opts.window.or(e.window),
                compare: true,
                ..*opts
            };
            Ok(ExperimentResult {
                entry: e.clone(),
                analysis: analyze(&e.design, &data, &o)?,
            })
        })
        .collect()
}

/// A measured stable equilibrium in a table cell.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MeasuredCell {
    /// Mean position over the runs (mm).
    pub y_mean: f64,
    /// Standard deviation (mm), `null` for one run.
    pub y_std: Option<f64>,
    /// In how many runs it was found.
    pub runs: usize,
}

/// A measured stable equilibrium and the model's matching one, either may be absent.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CellPair {
    /// The measured one, `null` if the data shows none.
    pub measured: Option<MeasuredCell>,
    /// The model's stable precision grasp (mm), `null` if the model has none.
    pub calculated: Option<f64>,
}

/// One cell of a table: one experiment's stable equilibria.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TableCell {
    /// The experiment's data file.
    pub file: String,
    /// The pairs, by position; empty when neither shows a stable equilibrium.
    pub pairs: Vec<CellPair>,
    /// Table III's form: "141 (140.2)", "- (160.2)", "159 (-)", or "-".
    pub text: String,
}

/// One row of a table: the experiments that differ only in Robj.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TableRow {
    /// The settings that distinguish the row, e.g. "r1=15.5, Rph=80 (r2/r1 = 0.30)".
    pub label: String,
    /// One cell per column, `null` where the manifest has no such experiment.
    pub cells: Vec<Option<TableCell>>,
}

/// Table III's layout for one series: rows by the varied settings, columns by Robj.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SeriesTable {
    /// The series.
    pub series: String,
    /// Column headings, e.g. "Robj=20" (one empty heading when Robj does not vary).
    pub columns: Vec<String>,
    /// The rows, in the manifest's order.
    pub rows: Vec<TableRow>,
}

fn cell_of(r: &ExperimentResult) -> TableCell {
    let a = &r.analysis;
    let total = a.runs.len();
    let mut pairs: Vec<CellPair> = a
        .equilibria
        .iter()
        // Reported when more than half of the repetitions show it.
        .filter(|e| e.stable && 2 * e.runs() > total)
        .map(|e| CellPair {
            measured: Some(MeasuredCell {
                y_mean: e.y_mean,
                y_std: e.y_std,
                runs: e.runs(),
            }),
            calculated: e.model_y,
        })
        .collect();
    if let Some(m) = &a.model {
        let shown: Vec<f64> = pairs.iter().filter_map(|p| p.calculated).collect();
        for e in m.equilibria.iter().filter(|e| e.is_stable_grasp()) {
            if !shown.iter().any(|&y| (y - e.y).abs() < 1e-9) {
                pairs.push(CellPair {
                    measured: None,
                    calculated: Some(e.y),
                });
            }
        }
    }
    let key = |p: &CellPair| {
        p.measured
            .map_or_else(|| p.calculated.unwrap_or(0.0), |m| m.y_mean)
    };
    pairs.sort_by(|a, b| key(a).total_cmp(&key(b)));
    let text = if pairs.is_empty() {
        "-".to_string()
    } else {
        pairs
            .iter()
            .map(|p| {
                let m = p
                    .measured
                    .map_or("-".to_string(), |m| format!("{:.0}", m.y_mean));
                let c = p.calculated.map_or("-".to_string(), |c| format!("{c:.1}"));
                format!("{m} ({c})")
            })
            .collect::<Vec<_>>()
            .join(", ")
    };
    TableCell {
        file: r.entry.file.clone(),
        pairs,
        text,
    }
}

/// Table III from the analysed experiments: one table per series, rows by the settings that
/// vary within the series (other than Robj), columns by Robj; each cell the stable equilibria
/// measured in more than half of the runs, beside the model's stable precision grasps.
pub fn tables(results: &[ExperimentResult]) -> Vec<SeriesTable> {
    let mut order: Vec<String> = Vec::new();
    for r in results {
        if !order.contains(&r.entry.series) {
            order.push(r.entry.series.clone());
        }
    }
    order
        .into_iter()
        .map(|series| {
            let members: Vec<&ExperimentResult> = results
                .iter()
                .filter(|r| r.entry.series == series)
                .collect();
            // A setting varies when two experiments give it different values (exact
            // comparison: the values are read from the same manifest text).
            let varies = |p: Param| {
                members
                    .iter()
                    .any(|r| r.entry.design.value(p) != members[0].entry.design.value(p))
            };
            let row_params: Vec<Param> = Param::ALL
                .into_iter()
                .filter(|&p| p != Param::Robj && varies(p))
                .collect();
            let robj_varies = varies(Param::Robj);
            let mut columns: Vec<String> = Vec::new();
            let mut col_of = |r: &ExperimentResult| {
                let name = if robj_varies {
                    format!("Robj={}", r.entry.design.value(Param::Robj))
                } else {
                    String::new()
                };
                match columns.iter().position(|c| *c == name) {
                    Some(i) => i,
                    None => {
                        columns.push(name);
                        columns.len() - 1
                    }
                }
            };
            let mut rows: Vec<TableRow> = Vec::new();
            let mut row_index: HashMap<String, usize> = HashMap::new();
            for r in &members {
                let d = &r.entry.design;
                let mut label = row_params
                    .iter()
                    .map(|&p| format!("{}={}", p.symbol(), d.value(p)))
                    .collect::<Vec<_>>()
                    .join(", ");
                if row_params.contains(&Param::R1) || row_params.contains(&Param::R2) {
                    let _ = write!(label, " (r2/r1 = {:.2})", d.r2() / d.r1());
                }
                let c = col_of(r);
                let i = *row_index.entry(label.clone()).or_insert_with(|| {
                    rows.push(TableRow {
                        label,
                        cells: Vec::new(),
                    });
                    rows.len() - 1
                });
                let cells = &mut rows[i].cells;
                if cells.len() <= c {
                    cells.resize(c + 1, None);
                }
                cells[c] = Some(cell_of(r));
            }
            for row in &mut rows {
                row.cells.resize(columns.len(), None);
            }
            SeriesTable {
                series,
                columns,
                rows,
            }
        })
        .collect()
}

/// Render tables as text, Table III's form: "measured (calculated)".
pub fn tables_text(tables: &[SeriesTable]) -> String {
    let mut s = String::new();
    for t in tables {
        let name = if t.series.is_empty() {
            "experiments".to_string()
        } else {
            format!("series {}", t.series)
        };
        let _ = writeln!(
            s,
            "== {name}: stable equilibria, measured (calculated) [mm]"
        );
        let w0 = t
            .rows
            .iter()
            .map(|r| r.label.chars().count())
            .max()
            .unwrap_or(0);
        let texts: Vec<Vec<String>> = t
            .rows
            .iter()
            .map(|r| {
                r.cells
                    .iter()
                    .map(|c| c.as_ref().map_or(String::new(), |c| c.text.clone()))
                    .collect()
            })
            .collect();
        let widths: Vec<usize> = (0..t.columns.len())
            .map(|c| {
                texts
                    .iter()
                    .map(|r| r[c].chars().count())
                    .chain([t.columns[c].chars().count()])
                    .max()
                    .unwrap_or(0)
            })
            .collect();
        let pad = |text: &str, w: usize| {
            let n = text.chars().count();
            format!("{text}{}", " ".repeat(w.saturating_sub(n)))
        };
        let mut line = pad("", w0);
        for (c, h) in t.columns.iter().enumerate() {
            line.push_str("  ");
            line.push_str(&pad(h, widths[c]));
        }
        let _ = writeln!(s, "{}", line.trim_end());
        for (r, row) in t.rows.iter().enumerate() {
            let mut line = pad(&row.label, w0);
            for (c, text) in texts[r].iter().enumerate() {
                line.push_str("  ");
                line.push_str(&pad(text, widths[c]));
            }
            let _ = writeln!(s, "{}", line.trim_end());
        }
    }
    s
}

/// One experiment in the `analyze --manifest --json` output.
#[derive(Debug, Clone, Serialize)]
pub struct ExperimentJson {
    /// The data file as the manifest names it.
    pub file: String,
    /// Its series.
    pub series: String,
    /// Every design parameter.
    pub design: DesignJson,
    /// The window used (mm), `null` for all positions.
    pub window: Option<Window>,
    /// The experiment's analysis, in the shape of `analyze --json`.
    #[serde(flatten)]
    pub analysis: AnalysisJson,
}

/// The `analyze --manifest --json` object: `{"tables", "experiments", "skipped_lines"}`.
#[derive(Debug, Clone, Serialize)]
pub struct ManifestJson {
    /// Table III's layout, one table per series.
    pub tables: Vec<SeriesTable>,
    /// Every experiment.
    pub experiments: Vec<ExperimentJson>,
    /// Lines skipped over all data files.
    pub skipped_lines: usize,
}

/// The JSON of a manifest's analysis.
pub fn manifest_json(results: &[ExperimentResult]) -> ManifestJson {
    ManifestJson {
        tables: tables(results),
        experiments: results
            .iter()
            .map(|r| ExperimentJson {
                file: r.entry.file.clone(),
                series: r.entry.series.clone(),
                design: (&r.entry.design).into(),
                window: r.analysis.options.window,
                analysis: r.analysis.to_json(),
            })
            .collect(),
        skipped_lines: results.iter().map(|r| r.analysis.skipped.total()).sum(),
    }
}
