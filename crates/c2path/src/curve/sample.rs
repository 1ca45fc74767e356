//! Points of a curve at equal arc-length steps: what controllers, charts and metrics read.

use super::arclength::ArcLengthTable;
use super::spline::Spline;
use crate::error::{Error, Result, positive};

/// The most samples a plan may ask for (`length / sample_step`): 10⁶, a 10 km path at 1 cm.
///
/// A plan costs a few hundred bytes per sample (samples, speed profile, JSON or typed arrays
/// downstream): at the former 10⁷ one CLI run took 52 s and 6.2 GB (issue #7); at 10⁶ the
/// worst case is about 3 s and 0.6 GB (release build).
pub const MAX_SAMPLES: usize = 1_000_000;

/// One point of the sampled path.
///
/// Serialised as the array `[s, x, y, heading, curvature]`, the CLI's JSON layout.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(from = "[f64; 5]", into = "[f64; 5]"))]
pub struct Sample {
    /// Arc length from the start (m).
    pub s: f64,
    /// Position x (m).
    pub x: f64,
    /// Position y (m).
    pub y: f64,
    /// Tangent heading (rad).
    pub heading: f64,
    /// Signed curvature (1/m, left turns positive).
    pub curvature: f64,
}

impl From<[f64; 5]> for Sample {
    fn from([s, x, y, heading, curvature]: [f64; 5]) -> Self {
        Sample {
            s,
            x,
            y,
            heading,
            curvature,
        }
    }
}

impl From<Sample> for [f64; 5] {
    fn from(p: Sample) -> Self {
        [p.s, p.x, p.y, p.heading, p.curvature]
    }
}

/// Samples `spline` every `step` of arc length, plus its end point.
///
/// # Errors
/// [`Error::NonFinite`] / [`Error::OutOfRange`] for a step that is not a positive number;
/// [`Error::OutOfRange`] if that makes more than [`MAX_SAMPLES`] samples.
pub fn sample(spline: &Spline, table: &ArcLengthTable, step: f64) -> Result<Vec<Sample>> {
    positive("sample step", step)?;
    let total = table.total_length();
    let n = (total / step).floor();
    if n >= MAX_SAMPLES as f64 {
        return Err(Error::OutOfRange {
            name: "sample step",
            value: step,
            expected: "too small for the path length (more than 10⁶ samples)",
        });
    }
    let n = n as usize;
    let mut out = Vec::with_capacity(n + 2);
    let mut push = |s: f64, seg: usize, u: f64| {
        let b = &spline.segments()[seg];
        let p = b.eval(u);
        out.push(Sample {
            s,
            x: p.x,
            y: p.y,
            heading: b.heading(u),
            curvature: b.curvature(u),
        });
    };
    let mut walker = table.walker();
    for i in 0..=n {
        let s = i as f64 * step;
        let (seg, u) = walker.locate(s);
        push(s, seg, u);
    }
    if total - n as f64 * step > 1e-9 {
        push(total, spline.len() - 1, 1.0);
    }
    Ok(out)
}

/// Checks samples for the measures that read them: between 2 and `max` samples (`expected`
/// says so in words), every arc length and curvature finite, and strictly increasing arc
/// lengths. Shared by [`curve_metrics`](crate::curve_metrics) and the speed profile.
pub(crate) fn check_samples(samples: &[Sample], max: usize, expected: &'static str) -> Result<()> {
    let n = samples.len();
    if !(2..=max).contains(&n) {
        return Err(Error::OutOfRange {
            name: "number of samples",
            value: n as f64,
            expected,
        });
    }
    for p in samples {
        crate::error::finite("arc length", p.s)?;
        crate::error::finite("curvature", p.curvature)?;
    }
    if let Some(w) = samples.windows(2).find(|w| w[1].s <= w[0].s) {
        return Err(Error::OutOfRange {
            name: "arc length",
            value: w[1].s,
            expected: "must increase strictly from sample to sample",
        });
    }
    Ok(())
}

/// Samples with arc lengths `s` and curvatures `curvature` (the other fields 0), for the tests
/// of the measures that read only those two.
#[cfg(test)]
pub(crate) fn samples_from(s: &[f64], curvature: &[f64]) -> Vec<Sample> {
    s.iter()
        .zip(curvature)
        .map(|(&s, &curvature)| Sample {
            s,
            curvature,
            ..Sample::from([0.0; 5])
        })
        .collect()
}

#[cfg(all(test, feature = "serde"))]
mod tests {
    use super::*;

    #[test]
    fn a_sample_is_the_cli_array() {
        let p = Sample::from([1.0, 2.0, 3.0, 0.5, -2.0]);
        assert_eq!(p.heading, 0.5);
        assert_eq!(<[f64; 5]>::from(p), [1.0, 2.0, 3.0, 0.5, -2.0]);
    }
}
