//! `stablegrasp pullout`: the pull-out force curve of Section II.D (Figs. 7-9).

use std::fmt::Write as _;

use clap::Args;
use serde::Serialize;
use stablegrasp::analyses::pullout::{
    Crossing, Pullout, PulloutOptions, Sample, Snap, try_pullout,
};
use stablegrasp::finger::design::DesignJson;
use stablegrasp::output::figures::pullout_chart;
use stablegrasp::output::plot::{line_chart_svg, write_file};

use super::{DesignArgs, OutputArgs, VariantArgs};

/// Move the object along Y and let the finger relax at each position; report the force, the
/// equilibria met and the snaps.
#[derive(Args, Debug)]
pub struct PulloutArgs {
    #[command(flatten)]
    design: DesignArgs,
    #[command(flatten)]
    variants: VariantArgs,
    /// Lowest object position [mm].
    #[arg(long, default_value_t = 40.0, allow_negative_numbers = true)]
    from: f64,
    /// Highest object position [mm].
    #[arg(long, default_value_t = 200.0, allow_negative_numbers = true)]
    to: f64,
    /// Distance between samples [mm].
    #[arg(long, default_value_t = 0.5, allow_negative_numbers = true)]
    step: f64,
    /// Push the object in (from --to down to --from) instead of pulling it out.
    #[arg(long)]
    reverse: bool,
    #[command(flatten)]
    output: OutputArgs,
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

fn opt(v: Option<f64>) -> String {
    v.map_or(String::new(), |v| format!("{v}"))
}

/// Run the command.
pub fn run(args: &PulloutArgs) -> anyhow::Result<()> {
    let opts = PulloutOptions {
        from: args.from,
        to: args.to,
        step: args.step,
        reverse: args.reverse,
    };
    let variants = args.variants.expand(&args.design)?;
    let runs: Vec<Pullout> = variants
        .iter()
        .map(|v| try_pullout(&v.design, &opts))
        .collect::<stablegrasp::Result<_>>()?;
    if let Some(path) = &args.output.plot {
        let labelled: Vec<(String, &Pullout)> = variants
            .iter()
            .map(|v| v.label.clone())
            .zip(&runs)
            .collect();
        let title = if args.reverse {
            "Push-in force (reverse run)"
        } else {
            "Pull-out force"
        };
        write_file(path, &line_chart_svg(&pullout_chart(title, &labelled))?)?;
    }
    if args.output.json {
        if let [run] = runs.as_slice() {
            println!("{}", serde_json::to_string_pretty(&run_json(run))?);
        } else {
            let series: Vec<SeriesJson> = variants
                .iter()
                .zip(&runs)
                .map(|(v, r)| SeriesJson {
                    label: &v.label,
                    design: (&v.design).into(),
                    run: run_json(r),
                })
                .collect();
            println!(
                "{}",
                serde_json::to_string_pretty(&serde_json::json!({ "series": series }))?
            );
        }
    } else if args.output.csv {
        let mut w = csv::Writer::from_writer(std::io::stdout());
        w.write_record([
            "series", "y", "force", "theta1", "theta2", "psi", "contact", "state",
        ])?;
        for (v, r) in variants.iter().zip(&runs) {
            for s in &r.samples {
                w.write_record([
                    v.label.clone(),
                    format!("{}", s.y),
                    format!("{}", s.force),
                    opt(s.theta1),
                    opt(s.theta2),
                    opt(s.psi),
                    opt(s.contact),
                    s.state.name().to_string(),
                ])?;
            }
        }
        w.flush()?;
    } else {
        for (v, r) in variants.iter().zip(&runs) {
            print!("{}", table(&v.label, r));
        }
    }
    Ok(())
}

fn table(label: &str, r: &Pullout) -> String {
    let mut s = String::new();
    if !label.is_empty() {
        let _ = writeln!(s, "== {label}");
    }
    let _ = writeln!(
        s,
        "{:>8}  {:>9}  {:>8}  {:>8}  {:>8}  {:>12}  state",
        "Y [mm]", "force [N]", "θ1 [rad]", "θ2 [rad]", "Ψ [rad]", "contact [mm]"
    );
    let f = |v: Option<f64>, p: usize| v.map_or("-".to_string(), |v| format!("{v:.p$}"));
    for x in &r.samples {
        let _ = writeln!(
            s,
            "{:>8.2}  {:>9.4}  {:>8}  {:>8}  {:>8}  {:>12}  {}",
            x.y,
            x.force,
            f(x.theta1, 4),
            f(x.theta2, 4),
            f(x.psi, 4),
            f(x.contact, 2),
            x.state.name()
        );
    }
    for c in &r.crossings {
        let kind = if c.stable { "stable" } else { "unstable" };
        let _ = writeln!(s, "equilibrium at Y = {:.2} mm ({kind})", c.y);
    }
    for n in &r.snaps {
        let _ = writeln!(
            s,
            "snap at Y = {:.2} mm: θ1 jumps from {:.4} to {:.4} rad",
            n.y, n.theta1_before, n.theta1_after
        );
    }
    if r.crossings.is_empty() {
        let _ = writeln!(s, "no equilibrium with the contact on the phalanx");
    }
    s
}
