//! A criterion measurement of the benchmark thread's CPU time (`CLOCK_THREAD_CPUTIME_ID`).
//!
//! The machines these benches run on are shared (two cores, often several builds at once), so
//! wall time mostly measures the scheduler: a benchmark that got half a core looks twice as
//! slow as its peer that ran while the machine was idle. CPU time of the measuring thread
//! leaves out the time it spent descheduled; it still includes cache and memory-bus
//! contention from the other jobs, which is why ratios are only taken within one run.

use std::time::Duration;

use cpu_time::ThreadTime;
use criterion::measurement::{Measurement, ValueFormatter, WallTime};

/// CPU time of the benchmark thread, formatted like wall time.
pub struct ThreadCpu;

/// Wall time's formatter (durations and throughputs), reused as is.
static WALL: WallTime = WallTime;

impl Measurement for ThreadCpu {
    type Intermediate = ThreadTime;
    type Value = Duration;

    fn start(&self) -> ThreadTime {
        ThreadTime::now()
    }
    fn end(&self, start: ThreadTime) -> Duration {
        start.elapsed()
    }
    fn add(&self, a: &Duration, b: &Duration) -> Duration {
        *a + *b
    }
    fn zero(&self) -> Duration {
        Duration::ZERO
    }
    fn to_f64(&self, value: &Duration) -> f64 {
        value.as_nanos() as f64
    }
    fn formatter(&self) -> &dyn ValueFormatter {
        WALL.formatter()
    }
}

/// A benchmark group with `samples` samples, 1 s of warm-up and `seconds` of measurement.
pub fn group<'a>(
    c: &'a mut criterion::Criterion<ThreadCpu>,
    name: impl Into<String>,
    samples: usize,
    seconds: u64,
) -> criterion::BenchmarkGroup<'a, ThreadCpu> {
    let mut group = c.benchmark_group(name);
    group.sample_size(samples);
    group.warm_up_time(Duration::from_secs(1));
    group.measurement_time(Duration::from_secs(seconds));
    group
}

/// The criterion configuration of every bench here.
pub fn config() -> criterion::Criterion<ThreadCpu> {
    criterion::Criterion::default().with_measurement(ThreadCpu)
}
