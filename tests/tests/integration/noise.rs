//! Pressure noise of the paper's plain source (eq. 12) against the mixed source of
//! Tanaka & Masunaga (2010): the hydrostatic tank's floor pressure (mean error and
//! standard deviation over time) and the roughness of a dam-break wall-probe signal.
//! `cargo test -p mps-tests --test integration noise -- --nocapture` prints the table.

use mps_host::case::{Case, ProbeSpec, Source};
use mps_host::reference::signal::roughness;
use mps_host::run::{run, RunOptions};
use mps_nostd::geometry::{self, TankLayers};
use mps_nostd::{Capacity, DensityWeight, Kind, Params, PpeSource, Solver};

/// Floor-pressure statistics of still water.
#[derive(Debug)]
struct Hydro {
    /// Mean over time of (mean floor pressure / rho g (h - y)) - 1.
    mean_error: f64,
    /// Standard deviation over time of that ratio.
    std: f64,
}

/// The particles of water `(width, depth)` filling the bottom of a tank that wide with
/// walls `wall_height` high (2 wall layers, dummies to 4 l0), from the lattice at `l0`;
/// with how far the walls reach outside the tank (m).
pub(crate) fn water_in_tank(
    l0: f64,
    (w, h): (f64, f64),
    wall_height: f64,
) -> (f64, Vec<(Kind, f64, f64)>) {
    let layers = TankLayers::filling(2, 4.0 * l0, l0);
    let depth = (layers.total() as f64 + 1.0) * l0;
    let mut pts = Vec::new();
    let mut sink = |k: Kind, x: f64, y: f64| {
        pts.push((k, x, y));
        Ok(())
    };
    geometry::fluid_block(0.0, 0.0, w, h, l0, &mut sink).unwrap();
    geometry::tank(w, wall_height, l0, layers, &mut sink).unwrap();
    (depth, pts)
}

/// The prepared `Solver<2>` of the points `pts` under `p`, handed to `f`.
pub(crate) fn with_points<R>(
    p: Params,
    pts: &[(Kind, f64, f64)],
    f: impl FnOnce(&mut Solver<2>) -> R,
) -> R {
    let cap = Capacity::for_particles(pts.len(), &p);
    let (mut fa, mut ua) = (vec![0.0; cap.f64_words()], vec![0; cap.index_words()]);
    let mut s = Solver::<2>::new(p, cap, &mut fa, &mut ua).unwrap();
    for &(k, x, y) in pts {
        s.add(k, x, y).unwrap();
    }
    s.prepare().unwrap();
    f(&mut s)
}

/// Water 0.2 m deep in a tank 0.2 m wide, l0 = 0.01 (20 x 20 particles), run for 2 s at
/// time step `dt`; the statistics over the second half, per step, of the mean pressure
/// of the bottom-row fluid particles at least 3 l0 from the side walls. Fails with the
/// solver's error (with its time) when a step fails.
fn hydrostatic(source: PpeSource, count: Option<f64>, dt: f64) -> Result<Hydro, String> {
    let l0 = 0.01;
    let (w, h) = (0.2, 0.2);
    let end = 2.0;
    let (depth, pts) = water_in_tank(l0, (w, h), h + 0.05);
    let mut p = Params::water(l0, dt, [-depth, -depth], [w + depth, h + 0.1]);
    p.source = source;
    p.surface_count_ratio = count;
    let rho = p.density;
    let ratios = with_points(p, &pts, |s| {
        let bottom: Vec<usize> = (0..s.len())
            .filter(|&i| {
                s.kind(i) == Kind::Fluid
                    && s.y()[i] < l0
                    && s.x()[i] > 3.0 * l0
                    && s.x()[i] < w - 3.0 * l0
            })
            .collect();
        let steps = (end / dt).round() as usize;
        let mut ratios = Vec::new();
        for k in 0..steps {
            s.step().map_err(|e| {
                format!(
                    "{source:?} {count:?}, dt = {dt}: t = {:.3} s: {e}",
                    s.time()
                )
            })?;
            if 2 * k >= steps {
                let (mut sum, mut exact) = (0.0, 0.0);
                for &i in &bottom {
                    sum += s.pressure()[i];
                    exact += rho * 9.81 * (h - s.y()[i]);
                }
                ratios.push(sum / exact);
            }
        }
        Ok::<_, String>(ratios)
    })?;
    let n = ratios.len() as f64;
    let mean = ratios.iter().sum::<f64>() / n;
    let var = ratios.iter().map(|r| (r - mean) * (r - mean)).sum::<f64>() / n;
    Ok(Hydro {
        mean_error: mean - 1.0,
        std: var.sqrt(),
    })
}

/// The dry dam break at l0 = L/20 with a probe on the back wall, 0.05 m above the floor,
/// radius 2 l0; returns the rms of the per-step signal minus its 10 ms moving average
/// over t in [0.02, 0.25] s, over rho g H0, and the signal's mean over rho g H0.
fn back_wall_probe(source: Source, count: f64) -> (f64, f64) {
    let mut case = Case::load("dam_break_dry").unwrap();
    case.refine(0.0075).unwrap();
    case.model.source = source;
    case.model.surface_count = count;
    case.probes.push(ProbeSpec {
        name: "back".into(),
        x: 0.0,
        y: 0.05,
        z: None,
        radius: 0.015,
        on: Default::default(),
        skip_surface: false,
    });
    case.validate().unwrap();
    let out = run(&case, &RunOptions::quiet(0.25)).unwrap();
    assert!(out.error.is_none(), "{source:?}: {:?}", out.error);
    let s = out.probes.unwrap();
    let (t, p) = (s.column("t").unwrap(), s.column("p_back").unwrap());
    let keep: Vec<usize> = (0..t.len()).filter(|&k| t[k] >= 0.02).collect();
    let t: Vec<f64> = keep.iter().map(|&k| t[k]).collect();
    let p: Vec<f64> = keep.iter().map(|&k| p[k]).collect();
    let scale = 1000.0 * 9.81 * case.reference_height();
    let mean = p.iter().sum::<f64>() / p.len() as f64;
    (roughness(&t, &p, 0.01) / scale, mean / scale)
}

const MIXED: PpeSource = PpeSource::mixed(0.01);
/// The count test of the free surface as the Zhou case uses it.
const COUNT: Option<f64> = Some(0.85);

/// The mixed source holds still water for 2 s at both time steps, with and without the
/// count test of the free surface. It failed before its divergence and gradient used
/// the PPE's radius: past the Courant limit at 0.69 s (dt = 1e-3 s) and 0.76 s
/// (dt = 5e-4 s).
#[test]
fn the_mixed_source_holds_still_water_for_2_s() {
    for dt in [1e-3, 5e-4] {
        for count in [None, COUNT] {
            let h = hydrostatic(MIXED, count, dt).unwrap();
            eprintln!("mixed, count {count:?}, dt = {dt}: {h:?}");
            assert!(h.mean_error.abs() < 0.05, "dt = {dt}, {count:?}: {h:?}");
            assert!(h.std < 0.3, "dt = {dt}, {count:?}: {h:?}");
        }
    }
}

#[test]
fn the_mixed_source_is_quieter_than_eq_12() {
    let mut rows = Vec::new();
    for dt in [1e-3, 5e-4] {
        let plain = hydrostatic(PpeSource::NUMBER_DENSITY, None, dt).unwrap();
        let mixed = hydrostatic(MIXED, None, dt).unwrap();
        let counted = hydrostatic(MIXED, COUNT, dt).unwrap();
        // Both keep the mean floor pressure within 5 % of rho g h.
        assert!(plain.mean_error.abs() < 0.05, "dt = {dt}: {plain:?}");
        assert!(mixed.mean_error.abs() < 0.05, "dt = {dt}: {mixed:?}");
        // The stabilised scheme is quieter by a clear margin.
        assert!(
            mixed.std < 0.5 * plain.std,
            "dt = {dt}: {plain:?} {mixed:?}"
        );
        assert!(
            counted.std < 0.5 * plain.std,
            "dt = {dt}: {plain:?} {counted:?}"
        );
        rows.push((dt, [plain, mixed, counted]));
    }
    let (plain_rough, plain_mean) = back_wall_probe(Source::Density, 0.0);
    let (mixed_rough, mixed_mean) = back_wall_probe(Source::Mixed, 0.0);
    let (counted_rough, counted_mean) = back_wall_probe(Source::Mixed, 0.85);
    eprintln!(
        "| source | floor mean error, dt = 1e-3 s | floor std | floor mean error, dt = 5e-4 s | floor std | back-wall probe roughness | probe mean / rho g H0 |"
    );
    eprintln!("|---|---|---|---|---|---|---|");
    for (name, pick, r, m) in [
        ("eq. (12) `density`", 0, plain_rough, plain_mean),
        ("mixed, gamma = 0.01", 1, mixed_rough, mixed_mean),
        (
            "mixed, gamma = 0.01, `surface_count = 0.85`",
            2,
            counted_rough,
            counted_mean,
        ),
    ] {
        let cells: Vec<String> = rows
            .iter()
            .map(|(_, hs)| {
                let h = &hs[pick];
                format!("{:+.3} | {:.3}", h.mean_error, h.std)
            })
            .collect();
        eprintln!("| {name} | {} | {r:.3} | {m:.3} |", cells.join(" | "));
    }
    assert!(
        mixed_rough < 0.5 * plain_rough,
        "{plain_rough} {mixed_rough}"
    );
    assert!(
        counted_rough < 0.5 * plain_rough,
        "{plain_rough} {counted_rough}"
    );
}

/// Mean `(n - n0) / n0` over time of the particles of a fluid block laid at 0.97 l0
/// (compressed about 6 %) in a weightless tank that starts at least 5 l0 inside it,
/// sampled every `every` s up to `end`, with the mixed source at step `dt` and either
/// `gamma` fixed or the relaxation time `time`.
fn compressed_block_relaxes(dt: f64, time: Option<f64>, every: f64, end: f64) -> Vec<f64> {
    let l0 = 0.01;
    let (w, h) = (0.3, 0.3);
    let (depth, pts) = water_in_tank(l0, (w, h), h + 0.2);
    let mut p = Params::water(l0, dt, [-depth, -depth], [w + depth, h + 0.3]);
    p.source = match time {
        Some(t) => PpeSource::Mixed {
            density: DensityWeight::RelaxationTime(t),
        },
        None => MIXED,
    };
    p.gravity = [0.0, 0.0];
    p.adaptive_dt = false;
    let squeeze = |(k, x, y): (Kind, f64, f64)| match k {
        Kind::Fluid => (k, 0.97 * x, 0.97 * y),
        _ => (k, x, y),
    };
    let pts: Vec<_> = pts.into_iter().map(squeeze).collect();
    with_points(p, &pts, |s| {
        let inner = |x: f64, y: f64| x > 5.0 * l0 && x < 0.97 * w - 5.0 * l0 && y > 5.0 * l0;
        let deep: Vec<usize> = (0..s.len())
            .filter(|&i| s.kind(i) == Kind::Fluid && inner(s.x()[i], s.y()[i] + 5.0 * l0))
            .filter(|&i| s.y()[i] < 0.97 * h - 5.0 * l0)
            .collect();
        let n0 = s.small_kernel().n0;
        let mean_error = |s: &Solver<2>| {
            let sum: f64 = deep.iter().map(|&i| s.number_density()[i] / n0 - 1.0).sum();
            sum / deep.len() as f64
        };
        let mut out = vec![mean_error(s)];
        let per = (every / dt).round() as usize;
        for k in 1..=(end / dt).round() as usize {
            s.step().unwrap();
            if k % per == 0 {
                out.push(mean_error(s));
            }
        }
        out
    })
}

/// With `gamma` fixed the mixed source removes that share of a number-density error
/// per step, so a step half as long relaxes a compressed block twice as fast in time;
/// with `density_relaxation_time = T` the weight is `dt / T` and the block relaxes at
/// the same rate at both steps.
#[test]
fn a_relaxation_time_makes_the_density_term_independent_of_the_step() {
    let (dt, every, end) = (1e-3, 0.01, 0.05);
    // The weight 0.005 at dt.
    let t = dt / 0.005;
    let fixed = [dt, dt / 2.0].map(|d| compressed_block_relaxes(d, None, every, end));
    let timed = [dt, dt / 2.0].map(|d| compressed_block_relaxes(d, Some(t), every, end));
    for (name, runs) in [("gamma", &fixed), ("T", &timed)] {
        eprintln!("{name}, dt: {:?}", runs[0]);
        eprintln!("{name}, dt/2: {:?}", runs[1]);
    }
    assert!(
        timed[0][0] > 0.04,
        "the block starts compressed: {:?}",
        timed[0]
    );
    // What the density term has removed by each sample.
    let removed = |e: &[f64], k: usize| e[0] - e[k];
    for k in 1..timed[0].len() {
        let (a, b) = (removed(&timed[0], k), removed(&timed[1], k));
        assert!(a > 0.05 * timed[0][0], "T, sample {k}: {a}");
        assert!((a - b).abs() < 0.05 * a, "T, sample {k}: {a} vs {b}");
    }
    let (a, b) = (removed(&fixed[0], 1), removed(&fixed[1], 1));
    assert!(b > 1.8 * a, "gamma, first sample: {a} vs {b}");
}
