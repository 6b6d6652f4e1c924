//! Drawings of the fingers and their object at one configuration (the paper's Fig. 2), to scale
//! in mm: the palm, both phalanges with their true shapes (the concave arc with its thickness
//! offset), the pulleys, the mechanical limit, the object, the contact point and the contact
//! force. One finger (the modelled left one) or a gripper (the right finger mirrored in x = 0).

use std::f64::consts::PI;

use plotters::prelude::*;

use crate::error::{Error, Result};
use crate::finger::design::{Design, Phalanx};
use crate::finger::equilibrium::Equilibrium;
use crate::finger::geometry::{contact_point, tip_angle};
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

/// Points of the distal phalanx's outline in the phalanx frame (along u, along n) from the
/// joint: the contact surface from the joint to the tip (radius Rph about the arc's centre
/// C = (0, Rph + d), Eq. 6), then the back, a constant thickness t = max(d, 3 mm) behind it,
/// from the tip back to the joint.
fn distal_outline(f: &Design) -> Vec<(f64, f64)> {
    let t = f.d().max(3.0);
    match (f.phalanx(), tip_angle(f)) {
        (Phalanx::Curved { radius }, Some(tip)) => {
            let c = radius + f.d();
            let n = 60;
            let angles: Vec<f64> = (0..=n).map(|k| tip * k as f64 / n as f64).collect();
            let surface = angles
                .iter()
                .map(|&p| (radius * p.sin(), c - radius * p.cos()));
            let back = angles
                .iter()
                .rev()
                .map(|&p| ((radius + t) * p.sin(), c - (radius + t) * p.cos()));
            surface.chain(back).collect()
        }
        _ => vec![
            (0.0, f.d()),
            (f.l2(), f.d()),
            (f.l2(), f.d() - t),
            (0.0, f.d() - t),
        ],
    }
}

fn circle_points(c: (f64, f64), r: f64) -> Vec<(f64, f64)> {
    (0..=72)
        .map(|k| {
            let a = 2.0 * PI * k as f64 / 72.0;
            (c.0 + r * a.cos(), c.1 + r * a.sin())
        })
        .collect()
}

/// A finger's drawn geometry in world coordinates.
struct Shape {
    p0: (f64, f64),
    j: (f64, f64),
    outline: Vec<(f64, f64)>,
    limit: Option<[(f64, f64); 2]>,
    contact: (f64, f64),
    along: f64,
}

fn shape(p: &FingerPose, object: (f64, f64)) -> Shape {
    let f = p.design;
    let sx = if p.mirrored { -1.0 } else { 1.0 };
    let world = |(x, y): (f64, f64)| (sx * x, y);
    // Everything in the finger's own (left) frame, mirrored at the end.
    let own_x = sx * object.0;
    let j = (-f.l0() + f.l1() * p.theta1.cos(), f.l1() * p.theta1.sin());
    let phi = p.theta1 + p.theta2;
    // u = (cos φ, sin φ), n = (sin φ, -cos φ).
    let frame = |(a, b): (f64, f64)| {
        (
            j.0 + a * phi.cos() + b * phi.sin(),
            j.1 + a * phi.sin() - b * phi.cos(),
        )
    };
    let outline = distal_outline(f)
        .into_iter()
        .map(|q| world(frame(q)))
        .collect();
    let limit = f.limit().map(|ml| {
        let a = p.theta1 + ml;
        [
            world(j),
            world((j.0 + 30.0 * a.cos(), j.1 + 30.0 * a.sin())),
        ]
    });
    let cp = contact_point(f, p.theta1, p.theta2, own_x, object.1);
    let contact = match (f.phalanx(), cp.psi) {
        (Phalanx::Curved { radius }, Some(psi)) => {
            frame((radius * psi.sin(), f.d() + radius * (1.0 - psi.cos())))
        }
        // The contact lies Robj from the object's centre against n.
        _ => (
            own_x - f.robj() * phi.sin(),
            object.1 + f.robj() * phi.cos(),
        ),
    };
    Shape {
        p0: world((-f.l0(), 0.0)),
        j: world(j),
        outline,
        limit,
        contact: world(contact),
        along: cp.along,
    }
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
    let view = View::new(fingers, object, robj);
    let mut drawn = None;
    let svg = render_svg(view.canvas, |root| {
        drawn = Some(frame(root, &view, caption)?);
        Ok(())
    })?;
    let frame = drawn.ok_or_else(|| Error::Plot {
        message: "the drawing's frame was not drawn".to_string(),
    })?;
    let (layer, legend) = scene_layer(&frame, &view, fingers, object, robj);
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
/// Height of the plotting area (px) and the width kept right of the scene for the legend (px).
const PLOT_HEIGHT: f64 = 640.0;
const LEGEND_WIDTH: f64 = 480.0;

/// What a drawing shows: the scene's extent in mm (the fingers, the palm and the object with a
/// 10 mm margin) and the canvas that holds it at equal scales in x and y, with room for the
/// legend on the right.
struct View {
    x: (f64, f64),
    y: (f64, f64),
    canvas: (u32, u32),
}

impl View {
    fn new(fingers: &[FingerPose], object: (f64, f64), robj: f64) -> View {
        let shapes: Vec<Shape> = fingers.iter().map(|p| shape(p, object)).collect();
        let pts = shapes
            .iter()
            .flat_map(|s| s.outline.iter().copied().chain([s.p0, s.j]));
        let pulleys = fingers.iter().zip(&shapes).flat_map(|(p, s)| {
            let r = p.design.r1();
            [(s.p0.0 - r, s.p0.1 - r), (s.p0.0 + r, s.p0.1 + r)]
        });
        let extra = [
            (object.0 - robj, object.1 - robj),
            (object.0 + robj, object.1 + robj),
            (0.0, -12.0),
        ];
        let (x, y) = extent(pts.chain(pulleys).chain(extra), 10.0);
        let scale = PLOT_HEIGHT / (y.1 - y.0);
        let x = (x.0, x.1 + LEGEND_WIDTH / scale);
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

/// The scene as SVG elements with sub-pixel coordinates, and its legend.
fn scene_layer(
    frame: &Frame,
    view: &View,
    fingers: &[FingerPose],
    object: (f64, f64),
    robj: f64,
) -> (Layer, Vec<Entry>) {
    let mut layer = Layer::default();
    let mut legend = Vec::new();
    let mut entry = |label: String, swatch: Swatch| legend.push(Entry { label, swatch });
    let px = |pts: &[(f64, f64)]| pts.iter().map(|p| frame.px(*p)).collect::<Vec<_>>();
    let shapes: Vec<Shape> = fingers.iter().map(|p| shape(p, object)).collect();
    // Palm (between the proximal joints, or from the one joint to the line of symmetry's other
    // side) and the line of symmetry.
    let (px0, px1) = shapes
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), s| {
            (a.min(s.p0.0), b.max(s.p0.0))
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
        &px(&[(0.0, view.y.0), (0.0, view.y.1)]),
        DARK,
        1.0,
        Dash::Dashed,
        false,
    );
    entry("line of symmetry".into(), line(DARK, 1.0, Dash::Dashed));
    let identical = fingers.windows(2).all(|w| w[0].design == w[1].design);
    for (k, (p, s)) in fingers.iter().zip(&shapes).enumerate() {
        let f = p.design;
        let side = match (fingers.len(), p.mirrored) {
            (1, _) => String::new(),
            _ if identical => "each finger: ".to_string(),
            (_, false) => "left ".to_string(),
            (_, true) => "right ".to_string(),
        };
        // Legend entries once per distinct design.
        let named = k == 0 || !identical;
        layer.polyline_px(&px(&[s.p0, s.j]), BLUE, 9.0, Dash::Solid, true);
        if k == 0 {
            entry("proximal phalanx (L1)".into(), line(BLUE, 6.0, Dash::Solid));
        }
        layer.polyline_px(
            &px(&circle_points(s.p0, f.r1())),
            DARK,
            2.0,
            Dash::Solid,
            true,
        );
        layer.polyline_px(
            &px(&circle_points(s.j, f.r2())),
            DARK,
            2.0,
            Dash::Solid,
            true,
        );
        if named {
            entry(
                format!("{side}pulleys r1 = {} mm, r2 = {} mm", f.r1(), f.r2()),
                Swatch::Ring(DARK),
            );
        }
        layer.shape_px(&px(&s.outline), GREEN, 0.45, Some((GREEN, 2.0)));
        if named {
            let label = match f.phalanx() {
                Phalanx::Curved { radius } => {
                    format!("{side}distal phalanx (Rph = {radius} mm, d = {} mm)", f.d())
                }
                Phalanx::Straight => format!("{side}distal phalanx (straight, d = {} mm)", f.d()),
            };
            entry(label, Swatch::Patch(RGBColor(140, 205, 165)));
        }
        if let (Some(seg), Some(ml)) = (s.limit, f.limit()) {
            layer.polyline_px(&px(&seg), RED, 2.0, Dash::Dashed, true);
            if named {
                entry(
                    format!("{side}mechanical limit θ2ML = {ml:.3} rad"),
                    line(RED, 2.0, Dash::Dashed),
                );
            }
        }
        layer.circle_px(frame.px(s.contact), 5.0, ORANGE, true);
        if named {
            entry(
                format!("{side}contact, {:.1} mm from the joint", s.along),
                Swatch::Dot(ORANGE),
            );
        }
        if let Some(force) = p.contact_force.filter(|v| v.is_finite()) {
            let a = arrow(s.contact, object, force);
            layer.polyline_px(&px(&a.shaft), ORANGE, 3.0, Dash::Solid, true);
            layer.shape_px(&px(&a.head), ORANGE, 1.0, None);
            if named {
                entry(
                    format!("{side}contact force F2 = {force:.2} N (10 mm/N)"),
                    line(ORANGE, 3.0, Dash::Solid),
                );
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
