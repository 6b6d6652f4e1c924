//! The figure of an analysed experiment, as the paper's Figs. 7-9: every measured run (the
//! corrected force Fobj,y against Yobj), the model's force curve dashed, the measured
//! equilibria marked (filled = stable) and the window's ends.

use super::analysis::{Analysis, Direction};
use crate::analyses::pullout::PathState;
use crate::output::plot::{LineChart, Marker, Series, Stroke};

/// The chart of an analysis.
pub fn analysis_chart(title: &str, a: &Analysis) -> LineChart {
    let mut series: Vec<Series> = a
        .runs
        .iter()
        .enumerate()
        .map(|(i, r)| Series {
            label: format!("measured {}", r.label),
            pieces: vec![r.y.iter().copied().zip(r.force.iter().copied()).collect()],
            dashed_pieces: Vec::new(),
            stroke: Stroke::Solid,
            color: i % 6,
        })
        .collect();
    if let Some(m) = &a.model {
        for (dir, p) in &m.curves {
            // The model only where it touches the object; pieces break at no contact.
            let mut pieces: Vec<Vec<(f64, f64)>> = Vec::new();
            let mut current = Vec::new();
            for s in &p.samples {
                if s.state == PathState::NoContact {
                    if !current.is_empty() {
                        pieces.push(std::mem::take(&mut current));
                    }
                } else {
                    current.push((s.y, s.force));
                }
            }
            if !current.is_empty() {
                pieces.push(current);
            }
            let label = match dir {
                Direction::Out => "model (pull-out)",
                Direction::In => "model (push-in)",
            };
            series.push(Series {
                label: label.to_string(),
                pieces,
                dashed_pieces: Vec::new(),
                stroke: Stroke::Dashed,
                color: 7,
            });
        }
    }
    if let Some(w) = a.options.window {
        let (lo, hi) = a
            .runs
            .iter()
            .flat_map(|r| r.force.iter().copied())
            .fold((0.0_f64, 0.0_f64), |(lo, hi), f| (lo.min(f), hi.max(f)));
        series.push(Series {
            label: format!("window {}:{} mm", w.from, w.to),
            pieces: vec![
                vec![(w.from, lo), (w.from, hi)],
                vec![(w.to, lo), (w.to, hi)],
            ],
            dashed_pieces: Vec::new(),
            stroke: Stroke::Dashed,
            color: 6,
        });
    }
    let markers = a
        .equilibria
        .iter()
        .map(|e| Marker {
            x: e.y_mean,
            y: 0.0,
            filled: e.stable,
            color: 4,
        })
        .collect();
    LineChart {
        title: title.to_string(),
        x_label: "Object position Yobj [mm]".to_string(),
        y_label: "Corrected force Fobj,y [N]".to_string(),
        series,
        markers,
        zero_line: true,
        marker_note: Some("measured equilibrium: filled = stable, open = unstable".to_string()),
    }
}
