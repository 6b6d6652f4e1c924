//! The browser explorer's API without a socket: one request (an endpoint and its query
//! parameters) in, one [`Reply`] out. The JSON is written by the same report builders as the
//! CLI's `--json`, the figures by the same code as `draw`, `pullout --plot`, `landscape --plot`
//! and `map --plot`, and the design is read by the same [`RawDesign::apply_set`] as `--set`, so
//! a request answers byte for byte what the CLI prints for the same design and options, and a
//! bad value gets the CLI's message.
//!
//! Endpoints (`GET`, the design's parameters as query parameters named by their symbols, e.g.
//! `?Rph=inf&theta2_ml=none&Robj=40`):
//! - `/api/equilibria`: `stablegrasp equilibria --json`;
//! - `/api/pullout` (`from`, `to`, `step` in mm, `reverse=true`): `pullout --json`;
//! - `/api/landscape` (`y`, `theta1` as `FROM:TO:N`): `landscape --json`;
//! - `/api/map` (`x`, `y` as `NAME:FROM:TO:N`, both required): `map --json`;
//! - each of these with `format=csv`: the CLI's `--csv`;
//! - `/api/figure/drawing` (`equilibrium=N`, 1 = lowest Y), `/api/figure/pullout` (both
//!   directions on one chart), `/api/figure/landscape`, `/api/figure/map`: SVG;
//! - `/api/design.toml`: the design as a design file (`--design` reads it back).
//!
//! Every grid is capped ([`MAX_PULLOUT_SAMPLES`], [`MAX_LANDSCAPE_POINTS`], [`MAX_MAP_CELLS`])
//! so that one request cannot occupy the server for long; the CLI takes larger grids.

use crate::analyses::landscape::try_landscape;
use crate::analyses::map::{MapOptions, try_map};
use crate::analyses::pullout::{Pullout, PulloutOptions, try_pullout};
use crate::error::{Error, Result};
use crate::finger::design::{Design, Param, RawDesign, Value};
use crate::finger::equilibrium::find_equilibria;
use crate::general::equilibria::beyond_closed_form;
use crate::numerics::range::{GridRange, parse_sweep};
use crate::output::draw::{equilibrium_pose, finger_svg};
use crate::output::figures::{
    figure_title, landscape_contour, landscape_grid, map_chart, pullout_chart,
};
use crate::output::plot::{class_map_svg, contour_chart_svg, line_chart_svg};
use crate::output::reports::{
    EquilibriaReport, LandscapeReport, MapReport, PulloutReport, PulloutSeries,
};
use crate::output::write::{Format, Report};

/// The most samples of one pull-out run a request may ask for (the CLI's cap is 10^6): about
/// 0.1 s of computation.
pub const MAX_PULLOUT_SAMPLES: u64 = 20_001;

/// The most grid points of one energy landscape a request may ask for (the CLI's cap is 10^7):
/// 501 × 501, about 0.3 s.
pub const MAX_LANDSCAPE_POINTS: u64 = 251_001;

/// The most cells of one design map a request may ask for (the CLI's cap is 10^6): 200 × 200,
/// about 0.5 s on two cores.
pub const MAX_MAP_CELLS: u64 = 40_000;

/// What the server sends back for one request.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Reply {
    /// HTTP status: 200, 400 for a bad parameter, 404 for an unknown endpoint.
    pub status: u16,
    /// The body's media type.
    pub content_type: &'static str,
    /// The body.
    pub body: Vec<u8>,
}

impl Reply {
    fn ok(content_type: &'static str, body: Vec<u8>) -> Reply {
        Reply {
            status: 200,
            content_type,
            body,
        }
    }

    /// `{"error": message}` with `status`.
    pub fn error(status: u16, message: &str) -> Reply {
        let mut body = serde_json::to_vec(&serde_json::json!({ "error": message }))
            .unwrap_or_else(|_| b"{\"error\": \"\"}".to_vec());
        body.push(b'\n');
        Reply {
            status,
            content_type: JSON,
            body,
        }
    }
}

const JSON: &str = "application/json";
const CSV: &str = "text/csv; charset=utf-8";
const SVG: &str = "image/svg+xml";
const TOML: &str = "application/toml";

/// The API's endpoints (paths under `/api/`).
pub const ENDPOINTS: [&str; 9] = [
    "equilibria",
    "pullout",
    "landscape",
    "map",
    "figure/drawing",
    "figure/pullout",
    "figure/landscape",
    "figure/map",
    "design.toml",
];

/// Answer `GET /api/{endpoint}?{query}` (the query as decoded key-value pairs, in order).
/// Never panics: a bad parameter is a 400 with the CLI's message, an unknown endpoint a 404.
pub fn answer(endpoint: &str, query: &[(String, String)]) -> Reply {
    if !ENDPOINTS.contains(&endpoint) {
        let known = ENDPOINTS.map(|e| format!("/api/{e}")).join(", ");
        return Reply::error(
            404,
            &format!("no endpoint /api/{endpoint} (known: {known})"),
        );
    }
    match Request::parse(endpoint, query).and_then(|r| r.run(endpoint)) {
        Ok(reply) => reply,
        Err(e) => Reply::error(400, &e.to_string()),
    }
}

/// The options an endpoint takes besides the design's parameters.
fn options_of(endpoint: &str) -> &'static [&'static str] {
    match endpoint {
        "equilibria" => &["format"],
        "pullout" => &["from", "to", "step", "reverse", "format"],
        "landscape" => &["y", "theta1", "format"],
        "map" => &["x", "y", "format"],
        "figure/map" => &["x", "y"],
        "figure/drawing" => &["equilibrium"],
        "figure/pullout" => &["from", "to", "step"],
        "figure/landscape" => &["y", "theta1"],
        _ => &[],
    }
}

/// One request, read: the design as `--set` would read it, and the endpoint's options.
struct Request {
    raw: RawDesign,
    options: Vec<(String, String)>,
}

impl Request {
    fn parse(endpoint: &str, query: &[(String, String)]) -> Result<Request> {
        let mut raw = RawDesign::default();
        let mut options: Vec<(String, String)> = Vec::new();
        let allowed = options_of(endpoint);
        for (key, value) in query {
            if allowed.contains(&key.as_str()) {
                if options.iter().any(|(k, _)| k == key) {
                    return Err(invalid(key, value, "is given twice"));
                }
                options.push((key.clone(), value.clone()));
            } else if Param::from_key(key.trim()).is_some() {
                raw.apply_set(&format!("{key}={value}"))?;
            } else {
                let reason = format!(
                    "is neither a design parameter ({}) nor an option of /api/{endpoint} ({})",
                    Param::known_keys(),
                    if allowed.is_empty() {
                        "it takes none".to_string()
                    } else {
                        allowed.join(", ")
                    }
                );
                return Err(invalid(key, value, &reason));
            }
        }
        Ok(Request { raw, options })
    }

    fn option(&self, key: &str) -> Option<&str> {
        self.options
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.as_str())
    }

    /// `format=json` (the default) or `format=csv`.
    fn format(&self) -> Result<Format> {
        match self.option("format") {
            None | Some("json") => Ok(Format::Json),
            Some("csv") => Ok(Format::Csv),
            Some(other) => Err(invalid("format", other, "must be json or csv")),
        }
    }

    fn design(&self) -> Result<Design> {
        Design::try_from(&self.raw)
    }

    fn run(&self, endpoint: &str) -> Result<Reply> {
        match endpoint {
            "equilibria" => self.equilibria(),
            "pullout" => self.pullout(),
            "landscape" => self.landscape(false),
            "map" => self.map(false),
            "figure/drawing" => self.drawing(),
            "figure/pullout" => self.pullout_figure(),
            "figure/landscape" => self.landscape(true),
            "figure/map" => self.map(true),
            _ => self.toml(),
        }
    }

    fn equilibria(&self) -> Result<Reply> {
        let format = self.format()?;
        let design = self.design()?;
        let equilibria = find_equilibria(&design);
        let beyond = beyond_closed_form(&design);
        report(
            &EquilibriaReport {
                design: &design,
                equilibria: &equilibria,
                beyond: &beyond,
            },
            format,
        )
    }

    /// The pull-out range: `from`, `to`, `step` (mm) as the CLI's `--from`, `--to`, `--step`,
    /// with the CLI's defaults, and the server's cap.
    fn pullout_options(&self, reverse: bool) -> Result<PulloutOptions> {
        let defaults = PulloutOptions::default();
        let number = |key: &str, default: f64| match self.option(key) {
            None => Ok(default),
            Some(text) => text
                .trim()
                .parse::<f64>()
                .map_err(|_| invalid(&format!("--{key}"), text, "expected a number in mm")),
        };
        let opts = PulloutOptions {
            from: number("from", defaults.from)?,
            to: number("to", defaults.to)?,
            step: number("step", defaults.step)?,
            reverse,
        };
        let samples = (opts.to - opts.from) / opts.step;
        if samples.is_finite() && samples > 0.0 {
            cap(
                "step",
                &opts.step.to_string(),
                samples.floor() as u64 + 1,
                "samples",
                MAX_PULLOUT_SAMPLES,
            )?;
        }
        opts.validate()?;
        Ok(opts)
    }

    fn pullout(&self) -> Result<Reply> {
        let format = self.format()?;
        let reverse = match self.option("reverse") {
            None | Some("false") => false,
            Some("true") => true,
            Some(other) => return Err(invalid("reverse", other, "must be true or false")),
        };
        let opts = self.pullout_options(reverse)?;
        let design = self.design()?;
        let run = try_pullout(&design, &opts)?;
        let series = vec![PulloutSeries {
            label: String::new(),
            design: &design,
            run: &run,
        }];
        report(&PulloutReport { series }, format)
    }

    /// Both directions on one chart, as `pullout --plot` draws labelled runs.
    fn pullout_figure(&self) -> Result<Reply> {
        let design = self.design()?;
        let out = try_pullout(&design, &self.pullout_options(false)?)?;
        let back = try_pullout(&design, &self.pullout_options(true)?)?;
        let runs: Vec<(String, &Pullout)> = vec![
            ("pulled out".to_string(), &out),
            ("pushed in".to_string(), &back),
        ];
        let title = figure_title("Pull-out and push-in force", &[&design], &[]);
        svg(line_chart_svg(&pullout_chart(&title, &runs))?)
    }

    /// `y` and `theta1` as the CLI's `--y` and `--theta1`; without them the axes fitted to the
    /// design's equilibria.
    fn landscape(&self, figure: bool) -> Result<Reply> {
        let format = self.format()?;
        let design = self.design()?;
        let opts = landscape_grid(&design, self.option("y"), self.option("theta1"))?;
        opts.validate()?;
        let points = (opts.y_points as u64).saturating_mul(opts.theta1_points as u64);
        let grid = format!("{} × {}", opts.y_points, opts.theta1_points);
        cap(
            "y × theta1",
            &grid,
            points,
            "grid points",
            MAX_LANDSCAPE_POINTS,
        )?;
        let l = try_landscape(&design, &opts, &|_| {})?;
        if figure {
            let title = figure_title("Potential energy V(Yobj, θ1)", &[&design], &[]);
            svg(contour_chart_svg(&landscape_contour(&title, &l))?)
        } else {
            report(&LandscapeReport { landscape: &l }, format)
        }
    }

    /// `x` and `y` as `NAME:FROM:TO:N` (or the CLI's `NAME=FROM:TO:N`); neither parameter may
    /// be set in the design, as with `map --x/--y`.
    fn map(&self, figure: bool) -> Result<Reply> {
        let format = self.format()?;
        let design = self.design()?;
        let axis = |key: &str| -> Result<(Param, GridRange)> {
            let text = self.option(key).ok_or_else(|| {
                invalid(key, "", "is required: NAME:FROM:TO:N, e.g. Rph:80:250:60")
            })?;
            parse_sweep(&format!("--{key}"), &cli_axis(text), 100)
        };
        let opts = MapOptions {
            x: axis("x")?,
            y: axis("y")?,
        };
        self.raw.not_fixed(opts.x.0, "--x")?;
        self.raw.not_fixed(opts.y.0, "--y")?;
        let cells = (opts.x.1.points as u64).saturating_mul(opts.y.1.points as u64);
        let grid = format!("{} × {}", opts.x.1.points, opts.y.1.points);
        cap("x × y", &grid, cells, "cells", MAX_MAP_CELLS)?;
        let cells = try_map(&design, &opts, &|| {})?;
        if figure {
            svg(class_map_svg(&map_chart(&opts, &cells))?)
        } else {
            report(
                &MapReport {
                    options: &opts,
                    cells: &cells,
                },
                format,
            )
        }
    }

    /// The finger at the `equilibrium`-th equilibrium (default: the first stable precision
    /// grasp, else the first), as `draw --equilibrium N` draws it.
    fn drawing(&self) -> Result<Reply> {
        let n = match self.option("equilibrium") {
            None => None,
            Some(text) => Some(text.trim().parse::<usize>().map_err(|_| {
                invalid(
                    "--equilibrium",
                    text,
                    "expected a whole number (1 = lowest Y)",
                )
            })?),
        };
        let design = self.design()?;
        let pose = equilibrium_pose(&find_equilibria(&design), n)?;
        svg(finger_svg(&design, &pose)?)
    }

    /// The design as a TOML design file: every parameter by its symbol, `"inf"` for a straight
    /// phalanx and `"none"` without a mechanical limit (what `--design` reads back).
    fn toml(&self) -> Result<Reply> {
        let design = self.design()?;
        let mut text = String::from("# stablegrasp design (the paper's symbols; mm, N, rad)\n");
        for p in Param::ALL {
            let value = match design.value(p) {
                Value::Number(x) if x.is_infinite() => "\"inf\"".to_string(),
                Value::Number(x) => format!("{x:?}"),
                Value::None => "\"none\"".to_string(),
            };
            text.push_str(&format!("{} = {value}  # {}\n", p.symbol(), p.unit()));
        }
        Ok(Reply::ok(TOML, text.into_bytes()))
    }
}

/// The CLI's spelling of a map axis: `Rph:80:250:60` becomes `Rph=80:250:60`; a text that
/// already has `=` is kept.
fn cli_axis(text: &str) -> String {
    if text.contains('=') {
        text.to_string()
    } else {
        text.replacen(':', "=", 1)
    }
}

/// Refuse `needed` cells over the server's `max`.
fn cap(option: &str, value: &str, needed: u64, unit: &str, max: u64) -> Result<()> {
    if needed > max {
        let reason = format!(
            "asks for {needed} {unit}, more than the {max} the server computes per request \
             (the CLI takes more with --max-cells)"
        );
        return Err(invalid(option, value, &reason));
    }
    Ok(())
}

fn invalid(option: &str, value: &str, reason: &str) -> Error {
    Error::InvalidOption {
        option: option.to_string(),
        value: value.to_string(),
        reason: reason.to_string(),
    }
}

/// A report in `format`, written by its own writer (the CLI's).
fn report(report: &dyn Report, format: Format) -> Result<Reply> {
    let mut body = Vec::new();
    report.write(format, &mut body).map_err(|e| Error::Plot {
        message: format!("cannot write the report: {e}"),
    })?;
    let content_type = if format == Format::Csv { CSV } else { JSON };
    Ok(Reply::ok(content_type, body))
}

fn svg(text: String) -> Result<Reply> {
    Ok(Reply::ok(SVG, text.into_bytes()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn query(pairs: &[(&str, &str)]) -> Vec<(String, String)> {
        pairs
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect()
    }

    #[test]
    fn a_set_parameter_reaches_the_design() {
        let r = answer("equilibria", &query(&[("Rph", "inf"), ("Robj", "30")]));
        assert_eq!(r.status, 200);
        let v: serde_json::Value = serde_json::from_slice(&r.body).unwrap();
        assert_eq!(v["design"]["Rph"], "inf");
        assert!((v["design"]["Robj"].as_f64().unwrap() - 30.0).abs() < 1e-12);
    }

    #[test]
    fn unknown_keys_and_endpoints_are_refused() {
        let r = answer("equilibria", &query(&[("Rpx", "1")]));
        assert_eq!(r.status, 400);
        assert!(String::from_utf8_lossy(&r.body).contains("Rpx"));
        assert_eq!(answer("nothing", &[]).status, 404);
    }

    #[test]
    fn axes_take_both_spellings() {
        assert_eq!(cli_axis("Rph:80:250:60"), "Rph=80:250:60");
        assert_eq!(cli_axis("Rph=80:250:60"), "Rph=80:250:60");
    }

    #[test]
    fn the_toml_reads_back_as_the_same_design() {
        let q = query(&[("Rph", "inf"), ("theta2_ml", "none"), ("r1", "12.25")]);
        let r = answer("design.toml", &q);
        let mut raw = RawDesign::default();
        raw.apply_toml(
            std::path::Path::new("x.toml"),
            std::str::from_utf8(&r.body).unwrap(),
        )
        .unwrap();
        let back = Design::try_from(&raw).unwrap();
        let direct = Request::parse("design.toml", &q).unwrap().design().unwrap();
        assert_eq!(back.to_json(), direct.to_json());
    }
}
