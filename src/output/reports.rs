//! Every command's result as a typed [`Report`]: the same data written as a table, JSON or CSV
//! through any [`Write`]. The command line only chooses the format and the destination.

use std::collections::BTreeMap;
use std::io::{self, Write};

use serde::Serialize;

use super::report::{EquilibriaJson, EquilibriumJson, equilibria_table, merged_json};
use super::write::{Report, csv_writer, json_compact, json_pretty};
use crate::Param;
use crate::analyses::landscape::Landscape;
use crate::analyses::limits::{LimitsOptions, Row};
use crate::analyses::map::{Cell, CellClass, MapOptions};
use crate::analyses::pullout::{Crossing, Pullout, Sample, Snap};
use crate::analyses::quality::Closing;
use crate::analyses::sweep::SweepRow;
use crate::analyses::synthesis::Synthesis;
use crate::finger::design::{Design, DesignJson};
use crate::finger::equilibrium::{Equilibrium, Reason, Verdict};
use crate::general::equilibria::GeneralEquilibrium;
use crate::gripper::Gripper;
use crate::gripper::equilibrium::GripperEquilibrium;
use crate::gripper::pullout::Pullout as GripperPullout;
use crate::gripper::report as gripper_report;
use crate::gripper::sweep::{SweepResult, write_csv as gripper_sweep_csv};

fn opt(v: Option<f64>) -> String {
    v.map_or(String::new(), |v| v.to_string())
}

/// A value with `digits` decimals for a table, `-` where it does not exist.
pub(crate) fn dash(v: Option<f64>, digits: usize) -> String {
    v.map_or("-".into(), |v| format!("{v:.digits$}"))
}

/// `equilibria`: every equilibrium of one design (Eqs. 8, 15), one CSV row each.
#[derive(Debug, Clone, Copy)]
pub struct EquilibriaReport<'a> {
    /// The design.
    pub design: &'a Design,
    /// Its equilibria on the distal profile (the closed form), by increasing Y.
    pub equilibria: &'a [Equilibrium],
    /// Its other equilibria (end corner, proximal phalanx, palm) from the general model.
    pub beyond: &'a [GeneralEquilibrium],
}

impl Report for EquilibriaReport<'_> {
    fn write_table(&self, w: &mut dyn Write) -> io::Result<()> {
        w.write_all(equilibria_table(self.design, self.equilibria, self.beyond).as_bytes())
    }

    fn write_json(&self, w: &mut dyn Write) -> io::Result<()> {
        json_pretty(
            w,
            &EquilibriaJson::new(self.design, self.equilibria, self.beyond),
        )
    }

    fn write_csv(&self, w: &mut dyn Write) -> io::Result<()> {
        let mut c = csv_writer(w);
        c.write_record([
            "index",
            "state",
            "y",
            "theta1",
            "theta2",
            "psi",
            "contact",
            "contact_force",
            "eigenvalues",
            "stable",
            "valid",
            "violations",
            "grasp",
            "contacts",
        ])?;
        for (i, j) in merged_json(self.design, self.equilibria, self.beyond)
            .iter()
            .enumerate()
        {
            let eig: Vec<String> = j.eigenvalues.iter().map(f64::to_string).collect();
            let contacts: Vec<String> = j
                .contacts
                .iter()
                .map(|c| format!("{}:{}:{}:{}", c.phalanx, c.at, c.position, c.force))
                .collect();
            c.write_record([
                (i + 1).to_string(),
                j.state.to_string(),
                j.y.to_string(),
                j.theta1.to_string(),
                j.theta2.to_string(),
                opt(j.psi),
                opt(j.contact),
                opt(j.contact_force),
                eig.join(" "),
                j.stable.to_string(),
                j.valid.to_string(),
                j.violations.join(" "),
                j.grasp.to_string(),
                contacts.join(" "),
            ])?;
        }
        c.flush()
    }
}

/// One object of `equilibria --objects`: its radius (mm) and the design with its equilibria, or
/// why the design is invalid (the message).
pub type ObjectCase = (
    f64,
    Result<(Design, Vec<Equilibrium>, Vec<GeneralEquilibrium>), String>,
);

/// `equilibria --objects`: the equilibria of one design for each of several objects, each with
/// its verdict; an object the design cannot take (e.g. Robj >= Rph) keeps its place with the
/// reason `invalid_design` and the message.
#[derive(Debug, Clone, Copy)]
pub struct ObjectsReport<'a> {
    /// Per object radius (mm): the design and its equilibria, or why the design is invalid.
    pub cases: &'a [ObjectCase],
}

impl Report for ObjectsReport<'_> {
    fn write_table(&self, w: &mut dyn Write) -> io::Result<()> {
        for (i, (robj, case)) in self.cases.iter().enumerate() {
            if i > 0 {
                writeln!(w)?;
            }
            match case {
                Ok((d, eqs, beyond)) => w.write_all(equilibria_table(d, eqs, beyond).as_bytes())?,
                Err(msg) => writeln!(w, "Robj = {robj} mm: invalid design: {msg}")?,
            }
        }
        Ok(())
    }

    fn write_json(&self, w: &mut dyn Write) -> io::Result<()> {
        let objects: Vec<serde_json::Value> = self
            .cases
            .iter()
            .map(|(robj, case)| match case {
                Ok((d, eqs, beyond)) => serde_json::to_value(EquilibriaJson::new(d, eqs, beyond))
                    .unwrap_or(serde_json::Value::Null),
                Err(msg) => serde_json::json!({
                    "Robj": robj,
                    "error": msg,
                    "verdict": Verdict::invalid_design(),
                }),
            })
            .collect();
        json_pretty(w, &serde_json::json!({ "objects": objects }))
    }

    fn write_csv(&self, w: &mut dyn Write) -> io::Result<()> {
        let mut c = csv_writer(w);
        c.write_record([
            "Robj",
            "index",
            "state",
            "y",
            "theta1",
            "theta2",
            "psi",
            "contact",
            "contact_force",
            "stable",
            "valid",
            "violations",
            "reason",
        ])?;
        for (robj, case) in self.cases {
            let (eqs, reason) = match case {
                Ok((d, eqs, beyond)) => (merged_json(d, eqs, beyond), Verdict::of(d, eqs).reason),
                Err(_) => (Vec::new(), Some(Reason::InvalidDesign)),
            };
            let reason = reason.map_or(String::new(), |r| r.name().to_string());
            // An object without equilibria keeps its row, with the reason.
            if eqs.is_empty() {
                let mut row = vec![robj.to_string(), "0".to_string()];
                row.extend(std::iter::repeat_n(String::new(), 10));
                row.push(reason.clone());
                c.write_record(&row)?;
            }
            for (i, e) in eqs.iter().enumerate() {
                c.write_record([
                    robj.to_string(),
                    (i + 1).to_string(),
                    e.state.to_string(),
                    e.y.to_string(),
                    e.theta1.to_string(),
                    e.theta2.to_string(),
                    opt(e.psi),
                    opt(e.contact),
                    opt(e.contact_force),
                    e.stable.to_string(),
                    e.valid.to_string(),
                    e.violations.join(" "),
                    reason.clone(),
                ])?;
            }
        }
        c.flush()
    }
}

/// `equilibria` for a general finger (docs/general-model.md): every symmetric equilibrium with
/// its contacts and active bounds, in the JSON shape of issue 9.
#[derive(Debug, Clone, Copy)]
pub struct GeneralEquilibriaReport<'a> {
    /// The report, as [`crate::general::report::general_report`] builds it.
    pub report: &'a crate::general::report::GeneralReport,
}

impl Report for GeneralEquilibriaReport<'_> {
    fn write_table(&self, w: &mut dyn Write) -> io::Result<()> {
        let r = self.report;
        writeln!(w, "design: {}", r.design)?;
        if r.equilibria.is_empty() {
            return writeln!(w, "no equilibrium with the object on the line of symmetry");
        }
        writeln!(
            w,
            "{:>2}  {:>8}  {:<9}  {:<28}  {:<30}  {:<12}  {:<6}  valid",
            "#",
            "Y [mm]",
            "grasp",
            "angles [rad]",
            "contacts (phalanx at mm: N)",
            "limits",
            "stable"
        )?;
        for (i, e) in r.equilibria.iter().enumerate() {
            let angles: Vec<String> = e.angles.iter().map(|a| format!("{a:.4}")).collect();
            let contacts: Vec<String> = e
                .contacts
                .iter()
                .map(|c| format!("{} {} {:.1}: {:.3}", c.phalanx, c.at, c.position, c.force))
                .collect();
            let limits: Vec<String> = e
                .limits
                .iter()
                .map(|l| format!("{} {}", l.joint, l.bound))
                .collect();
            let valid = if e.valid {
                "yes".to_string()
            } else {
                format!("no ({})", e.violations.join(", "))
            };
            writeln!(
                w,
                "{:>2}  {:>8.2}  {:<9}  {:<28}  {:<30}  {:<12}  {:<6}  {valid}",
                i + 1,
                e.y,
                e.grasp,
                angles.join(" "),
                contacts.join("; "),
                if limits.is_empty() {
                    "-".to_string()
                } else {
                    limits.join(", ")
                },
                if e.stable { "yes" } else { "no" },
            )?;
        }
        let grasps: Vec<String> = r
            .equilibria
            .iter()
            .filter(|e| e.stable && e.valid)
            .map(|e| format!("{} grasp at Y = {:.1} mm", e.grasp, e.y))
            .collect();
        if grasps.is_empty() {
            writeln!(w, "no stable grasp")
        } else {
            writeln!(w, "stable {}", grasps.join(" and "))
        }
    }

    fn write_json(&self, w: &mut dyn Write) -> io::Result<()> {
        json_pretty(w, self.report)
    }

    fn write_csv(&self, w: &mut dyn Write) -> io::Result<()> {
        let mut c = csv_writer(w);
        c.write_record([
            "index",
            "y",
            "grasp",
            "angles",
            "contacts",
            "limits",
            "stable",
            "valid",
            "violations",
        ])?;
        for (i, e) in self.report.equilibria.iter().enumerate() {
            let angles: Vec<String> = e.angles.iter().map(f64::to_string).collect();
            let contacts: Vec<String> = e
                .contacts
                .iter()
                .map(|c| format!("{}:{}:{}:{}", c.phalanx, c.at, c.position, c.force))
                .collect();
            let limits: Vec<String> = e
                .limits
                .iter()
                .map(|l| format!("{}:{}", l.joint, l.bound))
                .collect();
            c.write_record([
                (i + 1).to_string(),
                e.y.to_string(),
                e.grasp.to_string(),
                angles.join(" "),
                contacts.join(" "),
                limits.join(" "),
                e.stable.to_string(),
                e.valid.to_string(),
                e.violations.join(" "),
            ])?;
        }
        c.flush()
    }
}

/// One labelled pull-out run (Section II.D): the label is empty for the base design alone.
#[derive(Debug, Clone)]
pub struct PulloutSeries<'a> {
    /// The series' label (e.g. `Robj=40`), empty for a single run.
    pub label: String,
    /// Its design.
    pub design: &'a Design,
    /// Its run.
    pub run: &'a Pullout,
}

/// `pullout`: one or several pull-out runs (Figs. 7-9).
#[derive(Debug, Clone)]
pub struct PulloutReport<'a> {
    /// The runs, in the order asked.
    pub series: Vec<PulloutSeries<'a>>,
}

#[derive(Serialize)]
struct RunJson<'a> {
    samples: &'a [Sample],
    crossings: &'a [Crossing],
    snaps: &'a [Snap],
}

#[derive(Serialize)]
struct SeriesJson<'a> {
    label: &'a str,
    design: DesignJson,
    #[serde(flatten)]
    run: RunJson<'a>,
}

fn run_json(p: &Pullout) -> RunJson<'_> {
    RunJson {
        samples: &p.samples,
        crossings: &p.crossings,
        snaps: &p.snaps,
    }
}

fn pullout_table(w: &mut dyn Write, label: &str, r: &Pullout) -> io::Result<()> {
    if !label.is_empty() {
        writeln!(w, "== {label}")?;
    }
    writeln!(
        w,
        "{:>8}  {:>9}  {:>8}  {:>8}  {:>8}  {:>12}  state",
        "Y [mm]", "force [N]", "θ1 [rad]", "θ2 [rad]", "Ψ [rad]", "contact [mm]"
    )?;
    for x in &r.samples {
        writeln!(
            w,
            "{:>8.2}  {:>9.4}  {:>8}  {:>8}  {:>8}  {:>12}  {}",
            x.y,
            x.force,
            dash(x.theta1, 4),
            dash(x.theta2, 4),
            dash(x.psi, 4),
            dash(x.contact, 2),
            x.state.name()
        )?;
    }
    for c in &r.crossings {
        let kind = if c.stable { "stable" } else { "unstable" };
        writeln!(w, "equilibrium at Y = {:.2} mm ({kind})", c.y)?;
    }
    for n in &r.snaps {
        writeln!(
            w,
            "snap at Y = {:.2} mm: θ1 jumps from {:.4} to {:.4} rad",
            n.y, n.theta1_before, n.theta1_after
        )?;
    }
    if r.crossings.is_empty() {
        writeln!(w, "no equilibrium with the contact on the phalanx")?;
    }
    Ok(())
}

impl Report for PulloutReport<'_> {
    fn write_table(&self, w: &mut dyn Write) -> io::Result<()> {
        for s in &self.series {
            pullout_table(w, &s.label, s.run)?;
        }
        Ok(())
    }

    fn write_json(&self, w: &mut dyn Write) -> io::Result<()> {
        if let [one] = self.series.as_slice() {
            return json_pretty(w, &run_json(one.run));
        }
        let series: Vec<SeriesJson> = self
            .series
            .iter()
            .map(|s| SeriesJson {
                label: &s.label,
                design: s.design.into(),
                run: run_json(s.run),
            })
            .collect();
        json_pretty(w, &serde_json::json!({ "series": series }))
    }

    fn write_csv(&self, w: &mut dyn Write) -> io::Result<()> {
        let mut c = csv_writer(w);
        c.write_record([
            "series", "y", "force", "theta1", "theta2", "psi", "contact", "state",
        ])?;
        for s in &self.series {
            for x in &s.run.samples {
                c.write_record([
                    s.label.clone(),
                    x.y.to_string(),
                    x.force.to_string(),
                    opt(x.theta1),
                    opt(x.theta2),
                    opt(x.psi),
                    opt(x.contact),
                    x.state.name().to_string(),
                ])?;
            }
        }
        c.flush()
    }
}

/// `limits`: the intervals of one parameter with a stable precision grasp, against another,
/// for several objects (Figs. 11, 12).
#[derive(Debug, Clone, Copy)]
pub struct LimitsReport<'a> {
    /// The options of the run (the parameters' names).
    pub options: &'a LimitsOptions,
    /// One row per object and abscissa.
    pub rows: &'a [Row],
    /// With `--metric`: its name and, per row, its value at each interval's midpoint.
    pub metric: Option<(&'a str, &'a [Vec<Option<f64>>])>,
}

impl Report for LimitsReport<'_> {
    fn write_table(&self, w: &mut dyn Write) -> io::Result<()> {
        let o = self.options;
        writeln!(
            w,
            "{:>6}  {:>10}  intervals of {} with a stable precision grasp",
            "Robj",
            o.over.symbol(),
            o.param.symbol()
        )?;
        for r in self.rows {
            let iv = if r.intervals.is_empty() {
                format!("none ({})", reason_names(&r.reasons))
            } else {
                intervals_text(&r.intervals, 6)
            };
            let metric = match self.metric {
                Some((name, values)) if !r.intervals.is_empty() => {
                    let k = self
                        .rows
                        .iter()
                        .position(|x| std::ptr::eq(x, r))
                        .unwrap_or(0);
                    let v: Vec<String> = values[k].iter().map(|v| opt(*v)).collect();
                    format!("  {name} at the midpoints: {}", v.join(", "))
                }
                _ => String::new(),
            };
            writeln!(w, "{:>6}  {:>10.4}  {iv}{metric}", r.robj, r.over)?;
        }
        Ok(())
    }

    fn write_json(&self, w: &mut dyn Write) -> io::Result<()> {
        let o = self.options;
        let rows: Vec<serde_json::Value> = self
            .rows
            .iter()
            .enumerate()
            .map(|(k, r)| {
                let mut m = serde_json::Map::new();
                m.insert("Robj".into(), r.robj.into());
                m.insert(o.over.symbol().into(), r.over.into());
                if let Some((_, values)) = self.metric {
                    m.insert(
                        "metric".into(),
                        serde_json::to_value(&values[k]).unwrap_or_default(),
                    );
                }
                m.insert(
                    "intervals".into(),
                    serde_json::to_value(&r.intervals).unwrap_or_default(),
                );
                m.insert(
                    "reasons".into(),
                    r.reasons
                        .iter()
                        .map(|x| x.name())
                        .collect::<Vec<_>>()
                        .into(),
                );
                serde_json::Value::Object(m)
            })
            .collect();
        let mut top = serde_json::json!({ "param": o.param.symbol(), "over": o.over.symbol() });
        if let Some((name, _)) = self.metric {
            top["metric"] = name.into();
        }
        top["rows"] = rows.into();
        json_pretty(w, &top)
    }

    fn write_csv(&self, w: &mut dyn Write) -> io::Result<()> {
        let mut c = csv_writer(w);
        let (p, o) = (self.options.param.symbol(), self.options.over.symbol());
        c.write_record([
            "Robj",
            o,
            "interval",
            &format!("{p}_lower"),
            "lower_reason",
            &format!("{p}_upper"),
            "upper_reason",
            "reason",
        ])?;
        for r in self.rows {
            // A row without interval is kept, with why: interval 0 and empty ends.
            if r.intervals.is_empty() {
                c.write_record([
                    r.robj.to_string(),
                    r.over.to_string(),
                    "0".to_string(),
                    String::new(),
                    String::new(),
                    String::new(),
                    String::new(),
                    reason_names(&r.reasons),
                ])?;
            }
            for (k, i) in r.intervals.iter().enumerate() {
                c.write_record([
                    r.robj.to_string(),
                    r.over.to_string(),
                    (k + 1).to_string(),
                    i.lower.to_string(),
                    i.lower_reason.name().to_string(),
                    i.upper.to_string(),
                    i.upper_reason.name().to_string(),
                    String::new(),
                ])?;
            }
        }
        c.flush()
    }
}

/// Intervals for a table: `[0.4218 (leaves_limit), 1.2052 (beyond_tip)] ...` with `digits`
/// decimals.
fn intervals_text(intervals: &[crate::analyses::limits::Interval], digits: usize) -> String {
    intervals
        .iter()
        .map(|i| {
            format!(
                "[{:.digits$} ({}), {:.digits$} ({})]",
                i.lower,
                i.lower_reason.name(),
                i.upper,
                i.upper_reason.name()
            )
        })
        .collect::<Vec<_>>()
        .join(" ")
}

/// Reasons for "no grasp" joined for a table or CSV cell: `beyond_tip; leaves_limit`.
fn reason_names(reasons: &[crate::finger::equilibrium::Reason]) -> String {
    reasons
        .iter()
        .map(|r| r.name())
        .collect::<Vec<_>>()
        .join("; ")
}

/// `map`: every design of a grid over two parameters, classified.
#[derive(Debug, Clone, Copy)]
pub struct MapReport<'a> {
    /// The grid's parameters and ranges.
    pub options: &'a MapOptions,
    /// The cells.
    pub cells: &'a [Cell],
}

impl MapReport<'_> {
    fn counts(&self) -> BTreeMap<&'static str, usize> {
        let mut counts: BTreeMap<&str, usize> = BTreeMap::new();
        for class in CellClass::ALL {
            counts.insert(class.name(), 0);
        }
        for c in self.cells {
            *counts.entry(c.class.name()).or_default() += 1;
        }
        counts
    }
}

impl Report for MapReport<'_> {
    fn write_table(&self, w: &mut dyn Write) -> io::Result<()> {
        let (x, y) = (self.options.x.0.symbol(), self.options.y.0.symbol());
        writeln!(w, "{} cells over {x} × {y}", self.cells.len())?;
        let counts = self.counts();
        for class in CellClass::ALL {
            writeln!(w, "{:>16}: {}", class.name(), counts[class.name()])?;
        }
        Ok(())
    }

    fn write_json(&self, w: &mut dyn Write) -> io::Result<()> {
        let (x, y) = (self.options.x.0.symbol(), self.options.y.0.symbol());
        json_pretty(
            w,
            &serde_json::json!({
                "x": x,
                "y": y,
                "counts": self.counts(),
                "cells": self.cells,
            }),
        )
    }

    fn write_csv(&self, w: &mut dyn Write) -> io::Result<()> {
        let mut c = csv_writer(w);
        // A map coloured by a metric (`--metric`) has one more column, `metric`.
        let metric = self.cells.iter().any(|c| c.metric.is_some());
        let mut header = vec![
            self.options.x.0.symbol(),
            self.options.y.0.symbol(),
            "class",
            "grasp_y",
            "stiffness",
            "tip_margin",
            "limit_margin",
            "contact_force",
            "limit_clearance",
        ];
        if metric {
            header.push("metric");
        }
        c.write_record(header)?;
        for cell in self.cells {
            let mut row = vec![
                cell.x.to_string(),
                cell.y.to_string(),
                cell.class.name().to_string(),
                opt(cell.grasp_y),
                opt(cell.stiffness),
                opt(cell.tip_margin),
                opt(cell.limit_margin),
                opt(cell.contact_force),
                opt(cell.limit_clearance),
            ];
            if metric {
                row.push(opt(cell.metric));
            }
            c.write_record(row)?;
        }
        c.flush()
    }
}

/// `sweep`: every equilibrium along one parameter for several objects and designs (Fig. 10).
#[derive(Debug, Clone, Copy)]
pub struct SweepReport<'a> {
    /// The swept parameter.
    pub over: Param,
    /// One row per series, object and value.
    pub rows: &'a [SweepRow],
}

impl SweepReport<'_> {
    fn rows(&self, w: &mut dyn Write, delimiter: u8) -> io::Result<()> {
        let mut c = csv::WriterBuilder::new()
            .delimiter(delimiter)
            .from_writer(w);
        c.write_record([
            "series",
            "Robj",
            self.over.symbol(),
            "grasp_y",
            "equilibria",
            "valid_design",
        ])?;
        for r in self.rows {
            c.write_record([
                r.series.clone(),
                r.robj.to_string(),
                r.over.to_string(),
                r.grasp_y().map_or("-".to_string(), |y| format!("{y:.2}")),
                r.equilibria.as_ref().map_or(0, Vec::len).to_string(),
                r.equilibria.is_some().to_string(),
            ])?;
        }
        c.flush()
    }
}

impl Report for SweepReport<'_> {
    /// Tab-separated columns.
    fn write_table(&self, w: &mut dyn Write) -> io::Result<()> {
        self.rows(w, b'\t')
    }

    fn write_json(&self, w: &mut dyn Write) -> io::Result<()> {
        let over = self.over;
        let rows: Vec<serde_json::Value> = self
            .rows
            .iter()
            .map(|r| {
                let eqs: Vec<EquilibriumJson> = r
                    .equilibria
                    .iter()
                    .flatten()
                    .map(EquilibriumJson::from)
                    .collect();
                let mut m = serde_json::Map::new();
                m.insert("series".into(), r.series.clone().into());
                m.insert("Robj".into(), r.robj.into());
                m.insert(over.symbol().into(), r.over.into());
                m.insert("valid_design".into(), r.equilibria.is_some().into());
                m.insert("grasp_y".into(), r.grasp_y().into());
                m.insert(
                    "equilibria".into(),
                    serde_json::to_value(eqs).unwrap_or_default(),
                );
                serde_json::Value::Object(m)
            })
            .collect();
        json_pretty(
            w,
            &serde_json::json!({ "over": over.symbol(), "rows": rows }),
        )
    }

    fn write_csv(&self, w: &mut dyn Write) -> io::Result<()> {
        self.rows(w, b',')
    }
}

/// `landscape`: the potential energy V (Eq. 15) over a grid of (Yobj, θ1) (Figs. 4-6).
#[derive(Debug, Clone, Copy)]
pub struct LandscapeReport<'a> {
    /// The landscape.
    pub landscape: &'a Landscape,
}

fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

impl Report for LandscapeReport<'_> {
    fn write_table(&self, w: &mut dyn Write) -> io::Result<()> {
        let l = self.landscape;
        let o = &l.options;
        let values: Vec<f64> = l.energy.iter().copied().filter(|v| v.is_finite()).collect();
        let (lo, hi) = values
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            });
        writeln!(
            w,
            "grid: Y {}..{} mm × θ1 {}..{} rad, {} × {} points",
            o.y_from, o.y_to, o.theta1_from, o.theta1_to, o.y_points, o.theta1_points
        )?;
        writeln!(
            w,
            "V: {lo:.2} .. {hi:.2} N·mm over {} points in contact (of {})",
            values.len(),
            l.energy.len()
        )?;
        let excluded = l.beyond_limit.iter().filter(|v| **v > 0.0).count();
        if !l.bound.is_empty() {
            writeln!(
                w,
                "the mechanical limit excludes {excluded} grid points (θ2 > θ2ML)"
            )?;
        }
        for e in &l.equilibria {
            let kind = if e.stable() { "stable" } else { "unstable" };
            writeln!(
                w,
                "equilibrium ({}, {kind}) at Y = {:.2} mm, θ1 = {:.4} rad",
                e.state.name(),
                e.y,
                e.theta1
            )?;
        }
        Ok(())
    }

    /// `{"y": [...], "theta1": [...], "energy": [[V at (y_i, θ1_j) for i] for j], "beyond_limit":
    /// (same shape), "equilibria": [...]}`; `null` where the object is not in contact.
    fn write_json(&self, w: &mut dyn Write) -> io::Result<()> {
        let l = self.landscape;
        let (ys, ts) = (l.options.ys(), l.options.theta1s());
        let grid = |field: &[f64]| -> Vec<Vec<Option<f64>>> {
            (0..ts.len())
                .map(|j| {
                    (0..ys.len())
                        .map(|i| finite(field[l.index(i, j)]))
                        .collect()
                })
                .collect()
        };
        let eqs: Vec<EquilibriumJson> = l.equilibria.iter().map(EquilibriumJson::from).collect();
        json_compact(
            w,
            &serde_json::json!({
                "y": ys,
                "theta1": ts,
                "energy": grid(&l.energy),
                "beyond_limit": grid(&l.beyond_limit),
                "equilibria": eqs,
            }),
        )
    }

    fn write_csv(&self, w: &mut dyn Write) -> io::Result<()> {
        let l = self.landscape;
        let mut c = csv_writer(w);
        c.write_record(["y", "theta1", "energy", "beyond_limit"])?;
        let (ys, ts) = (l.options.ys(), l.options.theta1s());
        for (j, t) in ts.iter().enumerate() {
            for (i, y) in ys.iter().enumerate() {
                let k = l.index(i, j);
                c.write_record([
                    y.to_string(),
                    t.to_string(),
                    opt(finite(l.energy[k])),
                    opt(finite(l.beyond_limit[k])),
                ])?;
            }
        }
        c.flush()
    }
}

/// `design`: the design region holding every object and the recommended design (Section IV.A).
#[derive(Debug, Clone, Copy)]
pub struct SynthesisReport<'a> {
    /// `limit` or `spring`.
    pub space: &'a str,
    /// The abscissa parameter.
    pub x: Param,
    /// The ordinate parameter.
    pub y: Param,
    /// The object radii (mm).
    pub objects: &'a [f64],
    /// The region and recommendation.
    pub synthesis: &'a Synthesis,
    /// With `--objective holding_force`: its recommendation, which replaces the margin's.
    pub holding: Option<HoldingObjective<'a>>,
}

/// The recommendation of `design --objective holding_force`: the feasible grid point whose
/// smallest holding force over the objects is largest, and the sentences about its trust.
#[derive(Debug, Clone, Copy)]
pub struct HoldingObjective<'a> {
    /// `None` when no grid point of the region holds every object.
    pub recommended: Option<&'a crate::analyses::synthesis::HoldingRecommendation>,
    /// Where it sits on the edge of a scan.
    pub warnings: &'a [String],
}

/// "of radius 20-55 mm" for a list of object radii.
pub fn describe_objects(objects: &[f64]) -> String {
    let (lo, hi) = objects
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    format!("of radius {lo}-{hi} mm")
}

impl Report for SynthesisReport<'_> {
    fn write_table(&self, w: &mut dyn Write) -> io::Result<()> {
        let (px, py, s) = (self.x.symbol(), self.y.symbol(), self.synthesis);
        writeln!(w, "objects: {:?} mm", self.objects)?;
        writeln!(w, "{px:>10}  {py} interval holding every object")?;
        for b in &s.bands {
            let iv = if b.intervals.is_empty() {
                format!("none ({})", b.reasons.join("; "))
            } else {
                intervals_text(&b.intervals, 4)
            };
            writeln!(w, "{:>10.3}  {iv}", b.x)?;
        }
        if let Some(h) = &self.holding {
            return match h.recommended {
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
                    for warning in h.warnings {
                        writeln!(w, "warning: {warning}")?;
                    }
                    Ok(())
                }
                None => writeln!(
                    w,
                    "no grid point of this region holds every object {} in a stable precision grasp",
                    describe_objects(self.objects)
                ),
            };
        }
        match s.recommended {
            Some(r) => {
                let margin = match r.margin {
                    Some(m) => format!("margin {m:.4} to the nearest limit"),
                    None => "no limit within the scanned range".to_string(),
                };
                writeln!(
                    w,
                    "recommended: {px} = {:.3}, {py} = {:.4} ({margin})",
                    r.x, r.y
                )?;
                for warning in &s.warnings {
                    writeln!(w, "warning: {warning}")?;
                }
                Ok(())
            }
            None => writeln!(
                w,
                "no design in this region holds every object {} in a stable precision grasp",
                describe_objects(self.objects)
            ),
        }
    }

    fn write_json(&self, w: &mut dyn Write) -> io::Result<()> {
        if let Some(h) = &self.holding {
            return json_pretty(
                w,
                &serde_json::json!({
                    "space": self.space,
                    "x": self.x.symbol(),
                    "y": self.y.symbol(),
                    "objects": self.objects,
                    "region": self.synthesis.bands,
                    "objective": "holding_force",
                    "recommended": h.recommended,
                    "warnings": h.warnings,
                }),
            );
        }
        json_pretty(
            w,
            &serde_json::json!({
                "space": self.space,
                "x": self.x.symbol(),
                "y": self.y.symbol(),
                "objects": self.objects,
                "region": self.synthesis.bands,
                "recommended": self.synthesis.recommended,
                "warnings": self.synthesis.warnings,
            }),
        )
    }

    /// One row per interval of the region; the recommendation is not a row (see the JSON).
    fn write_csv(&self, w: &mut dyn Write) -> io::Result<()> {
        let (px, py) = (self.x.symbol(), self.y.symbol());
        let mut c = csv_writer(w);
        c.write_record([
            px,
            "interval",
            &format!("{py}_lower"),
            "lower_reason",
            &format!("{py}_upper"),
            "upper_reason",
            "reason",
        ])?;
        for b in &self.synthesis.bands {
            // A band without interval is kept, with why.
            if b.intervals.is_empty() {
                c.write_record([
                    b.x.to_string(),
                    "0".to_string(),
                    String::new(),
                    String::new(),
                    String::new(),
                    String::new(),
                    b.reasons.join("; "),
                ])?;
            }
            for (k, i) in b.intervals.iter().enumerate() {
                c.write_record([
                    b.x.to_string(),
                    (k + 1).to_string(),
                    i.lower.to_string(),
                    i.lower_reason.name().to_string(),
                    i.upper.to_string(),
                    i.upper_reason.name().to_string(),
                    String::new(),
                ])?;
            }
        }
        c.flush()
    }
}

/// `gripper equilibria`: every equilibrium of the two-finger gripper (Section II.A).
#[derive(Debug, Clone, Copy)]
pub struct GripperEquilibriaReport<'a> {
    /// The gripper.
    pub gripper: &'a Gripper,
    /// Its equilibria.
    pub equilibria: &'a [GripperEquilibrium],
}

impl Report for GripperEquilibriaReport<'_> {
    fn write_table(&self, w: &mut dyn Write) -> io::Result<()> {
        w.write_all(gripper_report::equilibria_table(self.gripper, self.equilibria).as_bytes())
    }

    fn write_json(&self, w: &mut dyn Write) -> io::Result<()> {
        json_pretty(
            w,
            &gripper_report::GripperEquilibriaJson::new(self.gripper, self.equilibria),
        )
    }

    fn write_csv(&self, w: &mut dyn Write) -> io::Result<()> {
        let mut c = csv_writer(w);
        c.write_record([
            "index",
            "x",
            "y",
            "stable",
            "valid",
            "left_state",
            "left_theta1",
            "left_theta2",
            "left_contact_force",
            "right_state",
            "right_theta1",
            "right_theta2",
            "right_contact_force",
        ])?;
        for (i, e) in self.equilibria.iter().enumerate() {
            c.write_record([
                (i + 1).to_string(),
                e.x.to_string(),
                e.y.to_string(),
                e.stable().to_string(),
                e.valid().to_string(),
                e.left.state.name().to_string(),
                e.left.theta1.to_string(),
                e.left.theta2.to_string(),
                e.left.contact_force.to_string(),
                e.right.state.name().to_string(),
                e.right.theta1.to_string(),
                e.right.theta2.to_string(),
                e.right.contact_force.to_string(),
            ])?;
        }
        c.flush()
    }
}

/// `gripper sweep`: the Section II.A reference gripper over a grid of designs.
#[derive(Debug, Clone, Copy)]
pub struct GripperSweepReport<'a> {
    /// The sweep.
    pub result: &'a SweepResult,
}

impl Report for GripperSweepReport<'_> {
    fn write_table(&self, w: &mut dyn Write) -> io::Result<()> {
        w.write_all(gripper_report::sweep_table(self.result).as_bytes())
    }

    /// Compact (one line): a sweep may hold millions of designs.
    fn write_json(&self, w: &mut dyn Write) -> io::Result<()> {
        json_compact(w, &gripper_report::SweepJson::from(self.result))
    }

    fn write_csv(&self, w: &mut dyn Write) -> io::Result<()> {
        gripper_sweep_csv(self.result, w)
    }
}

/// `gripper pullout`: the pull-out curve with the object free in x.
#[derive(Debug, Clone, Copy)]
pub struct GripperPulloutReport<'a> {
    /// The gripper.
    pub gripper: &'a Gripper,
    /// The curve.
    pub pullout: &'a GripperPullout,
}

impl Report for GripperPulloutReport<'_> {
    fn write_table(&self, w: &mut dyn Write) -> io::Result<()> {
        w.write_all(gripper_report::pullout_table(self.gripper, self.pullout).as_bytes())
    }

    fn write_json(&self, w: &mut dyn Write) -> io::Result<()> {
        json_pretty(
            w,
            &gripper_report::PulloutJson::new(self.gripper, self.pullout),
        )
    }

    fn write_csv(&self, w: &mut dyn Write) -> io::Result<()> {
        w.write_all(gripper_report::pullout_csv(self.pullout).as_bytes())
    }
}

/// The gripper's pull-out curve as a chart: Fobj,y against Y, one piece per run of held
/// samples, the loss marked on the zero line.
pub fn gripper_pullout_chart<R>(title: &str, p: &GripperPullout<R>) -> super::plot::LineChart {
    use super::plot::{LineChart, Marker, Series, Stroke};
    let points: Vec<(f64, f64)> = p
        .samples
        .iter()
        .filter(|s| s.force_y.is_finite())
        .map(|s| (s.y, s.force_y))
        .collect();
    let markers = p
        .lost
        .iter()
        .map(|l| Marker {
            x: l.y,
            y: 0.0,
            filled: false,
            color: 0,
        })
        .collect();
    LineChart {
        title: title.to_string(),
        x_label: "Object position Yobj [mm]".to_string(),
        y_label: "Pull-out force Fobj,y = ∂V/∂Y [N]".to_string(),
        series: vec![Series {
            label: "gripper, object free in x".to_string(),
            pieces: if points.is_empty() {
                Vec::new()
            } else {
                vec![points]
            },
            dashed_pieces: Vec::new(),
            stroke: Stroke::Solid,
            color: 0,
        }],
        markers,
        zero_line: true,
        marker_note: p
            .lost
            .as_ref()
            .map(|_| "open: where the object is lost".to_string()),
    }
}

/// `analyze`: the equilibria found in measured pull-out data (Section II.D), one CSV row each.
#[derive(Debug, Clone, Copy)]
pub struct AnalysisReport<'a> {
    /// The design the data are compared with.
    pub design: &'a Design,
    /// The analysis.
    pub analysis: &'a crate::experiment::analysis::Analysis,
}

impl Report for AnalysisReport<'_> {
    fn write_table(&self, w: &mut dyn Write) -> io::Result<()> {
        w.write_all(self.analysis.table(self.design).as_bytes())
    }

    fn write_json(&self, w: &mut dyn Write) -> io::Result<()> {
        json_pretty(w, &self.analysis.to_json())
    }

    /// `y_mean,y_std,stable,runs,model_y` (mm; `model_y` empty without `--compare`).
    fn write_csv(&self, w: &mut dyn Write) -> io::Result<()> {
        let mut c = csv_writer(w);
        c.write_record(["y_mean", "y_std", "stable", "runs", "model_y"])?;
        for e in &self.analysis.to_json().equilibria {
            c.write_record([
                e.y_mean.to_string(),
                opt(e.y_std),
                e.stable.to_string(),
                e.runs.to_string(),
                opt(e.model_y.flatten()),
            ])?;
        }
        c.flush()
    }
}

/// `close`: the path of the object held while the finger closes, then released, and where it
/// ends (`grasp` at Y, `ejected`, `escaped`; issue 12).
#[derive(Debug, Clone, Copy)]
pub struct CloseReport<'a>(pub &'a Closing);

impl Report for CloseReport<'_> {
    fn write_table(&self, w: &mut dyn Write) -> io::Result<()> {
        let c = self.0;
        writeln!(w, "  Y [mm]  force [N]  θ1 [rad]  θ2 [rad]  state")?;
        for s in &c.path {
            writeln!(
                w,
                "{:8.2} {:10.4} {:>9} {:>9}  {}",
                s.y,
                s.force,
                dash(s.theta1, 4),
                dash(s.theta2, 4),
                s.state.name()
            )?;
        }
        match c.outcome.y() {
            Some(y) => writeln!(w, "grasp at Y = {y:.2} mm"),
            None => writeln!(w, "{}", c.outcome.name()),
        }
    }

    fn write_json(&self, w: &mut dyn Write) -> io::Result<()> {
        let c = self.0;
        let path: Vec<_> = c
            .path
            .iter()
            .map(|s| {
                serde_json::json!({"y": s.y, "force": s.force, "theta1": s.theta1,
                                   "theta2": s.theta2, "state": s.state.name()})
            })
            .collect();
        json_pretty(
            w,
            &serde_json::json!({"outcome": c.outcome.name(), "y": c.outcome.y(), "path": path}),
        )
    }

    fn write_csv(&self, w: &mut dyn Write) -> io::Result<()> {
        let mut c = csv_writer(w);
        c.write_record(["y", "force", "theta1", "theta2", "state"])?;
        for s in &self.0.path {
            c.write_record([
                s.y.to_string(),
                s.force.to_string(),
                opt(s.theta1),
                opt(s.theta2),
                s.state.name().to_string(),
            ])?;
        }
        c.flush()
    }
}

/// `compare`: several designs side by side (issue 12, item 6): per object and design the stable
/// grasps with their quality, or why there is none, and the margins to the design limits. A
/// general design (GENERAL.md) has its own verdict (its class), its grasps in the shape of its
/// `equilibria --json` (with `state` and `contact_force` added) and no margins; with a general
/// design among them the table and the CSV add each grasp's kind and contacts.
#[derive(Debug, Clone, Copy)]
pub struct CompareReport<'a> {
    /// The designs' names (file stems, told apart).
    pub names: &'a [String],
    /// The design files, as given.
    pub files: &'a [std::path::PathBuf],
    /// The designs as read (each with its own Robj).
    pub designs: &'a [crate::analyses::compare::Compared],
    /// The object radii (mm).
    pub objects: &'a [f64],
    /// `cases[object][design]`.
    pub cases: &'a [Vec<crate::analyses::compare::Case>],
}

/// The verdict of one paper-form case of a comparison (`None` for a general design).
fn case_verdict(case: &crate::analyses::compare::Case) -> Option<Verdict> {
    use crate::analyses::compare::Case;
    match case {
        Case::Invalid(_) => Some(Verdict::invalid_design()),
        Case::Valid { verdict, .. } => Some(*verdict),
        Case::General { .. } => None,
    }
}

/// A general case's reason for having no stable precision grasp: its class's name (`power`:
/// only a power grasp; `unstable_only`, `no_valid`, `no_equilibrium`); `None` with one.
fn general_reason(class: crate::general::scan::GeneralClass) -> Option<&'static str> {
    use crate::general::scan::GeneralClass;
    (class != GeneralClass::Precision).then(|| class.name())
}

/// What a general design's class says, for the table.
fn general_explain(class: crate::general::scan::GeneralClass) -> &'static str {
    use crate::general::scan::GeneralClass;
    match class {
        GeneralClass::Precision => "a stable precision grasp",
        GeneralClass::Power => "only a power grasp (several contacts) is stable",
        GeneralClass::UnstableOnly => "every valid equilibrium is unstable",
        GeneralClass::NoValid => "no equilibrium is valid",
        GeneralClass::NoEquilibrium => "no equilibrium at all",
        GeneralClass::Invalid => "the design is invalid",
    }
}

/// Whether a case has a stable precision grasp, and the reason's name when it has none.
fn case_verdict_parts(case: &crate::analyses::compare::Case) -> (bool, Option<&'static str>) {
    use crate::analyses::compare::Case;
    match case {
        Case::General { class, .. } => (
            *class == crate::general::scan::GeneralClass::Precision,
            general_reason(*class),
        ),
        _ => {
            let v = case_verdict(case).unwrap_or_else(Verdict::invalid_design);
            (v.stable_grasp, v.reason.map(Reason::name))
        }
    }
}

/// The JSON verdict of one case: the paper form's `{"stable_grasp", "y", "reason"}`; for a
/// general design the same keys (`stable_grasp` a stable valid precision grasp, `y` the lowest,
/// `reason` [`general_reason`]) and its `class`.
fn case_verdict_json(case: &crate::analyses::compare::Case) -> serde_json::Value {
    use crate::analyses::compare::Case;
    match case {
        Case::General { class, grasp_y, .. } => {
            let precision = *class == crate::general::scan::GeneralClass::Precision;
            serde_json::json!({
                "stable_grasp": precision,
                "y": if precision { *grasp_y } else { None },
                "reason": general_reason(*class),
                "class": class.name(),
            })
        }
        _ => serde_json::json!(case_verdict(case)),
    }
}

/// The JSON of one grasp of a comparison: as `equilibria --json` names its fields (a general
/// grasp: its element of `equilibria --json` with `state` and `contact_force`, the distal
/// phalanx's contact force, added).
fn compare_grasp_json(g: &crate::analyses::compare::GraspRef) -> serde_json::Value {
    use crate::analyses::compare::GraspRef;
    match g {
        GraspRef::Paper(g) => {
            let (e, q) = (&g.equilibrium, &g.quality);
            serde_json::json!({
                "y": e.y,
                "state": e.state.name(),
                "theta1": e.theta1,
                "theta2": e.theta2,
                "contact_force": e.contact_force,
                "basin": [q.basin.lo.y, q.basin.hi.y],
                "holding_force": {"out": q.holding_force.out.force, "in": q.holding_force.inward.force},
                "barrier": {"out": q.barrier.out.energy, "in": q.barrier.inward.energy},
                "stiffness": q.stiffness,
            })
        }
        GraspRef::General(gq) => {
            let e = &gq.equilibrium;
            let json = crate::general::report::EquilibriumJson {
                quality: Some(super::report::QualityJson::from_quality(&gq.quality)),
                ..crate::general::report::EquilibriumJson::from(e)
            };
            let mut v = serde_json::to_value(json).unwrap_or(serde_json::Value::Null);
            if let Some(o) = v.as_object_mut() {
                let distal = e.angles.len();
                let force = e
                    .contacts
                    .iter()
                    .find(|c| c.candidate.phalanx_number() == distal)
                    .map(|c| c.force);
                o.insert("state".into(), g.state().into());
                o.insert("contact_force".into(), force.into());
            }
            v
        }
    }
}

fn margin_end_json(m: &crate::analyses::compare::MarginEnd) -> serde_json::Value {
    serde_json::json!({"distance": m.distance, "at": m.at, "reason": m.reason.name()})
}

/// The parameters with a margin in any case, in [`Param::ALL`] order.
fn margin_params(cases: &[Vec<crate::analyses::compare::Case>]) -> Vec<Param> {
    Param::ALL
        .into_iter()
        .filter(|p| {
            cases
                .iter()
                .flatten()
                .any(|c| c.margins().iter().any(|m| m.param == *p))
        })
        .collect()
}

/// Whether any case of a comparison is a general design's.
fn any_general(cases: &[Vec<crate::analyses::compare::Case>]) -> bool {
    cases
        .iter()
        .flatten()
        .any(|c| matches!(c, crate::analyses::compare::Case::General { .. }))
}

impl Report for CompareReport<'_> {
    fn write_table(&self, w: &mut dyn Write) -> io::Result<()> {
        use crate::analyses::compare::{Case, GraspRef};
        let general = any_general(self.cases);
        let width = self
            .names
            .iter()
            .map(|n| n.chars().count())
            .fold(22, usize::max);
        let label_width = 26;
        let row = |w: &mut dyn Write, label: &str, cells: &[String]| -> io::Result<()> {
            write!(w, "{label:<label_width$}")?;
            for c in cells {
                write!(w, "  {c:>width$}")?;
            }
            writeln!(w)
        };
        for (k, (robj, cases)) in self.objects.iter().zip(self.cases).enumerate() {
            if k > 0 {
                writeln!(w)?;
            }
            // The margin rows of the parameters some design has a margin of, at this object.
            let params = margin_params(std::slice::from_ref(cases));
            row(w, &format!("Robj = {robj} mm"), self.names)?;
            let grasps: Vec<Vec<GraspRef>> = cases.iter().map(Case::grasps).collect();
            let most = grasps.iter().map(Vec::len).max().unwrap_or(0).max(1);
            for g in 0..most {
                let prefix = if most > 1 {
                    format!("grasp {}: ", g + 1)
                } else {
                    String::new()
                };
                let ys: Vec<String> = cases
                    .iter()
                    .zip(&grasps)
                    .map(|(c, gs)| match (c, gs.get(g)) {
                        (_, Some(q)) => format!("{:.3}", q.y()),
                        (Case::Invalid(_), _) => "invalid design".to_string(),
                        (Case::Valid { verdict, .. }, None) if g == 0 => {
                            format!("none: {}", verdict.reason.map_or("unstable", Reason::name))
                        }
                        (Case::General { class, .. }, None) if g == 0 => {
                            format!("none: {}", class.name())
                        }
                        _ => "-".to_string(),
                    })
                    .collect();
                row(w, &format!("{prefix}grasp Y [mm]"), &ys)?;
                type Field<'f> = (&'f str, &'f dyn Fn(&GraspRef) -> String);
                let mut fields: Vec<Field> = vec![
                    ("holding force out [N]", &|q| {
                        format!("{:.4}", q.quality().holding_force.out.force)
                    }),
                    ("holding force in [N]", &|q| {
                        format!("{:.4}", q.quality().holding_force.inward.force)
                    }),
                    ("basin [mm]", &|q| {
                        let b = &q.quality().basin;
                        format!("{:.2}..{:.2}", b.lo.y, b.hi.y)
                    }),
                    ("stiffness [N/mm]", &|q| {
                        format!("{:.5}", q.quality().stiffness)
                    }),
                    ("barrier out [N·mm]", &|q| {
                        format!("{:.3}", q.quality().barrier.out.energy)
                    }),
                    ("barrier in [N·mm]", &|q| {
                        format!("{:.3}", q.quality().barrier.inward.energy)
                    }),
                    ("state", &|q| q.state().to_string()),
                ];
                if general {
                    fields.push(("grasp", &|q| q.kind().to_string()));
                    fields.push(("contacts", &|q| q.contacts()));
                }
                for (label, f) in fields {
                    let cells: Vec<String> = grasps
                        .iter()
                        .map(|gs| gs.get(g).map_or("-".to_string(), f))
                        .collect();
                    row(w, &format!("{prefix}{label}"), &cells)?;
                }
            }
            for p in &params {
                for below in [true, false] {
                    let cells: Vec<String> = cases
                        .iter()
                        .map(|c| {
                            c.margins().iter().find(|m| m.param == *p).map_or(
                                "-".to_string(),
                                |m| {
                                    let e = if below { &m.below } else { &m.above };
                                    format!("{:.4} {}", e.distance, e.reason.name())
                                },
                            )
                        })
                        .collect();
                    let side = if below { "-" } else { "+" };
                    row(w, &format!("margin {p} {side} [{}]", p.unit()), &cells)?;
                }
            }
            for (name, c) in self.names.iter().zip(cases) {
                match c {
                    Case::Invalid(msg) => writeln!(w, "{name}: invalid design: {msg}")?,
                    Case::Valid { verdict, .. } => {
                        if c.grasp().is_none()
                            && let Some(r) = verdict.reason
                        {
                            writeln!(w, "{name}: no stable grasp: {}", r.explain())?;
                        }
                    }
                    Case::General { class, .. } => {
                        if general_reason(*class).is_some() {
                            writeln!(
                                w,
                                "{name}: no stable precision grasp: {}",
                                general_explain(*class)
                            )?;
                        }
                    }
                }
            }
        }
        Ok(())
    }

    fn write_json(&self, w: &mut dyn Write) -> io::Result<()> {
        use crate::analyses::compare::{Case, Compared};
        let designs: Vec<serde_json::Value> = self
            .names
            .iter()
            .zip(self.files)
            .zip(self.designs)
            .map(|((n, f), d)| {
                let design = match d {
                    Compared::Paper(d) => serde_json::json!(DesignJson::from(d)),
                    Compared::General(g) => g.to_json(),
                };
                serde_json::json!({"name": n, "file": f.display().to_string(),
                                   "design": design})
            })
            .collect();
        let comparison: Vec<serde_json::Value> = self
            .objects
            .iter()
            .zip(self.cases)
            .map(|(robj, cases)| {
                let per: Vec<serde_json::Value> = self
                    .names
                    .iter()
                    .zip(cases)
                    .map(|(name, c)| {
                        let error = match c {
                            Case::Invalid(msg) => Some(msg.clone()),
                            _ => None,
                        };
                        let grasps: Vec<serde_json::Value> =
                            c.grasps().iter().map(compare_grasp_json).collect();
                        let margins: Vec<serde_json::Value> = c
                            .margins()
                            .iter()
                            .map(|m| {
                                serde_json::json!({
                                    "param": m.param.symbol(),
                                    "value": m.value,
                                    "below": margin_end_json(&m.below),
                                    "above": margin_end_json(&m.above),
                                })
                            })
                            .collect();
                        serde_json::json!({
                            "name": name,
                            "verdict": case_verdict_json(c),
                            "error": error,
                            "grasps": grasps,
                            "margins": margins,
                        })
                    })
                    .collect();
                serde_json::json!({"Robj": robj, "designs": per})
            })
            .collect();
        json_pretty(
            w,
            &serde_json::json!({
                "designs": designs,
                "objects": self.objects,
                "comparison": comparison,
            }),
        )
    }

    /// One row per (design, object): the verdict's grasp's quantities (the paper form's first
    /// stable grasp, a general design's class grasp), the number of stable grasps, and each
    /// parameter's margins below and above with their reasons; with a general design among them,
    /// that grasp's kind (`precision` | `power`) and contacts last.
    fn write_csv(&self, w: &mut dyn Write) -> io::Result<()> {
        let params = margin_params(self.cases);
        let general = any_general(self.cases);
        let mut header: Vec<String> = [
            "design",
            "Robj",
            "stable_grasp",
            "reason",
            "grasps",
            "y",
            "state",
            "holding_force_out",
            "holding_force_in",
            "basin_lo",
            "basin_hi",
            "barrier_out",
            "barrier_in",
            "stiffness",
        ]
        .map(String::from)
        .to_vec();
        for p in &params {
            for side in ["below", "above"] {
                header.push(format!("margin_{p}_{side}"));
                header.push(format!("margin_{p}_{side}_reason"));
            }
        }
        if general {
            header.push("grasp".into());
            header.push("contacts".into());
        }
        let mut c = csv_writer(w);
        c.write_record(&header)?;
        for (d, name) in self.names.iter().enumerate() {
            for (robj, cases) in self.objects.iter().zip(self.cases) {
                let case = &cases[d];
                let (stable, reason) = case_verdict_parts(case);
                let g = case.verdict_grasp();
                let q = |f: &dyn Fn(&crate::analyses::quality::Quality) -> f64| {
                    g.map_or(String::new(), |g| f(g.quality()).to_string())
                };
                let mut rec = vec![
                    name.clone(),
                    robj.to_string(),
                    stable.to_string(),
                    reason.unwrap_or_default().to_string(),
                    case.grasps().len().to_string(),
                    g.map_or(String::new(), |g| g.y().to_string()),
                    g.map_or(String::new(), |g| g.state().to_string()),
                    q(&|q| q.holding_force.out.force),
                    q(&|q| q.holding_force.inward.force),
                    q(&|q| q.basin.lo.y),
                    q(&|q| q.basin.hi.y),
                    q(&|q| q.barrier.out.energy),
                    q(&|q| q.barrier.inward.energy),
                    q(&|q| q.stiffness),
                ];
                let margins = case.margins();
                for p in &params {
                    let m = margins.iter().find(|m| m.param == *p);
                    for end in [m.map(|m| m.below), m.map(|m| m.above)] {
                        rec.push(end.map_or(String::new(), |e| e.distance.to_string()));
                        rec.push(end.map_or(String::new(), |e| e.reason.name().to_string()));
                    }
                }
                if general {
                    rec.push(g.map_or(String::new(), |g| g.kind().to_string()));
                    rec.push(g.map_or(String::new(), |g| g.contacts()));
                }
                c.write_record(&rec)?;
            }
        }
        c.flush()
    }
}

/// `tolerance`: a tolerance box around a design, for each object (issue 12, item 5).
#[derive(Debug, Clone, Copy)]
pub struct ToleranceReport<'a> {
    /// The tolerances, as given.
    pub tolerances: &'a [crate::analyses::tolerance::Tolerance],
    /// Interior points sampled.
    pub samples: usize,
    /// One result per object.
    pub results: &'a [crate::analyses::tolerance::ToleranceResult],
}

/// One object's tolerance box as `tolerance`'s table prints it for either finger form, after
/// its `Robj` line: the nominal grasp (`nominal`: Y in mm, the state's name, the holding force
/// out and in, N), the verdict (`why`: the reason the box is unsafe, `None` when safe) and the worst cases
/// ([`write_worst_cases`]).
pub(crate) fn write_box_summary(
    w: &mut dyn Write,
    names: &[String],
    nominal: (f64, &str, (f64, f64)),
    why: Option<String>,
    points: &[crate::analyses::tolerance::Point],
    worst: (
        Option<&crate::analyses::tolerance::Worst>,
        Option<&crate::analyses::tolerance::Worst>,
        Option<&(crate::analyses::tolerance::Worst, &str)>,
    ),
    lin: Option<crate::analyses::tolerance::Linear>,
) -> io::Result<()> {
    writeln!(
        w,
        "  nominal grasp: Y = {:.3} mm ({}), holding force out {:.4} N, in {:.4} N",
        nominal.0, nominal.1, nominal.2.0, nominal.2.1
    )?;
    match why {
        None => writeln!(w, "  verdict: safe (every point keeps a stable grasp)")?,
        Some(why) => {
            let failures = points.iter().filter(|p| !p.stable_grasp).count();
            writeln!(
                w,
                "  verdict: unsafe: {why}; {failures} of {} points fail",
                points.len()
            )?
        }
    }
    write_worst_cases(w, names, points, worst, lin)
}

/// A tolerance box's worst cases as `tolerance`'s table prints them: sampled Y min and max and the
/// smallest holding force, each beside its linear prediction and the point (by `names`) where
/// it was found.
pub(crate) fn write_worst_cases(
    w: &mut dyn Write,
    names: &[String],
    points: &[crate::analyses::tolerance::Point],
    worst: (
        Option<&crate::analyses::tolerance::Worst>,
        Option<&crate::analyses::tolerance::Worst>,
        Option<&(crate::analyses::tolerance::Worst, &str)>,
    ),
    lin: Option<crate::analyses::tolerance::Linear>,
) -> io::Result<()> {
    let (y_min, y_max, holding_min) = worst;
    let at = |i: usize| {
        names
            .iter()
            .zip(&points[i].values)
            .map(|(t, v)| format!("{t}={v}"))
            .collect::<Vec<_>>()
            .join(" ")
    };
    writeln!(w, "                      sampled        linear   at")?;
    for (label, m, l) in [
        ("Y min [mm]", y_min, lin.map(|l| l.y_min)),
        ("Y max [mm]", y_max, lin.map(|l| l.y_max)),
    ] {
        if let Some(m) = m {
            writeln!(
                w,
                "  {label:<14} {:>12.3} {:>12}   {}",
                m.value,
                dash(l, 3),
                at(m.point)
            )?;
        }
    }
    if let Some((m, dir)) = holding_min {
        let l = dash(lin.and_then(|l| l.holding_force_min), 4);
        writeln!(
            w,
            "  holding min [N]{:>12.4} {:>12}   {} ({dir})",
            m.value,
            l,
            at(m.point)
        )?;
    }
    Ok(())
}

/// `tolerance --json`: `{"tolerances": [{"param": name, "delta"}], "samples", "objects"}`.
pub(crate) fn write_box_json(
    w: &mut dyn Write,
    tolerances: impl Iterator<Item = (String, f64)>,
    samples: usize,
    objects: Vec<serde_json::Value>,
) -> io::Result<()> {
    let tolerances: Vec<_> = tolerances
        .map(|(name, delta)| serde_json::json!({"param": name, "delta": delta}))
        .collect();
    json_pretty(
        w,
        &serde_json::json!({
            "tolerances": tolerances,
            "samples": samples,
            "objects": objects,
        }),
    )
}

/// `tolerance --csv`: one row per point of every object's box, its values under `names`.
pub(crate) fn write_box_csv<'a>(
    w: &mut dyn Write,
    names: &[String],
    boxes: impl Iterator<Item = (f64, &'a [crate::analyses::tolerance::Point])>,
) -> io::Result<()> {
    let mut c = csv_writer(w);
    let mut header = vec!["Robj".to_string(), "kind".to_string()];
    header.extend(names.iter().cloned());
    header.extend(
        ["stable_grasp", "reason", "y", "holding_out", "holding_in"]
            .into_iter()
            .map(String::from),
    );
    c.write_record(&header)?;
    let opt = |v: Option<f64>| v.map_or(String::new(), |v| v.to_string());
    for (robj, points) in boxes {
        for p in points {
            let mut row = vec![
                robj.to_string(),
                match p.kind {
                    crate::analyses::tolerance::Kind::Corner => "corner".into(),
                    crate::analyses::tolerance::Kind::Sample => "sample".into(),
                },
            ];
            row.extend(p.values.iter().map(f64::to_string));
            row.push(p.stable_grasp.to_string());
            row.push(p.reason.unwrap_or("").to_string());
            row.push(opt(p.y));
            row.push(opt(p.holding_out));
            row.push(opt(p.holding_in));
            c.write_record(&row)?;
        }
    }
    c.flush()
}

/// The values of a tolerance box's point by name (`{"L1": 80.2, ...}`).
pub(crate) fn box_at(names: &[String], values: &[f64]) -> serde_json::Value {
    serde_json::Value::Object(
        names
            .iter()
            .zip(values)
            .map(|(n, v)| (n.clone(), serde_json::Value::from(*v)))
            .collect(),
    )
}

/// Why a box is unsafe: `nominal_missing` (the nominal design has no grasp: why) or the first
/// failing point's reason; `None` when safe.
pub(crate) fn box_unsafe_reason(
    safe: bool,
    nominal_missing: Option<&str>,
    points: &[crate::analyses::tolerance::Point],
) -> Option<String> {
    if safe {
        return None;
    }
    if let Some(why) = nominal_missing {
        return Some(format!("the nominal design has no stable grasp ({why})"));
    }
    let p = points.iter().find(|p| !p.stable_grasp)?;
    Some(format!(
        "no stable grasp at a {} of the box ({})",
        match p.kind {
            crate::analyses::tolerance::Kind::Corner => "corner",
            crate::analyses::tolerance::Kind::Sample => "sampled point",
        },
        p.reason.unwrap_or("unknown")
    ))
}

/// The JSON fields of one box that do not depend on the design's form: `verdict`, `reason`,
/// `points_evaluated`, `failures`, `first_failure`, `y_min`, `y_max`, `holding_force_min`,
/// `linear`, `points`; `names` are the toleranced values' names.
#[allow(clippy::too_many_arguments)]
pub(crate) fn box_json(
    names: &[String],
    safe: bool,
    nominal_missing: Option<&str>,
    points: &[crate::analyses::tolerance::Point],
    y_min: Option<&crate::analyses::tolerance::Worst>,
    y_max: Option<&crate::analyses::tolerance::Worst>,
    holding_force_min: Option<&(crate::analyses::tolerance::Worst, &'static str)>,
    linear: Option<crate::analyses::tolerance::Linear>,
) -> serde_json::Map<String, serde_json::Value> {
    use serde_json::json;
    let worst = |w: Option<&crate::analyses::tolerance::Worst>| {
        w.map_or(
            serde_json::Value::Null,
            |w| json!({"value": w.value, "at": box_at(names, &points[w.point].values)}),
        )
    };
    let failures = points.iter().filter(|p| !p.stable_grasp).count();
    let first_failure = points.iter().find(|p| !p.stable_grasp).map_or(
        serde_json::Value::Null,
        |p| json!({"kind": p.kind, "at": box_at(names, &p.values), "reason": p.reason}),
    );
    let holding_force_min = holding_force_min.map_or(serde_json::Value::Null, |(w, dir)| {
        json!({"value": w.value, "direction": dir, "at": box_at(names, &points[w.point].values)})
    });
    let list: Vec<_> = points
        .iter()
        .map(|p| {
            json!({
                "kind": p.kind,
                "at": box_at(names, &p.values),
                "stable_grasp": p.stable_grasp,
                "reason": p.reason,
                "y": p.y,
                "holding_force": {"out": p.holding_out, "in": p.holding_in},
            })
        })
        .collect();
    let value = json!({
        "verdict": if safe { "safe" } else { "unsafe" },
        "reason": box_unsafe_reason(safe, nominal_missing, points),
        "points_evaluated": points.len(),
        "failures": failures,
        "first_failure": first_failure,
        "y_min": worst(y_min),
        "y_max": worst(y_max),
        "holding_force_min": holding_force_min,
        "linear": linear,
        "points": list,
    });
    match value {
        serde_json::Value::Object(m) => m,
        _ => serde_json::Map::new(),
    }
}

/// One box's JSON object in the order of the README: `Robj`, `design`, `verdict`, `reason`,
/// `nominal`, then the other fields of [`box_json`].
pub(crate) fn box_object(
    robj: serde_json::Value,
    design: serde_json::Value,
    nominal: serde_json::Value,
    mut fields: serde_json::Map<String, serde_json::Value>,
) -> serde_json::Value {
    let mut m = serde_json::Map::new();
    m.insert("Robj".into(), robj);
    m.insert("design".into(), design);
    for k in ["verdict", "reason"] {
        if let Some(v) = fields.shift_remove(k) {
            m.insert(k.into(), v);
        }
    }
    m.insert("nominal".into(), nominal);
    m.extend(fields);
    serde_json::Value::Object(m)
}

impl ToleranceReport<'_> {
    fn names(&self) -> Vec<String> {
        self.tolerances
            .iter()
            .map(|t| t.param.symbol().to_string())
            .collect()
    }

    /// Why a box is unsafe: the nominal design's reason, or the first failing point's.
    fn unsafe_reason(r: &crate::analyses::tolerance::ToleranceResult) -> Option<String> {
        let missing = r
            .nominal
            .is_none()
            .then(|| r.verdict.reason.map_or("unknown", |x| x.name()));
        box_unsafe_reason(r.safe, missing, &r.points)
    }

    fn object_json(&self, r: &crate::analyses::tolerance::ToleranceResult) -> serde_json::Value {
        use serde_json::json;
        let nominal = r.nominal.as_ref().map_or(serde_json::Value::Null, |n| {
            json!({
                "y": n.grasp.y,
                "state": n.grasp.state.name(),
                "holding_force": {"out": n.holding.0, "in": n.holding.1},
                "sensitivity": n.sensitivity.to_json(),
            })
        });
        let missing = r
            .nominal
            .is_none()
            .then(|| r.verdict.reason.map_or("unknown", |x| x.name()));
        let fields = box_json(
            &self.names(),
            r.safe,
            missing,
            &r.points,
            r.y_min.as_ref(),
            r.y_max.as_ref(),
            r.holding_force_min.as_ref(),
            r.linear,
        );
        box_object(
            json!(r.design.robj()),
            json!(DesignJson::from(&r.design)),
            nominal,
            fields,
        )
    }
}

impl Report for ToleranceReport<'_> {
    fn write_table(&self, w: &mut dyn Write) -> io::Result<()> {
        let box_text: Vec<String> = self
            .tolerances
            .iter()
            .map(|t| format!("{} ± {} {}", t.param, t.delta, t.param.unit()))
            .collect();
        writeln!(
            w,
            "tolerance box: {} ({} corners + {} interior points)",
            box_text.join(", "),
            1u64 << self.tolerances.len(),
            self.samples
        )?;
        let names: Vec<String> = self
            .tolerances
            .iter()
            .map(|t| t.param.to_string())
            .collect();
        for r in self.results {
            writeln!(w)?;
            writeln!(w, "Robj = {} mm", r.design.robj())?;
            let Some(n) = &r.nominal else {
                writeln!(
                    w,
                    "  verdict: unsafe: {}",
                    Self::unsafe_reason(r).unwrap_or_default()
                )?;
                continue;
            };
            write_box_summary(
                w,
                &names,
                (n.grasp.y, n.grasp.state.name(), n.holding),
                Self::unsafe_reason(r),
                &r.points,
                (
                    r.y_min.as_ref(),
                    r.y_max.as_ref(),
                    r.holding_force_min.as_ref(),
                ),
                r.linear,
            )?;
            writeln!(
                w,
                "  sensitivities (exact):  dY/dp [mm/unit]  dF_out/dp [N/unit]  dF_in/dp [N/unit]"
            )?;
            let hf = n.sensitivity.holding_force.as_ref();
            for t in self.tolerances {
                let d = |s: Option<&crate::analyses::sensitivity::ForceSensitivity>| {
                    dash(s.and_then(|s| s.get(t.param)), 5)
                };
                writeln!(
                    w,
                    "    {:<10} {:>18} {:>19} {:>18}",
                    t.param.symbol(),
                    dash(n.sensitivity.dy(t.param), 5),
                    d(hf.map(|h| &h.out)),
                    d(hf.map(|h| &h.inward))
                )?;
            }
            if let Some(h) = hf {
                for (dir, s) in [("out", &h.out), ("in", &h.inward)] {
                    if let Some(why) = s.reason() {
                        writeln!(w, "    holding force {dir}: not differentiable: {why}")?;
                    }
                }
            }
        }
        Ok(())
    }

    fn write_json(&self, w: &mut dyn Write) -> io::Result<()> {
        let objects: Vec<_> = self.results.iter().map(|r| self.object_json(r)).collect();
        write_box_json(
            w,
            self.tolerances
                .iter()
                .map(|t| (t.param.symbol().to_string(), t.delta)),
            self.samples,
            objects,
        )
    }

    fn write_csv(&self, w: &mut dyn Write) -> io::Result<()> {
        let names: Vec<String> = self
            .tolerances
            .iter()
            .map(|t| t.param.symbol().to_string())
            .collect();
        write_box_csv(
            w,
            &names,
            self.results
                .iter()
                .map(|r| (r.design.robj(), r.points.as_slice())),
        )
    }
}

/// `equilibria --sensitivity`: [`EquilibriaReport`] with each stable valid grasp's exact
/// sensitivities ([`crate::analyses::sensitivity`]) as a `sensitivity` field in the JSON
/// (`null` for the other equilibria) and a table of them after the equilibria's table; the CSV
/// is the equilibria's.
#[derive(Debug, Clone, Copy)]
pub struct EquilibriaSensitivityReport<'a> {
    /// The equilibria.
    pub equilibria: EquilibriaReport<'a>,
    /// The sensitivities of each stable valid grasp, with the grasp.
    pub sensitivities: &'a [(Equilibrium, crate::analyses::sensitivity::Sensitivity)],
}

impl Report for EquilibriaSensitivityReport<'_> {
    fn write_table(&self, w: &mut dyn Write) -> io::Result<()> {
        self.equilibria.write_table(w)?;
        for (e, s) in self.sensitivities {
            writeln!(w)?;
            writeln!(
                w,
                "sensitivities of the grasp at Y = {:.3} mm ({}), exact:",
                e.y,
                e.state.name()
            )?;
            writeln!(
                w,
                "  {:<10} {:<10} {:>16} {:>18} {:>18}",
                "param", "unit", "dY/dp [mm/unit]", "dF_out/dp [N/unit]", "dF_in/dp [N/unit]"
            )?;
            let hf = s.holding_force.as_ref();
            for &(p, dy) in &s.y {
                writeln!(
                    w,
                    "  {:<10} {:<10} {:>16.6} {:>18} {:>18}",
                    p.symbol(),
                    p.unit(),
                    dy,
                    dash(hf.and_then(|h| h.out.get(p)), 6),
                    dash(hf.and_then(|h| h.inward.get(p)), 6)
                )?;
            }
            for (p, why) in &s.skipped {
                writeln!(w, "  {:<10} skipped: {why}", p.symbol())?;
            }
            if let Some(h) = hf {
                for (dir, f) in [("out", &h.out), ("in", &h.inward)] {
                    if let Some(why) = f.reason() {
                        writeln!(w, "  holding force {dir}: not differentiable: {why}")?;
                    }
                }
            }
        }
        Ok(())
    }

    fn write_json(&self, w: &mut dyn Write) -> io::Result<()> {
        let r = self.equilibria;
        let mut value = serde_json::to_value(EquilibriaJson::new(r.design, r.equilibria, r.beyond))
            .map_err(io::Error::other)?;
        if let Some(list) = value
            .get_mut("equilibria")
            .and_then(serde_json::Value::as_array_mut)
        {
            for j in list {
                let y = j.get("y").and_then(serde_json::Value::as_f64);
                let state = j.get("state").and_then(serde_json::Value::as_str);
                let found = self.sensitivities.iter().find(|(e, _)| {
                    y.is_some_and(|y| (e.y - y).abs() <= 1e-9 * (1.0 + y.abs()))
                        && state == Some(e.state.name())
                });
                if let Some(obj) = j.as_object_mut() {
                    let s = found.map_or(serde_json::Value::Null, |(_, s)| s.to_json());
                    obj.insert("sensitivity".into(), s);
                }
            }
        }
        json_pretty(w, &value)
    }

    fn write_csv(&self, w: &mut dyn Write) -> io::Result<()> {
        self.equilibria.write_csv(w)
    }
}
