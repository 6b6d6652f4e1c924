//! Several designs on one figure: `--series "Rph=140,Robj=20"` (repeatable) and
//! `--vary Robj=20,40,55`, each a labelled variant of the base design.

use crate::error::{Error, Result};
use crate::finger::design::{Design, RawDesign};

/// A labelled design for one line of a multi-series figure.
#[derive(Debug, Clone, PartialEq)]
pub struct Variant {
    /// Legend text: the settings that distinguish it (empty for the base design alone).
    pub label: String,
    /// The checked design.
    pub design: Design,
}

/// The variants of `base`: one per `--series` spec (comma-separated KEY=VALUE settings), each
/// crossed with every value of `--vary KEY=V1,V2,...`. Without either, the base design alone.
pub fn expand(base: &RawDesign, series: &[String], vary: Option<&str>) -> Result<Vec<Variant>> {
    let specs: Vec<Vec<String>> = if series.is_empty() {
        vec![Vec::new()]
    } else {
        series
            .iter()
            .map(|s| {
                s.split(',')
                    .map(|p| p.trim().to_string())
                    .filter(|p| !p.is_empty())
                    .collect()
            })
            .collect()
    };
    let varied: Vec<Option<String>> = match vary {
        None => vec![None],
        Some(v) => {
            let (key, values) = v.split_once('=').ok_or_else(|| Error::InvalidOption {
                option: "--vary".to_string(),
                value: v.to_string(),
                reason: "expected KEY=V1,V2,..., e.g. --vary Robj=20,40,55".to_string(),
            })?;
            if let Some(param) = crate::finger::design::Param::from_key(key.trim())
                && let Some(origin) = base.explicit(param)
            {
                return Err(Error::InvalidOption {
                    option: "--vary".to_string(),
                    value: v.to_string(),
                    reason: format!("varies {param}, which {origin} fixes: drop one of them"),
                });
            }
            let values: Vec<Option<String>> = values
                .split(',')
                .map(str::trim)
                .filter(|s| !s.is_empty())
                .map(|val| Some(format!("{}={val}", key.trim())))
                .collect();
            if values.is_empty() {
                return Err(Error::InvalidOption {
                    option: "--vary".to_string(),
                    value: v.to_string(),
                    reason: "lists no value".to_string(),
                });
            }
            values
        }
    };
    let mut out = Vec::new();
    for spec in &specs {
        for extra in &varied {
            let mut raw = base.clone();
            let mut label = Vec::new();
            for set in spec.iter().chain(extra) {
                raw.apply_set(set)?;
                label.push(set.clone());
            }
            out.push(Variant {
                label: label.join(", "),
                design: Design::try_from(&raw)?,
            });
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crosses_series_with_varied_values() {
        let base = RawDesign::default();
        let v = expand(
            &base,
            &["Rph=90".into(), "Rph=inf, theta2_ml=1.22".into()],
            Some("Robj=20,40"),
        )
        .unwrap();
        let labels: Vec<&str> = v.iter().map(|v| v.label.as_str()).collect();
        assert_eq!(
            labels,
            [
                "Rph=90, Robj=20",
                "Rph=90, Robj=40",
                "Rph=inf, theta2_ml=1.22, Robj=20",
                "Rph=inf, theta2_ml=1.22, Robj=40"
            ]
        );
        assert_eq!(v[3].design.robj(), 40.0);
        assert!(expand(&base, &[], Some("Robj")).is_err());
        assert!(expand(&base, &[], Some("Robj=")).is_err());
        assert!(expand(&base, &["Robj=200".into()], None).is_err());
        assert_eq!(expand(&base, &[], None).unwrap().len(), 1);
    }
}
