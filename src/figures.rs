//! Figures built from the analyses: which data goes on which axis, with which label. The
//! drawing itself is in [`crate::plot`].

use crate::plot::{LineChart, Marker, Series, Stroke};
use crate::pullout::Pullout;

/// Split samples into runs of consecutive points that satisfy `keep`.
fn pieces<T>(
    items: &[T],
    keep: impl Fn(&T) -> bool,
    point: impl Fn(&T) -> (f64, f64),
) -> Vec<Vec<(f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut current = Vec::new();
    for it in items {
        if keep(it) {
            current.push(point(it));
        } else if !current.is_empty() {
            out.push(std::mem::take(&mut current));
        }
    }
    if !current.is_empty() {
        out.push(current);
    }
    out
}

/// Pull-out force against object position, one line per run (Figs. 7-9): solid where the
/// contact is on the phalanx, thin dashed beyond its tip; equilibria marked (filled = stable).
pub fn pullout_chart(title: &str, runs: &[(String, &Pullout)]) -> LineChart {
    let mut series = Vec::new();
    let mut markers = Vec::new();
    for (i, (label, run)) in runs.iter().enumerate() {
        let on = pieces(&run.samples, |s| s.state.on_phalanx(), |s| (s.y, s.force));
        let off = pieces(
            &run.samples,
            |s| s.state == crate::pullout::PathState::BeyondTip,
            |s| (s.y, s.force),
        );
        let label = if label.is_empty() {
            "model".to_string()
        } else {
            label.clone()
        };
        series.push(Series {
            label,
            pieces: on,
            dashed_pieces: off,
            stroke: Stroke::Solid,
            color: i,
        });
        markers.extend(run.crossings.iter().map(|c| Marker {
            x: c.y,
            y: 0.0,
            filled: c.stable,
            color: i,
        }));
    }
    LineChart {
        title: title.to_string(),
        x_label: "Object position Yobj [mm]".to_string(),
        y_label: "Pull-out force Fobj,y = ∂V/∂Y [N]".to_string(),
        series,
        markers,
        zero_line: true,
        marker_note: Some(
            "equilibrium: filled = stable, open = unstable; dashed = beyond the tip".to_string(),
        ),
    }
}
