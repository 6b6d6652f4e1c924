//! Evenly spaced ranges typed on the command line: `FROM:TO:N` (N points, ends included).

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

/// Read a list of values: `A,B,C` or a range `FROM:TO:N` (`FROM:TO` takes `default_points`).
pub fn parse_list(option: &str, text: &str, default_points: usize) -> Result<Vec<f64>> {
    if text.contains(':') {
        return Ok(GridRange::parse(option, text, default_points)?.values());
    }
    let values: Vec<f64> = text
        .split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(|s| {
            s.parse::<f64>().map_err(|_| Error::InvalidOption {
                option: option.to_string(),
                value: text.to_string(),
                reason: format!("`{s}` is not a number"),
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
        ] {
            let e = GridRange::parse("--y", bad, 5).unwrap_err().to_string();
            assert!(e.contains("--y") && e.contains(bad), "{e}");
        }
    }
}
