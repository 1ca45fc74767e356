//! Stage 9, the plan: the one-call pipeline (map, start and goal poses, options → path) and the
//! safe method it runs by default.

mod planner;
mod safe;

pub use planner::{
    LATTICE_CACHE, MAX_SAMPLES, Plan, PlanOptions, Planner, Pose, Sample, SearchStats, plan, sample,
};
pub use safe::{DEFAULT_MAX_REFINEMENTS, SafeInputs, SafeReport, push_from_walls, safe_smooth};
