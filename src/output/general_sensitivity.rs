//! Reports of a general design's sensitivities and tolerance boxes (issue 12, item 5, for the
//! fingers of issue 9): `equilibria --sensitivity` and `tolerance` on a design in the general
//! form, in the JSON shapes of the paper form's, each value keyed by its path in the design file.

use std::io::{self, Write};

use super::reports::{
    box_json, box_object, box_unsafe_reason, dash, write_box_csv, write_box_json, write_box_summary,
};
use super::write::{Report, json_pretty};
use crate::analyses::tolerance::{GeneralTolerance, GeneralToleranceResult};
use crate::general::equilibria::GeneralEquilibrium;
use crate::general::report::GeneralReport;
use crate::general::sensitivity::{GeneralSensitivity, PeakSensitivity};
use crate::output::reports::GeneralEquilibriaReport;

/// The table of one grasp's sensitivities: a row per path (dY/dp, dF_out/dp, dF_in/dp), the
/// paths left out and the reasons a holding force is not differentiated.
fn sensitivity_table(
    w: &mut dyn Write,
    s: &GeneralSensitivity,
    paths: &[String],
) -> io::Result<()> {
    writeln!(
        w,
        "  {:<22} {:>16} {:>18} {:>18}",
        "path", "dY/dp [mm/unit]", "dF_out/dp [N/unit]", "dF_in/dp [N/unit]"
    )?;
    let hf = s.holding_force.as_ref();
    let d = |f: Option<&PeakSensitivity>, p: &str| dash(f.and_then(|f| f.get(p)), 6);
    for p in paths {
        writeln!(
            w,
            "  {:<22} {:>16} {:>18} {:>18}",
            p,
            dash(s.dy(p), 6),
            d(hf.map(|h| &h.out), p),
            d(hf.map(|h| &h.inward), p)
        )?;
    }
    if let Some(h) = hf {
        for (dir, f) in [("out", &h.out), ("in", &h.inward)] {
            if let Some(why) = f.reason() {
                writeln!(w, "  holding force {dir}: not differentiable: {why}")?;
            }
        }
    }
    Ok(())
}

/// `equilibria --sensitivity` on a general design: [`GeneralEquilibriaReport`] with each stable
/// valid grasp's sensitivities as a `sensitivity` field ([`GeneralSensitivity::to_json`];
/// `null` for the other equilibria) and a table of them after the equilibria's; the CSV is the
/// equilibria's.
#[derive(Debug, Clone, Copy)]
pub struct GeneralEquilibriaSensitivityReport<'a> {
    /// The equilibria, with their quality.
    pub report: &'a GeneralReport,
    /// The sensitivities of each stable valid grasp, with the grasp.
    pub sensitivities: &'a [(GeneralEquilibrium, GeneralSensitivity)],
}

impl Report for GeneralEquilibriaSensitivityReport<'_> {
    fn write_table(&self, w: &mut dyn Write) -> io::Result<()> {
        GeneralEquilibriaReport {
            report: self.report,
        }
        .write_table(w)?;
        for (e, s) in self.sensitivities {
            writeln!(w)?;
            writeln!(
                w,
                "sensitivities of the {} grasp at Y = {:.3} mm:",
                grasp_name(e),
                e.y
            )?;
            let paths: Vec<String> = s.y.iter().map(|(p, _)| p.clone()).collect();
            sensitivity_table(w, s, &paths)?;
            for (p, why) in &s.skipped {
                writeln!(w, "  {p:<22} skipped: {why}")?;
            }
        }
        Ok(())
    }

    fn write_json(&self, w: &mut dyn Write) -> io::Result<()> {
        let mut value = serde_json::to_value(self.report).map_err(io::Error::other)?;
        if let Some(list) = value
            .get_mut("equilibria")
            .and_then(serde_json::Value::as_array_mut)
        {
            for j in list {
                let y = j.get("y").and_then(serde_json::Value::as_f64);
                let angles: Option<Vec<f64>> = j
                    .get("angles")
                    .and_then(serde_json::Value::as_array)
                    .map(|a| a.iter().filter_map(serde_json::Value::as_f64).collect());
                let found = self.sensitivities.iter().find(|(e, _)| {
                    y.is_some_and(|y| (e.y - y).abs() <= 1e-9 * (1.0 + y.abs()))
                        && angles.as_ref().is_some_and(|a| {
                            a.len() == e.angles.len()
                                && a.iter().zip(&e.angles).all(|(p, q)| (p - q).abs() <= 1e-9)
                        })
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
        GeneralEquilibriaReport {
            report: self.report,
        }
        .write_csv(w)
    }
}

/// `tolerance` on a general design: the paper form's JSON shape
/// ([`crate::output::reports::ToleranceReport`]) with the values named by path, the nominal
/// grasp's `grasp` kind (`precision` | `power`) in place of the paper form's `state`, and the
/// design in the general form's keys.
#[derive(Debug, Clone, Copy)]
pub struct GeneralToleranceReport<'a> {
    /// The tolerances, as given.
    pub tolerances: &'a [GeneralTolerance],
    /// Interior points sampled.
    pub samples: usize,
    /// One result per object.
    pub results: &'a [GeneralToleranceResult],
}

impl GeneralToleranceReport<'_> {
    fn names(&self) -> Vec<String> {
        self.tolerances.iter().map(|t| t.path.to_string()).collect()
    }

    fn missing(r: &GeneralToleranceResult) -> Option<&'static str> {
        r.nominal.is_none().then(|| r.class.name())
    }

    fn object_json(&self, r: &GeneralToleranceResult) -> serde_json::Value {
        use serde_json::json;
        let nominal = r.nominal.as_ref().map_or(serde_json::Value::Null, |n| {
            json!({
                "y": n.grasp.y,
                "grasp": grasp_name(&n.grasp),
                "holding_force": {"out": n.holding.0, "in": n.holding.1},
                "sensitivity": n.sensitivity.to_json(),
            })
        });
        let fields = box_json(
            &self.names(),
            r.safe,
            Self::missing(r),
            &r.points,
            r.y_min.as_ref(),
            r.y_max.as_ref(),
            r.holding_force_min.as_ref(),
            r.linear,
        );
        box_object(json!(r.design.robj), r.design.to_json(), nominal, fields)
    }
}

fn grasp_name(e: &GeneralEquilibrium) -> &'static str {
    match e.grasp {
        crate::general::equilibria::Grasp::Precision => "precision",
        crate::general::equilibria::Grasp::Power => "power",
    }
}

impl Report for GeneralToleranceReport<'_> {
    fn write_table(&self, w: &mut dyn Write) -> io::Result<()> {
        let box_text: Vec<String> = self
            .tolerances
            .iter()
            .map(|t| format!("{} ± {} {}", t.path, t.delta, t.path.unit()))
            .collect();
        writeln!(
            w,
            "tolerance box: {} ({} corners + {} interior points)",
            box_text.join(", "),
            1u64 << self.tolerances.len(),
            self.samples
        )?;
        let names = self.names();
        for r in self.results {
            writeln!(w)?;
            writeln!(w, "Robj = {} mm", r.design.robj)?;
            let why = box_unsafe_reason(r.safe, Self::missing(r), &r.points);
            let Some(n) = &r.nominal else {
                writeln!(w, "  verdict: unsafe: {}", why.unwrap_or_default())?;
                continue;
            };
            write_box_summary(
                w,
                &names,
                (n.grasp.y, grasp_name(&n.grasp), n.holding),
                why,
                &r.points,
                (
                    r.y_min.as_ref(),
                    r.y_max.as_ref(),
                    r.holding_force_min.as_ref(),
                ),
                r.linear,
            )?;
            writeln!(w, "  sensitivities:")?;
            sensitivity_table(w, &n.sensitivity, &names)?;
        }
        Ok(())
    }

    fn write_json(&self, w: &mut dyn Write) -> io::Result<()> {
        let objects: Vec<_> = self.results.iter().map(|r| self.object_json(r)).collect();
        write_box_json(
            w,
            self.tolerances
                .iter()
                .map(|t| (t.path.to_string(), t.delta)),
            self.samples,
            objects,
        )
    }

    fn write_csv(&self, w: &mut dyn Write) -> io::Result<()> {
        write_box_csv(
            w,
            &self.names(),
            self.results
                .iter()
                .map(|r| (r.design.robj, r.points.as_slice())),
        )
    }
}
