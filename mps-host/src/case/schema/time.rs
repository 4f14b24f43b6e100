//! `[time]`: the step, the end, the output and checkpoint intervals.

use super::core;
use serde::{Deserialize, Serialize};

/// `[time]`.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct TimeSpec {
    /// Time step (s).
    pub dt: f64,
    /// End time (s), counted after `settle`: the run stops at `settle + end`.
    pub end: f64,
    /// Interval between rows of `front.csv` (s).
    pub output_interval: f64,
    /// Interval between particle snapshots (s); 0 for none.
    #[serde(default)]
    pub snapshot_interval: f64,
    /// Largest Courant number allowed.
    #[serde(default = "default_courant")]
    pub courant_max: f64,
    /// Shorten a step whose Courant number would exceed `courant_max` (otherwise the run
    /// stops with an error).
    #[serde(default)]
    pub adaptive_dt: bool,
    /// Write a checkpoint (`checkpoint_NNNNNN.bin`, for `mps resume`) every this many
    /// steps; 0 for none.
    #[serde(default)]
    pub checkpoint_every: u64,
    /// Seconds the water rests before the release: the gate starts its lift this much
    /// later, or (without a gate) walls hold each column's free faces until then and
    /// are removed. Until the release the fluid's velocity is damped (time constant
    /// `settle / 20`, dynamic relaxation) so the column starts from rest with its
    /// hydrostatic pressure. T in `front.csv` counts from the release. 0: released at
    /// t = 0.
    #[serde(default)]
    pub settle: f64,
}

impl TimeSpec {
    /// The simulated time at which the run stops: `settle + end`.
    pub fn run_end(&self) -> f64 {
        self.settle + self.end
    }
}

fn default_courant() -> f64 {
    core().courant_max
}
