//! Measurement: how smooth a sampled path is, in the terms the paper argues with.
//!
//! The paper's claim for the reproduce method is that it removes *sudden curvature changes*;
//! its figures plot κ(s). Two integrals make that a number:
//!
//! * the **curvature variation** `∫ |dκ/ds| ds`, the total variation of κ along the path: a
//!   spike of height K adds 2K, an oscillation adds twice its amplitude per swing, a circle
//!   adds nothing;
//! * the **bending energy** `∫ κ² ds`, the classic smoothness functional of splines (a
//!   natural cubic spline minimises its linearisation).
//!
//! Both are computed from samples `(s_i, κ_i)`: the variation as `Σ |κ_{i+1} − κ_i|` (exact
//! for a piecewise-monotone κ whose turning points are samples, otherwise a lower bound that
//! grows to the true value as the step shrinks), the energy by the trapezoid rule (error
//! `−L h² (κ²)''/12` for step h). The planner's 1 cm samples are the intended input.

use super::sample::{Sample, check_samples};
use crate::error::Result;

/// Smoothness measures of a sampled path; see the module docs.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct CurveMetrics {
    /// Arc length covered by the samples, `s_n − s_0` (m).
    pub length: f64,
    /// The largest sampled |κ| (1/m). (`Plan::max_abs_curvature` is the exact maximum of
    /// the curve itself.)
    pub max_abs_curvature: f64,
    /// `∫ |dκ/ds| ds` (1/m).
    pub curvature_variation: f64,
    /// `∫ κ² ds` (1/m).
    pub bending_energy: f64,
}

/// The smoothness measures of `samples` (their arc lengths `s`, strictly increasing, and
/// curvatures; the planner's [`Plan::samples`](crate::Plan::samples)).
///
/// ```
/// use c2path::Sample;
///
/// // A quarter circle of radius 0.5 m: κ = 2, no variation, ∫κ² ds = 4 · π/4.
/// let quarter: Vec<Sample> = (0..=100)
///     .map(|i| Sample::from([f64::from(i) * std::f64::consts::PI / 400.0, 0.0, 0.0, 0.0, 2.0]))
///     .collect();
/// let m = c2path::curve_metrics(&quarter)?;
/// assert_eq!(m.curvature_variation, 0.0);
/// assert!((m.bending_energy - std::f64::consts::PI).abs() < 1e-12);
/// # Ok::<(), c2path::Error>(())
/// ```
///
/// # Errors
/// [`Error::OutOfRange`](crate::Error::OutOfRange) for fewer than two samples or arc lengths
/// that do not increase; [`Error::NonFinite`](crate::Error::NonFinite) for a NaN or infinite
/// arc length or curvature.
pub fn curve_metrics(samples: &[Sample]) -> Result<CurveMetrics> {
    check_samples(samples, usize::MAX, "at least 2")?;
    let mut variation = 0.0;
    let mut energy = 0.0;
    for w in samples.windows(2) {
        let (k0, k1) = (w[0].curvature, w[1].curvature);
        variation += (k1 - k0).abs();
        energy += 0.5 * (k0 * k0 + k1 * k1) * (w[1].s - w[0].s);
    }
    Ok(CurveMetrics {
        length: samples[samples.len() - 1].s - samples[0].s,
        max_abs_curvature: samples.iter().fold(0.0, |m, p| m.max(p.curvature.abs())),
        curvature_variation: variation,
        bending_energy: energy,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::curve::sample::samples_from;

    fn curve_metrics(s: &[f64], curvature: &[f64]) -> Result<CurveMetrics> {
        super::curve_metrics(&samples_from(s, curvature))
    }

    fn grid(len: f64, n: usize) -> Vec<f64> {
        (0..=n).map(|i| len * i as f64 / n as f64).collect()
    }

    #[test]
    fn circle_arc_has_no_variation_and_energy_kappa_squared_length() {
        let s = grid(2.5, 250);
        let m = curve_metrics(&s, &vec![-0.8; s.len()]).unwrap();
        assert_eq!(m.curvature_variation, 0.0);
        assert!((m.bending_energy - 0.64 * 2.5).abs() < 1e-12);
        assert!((m.length - 2.5).abs() < 1e-15);
        assert_eq!(m.max_abs_curvature, 0.8);
    }

    #[test]
    fn clothoid_energy_error_is_the_trapezoid_error_for_every_step() {
        // κ = c s on [0, L]: variation c L exactly; ∫κ² = c² L³/3, and the trapezoid rule
        // overestimates a quadratic by exactly c² L h²/6.
        let (c, len) = (1.7, 2.0);
        for n in [1, 2, 10, 100, 1000] {
            let s = grid(len, n);
            let k: Vec<f64> = s.iter().map(|&x| c * x).collect();
            let m = curve_metrics(&s, &k).unwrap();
            let h = len / n as f64;
            assert!((m.curvature_variation - c * len).abs() < 1e-12);
            let want = c * c * len.powi(3) / 3.0 + c * c * len * h * h / 6.0;
            assert!((m.bending_energy - want).abs() < 1e-12 * want, "{n}");
        }
    }

    #[test]
    fn oscillation_and_spike_variations() {
        // κ = A sin(2π s) sampled at its extrema: 4A per period.
        let s = grid(3.0, 12);
        let k: Vec<f64> = s
            .iter()
            .map(|&x| 0.5 * (2.0 * std::f64::consts::PI * x).sin())
            .collect();
        let m = curve_metrics(&s, &k).unwrap();
        assert!((m.curvature_variation - 3.0 * 4.0 * 0.5).abs() < 1e-12);
        // A spike of height 9 on a straight line adds 18, whatever the sign.
        let s = grid(1.0, 4);
        let m = curve_metrics(&s, &[0.0, 0.0, -9.0, 0.0, 0.0]).unwrap();
        assert_eq!(m.curvature_variation, 18.0);
        assert_eq!(m.max_abs_curvature, 9.0);
    }

    #[test]
    fn bad_inputs_are_errors() {
        assert!(curve_metrics(&[0.0], &[0.0]).is_err());
        assert!(curve_metrics(&[0.0, 0.0], &[0.0, 0.0]).is_err());
        assert!(curve_metrics(&[0.0, 1.0], &[0.0, f64::NAN]).is_err());
        assert!(curve_metrics(&[0.0, f64::INFINITY], &[0.0, 0.0]).is_err());
    }
}
