//! The workspace's integration tests: one binary, one module per concept.
//!
//! - [`golden`] and [`digests`]: bit-identical results (the golden case and the digest
//!   matrix of `tests/digest_matrix/`);
//! - [`physics`]: exact results on lattices, brute force against the grid search,
//!   capacities, hydrostatics, in 2D and 3D; [`ppe`]: the pressure equation, CG
//!   against a direct solve; [`higher_order`]: the Khayyer-Gotoh models and the
//!   extrapolated wall pressure on the fields they are exact for; [`surface`]: the free
//!   surface and its count and spray tests;
//! - [`validation`], [`gate_and_mirror`], [`zhou`], [`noise`], [`still_water`]:
//!   validation against data and reference solutions at coarse resolutions (the 3D
//!   dam break, the 3D gate and the mirror planes across the depth among them);
//! - [`solids`]: obstacles, polygons and STL surfaces in the tank, from particles to
//!   resting water, the probes on their faces and SPHERIC Test 2 in 2D and 3D;
//! - [`bad_cases`]: the corpus of bad case files and random mutations of a good one;
//! - [`library`]: the core's documented starting point against the CLI.

mod bad_cases;
mod digests;
mod gate_and_mirror;
mod golden;
mod higher_order;
mod library;
mod noise;
mod physics;
mod ppe;
mod solids;
mod still_water;
mod surface;
mod validation;
mod zhou;

/// Runs `case` to `end` s with its output in a fresh temporary folder `mps-TAG-PID`,
/// checking that it ends without an error: the outcome and the folder (the caller
/// removes it).
pub(crate) fn run_into_temp(
    case: &mps_host::case::Case,
    end: f64,
    tag: &str,
) -> (mps_host::run::Outcome, std::path::PathBuf) {
    let dir = std::env::temp_dir().join(format!("mps-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let mut opts = mps_host::run::RunOptions::quiet(end);
    opts.out = Some(dir.clone());
    let out = mps_host::run::run(case, &opts).unwrap();
    assert!(out.error.is_none(), "{:?}", out.error);
    (out, dir)
}
