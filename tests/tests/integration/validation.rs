//! Validation of the dry dam break against Koshizuka & Oka (1996) and Martin & Moyce
//! (1952), at L/20 (seconds) or the bundled L/30 where the claim is about the bundled case,
//! and in 3D: the solver's front against the 2D run and the bundled 3D case against both.
//! The default-resolution figures are in docs/validation.md (`mps compare`).

use super::physics::arenas;
use super::physics::with_solver;
use super::physics::Sink;
use mps_host::case::Case;
use mps_host::case::Source;
use mps_host::reference::front::compare_front;
use mps_host::reference::interpolate;
use mps_host::reference::koshizuka_oka_mps;
use mps_host::reference::martin_moyce_table2;
use mps_host::run::run;
use mps_host::run::FrontRow;
use mps_host::run::RunOptions;
use mps_nostd::geometry::TankLayers;
use mps_nostd::particles::boxes;
use mps_nostd::Capacity;
use mps_nostd::Kind;
use mps_nostd::Params;
use mps_nostd::Preconditioner;
use mps_nostd::Solver;

#[test]
fn reference_data_is_bundled_and_parsed() {
    let mm = martin_moyce_table2();
    let ko = koshizuka_oka_mps();
    assert_eq!(mm.len(), 15, "{mm:?}");
    assert!(ko.len() > 50);
    assert_eq!(mm[0], (0.41, 1.11));
}

/// The share of interior fluid particles at P = 0, largest over the rows after the
/// first solve.
fn worst_interior_zero_share(front: &[mps_host::run::FrontRow]) -> f64 {
    front
        .iter()
        .filter(|r| r.t > 0.0)
        .map(|r| r.interior_p0)
        .fold(0.0, f64::max)
}

/// Runs `case` at `l0` to T = 2.86 and checks the front against Koshizuka & Oka
/// and Martin & Moyce with the tolerances of docs/validation.md; returns the worst share
/// of interior fluid particles at P = 0.
fn dry_front_within_tolerances(case: &mut Case, l0: f64, label: &str) -> f64 {
    case.refine(l0).unwrap();
    let out = run(case, &RunOptions::quiet(0.25)).unwrap();
    assert!(out.error.is_none(), "{label}: {:?}", out.error);
    let c = compare_front(&out.front, 0.5, 2.8);
    let zeros = worst_interior_zero_share(&out.front);
    eprintln!(
        "{label} (l0 = {l0}): {c:?}; interior P = 0 at most {:.2} %",
        100.0 * zeros
    );
    // Within 0.15 L of the K&O MPS curve on T in [0.5, 2.8].
    assert!(
        c.max_abs_vs_ko <= 0.15,
        "{label}: max |dZ| vs K&O = {}",
        c.max_abs_vs_ko
    );
    // Ahead of the experiment (instant release), by a few to ~25 % in position.
    assert!(c.mm_points >= 10);
    let lead = c.mean_lead_vs_mm;
    assert!(
        lead > 0.03 && lead < 0.30,
        "{label}: lead vs Martin & Moyce {lead}"
    );
    // Mass: every fluid particle is still in the tank.
    assert_eq!(out.summary.retired, 0);
    let f = &out.summary.fluid_at_end;
    assert_eq!(f.in_tank, out.summary.counts.fluid, "{label}: {f:?}");
    // The water front never moves backwards by more than a spacing.
    for w in out.front.windows(2) {
        assert!(
            w[1].z_over_l > w[0].z_over_l - l0 / 0.15 - 1e-12,
            "{label}: {w:?}"
        );
    }
    zeros
}

#[test]
fn dry_dam_break_front_matches_koshizuka_oka_with_a_pressure_field_without_holes() {
    let mut case = Case::load("dam_break_dry").unwrap();
    assert_eq!(case.model.source, Source::Mixed, "the bundled scheme");
    assert!(case.model.gradient_correction);
    // At the bundled resolution, L/30.
    let zeros = dry_front_within_tolerances(&mut case, 0.005, "dry, mixed source + GC");
    // Measured 4.4 % at most (when the jet hits the far wall), 1.2 % on average.
    assert!(
        zeros < 0.05,
        "interior P = 0 in up to {:.1} %",
        100.0 * zeros
    );
}

#[test]
fn dry_dam_break_with_the_papers_source_is_one_key_away() {
    let mut case = Case::load("dam_break_dry").unwrap();
    case.model.source = Source::Density;
    case.model.gradient_correction = false;
    let zeros = dry_front_within_tolerances(&mut case, 0.0075, "dry, eq. (12)");
    // The defect the mixed source removes: with eq. (12) most of the interior sits at
    // P = 0 (measured up to 96 %).
    assert!(
        zeros > 0.5,
        "eq. (12) interior P = 0 in at most {:.1} %",
        100.0 * zeros
    );
}

#[test]
fn dry_dam_break_with_mirror_walls_meets_the_same_tolerances() {
    let mut case = Case::load("dam_break_dry_mirror").unwrap();
    let counts = case.counts();
    // No wall or dummy particles: the walls are the mirror lines of eq. (16).
    assert_eq!(counts.wall + counts.dummy, 0);
    dry_front_within_tolerances(&mut case, 0.0075, "dry, mirror walls");
}

#[test]
fn settled_start_releases_a_column_at_rest_with_hydrostatic_pressure() {
    let mut case = Case::load("dam_break_dry").unwrap();
    case.time.settle = 0.5;
    case.refine(0.0075).unwrap();
    // Run 0.25 s past the release: T counts from it.
    let out = run(&case, &RunOptions::quiet(0.25)).unwrap();
    assert!(out.error.is_none(), "{:?}", out.error);
    let at_release = out.front.iter().rfind(|r| r.t_star <= 0.0).unwrap();
    eprintln!("settled column at the release: {at_release:?}");
    assert!((at_release.t - 0.5).abs() < 0.01, "{at_release:?}");
    // While it settles the walls hold the column's free face: the front cannot move.
    assert!(out
        .front
        .iter()
        .filter(|r| r.t_star <= 0.0)
        .all(|r| (r.z_over_l - 1.0).abs() < 0.05));
    assert!(
        at_release.u_rms < 0.01,
        "rms speed {} sqrt(g H0)",
        at_release.u_rms
    );
    assert!(
        (at_release.floor - 1.0).abs() < 0.02,
        "floor pressure {} rho g h",
        at_release.floor
    );
    // After the release the usual front, with T from the release.
    let c = compare_front(&out.front, 0.5, 2.8);
    eprintln!("settled start (l0 = L/20): {c:?}");
    assert!(
        c.max_abs_vs_ko <= 0.15,
        "max |dZ| vs K&O = {}",
        c.max_abs_vs_ko
    );
    assert!(c.mm_points >= 10);
}

/// The furthest x (in `l0` bins from x = 0) reached through contiguous bins of water at
/// least one particle layer deep: `layers` particles per bin per layer of depth (1 in
/// 2D, the tank's depth in `l0` in 3D).
fn water_front(x: &[f64], fluid: &[bool], l0: f64, layers: usize) -> f64 {
    let bins = 200;
    let mut count = vec![0usize; bins];
    for (i, &xi) in x.iter().enumerate() {
        if fluid[i] && xi >= 0.0 {
            let b = (xi / l0) as usize;
            if b < bins {
                count[b] += 1;
            }
        }
    }
    let reached = count.iter().take_while(|&&c| c >= layers).count();
    reached as f64 * l0
}

/// The dry dam break (column L = 0.15 m by 2L, tank 4L, free-slip walls, the bundled
/// scheme at 3.1 l0, Jacobi CG) at l0 = L/15 in 2D and as a 3D box 3 l0 deep (31k
/// particles): at T = t sqrt(2g/L) = 1, 1.5, 2 and 2.5 the 3D water front is within
/// 0.15 L of Koshizuka & Oka's MPS curve, and up to T = 2 within one bin (l0 = 0.067 L)
/// of the 2D one. Measured: 3D 1.467 / 2.000 / 2.600 / 3.200 L, 2D 1.533 / 2.067 /
/// 2.667 / 3.400 L, K&O 1.550 / 2.053 / 2.629 / 3.321 L. At T = 2.5 the 3D front is
/// 0.20 L behind the 2D one (0.13 L with the box 6 l0 deep): the side walls of a narrow
/// box still hold it back.
#[test]
fn the_3d_dam_break_front_follows_the_2d_one() {
    let (l0, width, height, tank, depth) = (0.01, 0.15f64, 0.30, [0.6, 0.45], 0.03);
    let layers = TankLayers::filling(2, 3.1 * l0, l0);
    let out = (layers.total() as f64 + 1.0) * l0;
    let mut p2 = Params::water(l0, 5e-4, [-out, -out], [tank[0] + out, tank[1] + 0.1]);
    p2.re_large_ratio = 3.1;
    p2.source = mps_nostd::PpeSource::mixed(0.01);
    p2.gradient_correction = true;
    p2.adaptive_dt = true;
    p2.wall = mps_nostd::WallCondition::FreeSlip;
    p2.preconditioner = Preconditioner::Jacobi;
    let p3 = Params {
        depth: Some([-out, depth + out]),
        ..p2
    };
    let scale = (2.0 * 9.81 / width).sqrt();
    let marks = [1.0, 1.5, 2.0, 2.5];
    let fronts_2d: Vec<f64> = {
        let cap_n = {
            let mut n = 0;
            mps_nostd::geometry::dam_break(
                width,
                height,
                tank[0],
                tank[1],
                l0,
                layers,
                &mut |_, _, _| {
                    n += 1;
                    Ok(())
                },
            )
            .unwrap();
            n
        };
        let cap = Capacity::for_particles(cap_n, &p2);
        let (mut fa, mut ua) = arenas(&cap);
        let mut s = Solver::<2>::new(p2, cap, &mut fa, &mut ua).unwrap();
        mps_nostd::geometry::dam_break(
            width,
            height,
            tank[0],
            tank[1],
            l0,
            layers,
            &mut |k, x, y| s.add(k, x, y),
        )
        .unwrap();
        s.prepare().unwrap();
        marks
            .iter()
            .map(|&t| {
                while s.time() * scale < t {
                    s.step().unwrap();
                }
                let fluid: Vec<bool> = (0..s.len()).map(|i| s.kind(i) == Kind::Fluid).collect();
                water_front(s.x(), &fluid, l0, 1)
            })
            .collect()
    };
    let build = move |sink: &mut Sink| {
        boxes::dam_break(
            [width, height, depth],
            [tank[0], tank[1], depth],
            l0,
            layers,
            &mut |k, r| sink(k, r),
        )
    };
    let nz = (depth / l0).round() as usize;
    let fronts_3d: Vec<f64> = with_solver(p3, build, |s| {
        marks
            .iter()
            .map(|&t| {
                while s.time() * scale < t {
                    s.step().unwrap();
                }
                let fluid: Vec<bool> = (0..s.len()).map(|i| s.kind(i) == Kind::Fluid).collect();
                water_front(s.x(), &fluid, l0, nz)
            })
            .collect()
    });
    let ko = mps_host::reference::koshizuka_oka_mps();
    let (t_ko, z_ko): (Vec<f64>, Vec<f64>) = ko.into_iter().unzip();
    for k in 0..marks.len() {
        let (z2, z3) = (fronts_2d[k] / width, fronts_3d[k] / width);
        let z = mps_host::reference::interpolate(&t_ko, &z_ko, marks[k]).unwrap();
        eprintln!(
            "T = {}: water front 2D {z2:.3} L, 3D {z3:.3} L, K&O {z:.3} L",
            marks[k]
        );
        if marks[k] <= 2.0 {
            let bin = l0 / width + 1e-9;
            assert!(
                (z3 - z2).abs() <= bin,
                "T = {}: 3D {z3} L, 2D {z2} L",
                marks[k]
            );
        }
        assert!(
            (z3 - z).abs() <= 0.15,
            "T = {}: 3D {z3} L, K&O {z} L",
            marks[k]
        );
    }
}

/// The front of `front.csv` rows at `t_star`, interpolated.
fn front_at(rows: &[FrontRow], t_star: f64) -> f64 {
    let (t, z): (Vec<f64>, Vec<f64>) = rows.iter().map(|r| (r.t_star, r.z_over_l)).unzip();
    interpolate(&t, &z, t_star).unwrap()
}

/// The bundled 3D dry dam break (l0 = L/15, 0.06 m = 6 l0 deep, 33k particles) against
/// Koshizuka & Oka and the 2D run at the same spacing and scheme (free slip, 3.1 l0):
/// the tolerances and measured figures of docs/validation.md.
#[test]
fn the_bundled_3d_dam_break_follows_koshizuka_oka_and_the_2d_run() {
    let case = Case::load("dam_break_dry_3d").unwrap();
    let ap = mps_host::reference::applies::Applicable::of(Some(&case));
    assert!(ap.dry_column.is_ok() && ap.kleefsman.is_err(), "{ap:?}");
    let end = case.time.end;
    let out = run(&case, &RunOptions::quiet(end)).unwrap();
    assert!(out.error.is_none(), "{:?}", out.error);
    let c = compare_front(&out.front, 0.5, 2.8);
    eprintln!("3D: {c:?}");
    assert!(
        c.max_abs_vs_ko <= 0.15,
        "max |Z - Z_KO| = {}",
        c.max_abs_vs_ko
    );
    let flat = ["model.re_large=3.1", "model.wall=free-slip"].map(String::from);
    let mut plane = Case::load_with("dam_break_dry", &flat).unwrap();
    plane.refine(case.geometry.l0).unwrap();
    let out2 = run(&plane, &RunOptions::quiet(end)).unwrap();
    let worst = (0..=46)
        .map(|k| 0.5 + 0.05 * k as f64)
        .map(|t| (front_at(&out.front, t) - front_at(&out2.front, t)).abs())
        .fold(0.0, f64::max);
    eprintln!("max |Z_3D - Z_2D| on T in [0.5, 2.8] = {worst:.3} L");
    assert!(worst <= MAX_3D_VS_2D, "{worst}");
    assert_eq!(out.summary.fluid_at_end.in_tank, out.summary.counts.fluid);
}

/// The largest gap between the bundled 3D front and the 2D one (L), measured 0.070.
const MAX_3D_VS_2D: f64 = 0.08;
