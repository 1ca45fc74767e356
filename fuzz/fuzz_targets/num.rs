//! The number of the fuzz inputs: usually a "nice" small integer that the target scales to
//! its problem, sometimes any f64 (NaN, ±∞, 1e-300 …).

use libfuzzer_sys::arbitrary::{self, Arbitrary};

/// A nice `N` (scaled by the target) or a raw f64.
#[derive(Arbitrary, Debug, Clone, Copy)]
pub enum Num<N> {
    Nice(N),
    Raw(f64),
}

impl<N: Into<f64>> Num<N> {
    /// The raw value, or `nice` of the nice one.
    pub fn get(self, nice: impl Fn(f64) -> f64) -> f64 {
        match self {
            Num::Nice(v) => nice(v.into()),
            Num::Raw(x) => x,
        }
    }
}
