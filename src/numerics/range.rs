//! Evenly spaced ranges typed on the command line: `FROM:TO:N` (N points, ends included), the
//! lists of objects, and the caps on the size of every grid, checked before anything is
//! allocated.

use crate::error::{Error, Result};

/// An evenly spaced range of `points` values from `from` to `to`, ends included.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridRange {
    /// First value.
    pub from: f64,
    /// Last value.
    pub to: f64,
    /// Number of values (>= 2).
    pub points: usize,
}

impl GridRange {
    /// Read `FROM:TO:N` (or `FROM:TO`, taking `default_points`). `option` names the option in
    /// errors. FROM < TO, both finite, N >= 2.
    pub fn parse(option: &str, text: &str, default_points: usize) -> Result<GridRange> {
        let bad = |reason: &str| Error::InvalidOption {
            option: option.to_string(),
            value: text.to_string(),
            reason: reason.to_string(),
        };
        let parts: Vec<&str> = text.split(':').map(str::trim).collect();
        let (from, to, points) = match parts.as_slice() {
            [a, b] => (*a, *b, None),
            [a, b, n] => (*a, *b, Some(*n)),
            _ => return Err(bad("expected FROM:TO:N, e.g. 80:250:100")),
        };
        let num = |s: &str| {
            s.parse::<f64>()
                .map_err(|_| bad(&format!("`{s}` is not a number")))
        };
        let (from, to) = (num(from)?, num(to)?);
        let points = match points {
            None => default_points,
            Some(n) => n
                .parse::<usize>()
                .map_err(|_| bad(&format!("`{n}` is not a whole number of points")))?,
        };
        if !(from.is_finite() && to.is_finite()) {
            return Err(bad("the ends must be finite"));
        }
        if !(from < to) {
            return Err(bad("is empty: FROM must be smaller than TO"));
        }
        if points < 2 {
            return Err(bad("needs N >= 2 points"));
        }
        Ok(GridRange { from, to, points })
    }

    /// The values.
    pub fn values(&self) -> Vec<f64> {
        (0..self.points)
            .map(|i| self.from + (self.to - self.from) * i as f64 / (self.points - 1) as f64)
            .collect()
    }
}

/// The default cap on the size of a grid or range (cells of a map, points of a landscape,
/// designs of a sweep, samples of a pull-out): what runs in seconds on one core. Raised with
/// `--max-cells N`.
pub const DEFAULT_MAX_CELLS: u64 = 1_000_000;

/// The default cap on the points of an energy landscape (one energy evaluation each, about
/// 100 times cheaper than a design): 10^7.
pub const DEFAULT_MAX_LANDSCAPE_POINTS: u64 = 10_000_000;

/// The default cap on the designs of a gripper sweep: 10^6 (about a second on one core).
pub const DEFAULT_MAX_GRIPPER_DESIGNS: u64 = 1_000_000;

/// Refuse a grid of `factors` (each a count, e.g. the points of each axis) whose product
/// exceeds `cap`, before anything is allocated. `what` names the grid and `unit` one of its
/// cells in the message, which gives the size it would need.
pub fn check_size(what: &str, unit: &str, factors: &[u64], cap: u64) -> Result<()> {
    let needed = factors.iter().fold(1u64, |acc, &n| acc.saturating_mul(n));
    if needed > cap {
        let dims: Vec<String> = factors.iter().map(u64::to_string).collect();
        let what = if factors.len() > 1 {
            format!("{what} of {}", dims.join(" × "))
        } else {
            what.to_string()
        };
        return Err(Error::TooLarge {
            what,
            needed,
            unit: unit.to_string(),
            cap,
        });
    }
    Ok(())
}

/// The default objects of every command: the paper's three test objects (Table II), radii in mm.
pub const DEFAULT_OBJECTS: &str = "20,40,55";

/// Points of an object range given as `FROM:TO` without N.
pub const DEFAULT_OBJECT_POINTS: usize = 8;

/// Read the object radii of `--objects`: a list `20,40,55` or a range `15:35[:N]`
/// ([`DEFAULT_OBJECT_POINTS`] points without N), at most `cap` of them (checked before the
/// range is expanded). Every radius must be positive and finite.
pub fn parse_objects(option: &str, text: &str, cap: u64) -> Result<Vec<f64>> {
    if text.contains(':') {
        let range = GridRange::parse(option, text, DEFAULT_OBJECT_POINTS)?;
        check_size(
            &format!("{option} {text}"),
            "objects",
            &[range.points as u64],
            cap,
        )?;
    }
    let values = parse_list(option, text, DEFAULT_OBJECT_POINTS)?;
    if let Some(bad) = values.iter().find(|r| !(r.is_finite() && **r > 0.0)) {
        return Err(Error::InvalidOption {
            option: option.to_string(),
            value: text.to_string(),
            reason: format!("radius {bad} mm: every radius must be positive and finite"),
        });
    }
    Ok(values)
}

/// Read a range that may name its variable, `NAME=FROM:TO:N` or `FROM:TO:N`, where the name must
/// be one of `names` (e.g. `y` for `--y y=105:150:201`).
pub fn parse_named(
    option: &str,
    text: &str,
    names: &[&str],
    default_points: usize,
) -> Result<GridRange> {
    match text.split_once('=') {
        Some((name, range)) => {
            if !names.iter().any(|n| n.eq_ignore_ascii_case(name.trim())) {
                return Err(Error::InvalidOption {
                    option: option.to_string(),
                    value: text.to_string(),
                    reason: format!(
                        "this option ranges over `{}`, not `{}`",
                        names.join("` or `"),
                        name.trim()
                    ),
                });
            }
            GridRange::parse(option, range, default_points)
        }
        None => GridRange::parse(option, text, default_points),
    }
}

/// Read a list of values: `A,B,C` or a range `FROM:TO:N` (`FROM:TO` takes `default_points`).
pub fn parse_list(option: &str, text: &str, default_points: usize) -> Result<Vec<f64>> {
    if text.contains(':') {
        return Ok(GridRange::parse(option, text, default_points)?.values());
    }
    // A trailing comma is forgiven; an empty item between two values is a typo.
    let items: Vec<&str> = text
        .trim()
        .trim_end_matches(',')
        .split(',')
        .map(str::trim)
        .collect();
    let values: Vec<f64> = items
        .iter()
        .filter(|s| !(items.len() == 1 && s.is_empty()))
        .map(|s| {
            s.parse::<f64>().map_err(|_| Error::InvalidOption {
                option: option.to_string(),
                value: text.to_string(),
                reason: if s.is_empty() {
                    "has an empty item".to_string()
                } else {
                    format!("`{s}` is not a number")
                },
            })
        })
        .collect::<Result<_>>()?;
    if values.is_empty() {
        return Err(Error::InvalidOption {
            option: option.to_string(),
            value: text.to_string(),
            reason: "lists no value".to_string(),
        });
    }
    Ok(values)
}

/// Read `NAME=FROM:TO:N`: a design parameter and its range.
pub fn parse_sweep(
    option: &str,
    text: &str,
    default_points: usize,
) -> Result<(crate::finger::design::Param, GridRange)> {
    let (name, range) = text.split_once('=').ok_or_else(|| Error::InvalidOption {
        option: option.to_string(),
        value: text.to_string(),
        reason: "expected NAME=FROM:TO:N, e.g. Rph=80:250:100".to_string(),
    })?;
    let param = crate::finger::design::Param::from_key(name.trim()).ok_or_else(|| {
        Error::InvalidOption {
            option: option.to_string(),
            value: text.to_string(),
            reason: format!(
                "unknown parameter `{}` (known: {})",
                name.trim(),
                crate::finger::design::Param::known_keys()
            ),
        }
    })?;
    Ok((param, GridRange::parse(option, range, default_points)?))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_and_rejects() {
        let r = GridRange::parse("--y", "105:150:10", 5).unwrap();
        assert_eq!(r.values().len(), 10);
        assert_eq!(r.values()[9], 150.0);
        assert_eq!(GridRange::parse("--y", "1:2", 7).unwrap().points, 7);
        for bad in [
            "150:105:10",
            "1:1:3",
            "1:2:1",
            "a:2:3",
            "1:2:x",
            "1",
            "1:2:3:4",
            "1:inf:3",
            "nan:2:3",
            "1:2:99999999999999999999999",
        ] {
            let e = GridRange::parse("--y", bad, 5).unwrap_err().to_string();
            assert!(e.contains("--y") && e.contains(bad), "{e}");
        }
    }

    #[test]
    fn negative_ranges() {
        let r = GridRange::parse("--over", "-0.6:-0.1:6", 5).unwrap();
        let v = r.values();
        assert_eq!(v.len(), 6);
        assert!((v[1] - -0.5).abs() < 1e-12 && (v[5] - -0.1).abs() < 1e-12);
    }

    #[test]
    fn sizes_are_checked_with_the_product() {
        assert!(check_size("the map", "cells", &[1000, 1000], 1_000_000).is_ok());
        let e = check_size("the map", "cells", &[100_000, 100_000], 1_000_000)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("10000000000 (1e10) cells") && e.contains("100000 × 100000"),
            "{e}"
        );
        assert!(e.contains("--max-cells"), "{e}");
        // No overflow: the product saturates (at u64::MAX, above any smaller cap).
        assert!(check_size("x", "cells", &[u64::MAX, u64::MAX, 3], u64::MAX - 1).is_err());
        assert!(check_size("x", "cells", &[1 << 32, 1 << 32], u64::MAX - 1).is_err());
    }

    #[test]
    fn objects_lists_and_ranges() {
        let parse = |text: &str| parse_objects("--objects", text, 100);
        assert_eq!(parse(DEFAULT_OBJECTS).unwrap(), [20.0, 40.0, 55.0]);
        assert_eq!(parse("15:35").unwrap().len(), DEFAULT_OBJECT_POINTS);
        assert_eq!(parse("15:35:3").unwrap(), [15.0, 25.0, 35.0]);
        for bad in ["-5,20", "0", "nan", "20,inf", "", "15:35:101"] {
            assert!(parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn named_ranges() {
        let r = parse_named("--y", "y=105:150:3", &["y", "Yobj"], 201).unwrap();
        assert_eq!(r.points, 3);
        assert_eq!(
            parse_named("--y", "105:150", &["y"], 201).unwrap().points,
            201
        );
        let e = parse_named("--y", "theta1=1:2:3", &["y"], 5)
            .unwrap_err()
            .to_string();
        assert!(e.contains("theta1"), "{e}");
    }
}
