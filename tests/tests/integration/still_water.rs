//! The bundled still-water case (`cases/still_water.toml`): water at rest in a tank
//! 0.36 m wide, 0.48 m deep, for 2 s. Every output row's floor pressure (the bottom
//! row's mean over rho g h) within 3 % of hydrostatics and the rms speed below
//! 0.01 sqrt(g H), at the case's step and at a quarter of it; the scheme of the dam
//! breaks (P_min gradient, eq. 17 alone) fails the same test.
//! `cargo test --release -p mps-tests --test integration still_water -- --nocapture`
//! prints the rows' extremes.

use mps_host::case::Case;
use mps_host::run::{run, RunOptions};
use mps_nostd::GradientVariant;

/// Extremes over the rows after t = 0 of a run of `case` for 2 s: the floor pressure
/// over hydrostatics (least, greatest) and the greatest rms speed over sqrt(g H); the
/// run's error, if it stopped.
fn extremes(case: &Case) -> ((f64, f64), f64, Option<String>) {
    let out = run(case, &RunOptions::quiet(2.0)).unwrap();
    let rows: Vec<_> = out.front.iter().filter(|r| r.t > 0.0).collect();
    assert!(
        rows.len() >= 20 || out.error.is_some(),
        "{} rows",
        rows.len()
    );
    let lo = rows.iter().map(|r| r.floor).fold(f64::INFINITY, f64::min);
    let hi = rows
        .iter()
        .map(|r| r.floor)
        .fold(f64::NEG_INFINITY, f64::max);
    let u = rows.iter().map(|r| r.u_rms).fold(0.0, f64::max);
    ((lo, hi), u, out.error)
}

fn still_water(dt: f64) -> Case {
    let mut case = Case::load("still_water").unwrap();
    case.time.dt = dt;
    case.validate().unwrap();
    case
}

/// The bundled case at dt = 2e-3 s (its own) and 5e-4 s. Measured: floor
/// 0.995..1.013, u_rms 0.0020 and 0.991..0.995, 0.0032.
#[test]
fn still_water_stays_hydrostatic_at_two_steps() {
    for dt in [2e-3, 5e-4] {
        let ((lo, hi), u, err) = extremes(&still_water(dt));
        eprintln!("still_water dt = {dt}: floor {lo:.4}..{hi:.4}, u_rms {u:.4}");
        assert!(err.is_none(), "dt = {dt}: {err:?}");
        assert!(lo > 0.97 && hi < 1.03, "dt = {dt}: floor {lo}..{hi}");
        assert!(u < 0.01, "dt = {dt}: u_rms {u}");
    }
}

/// The same water under the dam breaks' scheme: the floor swings 0.38..1.69 rho g h at
/// dt = 2e-3 s (an interior particle by the floor flagged by eq. 17 holds P = 0); the
/// bundled scheme without the scan test swings as far (0.34..1.64). Without dynamic
/// stabilisation the plain gradient lets particles pair up and the run stops on a
/// particle through the wall.
#[test]
fn still_water_fails_without_the_consistent_scheme() {
    let mut dry = still_water(2e-3);
    dry.model.gradient = GradientVariant::KoshizukaOka;
    dry.model.surface_scan = None;
    dry.model.gc_surface = false;
    dry.model.stabilization = None;
    dry.model.density_relaxation_time = None;
    let ((lo, hi), _, _) = measured("dam-break scheme", dry);
    assert!(lo < 0.97 || hi > 1.03, "floor {lo}..{hi}");

    let mut unscanned = still_water(2e-3);
    unscanned.model.surface_scan = None;
    let ((lo, hi), _, _) = measured("no scan test", unscanned);
    assert!(lo < 0.97 || hi > 1.03, "floor {lo}..{hi}");

    let mut unstable = still_water(2e-3);
    unstable.model.stabilization = None;
    let (_, u, err) = measured("no stabilisation", unstable);
    assert!(err.is_some() || u > 0.01, "u_rms {u}");
}

/// [`extremes`] of `case` once it is checked, printed under `what`.
fn measured(what: &str, case: Case) -> ((f64, f64), f64, Option<String>) {
    case.validate().unwrap();
    let ((lo, hi), u, err) = extremes(&case);
    eprintln!("{what}: floor {lo:.4}..{hi:.4}, u_rms {u:.4}, {err:?}");
    ((lo, hi), u, err)
}
