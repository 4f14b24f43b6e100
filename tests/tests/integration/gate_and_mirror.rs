//! The moving gate (in 2D and 3D), the wet-floor dam break against Stoker (1957), the
//! dry dam break released by the gate, mirror walls (eq. 16) and the fluid census (a
//! particle that escaped a 3D wall counted where it went), at
//! coarse resolutions (l0 = 0.01 m or L/20) so that each runs in seconds; in 3D the
//! mirror planes across the depth (`geometry.side_walls`): still water between them
//! hydrostatic and the same at every z, nothing crossing them, the same bits on any
//! number of threads and through a checkpoint, a box across the depth carrying the
//! water above it, a half tank with a plane of symmetry running as the whole, and the
//! key refused where it cannot hold. The default-resolution figures are in
//! docs/validation.md.

use super::physics::arenas;
use super::physics::params_3d;
use super::solids::resting_water_3d;
use super::solids::tail_mean;
use mps_host::case::Boundary;
use mps_host::case::Case;
use mps_host::case::Source;
use mps_host::measure::census;
use mps_host::output::read_snapshot;
use mps_host::reference::front::compare_front;
use mps_host::reference::front::front_speed;
use mps_host::reference::front::stoker_window;
use mps_host::run::run;
use mps_host::run::Arenas;
use mps_host::run::RunOptions;
use mps_host::shallow_water::stoker;
use mps_nostd::geometry::TankLayers;
use mps_nostd::particles::boxes;
use mps_nostd::AfterMotion;
use mps_nostd::Capacity;
use mps_nostd::Error;
use mps_nostd::Kind;
use mps_nostd::Solver;

/// The gated dry column with the gate kept shut (it would open only at t = 10 s), for
/// `boundary`: no fluid particle may pass the gate's face, the centre of mass must stay
/// put, and over the second 0.2 s the time-averaged pressure of the bottom row must be
/// hydrostatic. Undamped from the lattice with the bundled scheme (mixed source with the
/// gradient correction) it measured 0.994 / 0.993 rho g h and an rms speed of 0.014 /
/// 0.008 sqrt(g h) (dummy / mirror walls); eq. (12) jitters at 0.15 sqrt(g h).
fn closed_gate(boundary: Boundary) {
    let mut case = Case::load("dam_break_dry_gate").unwrap();
    case.model.boundary = boundary;
    case.time.settle = 0.0; // undamped: the scheme's own rest
    case.geometry.gate.as_mut().unwrap().start = 10.0;
    case.refine(0.01).unwrap();
    let l0 = case.geometry.l0;
    let gate_x = case.geometry.gate.as_ref().unwrap().x;
    let h = case.geometry.columns[0].height;
    let (rho, g) = (case.fluid.density, case.fluid.gravity);
    let mut arenas = Arenas::for_case(&case).unwrap();
    let mut s = arenas.solver::<2>(&case).unwrap();
    let fluid: Vec<usize> = (0..s.len()).filter(|&i| s.kind(i) == Kind::Fluid).collect();
    let bottom: Vec<usize> = fluid
        .iter()
        .copied()
        .filter(|&i| s.y()[i] < l0 && s.x()[i] > 2.0 * l0 && s.x()[i] < gate_x - 2.0 * l0)
        .collect();
    assert!(bottom.len() >= 8);
    let com = |s: &mps_nostd::Solver| {
        let (mut cx, mut cy) = (0.0, 0.0);
        for &i in &fluid {
            cx += s.x()[i];
            cy += s.y()[i];
        }
        (cx / fluid.len() as f64, cy / fluid.len() as f64)
    };
    // The lattice first settles under gravity (the centre of mass sinks by a few tenths
    // of l0); drift is measured from t = 0.2 s on.
    let (mut cx0, mut cy0) = com(&s);
    let mut settled = false;
    let (mut sum, mut exact, mut v2, mut samples) = (0.0, 0.0, 0.0, 0usize);
    let mut max_x = f64::NEG_INFINITY;
    while s.time() < 0.4 - 1e-9 {
        s.step().unwrap();
        for &i in &fluid {
            max_x = max_x.max(s.x()[i]);
        }
        if s.time() > 0.2 {
            if !settled {
                (cx0, cy0) = com(&s);
                settled = true;
            }
            for &i in &bottom {
                sum += s.pressure()[i];
                exact += rho * g * (h - s.y()[i]);
            }
            for &i in &fluid {
                v2 += s.u()[i].powi(2) + s.v()[i].powi(2);
            }
            samples += 1;
        }
    }
    let ratio = sum / exact;
    let vrms = (v2 / (samples * fluid.len()) as f64).sqrt();
    let census = census::census(&s, case.geometry.tank_width, 0.0);
    let (cx, cy) = com(&s);
    let drift = ((cx - cx0).powi(2) + (cy - cy0).powi(2)).sqrt();
    eprintln!(
        "closed gate ({boundary:?}): bottom pressure / rho g h = {ratio:.4}, rms speed {vrms:.4} m/s, \
         centre-of-mass drift {:.3} l0, largest fluid x {:.4} m (gate face {gate_x} m), {census:?}, put back {}",
        drift / l0,
        max_x + 0.5 * l0,
        s.put_back()
    );
    assert!(
        max_x < gate_x,
        "a particle centre passed the gate face: {max_x}"
    );
    // The drift is jitter, not flow: 0.03 / 0.005 l0 (dummy / mirror) with the bundled
    // scheme, 0.08 to 0.26 l0 with eq. (12) across CG settings; a leak or a sliding
    // column moves it by many l0.
    assert!(drift < 0.5 * l0, "centre of mass moved {drift} m");
    assert!((ratio - 1.0).abs() < 0.02, "bottom pressure ratio {ratio}");
    assert!(vrms < 0.03 * (g * h).sqrt(), "rms speed {vrms}");
    assert_eq!(census.in_tank, fluid.len());
    assert_eq!(census.retired, 0);
}

#[test]
fn column_stays_at_rest_behind_the_closed_gate_dummy_walls() {
    closed_gate(Boundary::Dummy);
}

#[test]
fn column_stays_at_rest_behind_the_closed_gate_mirror_walls() {
    closed_gate(Boundary::Mirror);
}

#[test]
fn stoker_solution_satisfies_its_jump_conditions() {
    let g = 9.81;
    for (h1, h0) in [(0.3, 0.01), (0.15, 0.01), (1.0, 0.5)] {
        let st = stoker(h1, h0, g);
        assert!(st.h_mid > h0 && st.h_mid < h1);
        // Rarefaction invariant and both Rankine-Hugoniot conditions.
        let u_rare = 2.0 * ((g * h1).sqrt() - (g * st.h_mid).sqrt());
        let mass = st.bore_speed * (st.h_mid - h0) - st.h_mid * st.u_mid;
        let momentum = st.bore_speed * st.h_mid * st.u_mid
            - (st.h_mid * st.u_mid * st.u_mid + 0.5 * g * (st.h_mid.powi(2) - h0 * h0));
        assert!((u_rare - st.u_mid).abs() < 1e-9, "{st:?}");
        assert!(mass.abs() < 1e-9 && momentum.abs() < 1e-9, "{st:?}");
    }
    // A bore slower than the dry-bed front 2 sqrt(g h1) and faster than sqrt(g h1).
    let st = stoker(0.3, 0.01, g);
    assert!(st.bore_speed < 2.0 * (g * 0.3).sqrt() && st.bore_speed > (g * 0.3).sqrt());
}

/// Runs a wet case at `l0` to 0.85 s and returns the bore speed (by water depth) over
/// Stoker's in the window where his solution holds for the case's reservoir.
fn wet_bore_over_stoker(name: &str, l0: f64) -> f64 {
    let mut case = Case::load(name).unwrap();
    case.refine(l0).unwrap();
    let out = run(&case, &RunOptions::quiet(0.85)).unwrap();
    assert!(out.error.is_none(), "{:?}", out.error);
    let l = case.reference_width();
    let st = stoker(
        case.reference_height(),
        case.geometry.bed_depth,
        case.fluid.gravity,
    );
    let w = stoker_window(&case, &st, 0.85);
    let (speed, rows) = front_speed(&out.front, l, w.from, w.to);
    let f = &out.summary.fluid_at_end;
    eprintln!(
        "{name} (l0 = {l0}): bore speed {speed:.3} m/s over {rows} rows on [{:.2}, {:.2}] s ({}), Stoker {:.3} m/s: ratio {:.3}; fluid {f:?}",
        w.from,
        w.to,
        w.ends,
        st.bore_speed,
        speed / st.bore_speed,
    );
    assert!(rows >= 20, "{rows} rows in the window");
    // Mass: every fluid particle is still inside the tank.
    assert_eq!(f.in_tank, out.summary.counts.fluid);
    assert_eq!(f.outside_tank + f.retired, 0);
    speed / st.bore_speed
}

#[test]
fn stoker_holds_until_the_reflected_rarefaction_reaches_the_bore() {
    // The paper's wet case: 0.15 m of reservoir; Janosi et al.: 0.38 m.
    let st = stoker(0.30, 0.01, 9.81);
    let hit = st.reflection_meets_bore(0.30, 0.15, 9.81);
    assert!((hit - 0.638).abs() < 0.005, "{hit}");
    let st = stoker(0.15, 0.01, 9.81);
    let hit = st.reflection_meets_bore(0.15, 0.38, 9.81);
    assert!((hit - 2.118).abs() < 0.005, "{hit}");
    // The head leaves the back wall when the rarefaction arrives, at L / sqrt(g H).
    assert!(hit > 0.38 / (9.81f64 * 0.15).sqrt());
}

/// The paper's wet case in its own valid window, [0.3, 0.64] s (the rarefaction
/// reflected from the back wall of the 0.15 m reservoir reaches the bore at 0.638 s):
/// measured 0.909 at 0.01 m and 0.959 at 0.005 m.
#[test]
fn wet_dam_break_bore_speed_matches_stoker() {
    let r = wet_bore_over_stoker("dam_break_wet", 0.01);
    assert!((r - 1.0).abs() <= 0.10, "bore speed / Stoker = {r}");
}

/// The bundled Janosi case in Stoker's valid window [0.3, 0.85] s: within 5 % at the
/// bundled l0 = 0.005 m (measured 1.019 on [0.3, 1.0] s) and 7 % at 0.01 m, where the
/// 10 mm bed is one particle row (measured 0.937). At 0.0025 m it measures 1.088
/// (docs/validation.md): the bore does not converge on Stoker's from either side.
#[test]
fn janosi_wet_dam_break_bore_speed_matches_stoker() {
    for (l0, tolerance) in [(0.01, 0.07), (0.005, 0.05)] {
        let r = wet_bore_over_stoker("dam_break_wet_janosi", l0);
        assert!(
            (r - 1.0).abs() <= tolerance,
            "l0 = {l0}: bore speed / Stoker = {r}"
        );
    }
}

#[test]
fn gated_dry_dam_break_leads_martin_moyce_within_5_points_of_the_instant_release() {
    let mut gate = Case::load("dam_break_dry_gate").unwrap();
    gate.refine(0.0075).unwrap();
    let mut instant = Case::load("dam_break_dry").unwrap();
    instant.refine(0.0075).unwrap();
    let a = run(&gate, &RunOptions::quiet(0.25)).unwrap();
    let b = run(&instant, &RunOptions::quiet(0.25)).unwrap();
    assert!(a.error.is_none() && b.error.is_none());
    let ca = compare_front(&a.front, 0.5, 2.8);
    let cb = compare_front(&b.front, 0.5, 2.8);
    eprintln!("gate (l0 = L/20): {ca:?}\ninstant (l0 = L/20): {cb:?}");
    // The front starts at the gate face and, while the gate is down, cannot move.
    assert!((a.front[0].z_over_l - 1.0).abs() < 1e-9);
    assert!(ca.mm_points >= 10 && cb.mm_points >= 10);
    // A gate lifted at 1.5 m/s from a column settled behind it (the bundled case) holds
    // the water back a little: the water front (not the furthest particle) leads the
    // experiment by a few points more than the instant release. Measured with `mps
    // compare` at L/20: 16.3 % against 13.6 % (0.120 L from K&O); at L/30 16.9 % against
    // 15.8 % (0.144 L).
    let extra = ca.mean_lead_vs_mm - cb.mean_lead_vs_mm;
    assert!(
        extra.abs() <= 0.05,
        "gate lead {} vs instant {}",
        ca.mean_lead_vs_mm,
        cb.mean_lead_vs_mm
    );
    assert!(
        ca.max_abs_vs_ko <= 0.15,
        "gate: max |Z - Z_KO| = {} L",
        ca.max_abs_vs_ko
    );
    assert_eq!(a.summary.fluid_at_end.in_tank, a.summary.counts.fluid);
    // Suction (docs/wall-loads.md, "Suction or rounding"): the interior solved below
    // `-rho g l0` before the clamp is part of the interior at P = 0 in every row; while
    // the gate lifts nearly all the holes are suction, and some rows hold holes that are
    // rounding about 0 (a negative solution above `-rho g l0`).
    let rows = || a.front.iter().filter(|r| r.t > 0.0);
    assert!(
        rows().all(|r| r.suction <= r.interior_p0),
        "suction beyond the holes"
    );
    let worst = |f: fn(&&mps_host::run::FrontRow) -> f64| rows().map(|r| f(&r)).fold(0.0, f64::max);
    let (holes, suction) = (worst(|r| r.interior_p0), worst(|r| r.suction));
    eprintln!("gate: interior at P = 0 at most {holes}, suction at most {suction}");
    assert!(suction > 0.5 * holes && holes > 0.0, "{suction} of {holes}");
    assert!(rows().any(|r| r.suction < r.interior_p0));
}

#[test]
fn a_gate_faster_than_the_courant_limit_stops_the_run_naming_the_wall() {
    let mut case = Case::load("dam_break_dry_gate").unwrap();
    case.time.settle = 0.0;
    case.refine(0.01).unwrap();
    case.time.adaptive_dt = false;
    // 0.30 m in 3 ms: 100 m/s, a Courant number of 5 at dt = 5e-4 s before any water moves.
    case.geometry.gate.as_mut().unwrap().duration = 0.003;
    let out = run(&case, &RunOptions::quiet(0.01)).unwrap();
    let error = out.error.expect("the run must stop");
    assert!(error.contains("wall") || error.contains("gate"), "{error}");
    assert_eq!(out.summary.steps, 0, "{error}");
}

#[test]
fn removed_gate_is_retired_and_counted() {
    let mut case = Case::load("dam_break_dry_gate").unwrap();
    // The gate's mechanics from t = 0 (without the settling, whose holders would count
    // as walls of the gate-less case below).
    case.time.settle = 0.0;
    case.geometry.gate.as_mut().unwrap().after = AfterMotion::Remove;
    case.refine(0.01).unwrap();
    let gate_particles = case.counts().wall - {
        let mut c = case.clone();
        c.geometry.gate = None;
        c.counts().wall
    };
    let rows = (case.gate_thickness().unwrap() / 0.01).round() as usize;
    assert_eq!(
        gate_particles,
        rows * (case.gate_height().unwrap() / 0.01).round() as usize
    );
    let out = run(&case, &RunOptions::quiet(0.25)).unwrap();
    assert!(out.error.is_none(), "{:?}", out.error);
    assert_eq!(out.summary.walls_removed, gate_particles);
    assert_eq!(out.summary.retired, 0);
    assert_eq!(out.summary.fluid_at_end.in_tank, out.summary.counts.fluid);
}

/// The mixed source without the gradient correction on mirror walls (eq. 16), at the
/// bundled L/30. Without the spray test a drop of two particles in the far corner reads
/// as interior (the mirror ghosts count as density), and at 0.24 s the pressure of its
/// approach kicks one of them 3 l0 through the far wall in one step. With `spray_count =
/// 3` the run ends with every particle in the tank; its front was 0.211 L from K&O
/// (docs/validation.md), held here to 0.25 L: a run that holds together, not a
/// validation.
#[test]
fn mirror_walls_with_the_mixed_source_keep_a_drop_of_spray_inside() {
    let mut case = Case::load("dam_break_dry_mirror").unwrap();
    case.model.source = Source::Mixed;
    assert!(!case.model.gradient_correction);
    case.model.spray_count = Some(3);
    let end = case.time.end;
    let out = run(&case, &RunOptions::quiet(end)).unwrap();
    assert!(out.error.is_none(), "{:?}", out.error);
    assert!(out.summary.time >= end - 1e-9, "t = {}", out.summary.time);
    let c = compare_front(&out.front, 0.5, 2.8);
    eprintln!("mirror walls, mixed source, spray test 3: {c:?}");
    assert!(c.max_abs_vs_ko <= 0.25, "{c:?}");
}

/// Still water 0.15 m deep filling a tank 0.2 m long and 0.06 m (6 l0) across between
/// two mirror planes, settled `settle` s and left alone `free` s; a probe on the back
/// wall and the load on the far wall.
fn between_mirrors(settle: f64, free: f64) -> Case {
    let text = format!(
        r#"
name = "between_mirrors"
[geometry]
l0 = 0.01
tank_width = 0.2
tank_height = 0.25
tank_depth = 0.06
side_walls = "mirror"
[[geometry.columns]]
x = 0.0
y = 0.0
width = 0.2
height = 0.15
[model]
re_large = 3.1
wall = "free-slip"
[time]
dt = 1.0e-3
end = {free}
settle = {settle}
output_interval = 0.01
snapshot_interval = {free}
[[probe]]
name = "back"
x = 0.0
y = 0.05
z = 0.03
radius = 0.015
on = "wall"
[[wall_load]]
name = "far"
x0 = 0.2
y0 = 0.0
x1 = 0.2
y1 = 0.15
"#
    );
    Case::from_toml(&text).unwrap()
}

#[test]
fn still_water_between_mirror_planes_rests_hydrostatic_and_the_same_across_z() {
    let (settle, free) = (0.2, 0.1);
    let case = between_mirrors(settle, free);
    let (out, dir) = crate::run_into_temp(&case, free, "mirror-3d");
    let at_release = out.front.iter().rfind(|r| r.t_star <= 0.0).unwrap();
    assert!(at_release.u_rms < 0.01, "{at_release:?}");
    let p = out.probes.unwrap();
    let from = settle + free - 0.05;
    let (rho_g, h) = (1000.0 * 9.81, 0.15);
    let back = tail_mean(&p, "p_back", from);
    let far = tail_mean(&p, "F_far", from);
    eprintln!("between mirrors: back wall {back:.1} Pa, far wall {far:.2} N/m");
    // The first layer of wall particles lies l0/2 behind the face.
    let back_exact = rho_g * (h - 0.05);
    assert!((back / back_exact - 1.0).abs() < 0.05, "back {back}");
    let far_exact = rho_g * h * h / 2.0;
    assert!((far / far_exact - 1.0).abs() < 0.05, "far wall {far}");
    // Across z: the layers by the planes carry the pressure of the middle ones.
    let s = last_snapshot(&dir);
    let _ = std::fs::remove_dir_all(&dir);
    let mean_p = |z0: f64, z1: f64| {
        let v: Vec<f64> = (0..s.len())
            .filter(|&i| s.kind[i] == Kind::Fluid)
            .filter(|&i| s.y[i] > 0.03 && s.y[i] < 0.09 && s.z[i] > z0 && s.z[i] < z1)
            .map(|i| s.p[i])
            .collect();
        assert!(!v.is_empty());
        v.iter().sum::<f64>() / v.len() as f64
    };
    let (by_plane, middle) = (mean_p(0.0, 0.01), mean_p(0.02, 0.04));
    let other_plane = mean_p(0.05, 0.06);
    eprintln!(
        "mean pressure by z = 0 {by_plane:.1}, middle {middle:.1}, by z = 0.06 {other_plane:.1} Pa"
    );
    assert!(
        (by_plane / middle - 1.0).abs() < 0.02,
        "{by_plane} vs {middle}"
    );
    assert!((other_plane / middle - 1.0).abs() < 0.02, "{other_plane}");
    for i in (0..s.len()).filter(|&i| s.kind[i] == Kind::Fluid) {
        assert!(
            s.z[i] > 0.0 && s.z[i] < 0.06,
            "fluid particle {i} at z = {}",
            s.z[i]
        );
    }
    assert_eq!(out.summary.retired, 0);
}

/// A box obstacle 0.06 m long and 0.05 m high across the whole depth between the planes,
/// under the still water of [`between_mirrors`]: a wall probe on its top.
#[test]
fn still_water_over_a_box_between_mirror_planes_loads_its_top_hydrostatically() {
    let (settle, free) = (0.2, 0.1);
    let mut text = toml::to_string(&between_mirrors(settle, free)).unwrap();
    text.push_str("\n[[geometry.obstacles]]\nx = 0.06\ny = 0.0\nwidth = 0.06\nheight = 0.05\n");
    text.push_str("\n[[probe]]\nname = \"top\"\nx = 0.09\ny = 0.05\nz = 0.03\nradius = 0.015\non = \"wall\"\n");
    let case = Case::from_toml(&text).unwrap();
    let (out, dir) = crate::run_into_temp(&case, free, "mirror-3d-box");
    let _ = std::fs::remove_dir_all(&dir);
    let p = out.probes.unwrap();
    let top = tail_mean(&p, "p_top", settle + free - 0.05);
    // The first layer of wall particles lies l0/2 below the face.
    let exact = 1000.0 * 9.81 * (0.15 - 0.045);
    eprintln!("box top between mirrors {top:.1} Pa against {exact:.1}");
    assert!((top / exact - 1.0).abs() < 0.05, "box top {top}");
    assert_eq!(out.summary.retired, 0);
}

#[test]
fn a_dam_break_between_mirror_planes_is_the_same_bits_on_two_threads_and_when_resumed() {
    let sets = ["geometry.side_walls=mirror".to_string()];
    let case = Case::load_with("dam_break_dry_3d", &sets).unwrap();
    // The floor and end walls alone: 1848 wall and 1944 dummy particles, against
    // 13 880 and 16 568 with the side walls of particles.
    let c = case.counts();
    assert_eq!((c.wall, c.dummy), (1848, 1944));
    let end = 0.02;
    let digest = |threads| {
        let opts = RunOptions {
            threads: Some(threads),
            ..RunOptions::quiet(end)
        };
        let out = run(&case, &opts).unwrap();
        assert!(out.error.is_none(), "{:?}", out.error);
        out.summary.digest
    };
    let one = digest(1);
    // Recorded as the other digests are (docs/determinism.md): a change to the 3D mirror
    // arithmetic says so and updates it.
    assert_eq!(one, "13fcd579ce57139d");
    assert_eq!(digest(2), one);
    // Checkpoints at steps 20 and 40; the run resumed from 20 ends as the whole one.
    let dir = std::env::temp_dir().join(format!("mps-mirror-3d-resume-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let mut opts = RunOptions::quiet(end);
    opts.out = Some(dir.clone());
    opts.checkpoint_every = Some(20);
    let whole = run(&case, &opts).unwrap();
    assert_eq!(whole.summary.digest, one);
    std::fs::remove_file(dir.join("checkpoint_000040.bin")).unwrap();
    let again = mps_host::run::ResumeOptions {
        quiet: true,
        ..Default::default()
    };
    let resumed = mps_host::run::resume(&dir, &again).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    assert_eq!(resumed.summary.resumed_from_step, Some(20));
    assert_eq!(resumed.summary.digest, one);
}

#[test]
fn mirror_side_walls_are_refused_in_2d_and_beside_solids() {
    let e = Case::load_with("dam_break_dry", &["geometry.side_walls=mirror".to_string()]);
    let e = format!("{:#}", e.unwrap_err());
    assert!(e.contains("`geometry.side_walls` is a 3D key"), "{e}");
    let text = toml::to_string(&between_mirrors(0.0, 0.01)).unwrap();
    let refusal = |text: &str| format!("{:#}", Case::from_toml(text).unwrap_err());
    let gated = format!("{text}\n[geometry.gate]\nx = 0.1\nlift = 0.1\nduration = 0.1\n");
    let e = refusal(&gated);
    assert!(e.contains("`geometry.gate` is given"), "{e}");
    // A wall probe on a side wall would read a face without wall particles.
    let probe =
        "\n[[probe]]\nname = \"side\"\nx = 0.1\ny = 0.05\nz = 0.0\nradius = 0.015\non = \"wall\"\n";
    let e = refusal(&format!("{text}{probe}"));
    assert!(
        e.contains("`probe[1].z` = 0 puts a wall probe on a side wall"),
        "{e}"
    );
    // A gauge's column counts the images across one plane, not across both.
    let gauge = |z: f64| format!("{text}\n[[gauge]]\nname = \"g\"\nx = 0.1\nz = {z}\n");
    assert!(Case::from_toml(&gauge(0.0)).is_ok());
    let narrow = (text.replace("tank_depth = 0.06", "tank_depth = 0.03"))
        .replace("z = 0.03\n", "z = 0.015\n");
    let narrow = format!("{narrow}\n[[gauge]]\nname = \"g\"\nx = 0.1\nz = 0.015\n");
    let e = refusal(&narrow);
    assert!(
        e.contains("`gauge[0].z` = 0.015: the gauge's column"),
        "{e}"
    );
    assert!(e.contains("reaches past both mirror side walls"), "{e}");
    // With a plane of symmetry the side wall at z = 0 has particles to read.
    let half = text.replace("side_walls = \"mirror\"", "side_walls = \"symmetry\"");
    assert!(Case::from_toml(&format!("{half}{probe}")).is_ok());
    let far = probe.replace("z = 0.0", "z = 0.06");
    let e = refusal(&format!("{half}{far}"));
    assert!(
        e.contains("`geometry.side_walls` = \"symmetry\" makes a mirror plane"),
        "{e}"
    );
}

/// The last particle snapshot a run wrote into `dir`.
fn last_snapshot(dir: &std::path::Path) -> mps_host::output::snapshot::Snapshot {
    let snap = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|q| q.extension().is_some_and(|e| e == "csv"))
        .filter(|q| q.to_string_lossy().contains("particles_"))
        .max()
        .unwrap();
    read_snapshot(&snap).unwrap()
}

/// The fluid particles of `dir`'s last snapshot as `(x, y, z)`, sorted, those with
/// `z < below`.
fn fluid_below(dir: &std::path::Path, below: f64) -> Vec<[f64; 3]> {
    let s = last_snapshot(dir);
    let mut v: Vec<[f64; 3]> = (0..s.len())
        .filter(|&i| s.kind[i] == Kind::Fluid && s.z[i] < below)
        .map(|i| [s.x[i], s.y[i], s.z[i]])
        .collect();
    v.sort_by(|a, b| a.partial_cmp(b).unwrap());
    v
}

/// The 3D dam break in a tank 0.06 m deep with side walls of particles, and its half
/// 0.03 m deep with a plane of symmetry at z = 0.03 m (`geometry.side_walls =
/// "symmetry"`), each with a gauge on the centre plane: the half is the whole.
#[test]
fn a_half_tank_with_a_plane_of_symmetry_runs_as_the_whole_tank() {
    let end = 0.06;
    let run_with = |depth: &str, sides: &str, tag: &str| {
        let sets = [
            format!("geometry.tank_depth={depth}"),
            format!("geometry.side_walls={sides}"),
            format!("time.snapshot_interval={end}"),
        ];
        let case = Case::load_with("dam_break_dry_3d", &sets).unwrap();
        let mut text = toml::to_string(&case).unwrap();
        text.push_str("\n[[gauge]]\nname = \"centre\"\nx = 0.1\nz = 0.03\n");
        let case = Case::from_toml(&text).unwrap();
        let particles = case.counts().total;
        let (out, dir) = crate::run_into_temp(&case, end, tag);
        let fluid = fluid_below(&dir, 0.03);
        let _ = std::fs::remove_dir_all(&dir);
        (out, fluid, particles)
    };
    let (whole, whole_fluid, n_whole) = run_with("0.06", "particles", "whole-tank");
    let (half, half_fluid, n_half) = run_with("0.03", "symmetry", "half-tank");
    eprintln!("particles: whole {n_whole}, half {n_half}");
    assert!(2 * n_half < n_whole + 2000, "{n_half} of {n_whole}");
    // The same fluid particles, to rounding.
    assert_eq!(half_fluid.len(), whole_fluid.len());
    let worst = (half_fluid.iter().zip(&whole_fluid))
        .flat_map(|(a, b)| (0..3).map(move |k| (a[k] - b[k]).abs()))
        .fold(0.0, f64::max);
    eprintln!("largest difference of a fluid coordinate: {worst:.2e} m");
    assert!(worst < 1e-7, "{worst}");
    let (a, b) = (whole.front.last().unwrap(), half.front.last().unwrap());
    assert!(
        a.t_star > 0.6 && (a.z_over_l - b.z_over_l).abs() < 1e-6,
        "{a:?} {b:?}"
    );
    // The gauge on the plane counts the images of the half for the other half.
    let (pw, ph) = (whole.probes.unwrap(), half.probes.unwrap());
    let hw = tail_mean(&pw, "h_centre", 0.0);
    let hh = tail_mean(&ph, "h_centre", 0.0);
    eprintln!("centre gauge: whole {hw:.5} m, half {hh:.5} m");
    assert!(hw > 0.01 && (hw - hh).abs() < 1e-9, "{hw} {hh}");
}

/// A gate in 3D (section 4.1): the column of the dam break held 0.1 s behind a plate of
/// wall particles across the whole depth, which then lifts at 1.5 m/s (a motion in the
/// x-y plane, as in 2D). While it is closed no water passes its face and the column
/// stays at rest (measured 0.020 sqrt(g H) at the lift); once it is lifted the water runs
/// under it and on (0.203 m, past the plate's far face at 0.10 m, at 0.25 s).
#[test]
fn a_gate_holds_the_column_then_lifts_in_3d() {
    let (l0, width, height, depth) = (0.01, 0.06, 0.12, 0.03);
    let tank = [0.24, 0.16, depth];
    let layers = TankLayers::filling(2, 3.1 * l0, l0);
    let out = (layers.total() as f64 + 1.0) * l0;
    let mut p = params_3d(l0, 5e-4, [-out; 3], [tank[0] + out, 0.5, depth + out]);
    p.source = mps_nostd::PpeSource::mixed(0.01);
    p.gradient_correction = true;
    p.motions[0] = Some(mps_nostd::Motion {
        start: 0.1,
        end: 0.3,
        velocity: [0.0, 1.5],
        after: mps_nostd::AfterMotion::Hold,
    });
    let plate = 4.0 * l0;
    let (gate, gate_size) = ([width, 0.0, 0.0], [plate, height + l0, depth]);
    // The case's particles, the gate's last (`moving`).
    let build = move |sink: &mut dyn FnMut(Kind, [f64; 3], bool) -> Result<(), Error>| {
        let mut still = |k, r| sink(k, r, false);
        boxes::dam_break([width, height, depth], tank, l0, layers, &mut still)?;
        boxes::block(Kind::Wall, gate, gate_size, l0, &mut |k, r| {
            sink(k, r, true)
        })
    };
    let mut n = 0;
    build(&mut |_, _, _| {
        n += 1;
        Ok(())
    })
    .unwrap();
    let cap = Capacity::for_particles(n, &p);
    let (mut fa, mut ua) = arenas(&cap);
    let mut s = Solver::<3>::new(p, cap, &mut fa, &mut ua).unwrap();
    build(&mut |k, r, moving| {
        if moving {
            s.add_in_motion_at(k, r, 0)
        } else {
            s.add_at(k, r, [0.0; 3])
        }
    })
    .unwrap();
    s.prepare().unwrap();
    let furthest = |s: &Solver<3>| {
        (0..s.len())
            .filter(|&i| s.kind(i) == Kind::Fluid)
            .map(|i| s.x()[i])
            .fold(f64::MIN, f64::max)
    };
    while s.time() < 0.1 {
        s.step().unwrap();
        assert!(
            furthest(&s) < width,
            "t = {}: water past the closed gate",
            s.time()
        );
    }
    let v2: f64 = (0..s.len())
        .filter(|&i| s.kind(i) == Kind::Fluid)
        .map(|i| s.u()[i].powi(2) + s.v()[i].powi(2) + s.w()[i].powi(2))
        .sum();
    let n_fluid = (0..s.len()).filter(|&i| s.kind(i) == Kind::Fluid).count();
    let vrms = (v2 / n_fluid as f64).sqrt() / (9.81 * height).sqrt();
    while s.time() < 0.25 {
        s.step().unwrap();
    }
    let front = furthest(&s);
    eprintln!(
        "3D gate: rms speed {vrms:.4} sqrt(g H) at the lift; furthest water {front:.3} m at 0.25 s"
    );
    assert!(vrms < 0.05, "the held column moves at {vrms} sqrt(g H)");
    assert!(
        front > width + plate + 2.0 * l0,
        "the water did not pass the lifted gate: {front}"
    );
    assert_eq!(s.retired(), 0);
}

/// What the escape check says of one fluid particle at `at` in the 3D case `case`.
fn escape_of(case: &Case, at: [f64; 3]) -> Option<String> {
    let p = case.params();
    let cap = mps_nostd::Capacity::for_particles(1, &p);
    let (mut fa, mut ua) = (vec![0.0; cap.f64_words()], vec![0; cap.index_words()]);
    let mut s = mps_nostd::Solver::<3>::new(p, cap, &mut fa, &mut ua).unwrap();
    s.add_at(Kind::Fluid, at, [0.0; 3]).unwrap();
    mps_host::measure::census::escaped(&s, case)
}

/// A fluid particle inside a wall (below the rim, more than a spacing past the inner
/// face) went through it; one outside the walls' outer faces came over the rim and is
/// left to fly on.
#[test]
fn a_particle_inside_a_wall_escaped_one_past_its_outer_face_came_over_the_rim() {
    let case = resting_water_3d(0.0, 0.01);
    let l0 = case.geometry.l0;
    let outer = case.layers().total() as f64 * l0;
    let (w, d) = (case.geometry.tank_width, case.tank_depth_on_lattice());
    let named = |at: [f64; 3]| escape_of(&case, at).unwrap_or_default();
    assert!(named([w + 1.5 * l0, 0.1, 0.05]).contains("far wall"));
    assert!(named([0.1, 0.1, -1.5 * l0]).contains("side wall"));
    assert!(named([0.1, 0.1, d + 1.5 * l0]).contains("side wall"));
    assert!(named([0.1, -1.5 * l0, 0.05]).contains("floor"));
    assert!(named([-1.5 * l0, 0.1, 0.05]).contains("back wall"));
    for outside in [
        [w + outer + 0.5 * l0, 0.1, 0.05],
        [0.1, 0.1, -outer - 0.5 * l0],
        [0.1, 0.1, d + outer + 0.5 * l0],
        [-outer - 0.5 * l0, 0.1, 0.05],
        [0.1, 0.1, 0.5 * l0],
    ] {
        assert_eq!(escape_of(&case, outside), None, "at {outside:?}");
    }
}
