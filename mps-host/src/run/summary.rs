//! `summary.json`: what a run did.

use crate::case::{Case, Counts};
use crate::measure::census::FluidCensus;
use crate::provenance::Provenance;
use serde::Serialize;

/// What a run did (`summary.json`).
#[derive(Clone, Debug, Serialize)]
pub struct Summary {
    /// Case name.
    pub case: String,
    /// `completed`, or `failed: <reason>`.
    pub status: String,
    /// Particle counts at the start.
    pub counts: Counts,
    /// Fluid particles retired after leaving the domain.
    pub retired: usize,
    /// Where the fluid particles are at the end (in the tank, outside it, retired): the
    /// three add up to `counts.fluid`.
    pub fluid_at_end: FluidCensus,
    /// Wall and dummy particles removed (a gate with `after = "remove"`).
    pub walls_removed: usize,
    /// Fluid particles put back across a mirror wall they had crossed (eq. 16 walls).
    pub put_back: usize,
    /// Bytes of the fixed arenas.
    pub memory_bytes: usize,
    /// Capacities.
    pub neighbours_per_particle: usize,
    /// Grid cells.
    pub cells: usize,
    /// Steps done.
    pub steps: u64,
    /// Simulated time (s).
    pub time: f64,
    /// Wall-clock seconds of the step loop (over all sessions of a resumed run).
    pub wall_seconds: f64,
    /// Particle-steps per wall-clock second.
    pub particle_steps_per_second: f64,
    /// Mean CG iterations per step.
    pub cg_iterations_mean: f64,
    /// Largest CG iterations of a step.
    pub cg_iterations_max: usize,
    /// Steps whose deflation could not be built (CG ran with Jacobi alone).
    pub coarse_fallbacks: u64,
    /// FNV-1a digest of the final state, hex.
    pub digest: String,
    /// Threads that ran the per-particle phases (the results do not depend on it).
    pub threads: usize,
    /// The step of the checkpoint this session resumed from (`mps resume`), if any.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub resumed_from_step: Option<u64>,
    /// The build, command line, start time (UTC) and input hashes of this session.
    #[serde(flatten)]
    pub provenance: Provenance,
    /// The case as run (after overrides).
    pub parameters: Case,
}

/// The case the run in `dir` ran, from its `summary.json`, if it can be read.
pub fn case_in(dir: &std::path::Path) -> Option<Case> {
    let text =
        crate::bounded::text(&dir.join("summary.json"), crate::bounded::TEXT, "summary").ok()?;
    let v: serde_json::Value = serde_json::from_str(&text).ok()?;
    serde_json::from_value(v["parameters"].clone()).ok()
}
