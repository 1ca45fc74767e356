//! Stages 3–5, the curve: one cubic Bezier segment and its exact max |κ|, the C² spline through
//! anchors, its arc length (the u ↔ s table) and its smoothness measures.

mod arclength;
mod bezier;
mod curvature;
mod metrics;
mod quadrature;
mod sample;
mod spline;

pub use arclength::{
    ArcLengthTable, ArcLengthWalker, DEFAULT_ACCURACY, MIN_ACCURACY, segment_length,
};
pub use bezier::CubicBezier;
pub use curvature::{CurvatureMax, SplineCurvatureMax};
pub use metrics::{CurveMetrics, curve_metrics};
pub(crate) use quadrature::gauss_length;
#[cfg(test)]
pub(crate) use sample::samples_from;
pub use sample::{MAX_SAMPLE_TURN, MAX_SAMPLES, Sample, sample, sample_at, turning_rate};
pub(crate) use sample::{check_samples, quick_samples, sample_with_peaks};
pub use spline::{DUPLICATE_TOLERANCE, MAX_ANCHORS, MAX_COORDINATE, Spline, heading_vector};
pub(crate) use spline::{distinct, peak_of};
