//! Drawings of the finger and its object at one configuration (the paper's Fig. 2), to scale in
//! mm: the palm, both phalanges with their true shapes (the concave arc with its thickness
//! offset), the pulleys, the mechanical limit, the object, the contact point and the contact
//! force.

use std::f64::consts::PI;

use plotters::prelude::*;

use crate::design::{Design, Phalanx};
use crate::error::{Error, Result};
use crate::geometry::{ContactPoint, contact_point, tip_angle};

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

fn to_world(j: (f64, f64), phi: f64, (a, b): (f64, f64)) -> (f64, f64) {
    // u = (cos φ, sin φ), n = (sin φ, -cos φ).
    (
        j.0 + a * phi.cos() + b * phi.sin(),
        j.1 + a * phi.sin() - b * phi.cos(),
    )
}

fn circle_points(c: (f64, f64), r: f64) -> Vec<(f64, f64)> {
    (0..=72)
        .map(|k| {
            let a = 2.0 * PI * k as f64 / 72.0;
            (c.0 + r * a.cos(), c.1 + r * a.sin())
        })
        .collect()
}

/// Draw the finger and object at `pose` as an SVG document.
pub fn finger_svg(f: &Design, pose: &Pose) -> Result<String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (800, 800)).into_drawing_area();
        draw(&root, f, pose).map_err(|e| Error::Plot {
            message: e.to_string(),
        })?;
        root.present().map_err(|e| Error::Plot {
            message: e.to_string(),
        })?;
    }
    Ok(svg)
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    f: &Design,
    pose: &Pose,
) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    root.fill(&WHITE)?;
    let p0 = (-f.l0(), 0.0);
    let j = (
        p0.0 + f.l1() * pose.theta1.cos(),
        f.l1() * pose.theta1.sin(),
    );
    let phi = pose.theta1 + pose.theta2;
    let outline: Vec<(f64, f64)> = distal_outline(f)
        .into_iter()
        .map(|p| to_world(j, phi, p))
        .collect();
    let object = (0.0, pose.y);
    // A square view that holds everything, in mm.
    let xs =
        outline
            .iter()
            .map(|p| p.0)
            .chain([p0.0 - 15.0, object.0 + f.robj() + 10.0, f.l0() * 0.3]);
    let ys = outline
        .iter()
        .map(|p| p.1)
        .chain([-15.0, object.1 + f.robj() + 10.0]);
    let (x0, x1) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    let (y0, y1) = ys.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    let span = (x1 - x0).max(y1 - y0) + 10.0;
    let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
    let mut ctx = ChartBuilder::on(root)
        .caption(&pose.caption, ("sans-serif", 18))
        .margin(14)
        .x_label_area_size(40)
        .y_label_area_size(50)
        .build_cartesian_2d(
            cx - span / 2.0..cx + span / 2.0,
            cy - span / 2.0..cy + span / 2.0,
        )?;
    ctx.configure_mesh()
        .x_desc("x [mm]")
        .y_desc("y [mm]")
        .light_line_style(RGBColor(240, 240, 240))
        .label_style(("sans-serif", 13))
        .draw()?;
    let dark = RGBColor(50, 50, 50);
    // Palm and line of symmetry.
    ctx.draw_series([Rectangle::new(
        [(p0.0 - 12.0, -12.0), (-p0.0, 0.0)],
        RGBColor(190, 190, 190).filled(),
    )])?
    .label("palm")
    .legend(|(x, y)| {
        Rectangle::new(
            [(x, y - 5), (x + 20, y + 5)],
            RGBColor(190, 190, 190).filled(),
        )
    });
    ctx.draw_series(DashedLineSeries::new(
        [(0.0, cy - span / 2.0), (0.0, cy + span / 2.0)],
        10,
        4,
        dark.stroke_width(1),
    ))?
    .label("line of symmetry")
    .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], dark));
    // Proximal phalanx with its pulley, distal pulley.
    ctx.draw_series([PathElement::new(
        [p0, j],
        RGBColor(0, 90, 181).stroke_width(9),
    )])?
    .label("proximal phalanx (L1)")
    .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], RGBColor(0, 90, 181).stroke_width(6)));
    ctx.draw_series([PathElement::new(
        circle_points(p0, f.r1()),
        dark.stroke_width(2),
    )])?
    .label(format!("pulleys r1 = {} mm, r2 = {} mm", f.r1(), f.r2()))
    .legend(move |(x, y)| Circle::new((x + 10, y), 5, dark.stroke_width(2)));
    ctx.draw_series([PathElement::new(
        circle_points(j, f.r2()),
        dark.stroke_width(2),
    )])?;
    // Distal phalanx: body between its back and its (concave) contact surface.
    let distal = RGBColor(0, 150, 60);
    let label = match f.phalanx() {
        Phalanx::Curved { radius } => {
            format!("distal phalanx (Rph = {radius} mm, d = {} mm)", f.d())
        }
        Phalanx::Straight => format!("distal phalanx (straight, d = {} mm)", f.d()),
    };
    ctx.draw_series([Polygon::new(outline.clone(), distal.mix(0.45).filled())])?
        .label(label)
        .legend(move |(x, y)| {
            Rectangle::new([(x, y - 5), (x + 20, y + 5)], distal.mix(0.45).filled())
        });
    ctx.draw_series([PathElement::new(outline, distal.stroke_width(2))])?;
    // The mechanical limit: the direction the distal phalanx cannot pass.
    if let Some(ml) = f.limit() {
        let a = pose.theta1 + ml;
        let end = (j.0 + 30.0 * a.cos(), j.1 + 30.0 * a.sin());
        let red = RGBColor(220, 50, 32);
        ctx.draw_series(DashedLineSeries::new([j, end], 5, 3, red.stroke_width(2)))?
            .label(format!("mechanical limit θ2ML = {ml:.3} rad"))
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], red.stroke_width(2)));
    }
    // The object.
    let purple = RGBColor(150, 60, 170);
    ctx.draw_series([PathElement::new(
        circle_points(object, f.robj()),
        purple.stroke_width(2),
    )])?
    .label(format!(
        "object (Robj = {} mm) at Y = {:.1} mm",
        f.robj(),
        pose.y
    ))
    .legend(move |(x, y)| Circle::new((x + 10, y), 5, purple.stroke_width(2)));
    ctx.draw_series([Circle::new(object, 3, purple.filled())])?;
    // Contact point and force: along the normal from the contact into the object.
    let cp: ContactPoint = contact_point(f, pose.theta1, pose.theta2, 0.0, pose.y);
    let c = contact_location(f, pose, &cp, j, phi);
    let orange = RGBColor(230, 140, 0);
    ctx.draw_series([Circle::new(c, 5, orange.filled())])?
        .label(format!("contact, {:.1} mm from the joint", cp.along))
        .legend(move |(x, y)| Circle::new((x + 10, y), 4, orange.filled()));
    if let Some(force) = pose.contact_force.filter(|v| v.is_finite()) {
        let (dx, dy) = (object.0 - c.0, object.1 - c.1);
        let len = dx.hypot(dy).max(1e-9);
        let scale = 10.0 * force / len;
        let tip = (c.0 + dx * scale, c.1 + dy * scale);
        let back = (-dx / len, -dy / len);
        let side = (-back.1, back.0);
        let head = [
            tip,
            (
                tip.0 + 4.0 * back.0 + 2.0 * side.0,
                tip.1 + 4.0 * back.1 + 2.0 * side.1,
            ),
            (
                tip.0 + 4.0 * back.0 - 2.0 * side.0,
                tip.1 + 4.0 * back.1 - 2.0 * side.1,
            ),
        ];
        ctx.draw_series([PathElement::new([c, tip], orange.stroke_width(3))])?
            .label(format!("contact force F2 = {force:.2} N (10 mm/N)"))
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], orange.stroke_width(3)));
        ctx.draw_series([Polygon::new(head.to_vec(), orange.filled())])?;
    }
    ctx.configure_series_labels()
        .background_style(WHITE.mix(0.9))
        .border_style(dark)
        .label_font(("sans-serif", 13))
        .position(SeriesLabelPosition::LowerRight)
        .draw()?;
    Ok(())
}

/// The contact point in world coordinates: on the object's circle toward the arc's centre
/// (curved) or along the phalanx's normal (straight).
fn contact_location(
    f: &Design,
    pose: &Pose,
    cp: &ContactPoint,
    j: (f64, f64),
    phi: f64,
) -> (f64, f64) {
    match (f.phalanx(), cp.psi) {
        (Phalanx::Curved { radius }, Some(psi)) => to_world(
            j,
            phi,
            (radius * psi.sin(), f.d() + radius * (1.0 - psi.cos())),
        ),
        _ => {
            let n = (phi.sin(), -phi.cos());
            (0.0 - f.robj() * n.0, pose.y - f.robj() * n.1)
        }
    }
}
