//! Drawings of the fingers and their object at one configuration (the paper's Fig. 2), to scale
//! in mm: the palm, every phalanx with its true shape (its contact profile, straight or a concave
//! arc with its thickness offset, and its back), the joints, the pulleys or the four-bar linkage,
//! the joint bounds, the object, the contacts and the contact forces. One finger (the modelled
//! left one) or a gripper (the right finger mirrored in x = 0).
//!
//! Every finger is drawn in the general form (GENERAL.md): the paper's finger is mapped onto it
//! ([`GeneralDesign::from_paper`]) and only its legend keeps the paper's names (L1, Rph, θ2ML,
//! F2). The phalanges' outlines are the workshop file's ([`crate::output::export`]).

use std::borrow::Cow;
use std::f64::consts::PI;

use plotters::prelude::*;

use crate::error::{Error, Result};
use crate::finger::design::{Design, Phalanx as PaperPhalanx};
use crate::finger::equilibrium::Equilibrium;
use crate::general::design::{Actuation, GeneralDesign, Profile};
use crate::general::equilibria::{GeneralEquilibrium, Grasp};
use crate::general::model::{Candidate, P2, chain, corner_point, local, rot};
use crate::output::export::{Linkage, workshop};
use crate::output::plot::layer::{Dash, Entry, Frame, Layer, Swatch, legend_size};
use crate::output::plot::{finish_svg, render_svg};

/// One configuration of finger and object to draw.
#[derive(Debug, Clone, PartialEq)]
pub struct Pose {
    /// θ1 (rad).
    pub theta1: f64,
    /// θ2 (rad).
    pub theta2: f64,
    /// Object position Yobj (mm).
    pub y: f64,
    /// Contact force F2 (N), if known: drawn as an arrow of 10 mm per N.
    pub contact_force: Option<f64>,
    /// A caption (state, stability).
    pub caption: String,
}

/// The pose of the `n`-th equilibrium (1 = lowest Y; default the first stable precision grasp,
/// else the first equilibrium), captioned.
pub fn equilibrium_pose(eqs: &[Equilibrium], n: Option<usize>) -> Result<Pose> {
    if eqs.is_empty() {
        return Err(invalid_pose(
            "--equilibrium",
            "-".into(),
            "the design has no equilibrium; use --at Y",
        ));
    }
    let index = match n {
        Some(n) if n >= 1 && n <= eqs.len() => n - 1,
        Some(n) => {
            let reason = format!(
                "must be between 1 and {} (the design's equilibria)",
                eqs.len()
            );
            return Err(invalid_pose("--equilibrium", n.to_string(), &reason));
        }
        None => eqs.iter().position(|e| e.is_stable_grasp()).unwrap_or(0),
    };
    let e = &eqs[index];
    let kind = if e.stable() { "stable" } else { "unstable" };
    let valid = if e.valid() {
        "valid".to_string()
    } else {
        format!(
            "invalid: {}",
            e.violations
                .iter()
                .map(|v| v.name())
                .collect::<Vec<_>>()
                .join(", ")
        )
    };
    Ok(Pose {
        theta1: e.theta1,
        theta2: e.theta2,
        y: e.y,
        contact_force: Some(e.contact_force),
        caption: format!(
            "equilibrium {} ({}, {kind}, {valid}) at Y = {:.1} mm",
            index + 1,
            e.state.name(),
            e.y
        ),
    })
}

/// An option error of a pose request.
fn invalid_pose(option: &str, value: String, reason: &str) -> Error {
    Error::InvalidOption {
        option: option.to_string(),
        value,
        reason: reason.to_string(),
    }
}

/// One finger of a scene, in its own frame (the left finger's; the right one is mirrored).
#[derive(Debug, Clone, PartialEq)]
pub struct FingerPose<'a> {
    /// The finger's design.
    pub design: &'a Design,
    /// θ1 (rad) in the finger's own frame.
    pub theta1: f64,
    /// θ2 (rad).
    pub theta2: f64,
    /// Contact force F2 (N), if known.
    pub contact_force: Option<f64>,
    /// Whether this is the right finger (drawn mirrored in x = 0).
    pub mirrored: bool,
}

/// A contact to mark: which candidate touches the object (the point follows from the
/// configuration and the object), and its force (N) if known, drawn as an arrow of 10 mm per N.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactMark {
    /// The touching profile, end corner or the palm.
    pub candidate: Candidate,
    /// The contact force (N), if known.
    pub force: Option<f64>,
}

/// One general finger of a scene (GENERAL.md), in its own frame (the left finger's; the right
/// one is mirrored).
#[derive(Debug, Clone, PartialEq)]
pub struct GeneralFingerPose<'a> {
    /// The finger's design.
    pub design: &'a GeneralDesign,
    /// θ1..θM (rad) in the finger's own frame.
    pub angles: Vec<f64>,
    /// The contacts to mark.
    pub contacts: Vec<ContactMark>,
    /// Whether this is the right finger (drawn mirrored in x = 0).
    pub mirrored: bool,
}

/// A finger as the drawing sees it: the general form, and the paper's design when the legend
/// should use the paper's names.
struct Finger<'a> {
    general: Cow<'a, GeneralDesign>,
    paper: Option<&'a Design>,
    angles: Vec<f64>,
    contacts: Vec<ContactMark>,
    mirrored: bool,
}

impl<'a> Finger<'a> {
    fn paper(p: &FingerPose<'a>) -> Finger<'a> {
        Finger {
            general: Cow::Owned(GeneralDesign::from_paper(p.design)),
            paper: Some(p.design),
            angles: vec![p.theta1, p.theta2],
            contacts: vec![ContactMark {
                candidate: Candidate::Profile(1),
                force: p.contact_force,
            }],
            mirrored: p.mirrored,
        }
    }

    fn general(p: &GeneralFingerPose<'a>) -> Finger<'a> {
        Finger {
            general: Cow::Borrowed(p.design),
            paper: None,
            angles: p.angles.clone(),
            contacts: p.contacts.clone(),
            mirrored: p.mirrored,
        }
    }
}

/// Points of a circle (mm).
fn circle_points(c: (f64, f64), r: f64) -> Vec<(f64, f64)> {
    (0..=72)
        .map(|k| {
            let a = 2.0 * PI * k as f64 / 72.0;
            (c.0 + r * a.cos(), c.1 + r * a.sin())
        })
        .collect()
}

/// Length (mm) of the dashed line that shows a joint bound: the direction the phalanx would
/// have against it.
const BOUND_LINE: f64 = 30.0;

/// A joint bound as drawn: the joint (0-based), max or min, its value (rad) and its line.
struct BoundLine {
    joint: usize,
    max: bool,
    value: f64,
    line: [(f64, f64); 2],
}

/// A contact as drawn: what touches, where (world, mm), how far from the phalanx's joint (mm;
/// from J1 along the palm for the palm) and the force (N).
struct Marked {
    candidate: Candidate,
    at: (f64, f64),
    position: f64,
    force: Option<f64>,
}

/// A finger's drawn geometry in world coordinates (mm).
struct Shape {
    joints: Vec<(f64, f64)>,
    outlines: Vec<Vec<(f64, f64)>>,
    pulleys: Vec<((f64, f64), f64)>,
    bounds: Vec<BoundLine>,
    linkage: Option<Linkage>,
    contacts: Vec<Marked>,
}

/// Where `candidate` touches the object centred at `o` (the finger's own frame, mm): the point
/// of the profile's line or circle nearest the object, the end corner, or the palm below the
/// object; and its distance from the phalanx's joint along the phalanx (R sin Ψ on an arc).
fn contact_at(
    f: &GeneralDesign,
    candidate: Candidate,
    joints: &[P2<f64>],
    phis: &[f64],
    o: P2<f64>,
) -> (P2<f64>, f64) {
    let world = |i: usize, p: P2<f64>| {
        let w = rot(&phis[i], p);
        [joints[i][0] + w[0], joints[i][1] + w[1]]
    };
    match candidate {
        Candidate::Palm => ([o[0], 0.0], o[0] + f.l0),
        Candidate::Corner(i) => {
            let p = &f.phalanges[i];
            (corner_point(p, &joints[i], &phis[i]), p.corner().0)
        }
        Candidate::Profile(i) => {
            let p = &f.phalanges[i];
            let q = local(joints[i], phis[i], o);
            match p.profile {
                Profile::Straight => (world(i, [q[0], -p.thickness]), q[0]),
                Profile::Arc { radius } => {
                    let c = -(radius + p.thickness);
                    let (dx, dy) = (q[0], q[1] - c);
                    let r = dx.hypot(dy).max(1e-12);
                    let (ux, uy) = (dx / r, dy / r);
                    (world(i, [radius * ux, c + radius * uy]), radius * ux)
                }
            }
        }
    }
}

fn shape(p: &Finger, object: (f64, f64)) -> Result<Shape> {
    let f = p.general.as_ref();
    let sx = if p.mirrored { -1.0 } else { 1.0 };
    let world = |q: P2<f64>| (sx * q[0], q[1]);
    // Everything in the finger's own (left) frame, mirrored at the end.
    let own = [sx * object.0, object.1];
    let parts = workshop(f, &p.angles)?;
    let (joints, phis) = chain(f, &p.angles);
    let outlines = parts
        .phalanges
        .iter()
        .map(|o| o.points().into_iter().map(world).collect())
        .collect();
    let pulleys = match &f.actuation {
        Actuation::Tendon { pulleys, .. } => joints
            .iter()
            .zip(pulleys)
            .filter(|(_, r)| **r > 0.0)
            .map(|(j, r)| (world(*j), *r))
            .collect(),
        _ => Vec::new(),
    };
    let mut bounds = Vec::new();
    for (i, ph) in f.phalanges.iter().enumerate() {
        let before = if i == 0 { 0.0 } else { phis[i - 1] };
        for (max, value) in [(true, ph.max), (false, ph.min)] {
            if let Some(value) = value {
                let a = before + value;
                let j = joints[i];
                bounds.push(BoundLine {
                    joint: i,
                    max,
                    value,
                    line: [
                        world(j),
                        world([j[0] + BOUND_LINE * a.cos(), j[1] + BOUND_LINE * a.sin()]),
                    ],
                });
            }
        }
    }
    let linkage = parts.linkage.map(|l| Linkage {
        j1: [sx * l.j1[0], l.j1[1]],
        a: [sx * l.a[0], l.a[1]],
        p: [sx * l.p[0], l.p[1]],
        j2: [sx * l.j2[0], l.j2[1]],
        theta_a: l.theta_a,
    });
    let contacts = p
        .contacts
        .iter()
        .map(|c| {
            let (at, position) = contact_at(f, c.candidate, &joints, &phis, own);
            Marked {
                candidate: c.candidate,
                at: world(at),
                position,
                force: c.force,
            }
        })
        .collect();
    Ok(Shape {
        joints: parts.joints.into_iter().map(world).collect(),
        outlines,
        pulleys,
        bounds,
        linkage,
        contacts,
    })
}

/// Draw one finger and its object at `pose` as an SVG document.
pub fn finger_svg(f: &Design, pose: &Pose) -> Result<String> {
    let finger = FingerPose {
        design: f,
        theta1: pose.theta1,
        theta2: pose.theta2,
        contact_force: pose.contact_force,
        mirrored: false,
    };
    scene_svg(&pose.caption, &[finger], (0.0, pose.y), f.robj())
}

/// Draw fingers and an object of radius `robj` centred at `object` (mm) as an SVG document.
pub fn scene_svg(
    caption: &str,
    fingers: &[FingerPose],
    object: (f64, f64),
    robj: f64,
) -> Result<String> {
    let fingers: Vec<Finger> = fingers.iter().map(Finger::paper).collect();
    draw_scene(caption, &fingers, object, robj)
}

/// Draw general fingers and an object of radius `robj` centred at `object` (mm) as an SVG
/// document.
pub fn general_scene_svg(
    caption: &str,
    fingers: &[GeneralFingerPose],
    object: (f64, f64),
    robj: f64,
) -> Result<String> {
    let fingers: Vec<Finger> = fingers.iter().map(Finger::general).collect();
    draw_scene(caption, &fingers, object, robj)
}

/// Draw one general finger at one of its equilibria (GENERAL.md; the object at (0, Y)), with
/// its contacts and their forces, as an SVG document.
pub fn general_equilibrium_svg(
    f: &GeneralDesign,
    e: &GeneralEquilibrium,
    caption: &str,
) -> Result<String> {
    let finger = GeneralFingerPose {
        design: f,
        angles: e.angles.clone(),
        contacts: e
            .contacts
            .iter()
            .map(|c| ContactMark {
                candidate: c.candidate,
                force: Some(c.force),
            })
            .collect(),
        mirrored: false,
    };
    general_scene_svg(caption, &[finger], (0.0, e.y), f.robj)
}

/// A caption for equilibrium `index` (0-based) of a general finger: its number, grasp,
/// stability, validity and Y.
pub fn general_caption(index: usize, e: &GeneralEquilibrium) -> String {
    let grasp = match e.grasp {
        Grasp::Precision => "precision",
        Grasp::Power => "power",
    };
    let kind = if e.stable() { "stable" } else { "unstable" };
    let valid = if e.valid() {
        "valid".to_string()
    } else {
        format!("invalid: {}", e.violations.join(", "))
    };
    format!(
        "equilibrium {} ({grasp}, {kind}, {valid}) at Y = {:.1} mm",
        index + 1,
        e.y
    )
}

fn draw_scene(caption: &str, fingers: &[Finger], object: (f64, f64), robj: f64) -> Result<String> {
    let shapes: Vec<Shape> = fingers
        .iter()
        .map(|p| shape(p, object))
        .collect::<Result<_>>()?;
    // The legend's width first (drawn against a stand-in frame), so the room kept for it fits.
    let probe = Frame {
        left: 0.0,
        right: 1.0,
        top: 0.0,
        bottom: 1.0,
        x: (0.0, 1.0),
        y: (0.0, 1.0),
    };
    let (_, legend) = scene_layer(&probe, fingers, &shapes, object, robj);
    let room = LEGEND_WIDTH.max(legend_size(&legend).0 + 24.0);
    let view = View::new(&shapes, object, robj, room);
    let mut drawn = None;
    let svg = render_svg(view.canvas, |root| {
        drawn = Some(frame(root, &view, caption)?);
        Ok(())
    })?;
    let frame = drawn.ok_or_else(|| Error::Plot {
        message: "the drawing's frame was not drawn".to_string(),
    })?;
    let (layer, legend) = scene_layer(&frame, fingers, &shapes, object, robj);
    // The legend in the room kept right of the scene.
    let (w, _) = legend_size(&legend);
    let at = (frame.right - w - 8.0, frame.top + 8.0);
    Ok(finish_svg(
        svg,
        &frame,
        &Layer::default(),
        &layer,
        &legend,
        Some(at),
    ))
}

/// Pixels of the drawing outside the plotting area: margins, axis labels and the caption.
const MARGIN: f64 = 14.0;
const X_LABELS: f64 = 40.0;
const Y_LABELS: f64 = 50.0;
const CAPTION: f64 = 30.0;
/// Height of the plotting area (px) and the least width kept right of the scene for the legend
/// (px; more when the legend is wider).
const PLOT_HEIGHT: f64 = 640.0;
const LEGEND_WIDTH: f64 = 480.0;

/// What a drawing shows: the scene's extent in mm (the fingers, the palm and the object with a
/// 10 mm margin) and the canvas that holds it at equal scales in x and y, with room for the
/// legend (`legend` px wide) on the right.
struct View {
    x: (f64, f64),
    y: (f64, f64),
    canvas: (u32, u32),
}

impl View {
    fn new(shapes: &[Shape], object: (f64, f64), robj: f64, legend: f64) -> View {
        let refs: Vec<&Shape> = shapes.iter().collect();
        View::new_of(&refs, object, robj, legend)
    }

    fn new_of(shapes: &[&Shape], object: (f64, f64), robj: f64, legend: f64) -> View {
        let pts = shapes.iter().flat_map(|s| {
            let outline = s.outlines.iter().flatten().copied();
            let pulleys = s
                .pulleys
                .iter()
                .flat_map(|&(c, r)| [(c.0 - r, c.1 - r), (c.0 + r, c.1 + r)]);
            let links = s
                .linkage
                .iter()
                .flat_map(|l| [l.a, l.p].map(|q| (q[0], q[1])));
            outline
                .chain(s.joints.iter().copied())
                .chain(pulleys)
                .chain(links)
        });
        let extra = [
            (object.0 - robj, object.1 - robj),
            (object.0 + robj, object.1 + robj),
            (0.0, -12.0),
        ];
        let (x, y) = extent(pts.chain(extra), 10.0);
        let scale = PLOT_HEIGHT / (y.1 - y.0);
        let x = (x.0, x.1 + legend / scale);
        let width = (x.1 - x.0) * scale + Y_LABELS + 2.0 * MARGIN;
        let height = PLOT_HEIGHT + X_LABELS + CAPTION + 2.0 * MARGIN;
        View {
            x,
            y,
            canvas: (width.ceil() as u32, height.ceil() as u32),
        }
    }
}

/// The smallest box holding `points`, grown by `margin` on every side.
fn extent(points: impl Iterator<Item = (f64, f64)>, margin: f64) -> ((f64, f64), (f64, f64)) {
    let (mut x, mut y) = (
        (f64::INFINITY, f64::NEG_INFINITY),
        (f64::INFINITY, f64::NEG_INFINITY),
    );
    for p in points {
        x = (x.0.min(p.0), x.1.max(p.0));
        y = (y.0.min(p.1), y.1.max(p.1));
    }
    ((x.0 - margin, x.1 + margin), (y.0 - margin, y.1 + margin))
}

/// Draw plotters' frame (caption, grid, axes in mm) and return it with the plotting area.
fn frame<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    view: &View,
    caption: &str,
) -> std::result::Result<Frame, DrawingAreaErrorKind<DB::ErrorType>> {
    root.fill(&WHITE)?;
    let mut ctx = ChartBuilder::on(root)
        .caption(caption, ("sans-serif", 18))
        .margin(MARGIN as u32)
        .x_label_area_size(X_LABELS as u32)
        .y_label_area_size(Y_LABELS as u32)
        .build_cartesian_2d(view.x.0..view.x.1, view.y.0..view.y.1)?;
    ctx.configure_mesh()
        .x_desc("x [mm]")
        .y_desc("y [mm]")
        .light_line_style(RGBColor(240, 240, 240))
        .label_style(("sans-serif", 13))
        .draw()?;
    let (left, bottom) = ctx.backend_coord(&(view.x.0, view.y.0));
    let (right, top) = ctx.backend_coord(&(view.x.1, view.y.1));
    Ok(Frame {
        left: f64::from(left),
        right: f64::from(right),
        top: f64::from(top),
        bottom: f64::from(bottom),
        x: view.x,
        y: view.y,
    })
}

/// The colours of the drawing.
const DARK: RGBColor = RGBColor(50, 50, 50);
const GREY: RGBColor = RGBColor(190, 190, 190);
const BLUE: RGBColor = RGBColor(0, 90, 181);
const GREEN: RGBColor = RGBColor(0, 150, 60);
const RED: RGBColor = RGBColor(220, 50, 32);
const ORANGE: RGBColor = RGBColor(230, 140, 0);
const PURPLE: RGBColor = RGBColor(150, 60, 170);

fn line(color: RGBColor, width: f64, dash: Dash) -> Swatch {
    Swatch::Line {
        color,
        width,
        dash,
        ring: false,
    }
}

/// The legend's names for one finger: the paper's (L1, Rph, θ2ML, F2) for a finger given in the
/// paper's form, the general ones (phalanx i, joint i) otherwise. `side` prefixes every entry
/// of a gripper's finger.
struct Names<'a> {
    paper: Option<&'a Design>,
    side: &'a str,
}

impl Names<'_> {
    fn phalanx(&self, f: &GeneralDesign, i: usize) -> String {
        let side = self.side;
        if let Some(d) = self.paper {
            return match (i, d.phalanx()) {
                (0, _) => "proximal phalanx (L1)".to_string(),
                (_, PaperPhalanx::Curved { radius }) => {
                    format!("{side}distal phalanx (Rph = {radius} mm, d = {} mm)", d.d())
                }
                (_, PaperPhalanx::Straight) => {
                    format!("{side}distal phalanx (straight, d = {} mm)", d.d())
                }
            };
        }
        let p = &f.phalanges[i];
        let profile = match p.profile {
            Profile::Straight => "straight".to_string(),
            Profile::Arc { radius } => format!("arc R = {radius} mm"),
        };
        format!(
            "{side}phalanx {}: L = {} mm, {profile}, d = {} mm",
            i + 1,
            p.length,
            p.thickness
        )
    }

    fn pulleys(&self, f: &GeneralDesign) -> Option<String> {
        let Actuation::Tendon { pulleys, .. } = &f.actuation else {
            return None;
        };
        let list: Vec<String> = pulleys
            .iter()
            .enumerate()
            .map(|(i, r)| format!("r{} = {r} mm", i + 1))
            .collect();
        Some(format!("{}pulleys {}", self.side, list.join(", ")))
    }

    fn bounds(&self, bounds: &[BoundLine]) -> String {
        let side = self.side;
        if self.paper.is_some() {
            let ml = bounds.first().map_or(f64::NAN, |b| b.value);
            return format!("{side}mechanical limit θ2ML = {ml:.3} rad");
        }
        let list: Vec<String> = bounds
            .iter()
            .map(|b| {
                let op = if b.max { "<=" } else { ">=" };
                format!("θ{} {op} {:.3}", b.joint + 1, b.value)
            })
            .collect();
        format!("{side}joint bounds {} rad", list.join(", "))
    }

    fn contact(&self, c: &Marked) -> String {
        let side = self.side;
        if self.paper.is_some() {
            return format!("{side}contact, {:.1} mm from the joint", c.position);
        }
        let force = c.force.map_or(String::new(), |v| format!(", {v:.2} N"));
        match c.candidate {
            Candidate::Palm => format!("{side}contact on the palm{force}"),
            Candidate::Profile(i) => format!(
                "{side}contact on phalanx {}, {:.1} mm from its joint{force}",
                i + 1,
                c.position
            ),
            Candidate::Corner(i) => {
                format!("{side}contact at phalanx {}'s end corner{force}", i + 1)
            }
        }
    }

    fn force(&self, force: f64) -> String {
        if self.paper.is_some() {
            format!("{}contact force F2 = {force:.2} N (10 mm/N)", self.side)
        } else {
            format!("{}contact forces (10 mm/N)", self.side)
        }
    }
}

/// The scene as SVG elements with sub-pixel coordinates, and its legend. Each phalanx is a
/// group of class `phalanx`, each joint's marker a group of class `joint`, the linkage a group
/// of class `linkage`.
fn scene_layer(
    frame: &Frame,
    fingers: &[Finger],
    shapes: &[Shape],
    object: (f64, f64),
    robj: f64,
) -> (Layer, Vec<Entry>) {
    let mut layer = Layer::default();
    let mut legend = Vec::new();
    let mut entry = |label: String, swatch: Swatch| legend.push(Entry { label, swatch });
    let px = |pts: &[(f64, f64)]| pts.iter().map(|p| frame.px(*p)).collect::<Vec<_>>();
    let pt = |p: P2<f64>| (p[0], p[1]);
    // Palm (between the proximal joints, or from the one joint to the line of symmetry's other
    // side) and the line of symmetry.
    let (px0, px1) = shapes
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), s| {
            (a.min(s.joints[0].0), b.max(s.joints[0].0))
        });
    let (px0, px1) = if shapes.len() == 1 {
        (px0, -px0)
    } else {
        (px0, px1)
    };
    let palm = [
        (px0 - 12.0, -12.0),
        (px1 + 12.0, -12.0),
        (px1 + 12.0, 0.0),
        (px0 - 12.0, 0.0),
    ];
    layer.shape_px(&px(&palm), GREY, 1.0, None);
    entry("palm".into(), Swatch::Patch(GREY));
    layer.polyline_px(
        &px(&[(0.0, frame.y.0), (0.0, frame.y.1)]),
        DARK,
        1.0,
        Dash::Dashed,
        false,
    );
    entry("line of symmetry".into(), line(DARK, 1.0, Dash::Dashed));
    let identical = fingers.windows(2).all(|w| w[0].general == w[1].general);
    for (k, (p, s)) in fingers.iter().zip(shapes).enumerate() {
        let f = p.general.as_ref();
        let side = match (fingers.len(), p.mirrored) {
            (1, _) => "",
            _ if identical => "each finger: ",
            (_, false) => "left ",
            (_, true) => "right ",
        };
        let names = Names {
            paper: p.paper,
            side,
        };
        // Legend entries once per distinct design.
        let named = k == 0 || !identical;
        let m = s.outlines.len();
        for (i, outline) in s.outlines.iter().enumerate() {
            let (fill, light) = if i + 1 == m {
                (GREEN, RGBColor(140, 205, 165))
            } else {
                (BLUE, RGBColor(140, 180, 225))
            };
            layer.svg.push_str("<g class=\"phalanx\">\n");
            layer.shape_px(&px(outline), fill, 0.45, Some((fill, 2.0)));
            layer.svg.push_str("</g>\n");
            // The paper's proximal phalanx is named once, without a side.
            if named && !(p.paper.is_some() && i == 0 && k > 0) {
                entry(names.phalanx(f, i), Swatch::Patch(light));
            }
        }
        for &(c, r) in &s.pulleys {
            layer.polyline_px(&px(&circle_points(c, r)), DARK, 2.0, Dash::Solid, true);
        }
        if named && let Some(label) = names.pulleys(f) {
            entry(label, Swatch::Ring(DARK));
        }
        for &j in &s.joints {
            layer.svg.push_str("<g class=\"joint\">\n");
            layer.circle_px(frame.px(j), 3.5, DARK, false);
            layer.svg.push_str("</g>\n");
        }
        for b in &s.bounds {
            layer.polyline_px(&px(&b.line), RED, 2.0, Dash::Dashed, true);
        }
        if named && !s.bounds.is_empty() {
            entry(names.bounds(&s.bounds), line(RED, 2.0, Dash::Dashed));
        }
        if let (Some(l), Actuation::FourBar(fb)) = (&s.linkage, &f.actuation) {
            layer.svg.push_str("<g class=\"linkage\">\n");
            let (j1, a, pin) = (pt(l.j1), pt(l.a), pt(l.p));
            layer.polyline_px(&px(&[j1, a]), DARK, 5.0, Dash::Solid, true);
            layer.polyline_px(&px(&[pt(l.j2), pin]), GREEN, 4.0, Dash::Solid, true);
            layer.polyline_px(&px(&[a, pin]), PURPLE, 3.0, Dash::Solid, true);
            layer.circle_px(frame.px(a), 3.5, PURPLE, false);
            layer.circle_px(frame.px(pin), 3.5, PURPLE, false);
            layer.svg.push_str("</g>\n");
            if named {
                entry(
                    format!(
                        "{side}four-bar: input link a = {} mm at θa = {:.3} rad, coupler b = {} mm, lever c = {} mm at ψ = {} rad",
                        fb.a, l.theta_a, fb.b, fb.c, fb.psi
                    ),
                    line(PURPLE, 3.0, Dash::Solid),
                );
            }
        }
        let mut forces = false;
        for c in &s.contacts {
            layer.circle_px(frame.px(c.at), 5.0, ORANGE, true);
            if named {
                entry(names.contact(c), Swatch::Dot(ORANGE));
            }
            if let Some(force) = c.force.filter(|v| v.is_finite()) {
                let a = arrow(c.at, object, force);
                layer.polyline_px(&px(&a.shaft), ORANGE, 3.0, Dash::Solid, true);
                layer.shape_px(&px(&a.head), ORANGE, 1.0, None);
                if named && !forces {
                    entry(names.force(force), line(ORANGE, 3.0, Dash::Solid));
                }
                forces = true;
            }
        }
    }
    let at = if object.0.abs() > 1e-9 {
        format!("({:.1}, {:.1}) mm", object.0, object.1)
    } else {
        format!("Y = {:.1} mm", object.1)
    };
    layer.polyline_px(
        &px(&circle_points(object, robj)),
        PURPLE,
        2.0,
        Dash::Solid,
        true,
    );
    layer.circle_px(frame.px(object), 3.0, PURPLE, true);
    entry(
        format!("object (Robj = {robj} mm) at {at}"),
        Swatch::Ring(PURPLE),
    );
    (layer, legend)
}

/// A design of an overlay drawing and the grasp to draw it at (`None` when it has none: listed
/// in the legend, not drawn).
#[derive(Debug, Clone, PartialEq)]
pub enum OverlayPose<'a> {
    /// The paper's finger (at the drawing's object).
    Paper {
        /// The design.
        design: &'a Design,
        /// Its grasp.
        grasp: Option<&'a Equilibrium>,
    },
    /// A general finger (GENERAL.md; at the drawing's object).
    General {
        /// The design.
        design: &'a GeneralDesign,
        /// Its grasp.
        grasp: Option<&'a GeneralEquilibrium>,
    },
}

/// One design of an overlay drawing ([`overlay_svg`]).
#[derive(Debug, Clone, PartialEq)]
pub struct OverlayFinger<'a> {
    /// Its name in the legend.
    pub label: &'a str,
    /// The design and its grasp.
    pub pose: OverlayPose<'a>,
    /// Why it has no grasp, for the legend.
    pub note: String,
    /// Its colour, an index into [`crate::output::plot::PALETTE`].
    pub color: usize,
}

/// A drawn grasp of an overlay: Y (mm), its state's name and the finger's shape.
struct Drawn {
    y: f64,
    state: &'static str,
    shape: Shape,
}

/// Several designs' fingers overlaid, each at its own grasp with its own object (of radius
/// `robj`, mm) and contacts, each in its own colour (the colour of its pull-out curve), to scale
/// in mm, as an SVG document. Each phalanx is a group of class `phalanx`.
pub fn overlay_svg(caption: &str, fingers: &[OverlayFinger], robj: f64) -> Result<String> {
    use crate::output::plot::PALETTE;
    let color = |k: usize| PALETTE[k % PALETTE.len()];
    let mut drawn: Vec<(&OverlayFinger, Drawn)> = Vec::new();
    for f in fingers {
        match f.pose {
            OverlayPose::Paper {
                design,
                grasp: Some(e),
            } => {
                let pose = FingerPose {
                    design,
                    theta1: e.theta1,
                    theta2: e.theta2,
                    contact_force: Some(e.contact_force),
                    mirrored: false,
                };
                let shape = shape(&Finger::paper(&pose), (0.0, e.y))?;
                drawn.push((
                    f,
                    Drawn {
                        y: e.y,
                        state: e.state.name(),
                        shape,
                    },
                ));
            }
            OverlayPose::General {
                design,
                grasp: Some(e),
            } => {
                let pose = GeneralFingerPose {
                    design,
                    angles: e.angles.clone(),
                    contacts: e
                        .contacts
                        .iter()
                        .map(|c| ContactMark {
                            candidate: c.candidate,
                            force: Some(c.force),
                        })
                        .collect(),
                    mirrored: false,
                };
                let shape = shape(&Finger::general(&pose), (0.0, e.y))?;
                drawn.push((
                    f,
                    Drawn {
                        y: e.y,
                        state: crate::analyses::compare::general_state(e),
                        shape,
                    },
                ));
            }
            _ => {}
        }
    }
    let mut legend = vec![
        Entry {
            label: "palm".into(),
            swatch: Swatch::Patch(GREY),
        },
        Entry {
            label: "line of symmetry".into(),
            swatch: line(DARK, 1.0, Dash::Dashed),
        },
    ];
    for f in fingers {
        let grasp = drawn
            .iter()
            .find(|(g, _)| std::ptr::eq(*g, f))
            .map(|(_, d)| d);
        let (label, dash) = match grasp {
            Some(d) => (
                format!(
                    "{}: grasp at Y = {:.1} mm ({}), its object and contact",
                    f.label, d.y, d.state
                ),
                Dash::Solid,
            ),
            None => (format!("{}: {} (not drawn)", f.label, f.note), Dash::Dashed),
        };
        legend.push(Entry {
            label,
            swatch: line(color(f.color), 3.0, dash),
        });
    }
    legend.push(Entry {
        label: format!("objects: Robj = {robj} mm (dashed, one per grasp)"),
        swatch: line(DARK, 2.0, Dash::Dashed),
    });
    let room = LEGEND_WIDTH.max(legend_size(&legend).0 + 24.0);
    let top = drawn.iter().map(|d| d.1.y).fold(robj + 10.0, f64::max);
    let shapes: Vec<&Shape> = drawn.iter().map(|d| &d.1.shape).collect();
    let view = View::new_of(&shapes, (0.0, top), robj, room);
    let mut framed = None;
    let svg = render_svg(view.canvas, |root| {
        framed = Some(frame(root, &view, caption)?);
        Ok(())
    })?;
    let frame = framed.ok_or_else(|| Error::Plot {
        message: "the drawing's frame was not drawn".to_string(),
    })?;
    let mut layer = Layer::default();
    let px = |pts: &[(f64, f64)]| pts.iter().map(|p| frame.px(*p)).collect::<Vec<_>>();
    // The palm between the leftmost proximal joint and its mirror image.
    let x0 = drawn
        .iter()
        .map(|d| d.1.shape.joints[0].0)
        .fold(f64::INFINITY, f64::min);
    let x0 = if x0.is_finite() { x0 } else { -40.0 };
    let palm = [
        (x0 - 12.0, -12.0),
        (-x0 + 12.0, -12.0),
        (-x0 + 12.0, 0.0),
        (x0 - 12.0, 0.0),
    ];
    layer.shape_px(&px(&palm), GREY, 1.0, None);
    layer.polyline_px(
        &px(&[(0.0, frame.y.0), (0.0, frame.y.1)]),
        DARK,
        1.0,
        Dash::Dashed,
        false,
    );
    for (f, d) in &drawn {
        let (s, y) = (&d.shape, d.y);
        let c = color(f.color);
        for outline in &s.outlines {
            layer.svg.push_str("<g class=\"phalanx\">\n");
            layer.shape_px(&px(outline), c, 0.12, Some((c, 2.0)));
            layer.svg.push_str("</g>\n");
        }
        for &j in &s.joints {
            layer.circle_px(frame.px(j), 3.5, c, false);
        }
        for m in &s.contacts {
            layer.circle_px(frame.px(m.at), 4.5, c, true);
        }
        layer.polyline_px(
            &px(&circle_points((0.0, y), robj)),
            c,
            2.0,
            Dash::Dashed,
            true,
        );
        layer.circle_px(frame.px((0.0, y)), 2.5, c, true);
    }
    let (w, _) = legend_size(&legend);
    let at = (frame.right - w - 8.0, frame.top + 8.0);
    Ok(finish_svg(
        svg,
        &frame,
        &Layer::default(),
        &layer,
        &legend,
        Some(at),
    ))
}

/// An arrow in mm: its shaft and its head (a triangle).
struct Arrow {
    shaft: [(f64, f64); 2],
    head: Vec<(f64, f64)>,
}

/// The contact force as an arrow from the contact `c` towards the object's centre, 10 mm per
/// N, with a head 4 mm long.
fn arrow(c: (f64, f64), object: (f64, f64), force: f64) -> Arrow {
    let (dx, dy) = (object.0 - c.0, object.1 - c.1);
    let len = dx.hypot(dy).max(1e-9);
    let scale = 10.0 * force / len;
    let tip = (c.0 + dx * scale, c.1 + dy * scale);
    let back = (-dx / len, -dy / len);
    let normal = (-back.1, back.0);
    let head = vec![
        tip,
        (
            tip.0 + 4.0 * back.0 + 2.0 * normal.0,
            tip.1 + 4.0 * back.1 + 2.0 * normal.1,
        ),
        (
            tip.0 + 4.0 * back.0 - 2.0 * normal.0,
            tip.1 + 4.0 * back.1 - 2.0 * normal.1,
        ),
    ];
    Arrow {
        shaft: [c, tip],
        head,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::general::find_general_equilibria;

    fn example(name: &str) -> GeneralDesign {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("examples")
            .join(name);
        GeneralDesign::from_sources::<&str>(&path, &[]).unwrap()
    }

    /// The marked contacts of every equilibrium of the example designs lie Robj from the object's
    /// centre, and a profile contact sits where the equilibrium search puts it (its `position`,
    /// computed there by `model::profile_position`).
    #[test]
    fn contacts_are_where_the_equilibria_put_them() {
        for name in ["paper-fig5.toml", "three-phalanx.toml", "fourbar.toml"] {
            let f = example(name);
            for e in find_general_equilibria(&f) {
                let (joints, phis) = chain(&f, &e.angles);
                for c in &e.contacts {
                    let (at, position) = contact_at(&f, c.candidate, &joints, &phis, [0.0, e.y]);
                    let gap = at[0].hypot(at[1] - e.y) - f.robj;
                    assert!(gap.abs() < 1e-6, "{name} Y = {}: {c:?} off by {gap}", e.y);
                    assert!(
                        (position - c.position).abs() < 1e-6,
                        "{name} Y = {}: {c:?} drawn at {position}",
                        e.y
                    );
                }
            }
        }
    }

    /// A right finger is the left one mirrored in x = 0.
    #[test]
    fn the_right_finger_is_the_left_one_mirrored() {
        let f = example("three-phalanx.toml");
        let pose = |mirrored| Finger {
            general: Cow::Borrowed(&f),
            paper: None,
            angles: vec![1.2, -0.3, 0.5],
            contacts: vec![ContactMark {
                candidate: Candidate::Profile(2),
                force: Some(1.0),
            }],
            mirrored,
        };
        let left = shape(&pose(false), (0.0, 90.0)).unwrap();
        let right = shape(&pose(true), (0.0, 90.0)).unwrap();
        for (a, b) in left
            .outlines
            .iter()
            .flatten()
            .zip(right.outlines.iter().flatten())
        {
            assert!((a.0 + b.0).abs() < 1e-12 && (a.1 - b.1).abs() < 1e-12);
        }
        let (a, b) = (left.contacts[0].at, right.contacts[0].at);
        assert!((a.0 + b.0).abs() < 1e-12 && (a.1 - b.1).abs() < 1e-12);
    }
}
