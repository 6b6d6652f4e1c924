//! Workshop files of a finger (issue 9, item 6): every phalanx's outline with its contact
//! profile, the joint centres and the linkage, at 1:1 in mm, as DXF (written by the `dxf`
//! crate) or SVG.
//!
//! The geometry is the general model's (GENERAL.md, "Frame"): the joints and absolute angles come
//! from [`chain`], a point fixed to phalanx i is Ji + Rot(φi) p with p in the phalanx's frame
//! (`model.rs`), so the profile is p = (s, -di) (straight) or (Ri sin Ψ, -(Ri + di) + Ri cos Ψ)
//! (arc, Eq. 6) up to the end corner. The same [`Outline`]s are what `draw` fills, so the
//! drawing and the workshop file cannot disagree.
//!
//! An outline is a closed polyline whose segments are straight or circular, each vertex carrying
//! the *bulge* of the segment that starts there (tan of a quarter of the included angle,
//! positive counter-clockwise): exactly a DXF LWPOLYLINE.

use std::f64::consts::PI;
use std::fmt::Write as _;
use std::io;

use crate::error::{Error, Result};
use crate::general::design::{Actuation, GeneralDesign, Phalanx, Profile};
use crate::general::model::{P2, chain, input_offset, rot};

/// The least thickness (mm) of a phalanx's body behind its contact profile: the back side lies
/// max(di, 3 mm) behind the profile, so a phalanx with d = 0 is still a 3 mm bar.
pub const MIN_BODY: f64 = 3.0;

/// Radius (mm) of the circle drawn at each joint centre and linkage pin: a 3 mm pin hole.
pub const PIN_RADIUS: f64 = 1.5;

/// One vertex of an [`Outline`]: a point (mm) and the bulge of the segment from it to the next
/// vertex (0 = straight; tan(θ/4) for a circular arc of included angle θ, positive
/// counter-clockwise).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Vertex {
    /// The point (mm).
    pub at: P2<f64>,
    /// The bulge of the segment that starts here.
    pub bulge: f64,
}

/// A closed outline (mm): the last vertex joins the first.
#[derive(Debug, Clone, PartialEq)]
pub struct Outline {
    /// The vertices in order.
    pub vertices: Vec<Vertex>,
}

/// A circular arc through its centre (mm), radius (mm), start angle and signed sweep (rad,
/// positive counter-clockwise).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Arc {
    /// Centre (mm).
    pub centre: P2<f64>,
    /// Radius (mm).
    pub radius: f64,
    /// Angle of the start point about the centre (rad).
    pub start: f64,
    /// Signed included angle (rad).
    pub sweep: f64,
}

/// The arc of the segment from `a` to `b` with `bulge` (`None` when it is straight).
pub fn bulge_arc(a: P2<f64>, b: P2<f64>, bulge: f64) -> Option<Arc> {
    if bulge.abs() < 1e-15 {
        return None;
    }
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let chord = dx.hypot(dy);
    // The centre lies on the chord's left normal (for a counter-clockwise arc), at
    // (chord / 2) (1 - b²) / (2 b) from its midpoint.
    let offset = 0.5 * (1.0 - bulge * bulge) / (2.0 * bulge);
    let centre = [
        0.5 * (a[0] + b[0]) - offset * dy,
        0.5 * (a[1] + b[1]) + offset * dx,
    ];
    let radius = 0.25 * chord * (1.0 + bulge * bulge) / bulge.abs();
    Some(Arc {
        centre,
        radius,
        start: (a[1] - centre[1]).atan2(a[0] - centre[0]),
        sweep: 4.0 * bulge.atan(),
    })
}

impl Outline {
    /// The segments (start, end, bulge), the closing one included.
    pub fn segments(&self) -> impl Iterator<Item = (P2<f64>, P2<f64>, f64)> + '_ {
        let n = self.vertices.len();
        (0..n).map(move |k| {
            let v = self.vertices[k];
            (v.at, self.vertices[(k + 1) % n].at, v.bulge)
        })
    }

    /// Points along the outline (mm), each arc split into pieces of at most 1.5° (its straight
    /// segments kept as they are): for drawing.
    pub fn points(&self) -> Vec<P2<f64>> {
        let mut out = Vec::new();
        for (a, b, bulge) in self.segments() {
            out.push(a);
            if let Some(arc) = bulge_arc(a, b, bulge) {
                let n = (arc.sweep.abs() / (1.5f64).to_radians()).ceil().max(1.0) as usize;
                out.extend((1..n).map(|k| {
                    let t = arc.start + arc.sweep * k as f64 / n as f64;
                    [
                        arc.centre[0] + arc.radius * t.cos(),
                        arc.centre[1] + arc.radius * t.sin(),
                    ]
                }));
            }
        }
        out
    }
}

/// The thickness (mm) of phalanx `p`'s body behind its profile: max(di, [`MIN_BODY`]).
pub fn body(p: &Phalanx) -> f64 {
    p.thickness.max(MIN_BODY)
}

/// Phalanx `p`'s closed outline in its own frame (mm; x along ui, y against ni): the contact
/// profile from the joint end to the end corner, the far end, the back side [`body`] behind the
/// profile, and the joint end.
fn local_outline(p: &Phalanx) -> Vec<Vertex> {
    let d = p.thickness;
    let t = body(p);
    let v = |x: f64, y: f64, bulge: f64| Vertex { at: [x, y], bulge };
    match (p.profile, p.end_angle()) {
        (Profile::Arc { radius }, Some(end)) => {
            // About the centre (0, -(R + d)) the profile's point at Ψ is at angle π/2 - Ψ: the
            // profile turns clockwise from the joint end to the corner, the back (radius R + t)
            // counter-clockwise on the way back.
            let c = -(radius + d);
            let q = (end / 4.0).tan();
            let (s, co) = end.sin_cos();
            vec![
                v(0.0, -d, -q),
                v(radius * s, c + radius * co, 0.0),
                v((radius + t) * s, c + (radius + t) * co, q),
                v(0.0, t - d, 0.0),
            ]
        }
        _ => vec![
            v(0.0, -d, 0.0),
            v(p.length, -d, 0.0),
            v(p.length, t - d, 0.0),
            v(0.0, t - d, 0.0),
        ],
    }
}

/// The linkage of a four-bar finger at one configuration (mm): the input link J1 → A (length a
/// at angle θa), the coupler A → P (length b) and the lever J2 → P (length c at angle ψ from
/// the distal phalanx's axis) that carries the pin P on the distal phalanx.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Linkage {
    /// The proximal joint J1, the input link's pivot.
    pub j1: P2<f64>,
    /// A = J1 + a (cos θa, sin θa).
    pub a: P2<f64>,
    /// P = J2 + c (cos(φ2 + ψ), sin(φ2 + ψ)).
    pub p: P2<f64>,
    /// The distal joint J2, the lever's pivot.
    pub j2: P2<f64>,
    /// θa (rad), absolute.
    pub theta_a: f64,
}

/// A finger at one configuration, ready to draw or to cut: the outlines of the phalanges
/// (proximal first), the joint centres J1..JM and the linkage (a four-bar finger only). mm, in
/// the left finger's frame (GENERAL.md).
#[derive(Debug, Clone, PartialEq)]
pub struct Workshop {
    /// One closed outline per phalanx.
    pub phalanges: Vec<Outline>,
    /// The joint centres J1..JM (mm).
    pub joints: Vec<P2<f64>>,
    /// The four-bar linkage, if the finger has one.
    pub linkage: Option<Linkage>,
}

/// The design's rest (open) configuration: every joint at its rest angle θi0 (0 by default),
/// clamped to its bounds (rad).
pub fn rest_angles(f: &GeneralDesign) -> Vec<f64> {
    f.phalanges
        .iter()
        .map(|p| {
            let lo = p.min.unwrap_or(f64::NEG_INFINITY);
            let hi = p.max.unwrap_or(f64::INFINITY);
            p.rest.max(lo).min(hi)
        })
        .collect()
}

fn bad_angles(value: &str, reason: String) -> Error {
    Error::InvalidOption {
        option: "--angles".into(),
        value: value.to_string(),
        reason,
    }
}

/// Check joint angles (rad), given as the `--angles` text `value`, against the design: one
/// finite angle per joint, each within its bounds.
pub fn check_angles(f: &GeneralDesign, angles: &[f64], value: &str) -> Result<()> {
    let m = f.m();
    if angles.len() != m {
        return Err(bad_angles(
            value,
            format!(
                "gives {} angle(s), but the design has {m} joints: θ1,...,θ{m} in rad",
                angles.len()
            ),
        ));
    }
    for (i, (&t, p)) in angles.iter().zip(&f.phalanges).enumerate() {
        let n = i + 1;
        if !t.is_finite() {
            return Err(bad_angles(value, format!("θ{n} = {t} must be finite")));
        }
        if let Some(hi) = p.max.filter(|&hi| t > hi) {
            return Err(bad_angles(
                value,
                format!("θ{n} = {t} rad lies above its bound phalanx.{n}.max = {hi} rad"),
            ));
        }
        if let Some(lo) = p.min.filter(|&lo| t < lo) {
            return Err(bad_angles(
                value,
                format!("θ{n} = {t} rad lies below its bound phalanx.{n}.min = {lo} rad"),
            ));
        }
    }
    Ok(())
}

/// The linkage at joint angles θ, or `None` for a finger without one. An error where the
/// linkage does not assemble (the coupler cannot reach the pin).
pub fn linkage(f: &GeneralDesign, angles: &[f64]) -> Result<Option<Linkage>> {
    let Actuation::FourBar(fb) = &f.actuation else {
        return Ok(None);
    };
    let (joints, phis) = chain(f, angles);
    let offset = input_offset(f.phalanges[0].length, fb, &angles[1]).ok_or_else(|| {
        Error::InvalidOption {
            option: "--angles".into(),
            value: angles
                .iter()
                .map(f64::to_string)
                .collect::<Vec<_>>()
                .join(","),
            reason: format!(
                "the four-bar linkage does not assemble at θ2 = {} rad (a = {}, b = {}, c = {})",
                angles[1], fb.a, fb.b, fb.c
            ),
        }
    })?;
    let theta_a = angles[0] + offset;
    let j1 = joints[0];
    let pin = rot(&(phis[1] + fb.psi), [fb.c, 0.0]);
    Ok(Some(Linkage {
        j1,
        a: [j1[0] + fb.a * theta_a.cos(), j1[1] + fb.a * theta_a.sin()],
        p: [joints[1][0] + pin[0], joints[1][1] + pin[1]],
        j2: joints[1],
        theta_a,
    }))
}

/// The finger at joint angles θ (rad; one per joint, within the bounds: see [`check_angles`]):
/// outlines, joints and linkage in mm.
pub fn workshop(f: &GeneralDesign, angles: &[f64]) -> Result<Workshop> {
    let text: Vec<String> = angles.iter().map(f64::to_string).collect();
    check_angles(f, angles, &text.join(","))?;
    let (joints, phis) = chain(f, angles);
    let phalanges = f
        .phalanges
        .iter()
        .enumerate()
        .map(|(i, p)| Outline {
            vertices: local_outline(p)
                .into_iter()
                .map(|v| {
                    let w = rot(&phis[i], v.at);
                    Vertex {
                        at: [joints[i][0] + w[0], joints[i][1] + w[1]],
                        bulge: v.bulge,
                    }
                })
                .collect(),
        })
        .collect();
    Ok(Workshop {
        phalanges,
        joints: joints[..f.m()].to_vec(),
        linkage: linkage(f, angles)?,
    })
}

/// A workshop file's format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ExportFormat {
    /// AutoCAD DXF (R2000, units mm).
    Dxf,
    /// SVG at 1:1 (width and height in mm, viewBox in mm).
    Svg,
}

impl ExportFormat {
    /// The format named `dxf` or `svg` (any case), e.g. a file's extension.
    pub fn from_name(name: &str) -> Option<ExportFormat> {
        match name.to_ascii_lowercase().as_str() {
            "dxf" => Some(ExportFormat::Dxf),
            "svg" => Some(ExportFormat::Svg),
            _ => None,
        }
    }
}

/// The DXF layer of phalanx i (0-based): `phalanx-1`, `phalanx-2`, ...
pub fn phalanx_layer(i: usize) -> String {
    format!("phalanx-{}", i + 1)
}

/// The DXF layer of the joint centres.
pub const JOINTS_LAYER: &str = "joints";
/// The DXF layer of the linkage (input link, coupler, pins).
pub const LINKAGE_LAYER: &str = "linkage";

/// The workshop drawing as a DXF document: one closed LWPOLYLINE (arcs as bulges) per phalanx on
/// its layer `phalanx-i`, a CIRCLE of [`PIN_RADIUS`] at each joint centre on `joints`, and on
/// `linkage` the input link, the coupler and the distal lever as LINEs (in that order: J1 → A,
/// A → P, J2 → P) with a CIRCLE at each pin (A, P).
/// Units mm ($INSUNITS = millimetres).
pub fn to_dxf(w: &Workshop) -> dxf::Drawing {
    use dxf::LwPolylineVertex;
    use dxf::entities::{Circle, Entity, EntityType, Line, LwPolyline};
    use dxf::enums::{AcadVersion, DrawingUnits, Units};
    use dxf::tables::Layer;
    use dxf::{Color, Point};

    let mut d = dxf::Drawing::new();
    d.header.version = AcadVersion::R2000;
    d.header.default_drawing_units = Units::Millimeters;
    d.header.drawing_units = DrawingUnits::Metric;
    let mut layer = |name: String, color: u8| {
        d.add_layer(Layer {
            name,
            color: Color::from_index(color),
            ..Default::default()
        });
    };
    for i in 0..w.phalanges.len() {
        layer(phalanx_layer(i), 1 + (i % 6) as u8);
    }
    layer(JOINTS_LAYER.into(), 7);
    if w.linkage.is_some() {
        layer(LINKAGE_LAYER.into(), 6);
    }
    let on = |layer: &str, specific: EntityType| {
        let mut e = Entity::new(specific);
        e.common.layer = layer.to_string();
        e
    };
    let circle = |c: P2<f64>| {
        EntityType::Circle(Circle {
            center: Point::new(c[0], c[1], 0.0),
            radius: PIN_RADIUS,
            ..Default::default()
        })
    };
    let mut entities = Vec::new();
    for (i, o) in w.phalanges.iter().enumerate() {
        let mut poly = LwPolyline {
            vertices: o
                .vertices
                .iter()
                .map(|v| LwPolylineVertex {
                    x: v.at[0],
                    y: v.at[1],
                    bulge: v.bulge,
                    ..Default::default()
                })
                .collect(),
            ..Default::default()
        };
        poly.set_is_closed(true);
        entities.push(on(&phalanx_layer(i), EntityType::LwPolyline(poly)));
    }
    for &j in &w.joints {
        entities.push(on(JOINTS_LAYER, circle(j)));
    }
    if let Some(l) = &w.linkage {
        let line = |a: P2<f64>, b: P2<f64>| {
            EntityType::Line(Line::new(
                Point::new(a[0], a[1], 0.0),
                Point::new(b[0], b[1], 0.0),
            ))
        };
        entities.push(on(LINKAGE_LAYER, line(l.j1, l.a)));
        entities.push(on(LINKAGE_LAYER, line(l.a, l.p)));
        entities.push(on(LINKAGE_LAYER, line(l.j2, l.p)));
        entities.push(on(LINKAGE_LAYER, circle(l.a)));
        entities.push(on(LINKAGE_LAYER, circle(l.p)));
    }
    for e in entities {
        d.add_entity(e);
    }
    d
}

/// Write the workshop drawing as DXF text.
pub fn write_dxf(w: &Workshop, out: &mut dyn io::Write) -> io::Result<()> {
    to_dxf(w)
        .save(out)
        .map_err(|e| io::Error::other(e.to_string()))
}

/// The SVG margin around the parts (mm), before rounding the sheet out to whole mm.
const SVG_MARGIN: f64 = 5.0;

/// The workshop drawing as an SVG document at 1:1: `width` and `height` in mm and a `viewBox`
/// in mm, y pointing up as in the model (the SVG's y is -y). One group per DXF layer
/// (`id` = the layer's name, an Inkscape layer), the phalanges as closed paths with true arcs
/// (`A`), the joints and pins as circles, the input link, the coupler and the lever as lines
/// (as in the DXF).
pub fn to_svg(w: &Workshop) -> String {
    let flip = |p: P2<f64>| (p[0] + 0.0, -p[1] + 0.0);
    let mut pts: Vec<P2<f64>> = w.phalanges.iter().flat_map(Outline::points).collect();
    pts.extend(&w.joints);
    if let Some(l) = &w.linkage {
        pts.extend([l.j1, l.a, l.p]);
    }
    let grow = SVG_MARGIN + PIN_RADIUS;
    let (x0, x1, y0, y1) = pts.iter().fold(
        (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ),
        |(a, b, c, d), p| (a.min(p[0]), b.max(p[0]), c.min(-p[1]), d.max(-p[1])),
    );
    // Whole millimetres outward, so the sheet's size reads plainly.
    let (x0, y0) = ((x0 - grow).floor(), (y0 - grow).floor());
    let (width, height) = ((x1 + grow).ceil() - x0, (y1 + grow).ceil() - y0);
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<?xml version="1.0" encoding="UTF-8"?>
<svg xmlns="http://www.w3.org/2000/svg" xmlns:inkscape="http://www.inkscape.org/namespaces/inkscape" width="{width}mm" height="{height}mm" viewBox="{x0} {y0} {width} {height}">"#
    );
    let group = |s: &mut String, name: &str, color: &str| {
        let _ = writeln!(
            s,
            r#"<g id="{name}" inkscape:groupmode="layer" inkscape:label="{name}" fill="none" stroke="{color}" stroke-width="0.25">"#
        );
    };
    let circle = |s: &mut String, c: P2<f64>| {
        let (x, y) = flip(c);
        let _ = writeln!(s, r#"<circle cx="{x}" cy="{y}" r="{PIN_RADIUS}"/>"#);
    };
    for (i, o) in w.phalanges.iter().enumerate() {
        group(&mut s, &phalanx_layer(i), "black");
        let _ = writeln!(s, r#"<path d="{}"/>"#, svg_path(o));
        s.push_str("</g>\n");
    }
    group(&mut s, JOINTS_LAYER, "blue");
    for &j in &w.joints {
        circle(&mut s, j);
    }
    s.push_str("</g>\n");
    if let Some(l) = &w.linkage {
        group(&mut s, LINKAGE_LAYER, "red");
        for (a, b) in [(l.j1, l.a), (l.a, l.p), (l.j2, l.p)] {
            let ((x1, y1), (x2, y2)) = (flip(a), flip(b));
            let _ = writeln!(s, r#"<line x1="{x1}" y1="{y1}" x2="{x2}" y2="{y2}"/>"#);
        }
        circle(&mut s, l.a);
        circle(&mut s, l.p);
        s.push_str("</g>\n");
    }
    s.push_str("</svg>\n");
    s
}

/// The SVG path of a closed outline, y flipped: `M`, then `L` or `A` per segment, then `Z`.
fn svg_path(o: &Outline) -> String {
    let mut d = String::new();
    let n = o.vertices.len();
    for (k, (a, b, bulge)) in o.segments().enumerate() {
        if k == 0 {
            let _ = write!(d, "M {} {}", a[0] + 0.0, -a[1] + 0.0);
        }
        match bulge_arc(a, b, bulge) {
            // In the flipped frame a counter-clockwise arc has sweep-flag 0.
            Some(arc) => {
                let large = u8::from(arc.sweep.abs() > PI);
                let sweep = u8::from(arc.sweep < 0.0);
                let _ = write!(
                    d,
                    " A {r} {r} 0 {large} {sweep} {} {}",
                    b[0] + 0.0,
                    -b[1] + 0.0,
                    r = arc.radius
                );
            }
            None if k + 1 < n => {
                let _ = write!(d, " L {} {}", b[0] + 0.0, -b[1] + 0.0);
            }
            None => {}
        }
    }
    d.push_str(" Z");
    d
}
