//! Stage 9, the plan: the settings, the planner (the one-call pipeline), the safe method it
//! runs by default, and the plan it returns (the one schema of every skin).

mod ends;
mod options;
mod planner;
mod report;
mod safe;
mod taut;

pub use ends::{EndTurns, Turn};
pub use options::{DEFAULT_SAMPLE_STEP, DEFAULT_SAMPLES, PlanOptions, Pose};
pub use planner::{LATTICE_CACHE, Planner, plan};
#[cfg(feature = "serde")]
pub use report::PlanReport;
pub use report::{Plan, SearchStats};
pub use safe::{
    DEFAULT_MAX_REFINEMENTS, FrontEnd, SafeOutcome, SafeReport, push_from_walls, safe_smooth,
};
