//! `stablegrasp limits`: bounds of one design parameter for a stable precision grasp as a
//! function of another, for several objects (Figs. 11, 12).

use std::fmt::Write as _;

use clap::Args;
use stablegrasp::analyses::limits::{LimitsOptions, Row, default_scan, try_limits};
use stablegrasp::numerics::range::{GridRange, parse_list, parse_sweep};
use stablegrasp::output::figures::{axis_label, limits_chart};
use stablegrasp::output::plot::{line_chart_svg, write_file};
use stablegrasp::{Design, Param};

use super::{DesignArgs, OutputArgs, progress_bar};

/// For each value of --over and each object, the intervals of --param with a valid stable
/// equilibrium, each end refined to --tolerance, with the reason it ends.
#[derive(Args, Debug)]
pub struct LimitsArgs {
    #[command(flatten)]
    design: DesignArgs,
    /// The parameter whose bounds are sought (a design symbol, e.g. theta2_ml).
    #[arg(long)]
    param: String,
    /// The parameter swept along the abscissa: NAME=FROM:TO:N, e.g. Rph=80:250:100.
    #[arg(long, value_name = "NAME=FROM:TO:N")]
    over: String,
    /// Object radii [mm]: a list 20,40,55 or a range 20:55:8.
    #[arg(long, default_value = "20,40,55")]
    objects: String,
    /// Range of --param scanned to bracket the ends, FROM:TO:N (default: Table I's range, 64 points).
    #[arg(long, value_name = "FROM:TO:N")]
    range: Option<String>,
    /// Precision of each end, in --param's unit.
    #[arg(long, default_value_t = 1e-6)]
    tolerance: f64,
    #[command(flatten)]
    output: OutputArgs,
}

/// Parse the options into the library's.
pub fn options(args: &LimitsArgs, design: &Design) -> stablegrasp::Result<LimitsOptions> {
    let param: Param = args
        .param
        .parse()
        .map_err(|_| stablegrasp::Error::InvalidOption {
            option: "--param".into(),
            value: args.param.clone(),
            reason: format!("unknown parameter (known: {})", Param::known_keys()),
        })?;
    let (over, over_range) = parse_sweep("--over", &args.over, 50)?;
    let scan = match &args.range {
        Some(r) => GridRange::parse("--range", r, 64)?,
        None => default_scan(param, design),
    };
    Ok(LimitsOptions {
        param,
        scan,
        over,
        over_range,
        objects: parse_list("--objects", &args.objects, 8)?,
        tolerance: args.tolerance,
    })
}

/// The JSON object of a limits run.
pub fn to_json(opts: &LimitsOptions, rows: &[Row]) -> serde_json::Value {
    let rows: Vec<serde_json::Value> = rows
        .iter()
        .map(|r| {
            let mut m = serde_json::Map::new();
            m.insert("Robj".into(), r.robj.into());
            m.insert(opts.over.symbol().into(), r.over.into());
            m.insert(
                "intervals".into(),
                serde_json::to_value(&r.intervals).unwrap_or_default(),
            );
            serde_json::Value::Object(m)
        })
        .collect();
    serde_json::json!({ "param": opts.param.symbol(), "over": opts.over.symbol(), "rows": rows })
}

/// Run the command.
pub fn run(args: &LimitsArgs) -> anyhow::Result<()> {
    let design = args.design.load()?;
    let opts = options(args, &design)?;
    let bar = progress_bar(
        (opts.objects.len() * opts.over_range.points) as u64,
        "limits",
    );
    let rows = try_limits(&design, &opts, &|| bar.inc(1))?;
    bar.finish_and_clear();
    if let Some(path) = &args.output.plot {
        let title = format!(
            "Bounds of {} for a stable precision grasp",
            opts.param.symbol()
        );
        let chart = limits_chart(
            &title,
            &axis_label(opts.param),
            &axis_label(opts.over),
            &rows,
        );
        write_file(path, &line_chart_svg(&chart)?)?;
    }
    if args.output.json {
        println!("{}", serde_json::to_string_pretty(&to_json(&opts, &rows))?);
    } else if args.output.csv {
        let mut w = csv::Writer::from_writer(std::io::stdout());
        let (p, o) = (opts.param.symbol(), opts.over.symbol());
        w.write_record([
            "Robj",
            o,
            "interval",
            &format!("{p}_lower"),
            "lower_reason",
            &format!("{p}_upper"),
            "upper_reason",
        ])?;
        for r in &rows {
            for (k, i) in r.intervals.iter().enumerate() {
                w.write_record([
                    r.robj.to_string(),
                    r.over.to_string(),
                    (k + 1).to_string(),
                    i.lower.to_string(),
                    i.lower_reason.name().to_string(),
                    i.upper.to_string(),
                    i.upper_reason.name().to_string(),
                ])?;
            }
        }
        w.flush()?;
    } else {
        print!("{}", table(&opts, &rows));
    }
    Ok(())
}

fn table(opts: &LimitsOptions, rows: &[Row]) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{:>6}  {:>10}  intervals of {} with a stable precision grasp",
        "Robj",
        opts.over.symbol(),
        opts.param.symbol()
    );
    for r in rows {
        let iv: Vec<String> = r
            .intervals
            .iter()
            .map(|i| {
                format!(
                    "[{:.6} ({}), {:.6} ({})]",
                    i.lower,
                    i.lower_reason.name(),
                    i.upper,
                    i.upper_reason.name()
                )
            })
            .collect();
        let iv = if iv.is_empty() {
            "none".to_string()
        } else {
            iv.join(" ")
        };
        let _ = writeln!(s, "{:>6}  {:>10.4}  {iv}", r.robj, r.over);
    }
    s
}
