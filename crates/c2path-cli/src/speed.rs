//! The robot's limits of the speed profile as command-line flags (defaults: the library's).

use c2path::ProfileOptions;

/// Limits of the differential-drive robot (defaults: the library's, for the paper's
/// Ø 0.4 m robot).
#[derive(clap::Args, Debug, Clone)]
pub struct ProfileArgs {
    /// Wheel radius r_w (m).
    #[arg(long, default_value_t = ProfileOptions::default().wheel_radius(), allow_hyphen_values = true)]
    pub wheel_radius: f64,
    /// Wheel separation l_w (m).
    #[arg(long, default_value_t = ProfileOptions::default().wheel_separation(), allow_hyphen_values = true)]
    pub wheel_separation: f64,
    /// Top speed v_max (m/s).
    #[arg(long, default_value_t = ProfileOptions::default().max_speed(), allow_hyphen_values = true)]
    pub max_speed: f64,
    /// Tangential acceleration limit a_max (m/s²), speeding up and braking.
    #[arg(long, default_value_t = ProfileOptions::default().max_accel(), allow_hyphen_values = true)]
    pub max_accel: f64,
    /// Lateral acceleration limit a_lat (m/s²): |κ| v² ≤ a_lat.
    #[arg(long, default_value_t = ProfileOptions::default().max_lateral_accel(), allow_hyphen_values = true)]
    pub max_lateral_accel: f64,
    /// Wheel angular speed limit (rad/s).
    #[arg(long, default_value_t = ProfileOptions::default().max_wheel_speed(), allow_hyphen_values = true)]
    pub max_wheel_speed: f64,
    /// Angular acceleration limit of a turn in place (rad/s²).
    #[arg(long, default_value_t = ProfileOptions::default().max_angular_accel(), allow_hyphen_values = true)]
    pub max_angular_accel: f64,
}

impl ProfileArgs {
    /// The library options these flags stand for.
    pub fn options(&self) -> ProfileOptions {
        ProfileOptions::default()
            .with_wheel_radius(self.wheel_radius)
            .with_wheel_separation(self.wheel_separation)
            .with_max_speed(self.max_speed)
            .with_max_accel(self.max_accel)
            .with_max_lateral_accel(self.max_lateral_accel)
            .with_max_wheel_speed(self.max_wheel_speed)
            .with_max_angular_accel(self.max_angular_accel)
    }
}
