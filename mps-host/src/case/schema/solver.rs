//! `[solver]`: the PPE's CG and the memory limit.

use super::core;
use mps_nostd::Preconditioner;
use serde::{Deserialize, Serialize};

/// `[solver]`.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct SolverSpec {
    /// Relative residual tolerance of CG.
    pub cg_tolerance: f64,
    /// CG iteration cap.
    pub cg_max_iterations: usize,
    /// CG preconditioner.
    pub preconditioner: Preconditioner,
    /// The most memory (GB, 1e9 bytes) a run of the case may allocate; `check` and `run`
    /// refuse a case that needs more before allocating anything.
    pub max_memory_gb: f64,
}

/// The default of `solver.max_memory_gb`.
pub const DEFAULT_MAX_MEMORY_GB: f64 = 8.0;

impl Default for SolverSpec {
    fn default() -> Self {
        let p = core();
        SolverSpec {
            cg_tolerance: p.cg_tolerance,
            cg_max_iterations: p.cg_max_iterations,
            preconditioner: p.preconditioner,
            max_memory_gb: DEFAULT_MAX_MEMORY_GB,
        }
    }
}
