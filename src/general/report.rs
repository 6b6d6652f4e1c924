//! The JSON shape of a general design's equilibria (issue 9, item 5):
//! `{"design": {...}, "equilibria": [{"y", "angles", "contacts": [{"phalanx", "at", "position",
//! "force"}], "limits": [{"joint", "bound"}], "grasp", "stable", "eigenvalues", "valid",
//! "violations"}]}`. Phalanx and joint numbers count from 1; 0 is the palm.

use std::io::{self, Write};

use serde::Serialize;

use crate::analyses::map::Metric;
use crate::analyses::synthesis::HoldingRecommendation;
use crate::general::design::GeneralDesign;
use crate::general::equilibria::{GeneralEquilibrium, Grasp, find_general_equilibria};
use crate::general::pullout::{GeneralPullout, GeneralSample, SampleState};
use crate::general::scan::{
    GeneralCell, GeneralClass, GeneralInterval, GeneralLimitsOptions, GeneralLimitsRow,
    GeneralMapOptions, GeneralParam, GeneralSweepRow, GeneralSynthesis,
};
use crate::output::report::QualityJson;
use crate::output::write::{Report, csv_writer, json_compact};

/// One contact: phalanx number (0 = palm), `profile` | `corner` | `palm`, position along the
/// phalanx from its joint (mm), force (N).
#[derive(Debug, Clone, Serialize)]
pub struct ContactJson {
    /// 1-based phalanx; 0 for the palm.
    pub phalanx: usize,
    /// `profile`, `corner` or `palm`.
    pub at: &'static str,
    /// mm along the phalanx from its joint.
    pub position: f64,
    /// N, positive when pushing.
    pub force: f64,
}

/// A joint on a bound.
#[derive(Debug, Clone, Serialize)]
pub struct LimitJson {
    /// 1-based joint.
    pub joint: usize,
    /// `max` or `min`.
    pub bound: &'static str,
}

/// One equilibrium.
#[derive(Debug, Clone, Serialize)]
pub struct EquilibriumJson {
    /// Y (mm).
    pub y: f64,
    /// θ1..θM (rad).
    pub angles: Vec<f64>,
    /// Active contacts.
    pub contacts: Vec<ContactJson>,
    /// Active bounds.
    pub limits: Vec<LimitJson>,
    /// `precision` or `power`.
    pub grasp: &'static str,
    /// Positive definite reduced Hessian.
    pub stable: bool,
    /// Its eigenvalues, ascending.
    pub eigenvalues: Vec<f64>,
    /// No violation.
    pub valid: bool,
    /// Why not valid.
    pub violations: Vec<String>,
    /// How good the grasp is (issue 12; [`crate::general::quality`]): in the `equilibria`
    /// command's JSON, `basin`, `holding_force`, `barrier` and `stiffness` for each stable valid
    /// grasp and `null` for the other equilibria, as the paper form writes them.
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub quality: Option<QualityJson>,
}

/// The whole output.
#[derive(Debug, Clone, Serialize)]
pub struct GeneralReport {
    /// The design, with the design file's keys.
    pub design: serde_json::Value,
    /// Every equilibrium, by increasing Y.
    pub equilibria: Vec<EquilibriumJson>,
}

impl From<&GeneralEquilibrium> for EquilibriumJson {
    fn from(e: &GeneralEquilibrium) -> Self {
        EquilibriumJson {
            y: e.y,
            angles: e.angles.clone(),
            contacts: e
                .contacts
                .iter()
                .map(|c| ContactJson {
                    phalanx: c.candidate.phalanx_number(),
                    at: c.candidate.at(),
                    position: c.position,
                    force: c.force,
                })
                .collect(),
            limits: e
                .limits
                .iter()
                .map(|l| LimitJson {
                    joint: l.joint + 1,
                    bound: l.bound.name(),
                })
                .collect(),
            grasp: match e.grasp {
                Grasp::Precision => "precision",
                Grasp::Power => "power",
            },
            stable: e.stable(),
            eigenvalues: e.hessian.eigenvalues.clone(),
            valid: e.valid(),
            violations: e.violations.clone(),
            quality: None,
        }
    }
}

/// Every equilibrium of `f` in the JSON shape of issue 9.
pub fn general_report(f: &GeneralDesign) -> GeneralReport {
    GeneralReport {
        design: f.to_json(),
        equilibria: find_general_equilibria(f)
            .iter()
            .map(EquilibriumJson::from)
            .collect(),
    }
}

/// The quality fields of equilibrium `e` of `f` (issue 12): computed for a stable valid grasp,
/// all `null` otherwise; the serialisation of the paper form's [`QualityJson`].
pub fn quality_json(f: &GeneralDesign, e: &GeneralEquilibrium) -> QualityJson {
    if !crate::general::quality::is_stable_grasp(e) {
        return QualityJson::none();
    }
    QualityJson::from_quality(&crate::general::quality::quality(f, e))
}

/// [`general_report`] with the quality fields of issue 12 on every equilibrium, as the
/// `equilibria` command prints it.
pub fn general_report_with_quality(f: &GeneralDesign) -> GeneralReport {
    GeneralReport {
        design: f.to_json(),
        equilibria: find_general_equilibria(f)
            .iter()
            .map(|e| EquilibriumJson {
                quality: Some(quality_json(f, e)),
                ..EquilibriumJson::from(e)
            })
            .collect(),
    }
}

/// `close` for a general finger (issue 12, item 1): `{"outcome", "y", "path"}`, the path's
/// samples in the general pull-out's sample shape ([`PulloutSampleJson`]); a table; or CSV, one
/// row per sample.
#[derive(Debug, Clone, Copy)]
pub struct GeneralCloseReport<'a> {
    /// The design.
    pub design: &'a GeneralDesign,
    /// The closing and release.
    pub closing: &'a crate::general::quality::GeneralClosing,
}

impl GeneralCloseReport<'_> {
    fn samples(&self) -> Vec<PulloutSampleJson> {
        self.closing
            .path
            .iter()
            .map(|s| PulloutSampleJson::new(self.design, s))
            .collect()
    }
}

impl Report for GeneralCloseReport<'_> {
    fn write_table(&self, w: &mut dyn Write) -> io::Result<()> {
        writeln!(
            w,
            "{:>8}  {:>9}  {:<28}  state",
            "Y [mm]", "force [N]", "angles [rad]"
        )?;
        for s in self.samples() {
            let angles: Vec<String> = s.angles.iter().map(|a| format!("{a:.4}")).collect();
            writeln!(
                w,
                "{:>8.2}  {:>9.4}  {:<28}  {}",
                s.y,
                s.force,
                angles.join(" "),
                state_name(s.state)
            )?;
        }
        match self.closing.outcome.y() {
            Some(y) => writeln!(w, "grasp at Y = {y:.2} mm"),
            None => writeln!(w, "{}", self.closing.outcome.name()),
        }
    }

    fn write_json(&self, w: &mut dyn Write) -> io::Result<()> {
        let o = self.closing.outcome;
        json_compact(
            w,
            &serde_json::json!({"outcome": o.name(), "y": o.y(), "path": self.samples()}),
        )
    }

    fn write_csv(&self, w: &mut dyn Write) -> io::Result<()> {
        let mut c = csv_writer(w);
        c.write_record(["y", "force", "angles", "state", "contacts", "valid"])?;
        for s in self.samples() {
            let angles: Vec<String> = s.angles.iter().map(f64::to_string).collect();
            c.write_record([
                s.y.to_string(),
                s.force.to_string(),
                angles.join(" "),
                state_name(s.state).to_string(),
                contacts_text(&s.contacts),
                s.valid.to_string(),
            ])?;
        }
        c.flush()
    }
}

/// One sample of a general pull-out run in JSON: `{"y", "force", "angles", "contacts",
/// "limits", "state", "valid", "violations"}`.
#[derive(Debug, Clone, Serialize)]
pub struct PulloutSampleJson {
    /// Y (mm).
    pub y: f64,
    /// dV*/dY (N): positive when the finger pulls the object back toward the palm.
    pub force: f64,
    /// θ1..θM (rad).
    pub angles: Vec<f64>,
    /// The touching contacts.
    pub contacts: Vec<ContactJson>,
    /// The joints on a bound.
    pub limits: Vec<LimitJson>,
    /// `profile` (the distal profile alone), `corner` (the distal end corner alone), `power`
    /// (any other contacts) or `no_contact`.
    pub state: SampleState,
    /// No violation: the model describes the sample.
    pub valid: bool,
    /// Why not (`not_converged`, `penetrates_profile_N`, `penetrates_corner_N`).
    pub violations: Vec<String>,
}

impl PulloutSampleJson {
    /// The JSON of one sample of `f`'s run.
    pub fn new(f: &GeneralDesign, s: &GeneralSample) -> Self {
        PulloutSampleJson {
            y: s.y,
            force: s.relaxed.force,
            angles: s.relaxed.angles.clone(),
            contacts: s
                .contacts(f)
                .into_iter()
                .map(|(c, position, force)| ContactJson {
                    phalanx: c.phalanx_number(),
                    at: c.at(),
                    position,
                    force,
                })
                .collect(),
            limits: s
                .limits()
                .into_iter()
                .map(|(joint, bound)| LimitJson {
                    joint: joint + 1,
                    bound: bound.name(),
                })
                .collect(),
            state: s.state,
            valid: s.violations.is_empty(),
            violations: s.violations.clone(),
        }
    }
}

/// `pullout` for a general finger: `{"design", "samples", "crossings", "snaps"}`, a table, or
/// CSV (one row per sample).
#[derive(Debug, Clone, Copy)]
pub struct GeneralPulloutReport<'a> {
    /// The design.
    pub design: &'a GeneralDesign,
    /// Its run.
    pub run: &'a GeneralPullout,
}

impl GeneralPulloutReport<'_> {
    fn samples(&self) -> Vec<PulloutSampleJson> {
        self.run
            .samples
            .iter()
            .map(|s| PulloutSampleJson::new(self.design, s))
            .collect()
    }
}

fn contacts_text(contacts: &[ContactJson]) -> String {
    contacts
        .iter()
        .map(|c| format!("{}:{}:{}:{}", c.phalanx, c.at, c.position, c.force))
        .collect::<Vec<_>>()
        .join(" ")
}

/// The table of one general pull-out run.
fn general_pullout_table(
    w: &mut dyn Write,
    samples: &[PulloutSampleJson],
    run: &GeneralPullout,
) -> io::Result<()> {
    writeln!(
        w,
        "{:>8}  {:>9}  {:<28}  {:<10}  contacts (phalanx at position [mm]: force [N])",
        "Y [mm]", "force [N]", "angles [rad]", "state"
    )?;
    for s in samples {
        let angles = s
            .angles
            .iter()
            .map(|a| format!("{a:.4}"))
            .collect::<Vec<_>>()
            .join(" ");
        let contacts = s
            .contacts
            .iter()
            .map(|c| format!("{} {} {:.2}: {:.3}", c.phalanx, c.at, c.position, c.force))
            .collect::<Vec<_>>()
            .join("; ");
        let note = if s.valid {
            String::new()
        } else {
            format!("  ({})", s.violations.join(", "))
        };
        writeln!(
            w,
            "{:>8.2}  {:>9.4}  {:<28}  {:<10}  {contacts}{note}",
            s.y,
            s.force,
            angles,
            state_name(s.state),
        )?;
    }
    for c in &run.crossings {
        let kind = if c.stable { "stable" } else { "unstable" };
        writeln!(w, "equilibrium at Y = {:.2} mm ({kind})", c.y)?;
    }
    for s in &run.snaps {
        writeln!(w, "snap at Y = {:.2} mm", s.y)?;
    }
    Ok(())
}

/// The CSV columns of a general pull-out sample.
const SAMPLE_COLUMNS: [&str; 8] = [
    "y",
    "force",
    "angles",
    "state",
    "contacts",
    "limits",
    "valid",
    "violations",
];

/// One sample's CSV record, in [`SAMPLE_COLUMNS`] order.
fn sample_record(s: &PulloutSampleJson) -> [String; 8] {
    let angles: Vec<String> = s.angles.iter().map(f64::to_string).collect();
    let limits: Vec<String> = s
        .limits
        .iter()
        .map(|l| format!("{}:{}", l.joint, l.bound))
        .collect();
    [
        s.y.to_string(),
        s.force.to_string(),
        angles.join(" "),
        state_name(s.state).to_string(),
        contacts_text(&s.contacts),
        limits.join(" "),
        s.valid.to_string(),
        s.violations.join(" "),
    ]
}

impl Report for GeneralPulloutReport<'_> {
    fn write_table(&self, w: &mut dyn Write) -> io::Result<()> {
        general_pullout_table(w, &self.samples(), self.run)
    }

    fn write_json(&self, w: &mut dyn Write) -> io::Result<()> {
        json_compact(
            w,
            &serde_json::json!({
                "design": self.design.to_json(),
                "samples": self.samples(),
                "crossings": self.run.crossings,
                "snaps": self.run.snaps,
            }),
        )
    }

    fn write_csv(&self, w: &mut dyn Write) -> io::Result<()> {
        let mut c = csv_writer(w);
        c.write_record(SAMPLE_COLUMNS)?;
        for s in self.samples() {
            c.write_record(sample_record(&s))?;
        }
        c.flush()
    }
}

/// One labelled run of `pullout --vary/--series` on a general design.
#[derive(Debug, Clone, Copy)]
pub struct GeneralPulloutSeries<'a> {
    /// The variant's label (`PATH=V, ...` as typed; [`crate::general::scan::GeneralVariant`]).
    pub label: &'a str,
    /// The variant's design.
    pub design: &'a GeneralDesign,
    /// Its run.
    pub run: &'a GeneralPullout,
}

/// `pullout --vary/--series` on a general design, in the paper form's shapes for variants: one
/// run alone is [`GeneralPulloutReport`]'s JSON; several are `{"series": [{"label", "design",
/// "samples", "crossings", "snaps"}]}`; the table prints each run under `== label`; the CSV
/// has a `series` column (the label) before [`GeneralPulloutReport`]'s columns.
#[derive(Debug, Clone)]
pub struct GeneralPulloutSeriesReport<'a> {
    /// The runs, in the order of the variants.
    pub series: Vec<GeneralPulloutSeries<'a>>,
}

impl GeneralPulloutSeries<'_> {
    fn samples(&self) -> Vec<PulloutSampleJson> {
        GeneralPulloutReport {
            design: self.design,
            run: self.run,
        }
        .samples()
    }
}

impl Report for GeneralPulloutSeriesReport<'_> {
    fn write_table(&self, w: &mut dyn Write) -> io::Result<()> {
        for s in &self.series {
            if !s.label.is_empty() {
                writeln!(w, "== {}", s.label)?;
            }
            general_pullout_table(w, &s.samples(), s.run)?;
        }
        Ok(())
    }

    fn write_json(&self, w: &mut dyn Write) -> io::Result<()> {
        if let [one] = self.series.as_slice() {
            return GeneralPulloutReport {
                design: one.design,
                run: one.run,
            }
            .write_json(w);
        }
        let series: Vec<serde_json::Value> = self
            .series
            .iter()
            .map(|s| {
                serde_json::json!({
                    "label": s.label,
                    "design": s.design.to_json(),
                    "samples": s.samples(),
                    "crossings": s.run.crossings,
                    "snaps": s.run.snaps,
                })
            })
            .collect();
        json_compact(w, &serde_json::json!({ "series": series }))
    }

    fn write_csv(&self, w: &mut dyn Write) -> io::Result<()> {
        let mut c = csv_writer(w);
        let mut header = vec!["series"];
        header.extend(SAMPLE_COLUMNS);
        c.write_record(&header)?;
        for s in &self.series {
            for x in s.samples() {
                let mut rec = vec![s.label.to_string()];
                rec.extend(sample_record(&x));
                c.write_record(&rec)?;
            }
        }
        c.flush()
    }
}

fn state_name(s: SampleState) -> &'static str {
    match s {
        SampleState::Profile => "profile",
        SampleState::Corner => "corner",
        SampleState::Power => "power",
        SampleState::NoContact => "no_contact",
    }
}

// ---- scans: map, sweep, limits (issue 9, item 5) ---------------------------------------------

fn cell(v: Option<f64>) -> String {
    v.map_or_else(String::new, |x| x.to_string())
}

/// `map` for a general design: `{"x", "y", "counts", "cells"}` (each cell `{"x", "y", "class",
/// "grasp_y", "angles", "contact_force", "eigenvalue"}`, and with `--metric` `"metric"`: its
/// grasp's value, `null` without a grasp), the counts as a table, or one CSV row per cell (a
/// `metric` column with `--metric`).
#[derive(Debug, Clone, Copy)]
pub struct GeneralMapReport<'a> {
    /// The axes.
    pub options: &'a GeneralMapOptions,
    /// The cells, x fastest.
    pub cells: &'a [GeneralCell],
    /// The metric the cells are graded by (`--metric`), if any.
    pub metric: Option<Metric>,
}

impl GeneralMapReport<'_> {
    fn counts(&self) -> std::collections::BTreeMap<&'static str, usize> {
        let mut counts: std::collections::BTreeMap<&str, usize> =
            GeneralClass::ALL.iter().map(|c| (c.name(), 0)).collect();
        for c in self.cells {
            *counts.entry(c.class.name()).or_default() += 1;
        }
        counts
    }
}

impl Report for GeneralMapReport<'_> {
    fn write_table(&self, w: &mut dyn Write) -> io::Result<()> {
        let (x, y) = (self.options.x.0.path(), self.options.y.0.path());
        writeln!(w, "{} cells over {x} × {y}", self.cells.len())?;
        let counts = self.counts();
        for class in GeneralClass::ALL {
            writeln!(w, "{:>16}: {}", class.name(), counts[class.name()])?;
        }
        if let Some(m) = self.metric {
            let values: Vec<f64> = self
                .cells
                .iter()
                .filter_map(|c| c.metric.flatten())
                .filter(|v| v.is_finite())
                .collect();
            let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            if values.is_empty() {
                writeln!(w, "{}: no cell with a grasp", m.name())?;
            } else {
                writeln!(
                    w,
                    "{} of the grasps: {lo:.4} to {hi:.4} {} ({} cells)",
                    m.name(),
                    m.unit(),
                    values.len()
                )?;
            }
        }
        Ok(())
    }

    fn write_json(&self, w: &mut dyn Write) -> io::Result<()> {
        let mut top = serde_json::json!({
            "x": self.options.x.0.path(),
            "y": self.options.y.0.path(),
        });
        if let Some(m) = self.metric {
            top["metric"] = m.name().into();
        }
        top["counts"] = serde_json::json!(self.counts());
        top["cells"] = serde_json::json!(self.cells);
        json_compact(w, &top)
    }

    fn write_csv(&self, w: &mut dyn Write) -> io::Result<()> {
        let mut c = csv_writer(w);
        // A map coloured by a metric (`--metric`) has one more column, `metric`.
        let metric = self.cells.iter().any(|c| c.metric.is_some());
        let mut header = vec![
            self.options.x.0.path(),
            self.options.y.0.path(),
            "class",
            "grasp_y",
            "angles",
            "contact_force",
            "eigenvalue",
        ];
        if metric {
            header.push("metric");
        }
        c.write_record(header)?;
        for k in self.cells {
            let angles: Vec<String> = k.angles.iter().flatten().map(f64::to_string).collect();
            let mut row = vec![
                k.x.to_string(),
                k.y.to_string(),
                k.class.name().to_string(),
                cell(k.grasp_y),
                angles.join(" "),
                cell(k.contact_force),
                cell(k.eigenvalue),
            ];
            if metric {
                row.push(cell(k.metric.flatten()));
            }
            c.write_record(row)?;
        }
        c.flush()
    }
}

/// `sweep` for a general design, in the shape of the paper form's: `{"over", "rows":
/// [{"series", "Robj", PATH: value, "valid_design", "class", "grasp_y", "equilibria": [...]}]}`
/// (each equilibrium in the shape of `equilibria --json`; `series` the `--series`/`--vary`
/// label, empty for the design alone), a tab-separated table, or CSV, one row per design.
#[derive(Debug, Clone, Copy)]
pub struct GeneralSweepReport<'a> {
    /// The swept path.
    pub over: &'a GeneralParam,
    /// The rows, by object then value.
    pub rows: &'a [GeneralSweepRow],
}

impl GeneralSweepReport<'_> {
    fn records(&self) -> Vec<[String; 7]> {
        self.rows
            .iter()
            .map(|r| {
                [
                    r.series.clone(),
                    r.robj.to_string(),
                    r.value.to_string(),
                    r.outcome
                        .grasp_y()
                        .map_or_else(String::new, |y| format!("{y:.2}")),
                    r.outcome.equilibria.len().to_string(),
                    (r.outcome.class != GeneralClass::Invalid).to_string(),
                    r.outcome.class.name().to_string(),
                ]
            })
            .collect()
    }

    fn header(&self) -> [&str; 7] {
        [
            "series",
            "Robj",
            self.over.path(),
            "grasp_y",
            "equilibria",
            "valid_design",
            "class",
        ]
    }
}

impl Report for GeneralSweepReport<'_> {
    fn write_table(&self, w: &mut dyn Write) -> io::Result<()> {
        writeln!(w, "{}", self.header().join("\t"))?;
        for r in self.records() {
            writeln!(w, "{}", r.join("\t"))?;
        }
        Ok(())
    }

    fn write_json(&self, w: &mut dyn Write) -> io::Result<()> {
        let rows: Vec<serde_json::Value> = self
            .rows
            .iter()
            .map(|r| {
                let mut o = serde_json::Map::new();
                o.insert("series".into(), r.series.clone().into());
                o.insert("Robj".into(), r.robj.into());
                o.insert(self.over.path().into(), r.value.into());
                o.insert(
                    "valid_design".into(),
                    (r.outcome.class != GeneralClass::Invalid).into(),
                );
                o.insert("class".into(), r.outcome.class.name().into());
                o.insert("grasp_y".into(), r.outcome.grasp_y().into());
                let eqs: Vec<EquilibriumJson> = r
                    .outcome
                    .equilibria
                    .iter()
                    .map(EquilibriumJson::from)
                    .collect();
                o.insert("equilibria".into(), serde_json::json!(eqs));
                serde_json::Value::Object(o)
            })
            .collect();
        json_compact(
            w,
            &serde_json::json!({"over": self.over.path(), "rows": rows}),
        )
    }

    fn write_csv(&self, w: &mut dyn Write) -> io::Result<()> {
        let mut c = csv_writer(w);
        c.write_record(self.header())?;
        for r in self.records() {
            c.write_record(r)?;
        }
        c.flush()
    }
}

/// `limits` for a general design, in the shape of the paper form's: `{"param", "over", "rows":
/// [{"Robj", OVER_PATH: value, "intervals": [{"lower", "lower_reason", "upper",
/// "upper_reason"}], "reasons"}]}`, a table, or CSV, one row per interval (a row without one
/// has empty bounds and its reasons). With `--metric` (as the paper form): `"metric": NAME` at
/// the top and in each row `"metric": [value at each interval's midpoint, null where the
/// midpoint has no grasp]`, and a `metric` column in the CSV.
#[derive(Debug, Clone, Copy)]
pub struct GeneralLimitsReport<'a> {
    /// What was scanned.
    pub options: &'a GeneralLimitsOptions,
    /// The rows.
    pub rows: &'a [GeneralLimitsRow],
    /// With `--metric`: its name and, per row, its value at each interval's midpoint.
    pub metric: Option<(&'a str, &'a [Vec<Option<f64>>])>,
}

impl Report for GeneralLimitsReport<'_> {
    fn write_table(&self, w: &mut dyn Write) -> io::Result<()> {
        let (p, o) = (self.options.param.0.path(), self.options.over.0.path());
        writeln!(w, "intervals of {p} with a stable grasp, against {o}")?;
        writeln!(
            w,
            "{:>9}  {:>12}  intervals [lower (reason), upper (reason)]",
            "Robj [mm]", o
        )?;
        for (k, r) in self.rows.iter().enumerate() {
            let text = if r.intervals.is_empty() {
                format!("none ({})", r.reasons.join(", "))
            } else {
                r.intervals
                    .iter()
                    .map(|i| {
                        format!(
                            "[{:.6} ({}), {:.6} ({})]",
                            i.lower, i.lower_reason, i.upper, i.upper_reason
                        )
                    })
                    .collect::<Vec<_>>()
                    .join(" ")
            };
            let metric = match self.metric {
                Some((name, values)) if !r.intervals.is_empty() => {
                    let v: Vec<String> = values[k]
                        .iter()
                        .map(|v| v.map_or_else(|| "-".to_string(), |x| format!("{x:.4}")))
                        .collect();
                    format!("  {name} at the midpoints: {}", v.join(", "))
                }
                _ => String::new(),
            };
            writeln!(w, "{:>9}  {:>12}  {text}{metric}", r.robj, r.over)?;
        }
        Ok(())
    }

    fn write_json(&self, w: &mut dyn Write) -> io::Result<()> {
        let rows: Vec<serde_json::Value> = self
            .rows
            .iter()
            .enumerate()
            .map(|(k, r)| {
                let mut o = serde_json::Map::new();
                o.insert("Robj".into(), r.robj.into());
                o.insert(self.options.over.0.path().into(), r.over.into());
                if let Some((_, values)) = self.metric {
                    o.insert("metric".into(), serde_json::json!(values[k]));
                }
                o.insert("intervals".into(), serde_json::json!(r.intervals));
                o.insert("reasons".into(), serde_json::json!(r.reasons));
                serde_json::Value::Object(o)
            })
            .collect();
        let mut top = serde_json::json!({
            "param": self.options.param.0.path(),
            "over": self.options.over.0.path(),
        });
        if let Some((name, _)) = self.metric {
            top["metric"] = name.into();
        }
        top["rows"] = rows.into();
        json_compact(w, &top)
    }

    fn write_csv(&self, w: &mut dyn Write) -> io::Result<()> {
        let mut c = csv_writer(w);
        let mut header = vec![
            "Robj",
            self.options.over.0.path(),
            "lower",
            "lower_reason",
            "upper",
            "upper_reason",
            "reasons",
        ];
        if self.metric.is_some() {
            header.push("metric");
        }
        c.write_record(header)?;
        for (k, r) in self.rows.iter().enumerate() {
            let (robj, over) = (r.robj.to_string(), r.over.to_string());
            if r.intervals.is_empty() {
                let mut row = vec![
                    robj.clone(),
                    over.clone(),
                    String::new(),
                    String::new(),
                    String::new(),
                    String::new(),
                    r.reasons.join(" "),
                ];
                if self.metric.is_some() {
                    row.push(String::new());
                }
                c.write_record(row)?;
            }
            for (n, i) in r.intervals.iter().enumerate() {
                let mut row = vec![
                    robj.clone(),
                    over.clone(),
                    i.lower.to_string(),
                    i.lower_reason.clone(),
                    i.upper.to_string(),
                    i.upper_reason.clone(),
                    String::new(),
                ];
                if let Some((_, values)) = self.metric {
                    row.push(cell(values[k].get(n).copied().flatten()));
                }
                c.write_record(row)?;
            }
        }
        c.flush()
    }
}

/// `design` for a general design, in the shape of the paper form's: `{"x", "y", "objects",
/// "region": [{"x", "intervals": [{"lower", "lower_reason", "upper", "upper_reason"}],
/// "reasons"}], "recommended": {"x", "y", "margin", "interval"} | null, "warnings"}`, a table, or
/// CSV, one row per interval of the region. With `--objective holding_force` (as the paper
/// form): `"objective": "holding_force"` and `"recommended": {"x", "y", "holding_force":
/// {"force", "robj", "direction"}, "interval"} | null`.
#[derive(Debug, Clone, Copy)]
pub struct GeneralSynthesisReport<'a> {
    /// What was scanned (the ordinate is the limits' parameter, the abscissa its `over`).
    pub options: &'a GeneralLimitsOptions,
    /// The region and recommendation.
    pub synthesis: &'a GeneralSynthesis,
    /// With `--objective holding_force`: its recommendation (`None` when no grid point of the
    /// region holds every object) and the sentences about its trust, which replace the
    /// margin's.
    pub holding: Option<(
        Option<&'a HoldingRecommendation<GeneralInterval>>,
        &'a [String],
    )>,
}

impl Report for GeneralSynthesisReport<'_> {
    fn write_table(&self, w: &mut dyn Write) -> io::Result<()> {
        let (px, py) = (self.options.over.0.path(), self.options.param.0.path());
        let objects: Vec<f64> = self.options.objects.iter().map(|o| o.0).collect();
        writeln!(w, "objects: {objects:?} mm")?;
        writeln!(w, "{px:>16}  {py} interval holding every object")?;
        for b in &self.synthesis.bands {
            let iv = if b.intervals.is_empty() {
                format!("none ({})", b.reasons.join("; "))
            } else {
                b.intervals
                    .iter()
                    .map(|i| {
                        format!(
                            "[{:.4} ({}), {:.4} ({})]",
                            i.lower, i.lower_reason, i.upper, i.upper_reason
                        )
                    })
                    .collect::<Vec<_>>()
                    .join(" ")
            };
            writeln!(w, "{:>16.3}  {iv}", b.x)?;
        }
        if let Some((recommended, warnings)) = self.holding {
            match recommended {
                Some(r) => {
                    let weak = &r.holding_force;
                    let dir = match weak.direction {
                        crate::analyses::quality::Direction::Out => "pulled out",
                        crate::analyses::quality::Direction::In => "pushed in",
                    };
                    writeln!(
                        w,
                        "recommended (largest smallest holding force): {px} = {:.3}, {py} = {:.4}: holding force {:.4} N, limited by Robj {} mm {dir}",
                        r.x, r.y, weak.force, weak.robj
                    )?;
                }
                None => writeln!(
                    w,
                    "no grid point of this region holds every object in a stable grasp"
                )?,
            }
            for warning in warnings {
                writeln!(w, "warning: {warning}")?;
            }
            return Ok(());
        }
        match &self.synthesis.recommended {
            Some(r) => {
                let m = match r.margin {
                    Some(m) => format!("margin {m:.4} to the nearest limit"),
                    None => "no limit within the scanned range".to_string(),
                };
                writeln!(w, "recommended: {px} = {:.3}, {py} = {:.4} ({m})", r.x, r.y)?;
            }
            None => writeln!(w, "no design of the scanned region holds every object")?,
        }
        for warning in &self.synthesis.warnings {
            writeln!(w, "warning: {warning}")?;
        }
        Ok(())
    }

    fn write_json(&self, w: &mut dyn Write) -> io::Result<()> {
        let objects: Vec<f64> = self.options.objects.iter().map(|o| o.0).collect();
        if let Some((recommended, warnings)) = self.holding {
            return json_compact(
                w,
                &serde_json::json!({
                    "x": self.options.over.0.path(),
                    "y": self.options.param.0.path(),
                    "objects": objects,
                    "region": self.synthesis.bands,
                    "objective": "holding_force",
                    "recommended": recommended,
                    "warnings": warnings,
                }),
            );
        }
        json_compact(
            w,
            &serde_json::json!({
                "x": self.options.over.0.path(),
                "y": self.options.param.0.path(),
                "objects": objects,
                "region": self.synthesis.bands,
                "recommended": self.synthesis.recommended,
                "warnings": self.synthesis.warnings,
            }),
        )
    }

    fn write_csv(&self, w: &mut dyn Write) -> io::Result<()> {
        let (px, py) = (self.options.over.0.path(), self.options.param.0.path());
        let mut c = csv_writer(w);
        let (lo, hi) = (format!("{py}_lower"), format!("{py}_upper"));
        c.write_record([
            px,
            "interval",
            &lo,
            "lower_reason",
            &hi,
            "upper_reason",
            "reason",
        ])?;
        for b in &self.synthesis.bands {
            let x = b.x.to_string();
            if b.intervals.is_empty() {
                c.write_record([&x, "", "", "", "", "", &b.reasons.join("; ")])?;
            }
            for (k, i) in b.intervals.iter().enumerate() {
                c.write_record([
                    x.clone(),
                    (k + 1).to_string(),
                    i.lower.to_string(),
                    i.lower_reason.clone(),
                    i.upper.to_string(),
                    i.upper_reason.clone(),
                    String::new(),
                ])?;
            }
        }
        c.flush()
    }
}
