//! Stage 8: the time-optimal speed profile along the path, and the wheel speeds of the
//! differential drive (eq. 1).
//!
//! The paper argues that a C² path is faster to drive; this stage measures it. Given the arc
//! length `s_i` and signed curvature `κ_i` of samples along the path, and the robot's limits
//! ([`ProfileOptions`]), [`speed_profile`] finds the fastest speeds `v_i ≥ 0` such that at
//! every sample
//!
//! * `v ≤ v_max`;
//! * the lateral acceleration `|κ| v² ≤ a_lat` ⇒ `v ≤ √(a_lat / |κ|)`;
//! * both wheels stay within `ω_max`: by eq. (1), `ω_r,l = v (1 ± κ l_w/2) / r_w`, so
//!   `max(|ω_r|, |ω_l|) = v (1 + |κ| l_w/2) / r_w ≤ ω_max` ⇒ `v ≤ ω_max r_w / (1 + |κ| l_w/2)`;
//! * the wheels' rims accelerate by at most `a_max` where the curvature changes: at constant
//!   speed `d(v_r,l)/dt = ± v² (l_w/2) dκ/ds` ⇒ `v ≤ √(a_max / ((l_w/2) |dκ/ds|))`, with
//!   `dκ/ds` the central difference of the samples' curvatures. Without this a near-cusp (a
//!   spike of κ over millimetres) would be driven at the yaw rate of a turn in place, as if the
//!   wheels could reverse instantly; with it, such a spike costs what a turn in place with
//!   bounded acceleration costs, or more;
//!
//! and between samples the tangential acceleration stays within `±a_max`:
//! `|v_{i+1}² − v_i²| ≤ 2 a_max (s_{i+1} − s_i)`. The classic two-pass algorithm solves this
//! exactly: cap every sample, sweep forward (`v_{i+1}² ≤ v_i² + 2aΔs`, accelerating from the
//! start speed) and backward (the same, braking to the end speed).
//!
//! **Time.** Between two samples the robot moves at constant acceleration when one pass
//! bounds the interval, giving `Δt = 2Δs / (v_i + v_{i+1})` exactly. Where neither does (the
//! top of a speed hill between two samples) the robot accelerates at `a_max`, cruises at the
//! lower of the two samples' caps if it reaches it, and brakes at `a_max`; that bang-bang time
//! is exact too, and reduces to the formula above when the interval is all one phase. So the
//! straight-line and constant-curvature closed forms are met to rounding, whatever the sample
//! step.
//!
//! **Accuracy.** The limits are enforced at the samples (and inside each interval at the
//! lower cap of its two ends, or the faster end's speed if that is higher); between samples
//! the curvature may peak a little higher. With the planner's 1 cm sample step this is far
//! below the slack of any real robot.

use crate::curve::{Sample, check_samples};
use crate::error::{Error, Result, finite};

/// The most samples [`speed_profile`] accepts (as many as a plan may have).
const MAX_PROFILE_SAMPLES: usize = 10_000_000;

/// The range every limit of [`ProfileOptions`] must lie in, in its SI unit (m, m/s, m/s²,
/// rad/s, rad/s²): from a micrometre-sized, micrometre-per-second robot to one of a thousand
/// kilometres. Within it every speed, time and wheel speed of a profile is finite (a travel
/// time of 10¹⁹ s at most on the longest path); beyond it a positive limit could still round
/// a speed to 0 (5·10⁻³²⁴ rad/s for the wheels gave a travel time of ∞, JSON `null`) or a
/// square to ∞.
pub const PROFILE_LIMITS: std::ops::RangeInclusive<f64> = 1e-6..=1e6;

/// Limits of the differential-drive robot, with defaults for the paper's Ø 0.4 m robot.
///
/// | setting | default | reasoning |
/// |---|---|---|
/// | `wheel_radius` r_w | 0.05 m | a 10 cm wheel, usual for a robot of this size |
/// | `wheel_separation` l_w | 0.35 m | wheels just inside the 0.4 m disk |
/// | `max_speed` v_max | 0.5 m/s | indoor service-robot speed |
/// | `max_accel` a_max | 0.5 m/s² | tangential, both accelerating and braking |
/// | `max_lateral_accel` a_lat | 0.3 m/s² | a service robot carrying a load (well below wheel slip at µg ≈ 5 m/s²); it binds on turns of radius 0.04–0.8 m, a 0.5 m turn is taken at ≤ 0.39 m/s |
/// | `max_wheel_speed` ω_max | 12 rad/s | a 115 rpm gear motor, 0.6 m/s at the rim: above v_max on straight lines, binding on the tightest turns (radius < 4 cm) where the outer wheel runs fastest |
/// | `max_angular_accel` α | 2.5 rad/s² | turning in place: the wheels' rims accelerate at α l_w/2 = 0.44 m/s², within a_max |
/// | `start_speed` | 0 m/s | start at rest |
/// | `end_speed` | 0 m/s | stop at the goal |
///
/// The start and end speeds are upper bounds: a sharp turn right at the start, or a goal too
/// close to brake for, lowers them.
///
/// Deserialised, every missing field takes its default and an unknown one is an error.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct ProfileOptions {
    wheel_radius: f64,
    wheel_separation: f64,
    max_speed: f64,
    max_accel: f64,
    max_lateral_accel: f64,
    max_wheel_speed: f64,
    max_angular_accel: f64,
    start_speed: f64,
    end_speed: f64,
}

impl Default for ProfileOptions {
    fn default() -> Self {
        ProfileOptions {
            wheel_radius: 0.05,
            wheel_separation: 0.35,
            max_speed: 0.5,
            max_accel: 0.5,
            max_lateral_accel: 0.3,
            max_wheel_speed: 12.0,
            max_angular_accel: 2.5,
            start_speed: 0.0,
            end_speed: 0.0,
        }
    }
}

impl ProfileOptions {
    /// Sets the wheel radius r_w (m).
    pub fn with_wheel_radius(mut self, r: f64) -> Self {
        self.wheel_radius = r;
        self
    }

    /// Sets the wheel separation (track width) l_w (m).
    pub fn with_wheel_separation(mut self, l: f64) -> Self {
        self.wheel_separation = l;
        self
    }

    /// Sets the top speed v_max (m/s).
    pub fn with_max_speed(mut self, v: f64) -> Self {
        self.max_speed = v;
        self
    }

    /// Sets the tangential acceleration limit a_max (m/s²), for speeding up and braking.
    pub fn with_max_accel(mut self, a: f64) -> Self {
        self.max_accel = a;
        self
    }

    /// Sets the lateral acceleration limit a_lat (m/s²): `|κ| v² ≤ a_lat`.
    pub fn with_max_lateral_accel(mut self, a: f64) -> Self {
        self.max_lateral_accel = a;
        self
    }

    /// Sets the wheel angular speed limit ω_max (rad/s), for both wheels.
    pub fn with_max_wheel_speed(mut self, w: f64) -> Self {
        self.max_wheel_speed = w;
        self
    }

    /// Sets the angular acceleration limit α (rad/s²) of a turn in place.
    pub fn with_max_angular_accel(mut self, a: f64) -> Self {
        self.max_angular_accel = a;
        self
    }

    /// Sets the speed at the start (m/s, an upper bound).
    pub fn with_start_speed(mut self, v: f64) -> Self {
        self.start_speed = v;
        self
    }

    /// Sets the speed at the goal (m/s, an upper bound).
    pub fn with_end_speed(mut self, v: f64) -> Self {
        self.end_speed = v;
        self
    }

    /// The wheel radius r_w (m).
    pub fn wheel_radius(&self) -> f64 {
        self.wheel_radius
    }

    /// The wheel separation l_w (m).
    pub fn wheel_separation(&self) -> f64 {
        self.wheel_separation
    }

    /// The top speed (m/s).
    pub fn max_speed(&self) -> f64 {
        self.max_speed
    }

    /// The tangential acceleration limit (m/s²).
    pub fn max_accel(&self) -> f64 {
        self.max_accel
    }

    /// The lateral acceleration limit (m/s²).
    pub fn max_lateral_accel(&self) -> f64 {
        self.max_lateral_accel
    }

    /// The wheel angular speed limit (rad/s).
    pub fn max_wheel_speed(&self) -> f64 {
        self.max_wheel_speed
    }

    /// The angular acceleration limit of a turn in place (rad/s²).
    pub fn max_angular_accel(&self) -> f64 {
        self.max_angular_accel
    }

    /// The fastest yaw rate of a turn in place (rad/s): the wheels at ω_max in opposite
    /// directions, eq. (1) with v = 0: ω = ω_max r_w / (l_w/2).
    pub fn max_turn_rate(&self) -> f64 {
        self.max_wheel_speed * self.wheel_radius / (self.wheel_separation / 2.0)
    }

    /// The least time (s) to turn in place by `angle` (rad, either sign) from rest to rest:
    /// accelerate at α, turn at [`max_turn_rate`](Self::max_turn_rate) if it is reached,
    /// brake at α — `2√(|Δ|/α)` for a short turn, `|Δ|/ω + ω/α` for a long one.
    pub fn turn_duration(&self, angle: f64) -> f64 {
        let (d, w, a) = (angle.abs(), self.max_turn_rate(), self.max_angular_accel);
        if d <= w * w / a {
            2.0 * (d / a).sqrt()
        } else {
            d / w + w / a
        }
    }

    /// The start speed bound (m/s).
    pub fn start_speed(&self) -> f64 {
        self.start_speed
    }

    /// The end speed bound (m/s).
    pub fn end_speed(&self) -> f64 {
        self.end_speed
    }

    /// Checks every setting.
    ///
    /// # Errors
    /// [`Error::NonFinite`] or [`Error::OutOfRange`] naming the first bad setting: every limit
    /// must be finite and within [`PROFILE_LIMITS`] (10⁻⁶ to 10⁶), the start and end speeds
    /// finite and ≥ 0.
    pub fn validate(&self) -> Result<()> {
        for (name, v) in [
            ("wheel radius", self.wheel_radius),
            ("wheel separation", self.wheel_separation),
            ("max speed", self.max_speed),
            ("max acceleration", self.max_accel),
            ("max lateral acceleration", self.max_lateral_accel),
            ("max wheel speed", self.max_wheel_speed),
            ("max angular acceleration", self.max_angular_accel),
        ] {
            finite(name, v)?;
            if !PROFILE_LIMITS.contains(&v) {
                return Err(Error::OutOfRange {
                    name,
                    value: v,
                    expected: "must be between 1e-6 and 1e6",
                });
            }
        }
        for (name, v) in [
            ("start speed", self.start_speed),
            ("end speed", self.end_speed),
        ] {
            finite(name, v)?;
            if v < 0.0 {
                return Err(Error::OutOfRange {
                    name,
                    value: v,
                    expected: "must be ≥ 0",
                });
            }
        }
        Ok(())
    }

    /// The highest speed allowed at curvature `kappa` by v_max, the lateral acceleration and
    /// the wheel speed limit (module docs).
    pub fn speed_cap(&self, kappa: f64) -> f64 {
        // √(x²) rounds back to x exactly (x² not subnormal): the cap itself.
        self.speed_cap_squared(kappa).sqrt()
    }

    /// The square of [`ProfileOptions::speed_cap`], without square roots: v_max², the
    /// lateral limit a_lat / |κ|, and the wheels' (eq. (1): the faster wheel turns at
    /// v (1 + |κ| l_w/2) / r_w).
    fn speed_cap_squared(&self, kappa: f64) -> f64 {
        let k = kappa.abs();
        let lateral = if k > 0.0 {
            self.max_lateral_accel / k
        } else {
            f64::INFINITY
        };
        let wheel =
            self.max_wheel_speed * self.wheel_radius / (1.0 + k * self.wheel_separation / 2.0);
        (self.max_speed * self.max_speed)
            .min(lateral)
            .min(wheel * wheel)
    }

    /// The wheel angular speeds `(ω_l, ω_r)` (rad/s) for forward speed `v` on curvature
    /// `kappa`: eq. (1) solved for the wheels with `ω = v κ`,
    /// `ω_r,l = (v ± ω l_w/2) / r_w`.
    pub fn wheel_speeds(&self, v: f64, kappa: f64) -> (f64, f64) {
        // The division by r_w as a product: in the profile's loop over the samples the
        // reciprocal is taken once.
        let (half, inv_radius) = (self.wheel_separation / 2.0, 1.0 / self.wheel_radius);
        let omega = v * kappa;
        (
            (v - omega * half) * inv_radius,
            (v + omega * half) * inv_radius,
        )
    }
}

/// A speed profile along a path: one entry per input sample, and the limits it obeys.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Profile {
    /// Total travel time (s): the last entry of `t`.
    pub travel_time: f64,
    /// The robot's limits the profile was computed for.
    pub options: ProfileOptions,
    /// Forward speed v (m/s).
    pub v: Vec<f64>,
    /// Time at which the sample is passed (s); starts at 0.
    pub t: Vec<f64>,
    /// Yaw rate ω = v κ (rad/s).
    pub omega: Vec<f64>,
    /// Left wheel angular speed ω_l (rad/s), eq. (1).
    pub omega_left: Vec<f64>,
    /// Right wheel angular speed ω_r (rad/s), eq. (1).
    pub omega_right: Vec<f64>,
}

/// The time-optimal speed profile along `samples` (their arc lengths and signed curvatures;
/// the planner's [`Plan::samples`](crate::Plan::samples), which every plan already profiles
/// as [`Plan::profile`](crate::Plan::profile)); see the module docs for the limits and the
/// method.
///
/// ```
/// use c2path::{ProfileOptions, Sample, speed_profile};
///
/// // Samples every centimetre of a path with constant curvature `k`.
/// let path = |k: f64| -> Vec<Sample> {
///     (0..=200).map(|i| Sample::from([f64::from(i) * 0.01, 0.0, 0.0, 0.0, k])).collect()
/// };
/// // 2 m straight, from rest to rest: accelerate at 0.5 m/s² to 0.5 m/s (0.25 m), cruise,
/// // brake: 2/0.5 + 0.5/0.5 = 5 s.
/// let p = speed_profile(&path(0.0), &ProfileOptions::default())?;
/// assert!((p.travel_time - 5.0).abs() < 1e-9);
/// // On a 0.5 m radius turn the lateral limit binds: √(0.3 · 0.5) ≈ 0.387 m/s.
/// let o = ProfileOptions::default().with_start_speed(1.0).with_end_speed(1.0);
/// let p = speed_profile(&path(2.0), &o)?;
/// assert!((p.v[100] - 0.15_f64.sqrt()).abs() < 1e-12);
/// # Ok::<(), c2path::Error>(())
/// ```
///
/// # Arguments
/// The samples' arc lengths may start anywhere and must increase strictly; each sample's
/// curvature is the curvature at its arc length (left turns positive). Positions and
/// headings are not read.
///
/// # Returns
/// Speeds, pass times, yaw rates and wheel speeds at every sample, and the travel time.
///
/// # Errors
/// As [`ProfileOptions::validate`]; [`Error::OutOfRange`] for fewer than two samples, more
/// than 10⁷, or arc lengths that do not increase; [`Error::NonFinite`] for a NaN or infinite
/// arc length or curvature.
///
/// # Performance
/// O(n) time, five output vectors of n floats.
pub fn speed_profile(samples: &[Sample], options: &ProfileOptions) -> Result<Profile> {
    options.validate()?;
    check_samples(samples, MAX_PROFILE_SAMPLES, "between 2 and 10⁷")?;
    let n = samples.len();
    let s = |i: usize| samples[i].s;
    let a = options.max_accel;
    // The caps and the passes run on w = v²: the bounds are linear there (no square root
    // in the chain from sample to sample, none in the caps), one root per sample at the end.
    let cap = sample_caps(samples, options);
    let mut w = cap.clone();
    w[0] = w[0].min(options.start_speed * options.start_speed);
    w[n - 1] = w[n - 1].min(options.end_speed * options.end_speed);
    // Forward pass: v_{i+1}² ≤ v_i² + 2 a Δs.
    for i in 0..n - 1 {
        w[i + 1] = w[i + 1].min(w[i] + 2.0 * a * (s(i + 1) - s(i)));
    }
    // Backward pass: v_i² ≤ v_{i+1}² + 2 a Δs.
    for i in (0..n - 1).rev() {
        w[i] = w[i].min(w[i + 1] + 2.0 * a * (s(i + 1) - s(i)));
    }
    // A speed held at its cap is the root of the same square as the cap's.
    let v: Vec<f64> = w.iter().map(|w| w.sqrt()).collect();
    let mut t = Vec::with_capacity(n);
    t.push(0.0);
    for i in 0..n - 1 {
        // Inside the interval: the lower cap of its ends, but never below the end speeds (the
        // faster end may be above the slower end's cap).
        let inner = cap[i].min(cap[i + 1]).max(w[i]).max(w[i + 1]);
        let dt = interval_time(v[i], v[i + 1], s(i + 1) - s(i), inner, a);
        t.push(t[i] + dt);
    }
    let mut omega = Vec::with_capacity(n);
    let mut omega_left = Vec::with_capacity(n);
    let mut omega_right = Vec::with_capacity(n);
    for (&vi, p) in v.iter().zip(samples) {
        let (l, r) = options.wheel_speeds(vi, p.curvature);
        omega.push(vi * p.curvature);
        omega_left.push(l);
        omega_right.push(r);
    }
    Ok(Profile {
        travel_time: t[n - 1],
        options: options.clone(),
        v,
        t,
        omega,
        omega_left,
        omega_right,
    })
}

/// The square of the highest speed at each sample (two or more, arc lengths increasing): the caps of
/// [`ProfileOptions::speed_cap`] and of the wheels' acceleration where the curvature changes
/// (module docs), with `dκ/ds` the central difference of the curvatures (one-sided at the
/// ends). The curvature a cap reads is the sample's, or the rate at which the heading turns
/// between it and a neighbour if that is more: a cusp (the tangent reversing, where the
/// curvature of the samples around may read 0) then slows the robot as a spike would.
fn sample_caps(samples: &[Sample], options: &ProfileOptions) -> Vec<f64> {
    let n = samples.len();
    let half_track = options.wheel_separation / 2.0;
    // The turning rate between each pair of neighbours, once: `after` of one sample is
    // `before` of the next.
    let mut before = 0.0;
    (0..n)
        .map(|i| {
            let after = if i + 1 < n {
                crate::curve::turning_rate(samples[i], samples[i + 1])
            } else {
                0.0
            };
            let kappa = samples[i].curvature.abs().max(before).max(after);
            before = after;
            let (lo, hi) = (i.saturating_sub(1), (i + 1).min(n - 1));
            let rate =
                (samples[hi].curvature - samples[lo].curvature) / (samples[hi].s - samples[lo].s);
            let wheels = if rate != 0.0 {
                options.max_accel / (half_track * rate.abs())
            } else {
                f64::INFINITY
            };
            options.speed_cap_squared(kappa).min(wheels)
        })
        .collect()
}

/// The least time to cover `ds` from speed `v0` to speed `v1` with `|acceleration| ≤ a` and
/// speed ≤ √`cap2`, given that the passes made `|v1² − v0²| ≤ 2 a ds` and `v0, v1 ≤ √cap2`:
/// accelerate, cruise at the cap if it is reached, brake.
fn interval_time(v0: f64, v1: f64, ds: f64, cap2: f64, a: f64) -> f64 {
    // Where the accelerating and braking parabolas meet: v_p² = (v0² + v1²)/2 + a ds.
    let d = (v1 * v1 - v0 * v0) / (2.0 * a);
    let peak2 = (v0 * v0 + v1 * v1) / 2.0 + a * ds;
    if peak2 <= cap2 {
        let peak = peak2.sqrt();
        // (v_p − v0)/a + (v_p − v1)/a, written without the cancellation of the
        // differences: v_p − v0 = (v_p² − v0²)/(v_p + v0) = a (ds + d)/(v_p + v0). With one
        // phase only (d = ±ds) this is 2 Δs / (v0 + v1).
        (ds + d).max(0.0) / (peak + v0) + (ds - d).max(0.0) / (peak + v1)
    } else {
        let cap = cap2.sqrt();
        let ramps = (2.0 * cap * cap - v0 * v0 - v1 * v1) / (2.0 * a);
        (2.0 * cap - v0 - v1) / a + (ds - ramps).max(0.0) / cap
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::curve::samples_from;
    use proptest::prelude::*;

    fn speed_profile(s: &[f64], k: &[f64], o: &ProfileOptions) -> Result<Profile> {
        super::speed_profile(&samples_from(s, k), o)
    }

    fn line(len: f64, n: usize) -> Vec<f64> {
        (0..=n).map(|i| len * i as f64 / n as f64).collect()
    }

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol * b.abs().max(1.0)
    }

    #[test]
    fn straight_line_triangular_and_trapezoidal_profiles() {
        let o = ProfileOptions::default(); // v_max 0.5, a 0.5: full speed after 0.25 m
        for (len, n) in [
            (0.3, 7),
            (0.3, 1),
            (0.5, 10),
            (0.37, 13),
            (5.0, 501),
            (5.0, 3),
        ] {
            let s = line(len, n);
            let p = speed_profile(&s, &vec![0.0; s.len()], &o).unwrap();
            let (v, a) = (0.5_f64, 0.5_f64);
            // Rest to rest: triangle 2√(L/a) if L ≤ v²/a, else trapezoid L/v + v/a.
            let want = if len <= v * v / a {
                2.0 * (len / a).sqrt()
            } else {
                len / v + v / a
            };
            assert!(
                close(p.travel_time, want, 1e-12),
                "{len} {n}: {} vs {want}",
                p.travel_time
            );
            assert_eq!(p.v[0], 0.0);
            assert_eq!(*p.v.last().unwrap(), 0.0);
            for (i, &si) in s.iter().enumerate() {
                let want = v
                    .min((2.0 * a * si).sqrt())
                    .min((2.0 * a * (len - si)).sqrt());
                assert!(close(p.v[i], want, 1e-12), "v({si}) = {} vs {want}", p.v[i]);
            }
        }
        // Flying start and finish: constant speed, time L / v.
        let s = line(2.0, 20);
        let o = o.with_start_speed(0.5).with_end_speed(0.5);
        let p = speed_profile(&s, &[0.0; 21], &o).unwrap();
        assert!(close(p.travel_time, 4.0, 1e-12));
        assert!(p.omega.iter().all(|&w| w == 0.0));
        assert!(p.omega_left.iter().zip(&p.omega_right).all(|(l, r)| l == r));
    }

    #[test]
    fn circular_arc_at_the_binding_limit() {
        // Each curvature makes a different limit bind (defaults: v_max 0.5, a_lat 0.3,
        // wheel rim speed ω_max r_w = 0.6 m/s, half track 0.175 m).
        let o = ProfileOptions::default();
        let cases = [
            // lateral √(0.3/0.5) = 0.77, wheel 0.6/1.0875 = 0.55: v_max binds.
            (0.5, 0.5),
            // lateral √(0.3/3) = 0.316, wheel 0.6/1.525 = 0.393: lateral binds.
            (3.0, 0.1_f64.sqrt()),
            (-3.0, 0.1_f64.sqrt()),
            // lateral √(0.3/40) = 0.087, wheel 0.6/8 = 0.075: the outer wheel binds.
            (-40.0, 0.075),
        ];
        for (k, cap) in cases {
            assert!(close(o.speed_cap(k), cap, 1e-15), "{k}: {}", o.speed_cap(k));
            let len = 3.0;
            let s = line(len, 300);
            let p = speed_profile(&s, &vec![k; s.len()], &o).unwrap();
            // Rest to rest: a trapezoid with top speed `cap` (a triangle if it is not reached).
            let a = 0.5;
            let want_t = if len <= cap * cap / a {
                2.0 * (len / a).sqrt()
            } else {
                len / cap + cap / a
            };
            assert!(
                close(p.travel_time, want_t, 1e-12),
                "{k}: {} vs {want_t}",
                p.travel_time
            );
            let mid = s.len() / 2;
            assert!(close(p.v[mid], cap, 1e-15));
            // eq. (1) gives back v and ω = vκ from the wheel speeds.
            let (rw, lw) = (0.05, 0.35);
            let (l, r) = (p.omega_left[mid], p.omega_right[mid]);
            assert!(close(rw * (r + l) / 2.0, p.v[mid], 1e-14));
            assert!(close(rw * (r - l) / lw, p.v[mid] * k, 1e-14));
            assert!(close(p.omega[mid], p.v[mid] * k, 1e-15));
            assert!(l.abs().max(r.abs()) <= 12.0 * (1.0 + 1e-12));
            // A left turn (κ > 0) spins the right wheel faster.
            assert_eq!(r > l, k > 0.0);
        }
        // With a flying start and finish the whole arc is taken at the cap.
        let cap = o.speed_cap(4.0);
        let o = o.with_start_speed(1.0).with_end_speed(1.0);
        let p = speed_profile(&line(1.0, 10), &[4.0; 11], &o).unwrap();
        assert!(close(p.travel_time, 1.0 / cap, 1e-12));
    }

    #[test]
    fn a_sharp_corner_slows_the_robot_down_and_up_again() {
        // Straight, a short sharp bend (κ = 10 → lateral cap √0.03 = 0.173), straight. Where
        // κ jumps (dκ/ds = 10 / 0.02 m by central differences) the wheels' acceleration caps
        // the speed at √(0.5 / (0.175 · 500)) = 0.0756 m/s.
        let s = line(4.0, 400);
        let k: Vec<f64> = s
            .iter()
            .map(|&x| {
                if (1.95..=2.05).contains(&x) {
                    10.0
                } else {
                    0.0
                }
            })
            .collect();
        let p = speed_profile(&s, &k, &ProfileOptions::default()).unwrap();
        let cap = 0.03_f64.sqrt();
        assert!(close(p.v[200], cap, 1e-12));
        assert!(close(p.v[100], 0.5, 1e-12));
        let jump = (0.5 / (0.175 * 500.0_f64)).sqrt();
        assert!(close(p.v[195], jump, 1e-12), "{}", p.v[195]);
        // Braking from 0.5 to the jump's cap takes (0.25 − cap²)/(2 a) of distance: the robot
        // must already slow down before the bend, but not too early.
        let brake = (0.25 - jump * jump) / (2.0 * 0.5);
        let before = ((1.94 - brake) * 100.0).floor() as usize;
        assert!(close(p.v[before], 0.5, 1e-12));
        assert!(p.v[before + 2] < 0.5);
    }

    #[test]
    fn bad_inputs_are_errors() {
        let o = ProfileOptions::default();
        assert!(matches!(
            speed_profile(&[0.0], &[0.0], &o),
            Err(Error::OutOfRange { .. })
        ));
        assert!(matches!(
            speed_profile(&[0.0, 0.0], &[0.0, 0.0], &o),
            Err(Error::OutOfRange { .. })
        ));
        assert!(matches!(
            speed_profile(&[1.0, 0.0], &[0.0, 0.0], &o),
            Err(Error::OutOfRange { .. })
        ));
        assert!(matches!(
            speed_profile(&[0.0, f64::NAN], &[0.0, 0.0], &o),
            Err(Error::NonFinite { .. })
        ));
        assert!(matches!(
            speed_profile(&[0.0, 1.0], &[0.0, f64::INFINITY], &o),
            Err(Error::NonFinite { .. })
        ));
        for bad in [
            o.clone().with_max_speed(0.0),
            o.clone().with_max_accel(-1.0),
            o.clone().with_wheel_radius(f64::NAN),
            o.clone().with_wheel_separation(f64::INFINITY),
            o.clone().with_max_lateral_accel(0.0),
            o.clone().with_max_wheel_speed(0.0),
            o.clone().with_start_speed(-0.1),
            o.clone().with_end_speed(f64::NAN),
        ] {
            assert!(
                speed_profile(&[0.0, 1.0], &[0.0, 0.0], &bad).is_err(),
                "{bad:?}"
            );
        }
    }

    #[test]
    fn limits_outside_their_range_are_refused_and_within_it_every_time_is_finite() {
        let o = ProfileOptions::default();
        // Found by the `plan` fuzz target: 5e-324 rad/s passed as > 0, the wheels' top speed
        // rounded to 0 and the travel time was ∞.
        for (name, bad) in [
            ("max wheel speed", o.clone().with_max_wheel_speed(5e-324)),
            ("max acceleration", o.clone().with_max_accel(9.9e-7)),
            ("wheel separation", o.clone().with_wheel_separation(1e308)),
            ("max speed", o.clone().with_max_speed(1.01e6)),
            (
                "max angular acceleration",
                o.clone().with_max_angular_accel(1e300),
            ),
        ] {
            let e = speed_profile(&[0.0, 1.0], &[0.0, 0.0], &bad).unwrap_err();
            assert!(
                matches!(e, Error::OutOfRange { name: n, .. } if n == name),
                "{e}"
            );
        }
        // Every corner of the range, on 10 km with a spike of κ = 10⁶ 1/m at its middle.
        let s: Vec<f64> = (0..=1000).map(|i| f64::from(i) * 10.0).collect();
        let k: Vec<f64> = (0..=1000)
            .map(|i| if i == 500 { 1e6 } else { 0.0 })
            .collect();
        for corner in 0..128u32 {
            let pick = |bit: u32| if corner >> bit & 1 == 1 { 1e6 } else { 1e-6 };
            let o = ProfileOptions::default()
                .with_wheel_radius(pick(0))
                .with_wheel_separation(pick(1))
                .with_max_speed(pick(2))
                .with_max_accel(pick(3))
                .with_max_lateral_accel(pick(4))
                .with_max_wheel_speed(pick(5))
                .with_max_angular_accel(pick(6));
            let p = speed_profile(&s, &k, &o).unwrap();
            assert!(p.travel_time.is_finite() && p.travel_time > 0.0, "{o:?}");
            for series in [&p.v, &p.t, &p.omega, &p.omega_left, &p.omega_right] {
                assert!(series.iter().all(|x| x.is_finite()), "{o:?}");
            }
            assert!(o.turn_duration(std::f64::consts::PI).is_finite(), "{o:?}");
        }
        // The slowest robot on a straight 10 km: the wheels' rim speed ω r_w = 10⁻¹² m/s
        // binds, rest to rest L/v + v/a.
        let slow = ProfileOptions::default()
            .with_wheel_radius(1e-6)
            .with_wheel_separation(1e-6)
            .with_max_speed(1e-6)
            .with_max_accel(1e-6)
            .with_max_lateral_accel(1e-6)
            .with_max_wheel_speed(1e-6)
            .with_max_angular_accel(1e-6);
        let p = speed_profile(&s, &vec![0.0; s.len()], &slow).unwrap();
        assert!(close(p.travel_time, 1e4 / 1e-12 + 1e-12 / 1e-6, 1e-12));
    }

    fn options() -> impl Strategy<Value = ProfileOptions> {
        (
            0.01..0.2f64,
            0.1..1.0f64,
            0.05..3.0f64,
            0.05..5.0f64,
            0.05..5.0f64,
            1.0..50.0f64,
            0.0..2.0f64,
            0.0..2.0f64,
        )
            .prop_map(|(r, l, v, a, lat, w, v0, v1)| {
                ProfileOptions::default()
                    .with_wheel_radius(r)
                    .with_wheel_separation(l)
                    .with_max_speed(v)
                    .with_max_accel(a)
                    .with_max_lateral_accel(lat)
                    .with_max_wheel_speed(w)
                    .with_start_speed(v0)
                    .with_end_speed(v1)
            })
    }

    proptest! {
        /// No limit is ever exceeded, and the profile is the fastest: every speed is held down
        /// by its own cap, a neighbour's reach, or an end-speed bound.
        #[test]
        fn limits_hold_and_speeds_are_maximal(
            o in options(),
            steps in prop::collection::vec((0.001..0.5f64, -20.0..20.0f64), 1..200),
            k0 in -20.0..20.0f64,
        ) {
            let mut s = vec![0.0];
            let mut k = vec![k0];
            for &(ds, ki) in &steps {
                s.push(s[s.len() - 1] + ds);
                k.push(ki);
            }
            let p = speed_profile(&s, &k, &o).unwrap();
            let n = s.len();
            let tol = 1e-9;
            let a = o.max_accel();
            let caps: Vec<f64> =
                sample_caps(&samples_from(&s, &k), &o).iter().map(|c| c.sqrt()).collect();
            for i in 0..n {
                let v = p.v[i];
                prop_assert!(v >= 0.0);
                prop_assert!(v <= o.max_speed() * (1.0 + tol));
                prop_assert!(k[i].abs() * v * v <= o.max_lateral_accel() * (1.0 + tol));
                prop_assert!(p.omega_left[i].abs() <= o.max_wheel_speed() * (1.0 + tol));
                prop_assert!(p.omega_right[i].abs() <= o.max_wheel_speed() * (1.0 + tol));
                let cap = caps[i];
                prop_assert!(cap <= o.speed_cap(k[i]));
                // The wheels' rim acceleration where κ changes (central difference).
                let (lo, hi) = (i.saturating_sub(1), (i + 1).min(n - 1));
                let rate = (k[hi] - k[lo]) / (s[hi] - s[lo]);
                prop_assert!(v * v * o.wheel_separation() / 2.0 * rate.abs() <= a * (1.0 + tol));
                let reach = |j: usize| {
                    let d = (s[i] - s[j]).abs();
                    (p.v[j] * p.v[j] + 2.0 * a * d).sqrt()
                };
                let held = close(v, cap, tol)
                    || (i > 0 && close(v, reach(i - 1), tol))
                    || (i + 1 < n && close(v, reach(i + 1), tol))
                    || (i == 0 && close(v, o.start_speed(), tol))
                    || (i == n - 1 && close(v, o.end_speed(), tol));
                prop_assert!(held, "sample {} speed {} is not held down by anything", i, v);
            }
            prop_assert!(p.v[0] <= o.start_speed() * (1.0 + tol) + 1e-15);
            prop_assert!(p.v[n - 1] <= o.end_speed() * (1.0 + tol) + 1e-15);
            for i in 0..n - 1 {
                let ds = s[i + 1] - s[i];
                let dv2 = (p.v[i + 1] * p.v[i + 1] - p.v[i] * p.v[i]).abs();
                prop_assert!(dv2 <= 2.0 * a * ds * (1.0 + tol) + 1e-15);
                let dt = p.t[i + 1] - p.t[i];
                prop_assert!(dt > 0.0 && dt.is_finite());
                // Never faster than the interval's cap allows, never slower than the
                // slower end speed would take.
                let cap = caps[i].min(caps[i + 1]).max(p.v[i]).max(p.v[i + 1]);
                prop_assert!(dt >= ds / cap * (1.0 - tol));
                let slow = p.v[i].max(p.v[i + 1]);
                if slow > 0.0 && p.v[i].min(p.v[i + 1]) > 0.0 {
                    prop_assert!(dt <= ds / p.v[i].min(p.v[i + 1]) * (1.0 + tol));
                }
            }
            prop_assert_eq!(p.travel_time, p.t[n - 1]);
        }
    }

    /// Turns in place: the triangular and trapezoidal yaw-rate profiles in closed form, and
    /// one formula on both sides of their boundary.
    #[test]
    fn turns_in_place_in_closed_form() {
        let o = ProfileOptions::default();
        // ω = 12 · 0.05 / 0.175 = 3.43 rad/s, α = 2.5: a half turn never reaches ω.
        assert!(close(o.max_turn_rate(), 12.0 * 0.05 / 0.175, 1e-15));
        let half = o.turn_duration(std::f64::consts::PI);
        assert!(close(
            half,
            2.0 * (std::f64::consts::PI / 2.5).sqrt(),
            1e-15
        ));
        assert_eq!(o.turn_duration(-1.0), o.turn_duration(1.0));
        assert_eq!(o.turn_duration(0.0), 0.0);
        // Slow wheels: ω = 2 · 0.05 / 0.175 = 0.571 rad/s, reached after 0.23 s.
        let slow = o.clone().with_max_wheel_speed(2.0);
        let w = slow.max_turn_rate();
        let want = std::f64::consts::PI / w + w / 2.5;
        assert!(close(slow.turn_duration(std::f64::consts::PI), want, 1e-15));
        let edge = w * w / 2.5;
        let (below, above) = (
            slow.turn_duration(edge * (1.0 - 1e-12)),
            slow.turn_duration(edge * (1.0 + 1e-12)),
        );
        assert!(close(below, above, 1e-9), "{below} vs {above}");
        let bad = o.with_max_angular_accel(0.0);
        assert!(bad.validate().is_err());
    }
}
