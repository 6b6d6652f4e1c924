//! `stablegrasp export`: a finger's workshop file (issue 9, item 6): every phalanx's outline
//! with its contact profile, the joint centres and the linkage, at 1:1 in mm, as DXF or SVG.

use std::path::PathBuf;

use clap::{Args, ValueEnum};
use stablegrasp::general::design::GeneralDesign;
use stablegrasp::numerics::range::parse_list;
use stablegrasp::output::export::{
    ExportFormat, check_angles, rest_angles, to_svg, workshop, write_dxf,
};
use stablegrasp::output::write::OutputSet;
use stablegrasp::{Error, Result};

use super::DesignArgs;

/// The file format of `--format`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum FormatArg {
    /// AutoCAD DXF (R2000, mm): LWPOLYLINEs with bulges, CIRCLEs, LINEs, a layer per part.
    Dxf,
    /// SVG at 1:1: width and height in mm, viewBox in mm, a group (layer) per part.
    Svg,
}

/// Write the finger's parts for the workshop: every phalanx's closed outline (its contact
/// profile and a back), the joint centres and the linkage, in mm at 1:1, on layers phalanx-1,
/// ..., joints, linkage.
#[derive(Args, Debug)]
pub struct ExportArgs {
    #[command(flatten)]
    design: DesignArgs,
    /// The joint angles θ1,...,θM [rad] (default: the rest configuration, every joint at its
    /// rest angle clamped to its bounds).
    #[arg(long, value_name = "θ1,...,θM", allow_hyphen_values = true)]
    angles: Option<String>,
    /// The file format (default: from the file's extension, .dxf or .svg).
    #[arg(long, value_enum)]
    format: Option<FormatArg>,
    /// The file to write (FILE.dxf or FILE.svg).
    #[arg(short = 'o', long = "output", value_name = "FILE")]
    output: PathBuf,
}

/// The design in the general form (GENERAL.md): a `[[phalanx]]` file as it is, the paper's
/// parameter form (or the default design) mapped onto it.
pub fn general_design(args: &DesignArgs) -> Result<GeneralDesign> {
    match &args.design {
        Some(path) if super::equilibria::is_general(path) => {
            GeneralDesign::from_sources(path, &args.sets)
        }
        _ => Ok(GeneralDesign::from_paper(&args.load()?)),
    }
}

/// The angles of `--angles`, checked against the design; the rest configuration without it.
fn angles(f: &GeneralDesign, text: Option<&str>) -> Result<Vec<f64>> {
    let Some(text) = text else {
        return Ok(rest_angles(f));
    };
    if text.contains(':') {
        return Err(Error::InvalidOption {
            option: "--angles".into(),
            value: text.into(),
            reason: "takes a list θ1,...,θM in rad, not a range".into(),
        });
    }
    let angles = parse_list("--angles", text, 0)?;
    check_angles(f, &angles, text)?;
    Ok(angles)
}

impl ExportArgs {
    /// The format: `--format`, else the output's extension.
    fn format(&self) -> Result<ExportFormat> {
        if let Some(f) = self.format {
            return Ok(match f {
                FormatArg::Dxf => ExportFormat::Dxf,
                FormatArg::Svg => ExportFormat::Svg,
            });
        }
        let ext = self
            .output
            .extension()
            .and_then(|e| e.to_str())
            .unwrap_or("");
        ExportFormat::from_name(ext).ok_or_else(|| Error::InvalidOption {
            option: "--output".into(),
            value: self.output.display().to_string(),
            reason: "has no .dxf or .svg extension: name the format with --format dxf|svg".into(),
        })
    }
}

/// Run the command.
pub fn run(args: &ExportArgs) -> anyhow::Result<()> {
    let format = args.format()?;
    let f = general_design(&args.design)?;
    let angles = angles(&f, args.angles.as_deref())?;
    let parts = workshop(&f, &angles)?;
    let set = OutputSet::new();
    match format {
        ExportFormat::Dxf => set.write(&args.output, "--output", |w| write_dxf(&parts, w))?,
        ExportFormat::Svg => set.write_str(&args.output, "--output", &to_svg(&parts))?,
    }
    set.commit()?;
    Ok(())
}
