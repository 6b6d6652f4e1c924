//! What the paper's protocol would record for a design (Section II.D): the object starts at
//! Yobj = 44 mm (60 mm for Robj = 55 mm), the finger closes onto it, and the stage pulls it out
//! at v = 15.7 mm/s while the sensor is sampled at 20 Hz. The recorded force is the model's
//! pull-out force Fobj,y = ∂V/∂Y along the path of minimum energy ([`try_pullout`]), plus the
//! sensor's cross-talk k Fobj,x (Eq. 17) and Gaussian noise from a seeded generator.
//!
//! Positions are Y0 + v t at t = i / rate. Recording starts at the first sample where the
//! finger touches the object. Beyond the phalanx's tip the finger touches with its end corner
//! ([`PathState::Corner`]); after the object
//! has left the finger (the pull-out path's `no_contact`, e.g. without a mechanical limit once
//! the finger closes past the object) the sensor reads zero (plus noise).

use std::io::Write;

use rand::SeedableRng;
use rand::rngs::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

use super::analysis::Window;
use super::crosstalk_reading;
use crate::analyses::pullout::{PathState, Pullout, PulloutOptions, try_pullout};
use crate::error::{Error, Result};
use crate::finger::design::Design;

/// The protocol of one simulated experiment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Protocol {
    /// Start position Y0 (mm); `None`: [`default_start`].
    pub start: Option<f64>,
    /// Where the stage stops (mm).
    pub end: f64,
    /// Stage speed v (mm/s).
    pub speed: f64,
    /// Sampling rate (Hz).
    pub rate: f64,
    /// Standard deviation of the Gaussian sensor noise (N); 0: none.
    pub noise: f64,
    /// Seed of the noise generator (ChaCha8): the same seed gives the same data.
    pub seed: u64,
    /// The sensor's cross-talk k (N read per N of Fobj,x, Eq. 17).
    pub crosstalk: f64,
    /// Number of repetitions (runs).
    pub repetitions: usize,
}

impl Default for Protocol {
    /// The paper's: from 44 mm (60 mm for large objects) to 200 mm at 15.7 mm/s, 20 Hz, three
    /// repetitions, no noise, no cross-talk, seed 1.
    fn default() -> Self {
        Protocol {
            start: None,
            end: 200.0,
            speed: 15.7,
            rate: 20.0,
            noise: 0.0,
            seed: 1,
            crosstalk: 0.0,
            repetitions: 3,
        }
    }
}

/// Most repetitions one simulation may have.
pub const MAX_REPETITIONS: usize = 10_000;

/// The paper's start position for an object of radius Robj (mm): 44 mm, or 60 mm for the
/// 55 mm object; in general 44 mm when Robj < 44 mm, else Robj + 5 mm (clear of the palm).
pub fn default_start(design: &Design) -> f64 {
    if design.robj() < 44.0 {
        44.0
    } else {
        design.robj() + 5.0
    }
}

impl Protocol {
    /// Check every option's domain.
    pub fn validate(&self) -> Result<()> {
        let bad = |option: &str, value: String, reason: &str| Error::InvalidOption {
            option: option.to_string(),
            value,
            reason: reason.to_string(),
        };
        let positive = |option: &str, v: f64| {
            if v > 0.0 && v.is_finite() {
                Ok(())
            } else {
                Err(bad(
                    option,
                    v.to_string(),
                    "must be a positive finite number",
                ))
            }
        };
        positive("--speed", self.speed)?;
        positive("--rate", self.rate)?;
        if !(self.noise >= 0.0 && self.noise.is_finite()) {
            return Err(bad(
                "--noise",
                self.noise.to_string(),
                "must be a finite standard deviation >= 0 (N)",
            ));
        }
        if !self.crosstalk.is_finite() {
            return Err(bad(
                "--crosstalk",
                self.crosstalk.to_string(),
                "must be a finite number",
            ));
        }
        if !(1..=MAX_REPETITIONS).contains(&self.repetitions) {
            return Err(bad(
                "--repetitions",
                self.repetitions.to_string(),
                &format!("must be between 1 and {MAX_REPETITIONS}"),
            ));
        }
        if let Some(s) = self.start
            && !s.is_finite()
        {
            return Err(bad("--start", s.to_string(), "must be a finite number"));
        }
        if !self.end.is_finite() {
            return Err(bad(
                "--end",
                self.end.to_string(),
                "must be a finite number",
            ));
        }
        Ok(())
    }
}

/// A simulated experiment: the model's path at the sample positions and the recorded runs.
#[derive(Debug, Clone, PartialEq)]
pub struct SimulatedExperiment {
    /// The model's pull-out path at the recorded positions (from the first contact on).
    pub model: Pullout,
    /// The time of each sample (s) since the stage left Y0.
    pub time: Vec<f64>,
    /// The sensor's readings (N), one vector per repetition, aligned with `model.samples`.
    pub readings: Vec<Vec<f64>>,
    /// The positions where only the distal phalanx touches the object in the model: from the
    /// first contact to the last sample before the contact first leaves the phalanx (its tip).
    /// `None` if the contact is never on the phalanx.
    pub window: Option<Window>,
}

/// Run the protocol on a design.
pub fn simulate(design: &Design, protocol: &Protocol) -> Result<SimulatedExperiment> {
    protocol.validate()?;
    let start = protocol.start.unwrap_or_else(|| default_start(design));
    let step = protocol.speed / protocol.rate;
    let opts = PulloutOptions {
        from: start,
        to: protocol.end,
        step,
        reverse: false,
    };
    if !(start < protocol.end) {
        return Err(Error::InvalidOption {
            option: "--end".to_string(),
            value: protocol.end.to_string(),
            reason: format!("must lie beyond the start position {start} mm"),
        });
    }
    let mut path = try_pullout(design, &opts)?;
    let first = path
        .samples
        .iter()
        .position(|s| s.state != PathState::NoContact)
        .ok_or_else(|| Error::InvalidOption {
            option: "--start".to_string(),
            value: start.to_string(),
            reason: format!(
                "the finger never touches the object between {start} and {} mm",
                protocol.end
            ),
        })?;
    path.samples = path.samples.split_off(first);
    let last_y = path.samples.last().map_or(start, |s| s.y);
    path.crossings.retain(|c| c.y <= last_y);
    path.snaps.retain(|s| s.y <= last_y);
    path.crossings.retain(|c| c.y >= path.samples[0].y);
    path.snaps.retain(|s| s.y >= path.samples[0].y);
    let time: Vec<f64> = (first..first + path.samples.len())
        .map(|i| i as f64 / protocol.rate)
        .collect();
    let window = {
        let on = path.samples.iter().position(|s| s.state.on_phalanx());
        on.map(|a| {
            let b = path.samples[a..]
                .iter()
                .position(|s| !s.state.on_phalanx())
                .map_or(path.samples.len() - 1, |k| a + k - 1);
            Window {
                from: round6(path.samples[a].y),
                to: round6(path.samples[b].y),
            }
        })
    };
    let clean: Vec<f64> = path
        .samples
        .iter()
        .map(|s| match s.state {
            PathState::NoContact => 0.0,
            _ => crosstalk_reading(design, protocol.crosstalk, s.y, s.force),
        })
        .collect();
    let mut rng = ChaCha8Rng::seed_from_u64(protocol.seed);
    let normal = Normal::new(0.0, protocol.noise).map_err(|e| Error::InvalidOption {
        option: "--noise".to_string(),
        value: protocol.noise.to_string(),
        reason: e.to_string(),
    })?;
    let readings = (0..protocol.repetitions)
        .map(|_| {
            clean
                .iter()
                .map(|&c| {
                    if protocol.noise > 0.0 {
                        c + normal.sample(&mut rng)
                    } else {
                        c
                    }
                })
                .collect()
        })
        .collect();
    Ok(SimulatedExperiment {
        model: path,
        time,
        readings,
        window,
    })
}

impl SimulatedExperiment {
    /// Write the runs as CSV in the format `analyze` reads: `run,t,y,force` with runs numbered
    /// from 1, t in s, y in mm, force (the sensor reading of Fobj,y) in N.
    pub fn write_csv<W: Write>(&self, out: W) -> std::io::Result<()> {
        let mut w = std::io::BufWriter::new(out);
        writeln!(w, "run,t,y,force")?;
        for (r, run) in self.readings.iter().enumerate() {
            for ((s, t), f) in self.model.samples.iter().zip(&self.time).zip(run) {
                // Positions and times to 1 nm / 1 ns: no float noise such as 44.785000000000004.
                writeln!(w, "{},{},{},{}", r + 1, round6(*t), round6(s.y), f)?;
            }
        }
        w.flush()
    }
}

fn round6(x: f64) -> f64 {
    (x * 1e6).round() / 1e6
}
