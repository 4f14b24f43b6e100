//! 3D case files (`geometry.tank_depth`): still water on a box read by the 3D probes,
//! gauges and wall loads; the outputs' third coordinate; threads and a resumed run to
//! the same bits; the keys of one dimension refused in the other; the bundled
//! `dam_break_dry_3d` against Koshizuka & Oka and the 2D run; `kleefsman_2005` at its
//! start.

use mps_host::case::Case;
use mps_host::output::read_snapshot;
use mps_host::output::vtu_read::read_vtu;
use mps_host::reference::front::compare_front;
use mps_host::reference::interpolate;
use mps_host::run::{run, FrontRow, RunOptions};
use mps_nostd::Kind;

/// Still water 0.15 m deep filling a tank 0.2 m x 0.1 m across (l0 = 0.01), over a box
/// 0.06 m long, 0.05 m high and 0.04 m across in its middle; settled `settle` s, then
/// left alone for `free` s. Wall probes on the box's top and the back wall, gauges over
/// the box and beside it, the load on the far wall and on the box.
pub(crate) fn resting_water_3d(settle: f64, free: f64) -> Case {
    let text = format!(
        r#"
name = "resting_3d"
[geometry]
l0 = 0.01
tank_width = 0.2
tank_height = 0.25
tank_depth = 0.1
[[geometry.columns]]
x = 0.0
y = 0.0
width = 0.2
height = 0.15
[[geometry.obstacles]]
x = 0.06
y = 0.0
width = 0.06
height = 0.05
z = 0.03
depth = 0.04
[model]
re_large = 3.1
wall = "free-slip"
[solver]
preconditioner = "jacobi"
[time]
dt = 1.0e-3
end = {free}
settle = {settle}
output_interval = 0.01
snapshot_interval = {free}
[[probe]]
name = "top"
x = 0.09
y = 0.05
z = 0.05
radius = 0.015
on = "wall"
[[probe]]
name = "back"
x = 0.0
y = 0.05
z = 0.05
radius = 0.015
on = "wall"
[[probe]]
name = "side"
x = 0.16
y = 0.05
z = 0.0
radius = 0.015
on = "wall"
[[probe]]
name = "end"
x = 0.09
y = 0.025
z = 0.03
radius = 0.015
on = "wall"
[[gauge]]
name = "over"
x = 0.09
z = 0.05
[[gauge]]
name = "beside"
x = 0.16
z = 0.05
[[wall_load]]
name = "far"
x0 = 0.2
y0 = 0.0
x1 = 0.2
y1 = 0.15
[[solid_load]]
name = "box"
solid = "geometry.obstacles[0]"
"#
    );
    Case::from_toml(&text).unwrap()
}

/// The mean of `column` over the samples after `from` s.
pub(crate) fn tail_mean(p: &mps_host::measure::monitor::Samples, column: &str, from: f64) -> f64 {
    let (t, v) = (p.column("t").unwrap(), p.column(column).unwrap());
    let tail: Vec<f64> = (0..t.len())
        .filter(|&k| t[k] > from)
        .map(|k| v[k])
        .collect();
    tail.iter().sum::<f64>() / tail.len() as f64
}

#[test]
fn still_water_in_3d_rests_hydrostatic_and_the_3d_sensors_read_it() {
    let (settle, free) = (0.2, 0.1);
    let case = resting_water_3d(settle, free);
    assert_eq!(case.dimension(), 3);
    let (out, dir) = crate::run_into_temp(&case, free, "3d-rest");
    let at_release = out.front.iter().rfind(|r| r.t_star <= 0.0).unwrap();
    eprintln!("3D resting water at the release: {at_release:?}");
    assert!(at_release.u_rms < 0.01, "{at_release:?}");
    let p = out.probes.unwrap();
    let from = settle + free - 0.05;
    let (rho_g, h) = (1000.0 * 9.81, 0.15);
    let top = tail_mean(&p, "p_top", from);
    let back = tail_mean(&p, "p_back", from);
    let far = tail_mean(&p, "F_far", from);
    let (over, beside) = (
        tail_mean(&p, "h_over", from),
        tail_mean(&p, "h_beside", from),
    );
    eprintln!("box top {top:.1} Pa, back wall {back:.1} Pa, far wall {far:.2} N/m, depths {over:.4} / {beside:.4} m");
    // The first layer of wall particles lies l0/2 behind the face.
    let top_exact = rho_g * (h - 0.045);
    assert!(
        (top / top_exact - 1.0).abs() < 0.05,
        "box top {top} vs {top_exact}"
    );
    let back_exact = rho_g * (h - 0.05);
    assert!(
        (back / back_exact - 1.0).abs() < 0.05,
        "back {back} vs {back_exact}"
    );
    // Faces across z: the side wall z = 0, and the box's end at z = 0.03.
    let side = tail_mean(&p, "p_side", from);
    let end = tail_mean(&p, "p_end", from);
    eprintln!("side wall {side:.1} Pa, box end {end:.1} Pa");
    assert!((side / back_exact - 1.0).abs() < 0.05, "side {side}");
    let end_exact = rho_g * (h - 0.025);
    assert!(
        (end / end_exact - 1.0).abs() < 0.05,
        "box end {end} vs {end_exact}"
    );
    // rho g h^2 / 2 per metre across the tank.
    let far_exact = rho_g * h * h / 2.0;
    assert!(
        (far / far_exact - 1.0).abs() < 0.05,
        "far wall {far} vs {far_exact}"
    );
    assert!((over - (h - 0.05)).abs() < 0.01, "over the box {over}");
    // The box carries the water over its top; its sides cancel, its bottom is on the
    // floor. Within 5 % (its first wall layer reads half a spacing deeper).
    let f = ["Fx_box", "Fy_box", "Fz_box"].map(|c| tail_mean(&p, c, from));
    let top_load = -rho_g * (h - 0.05) * 0.06 * 0.04;
    eprintln!("box load {f:?} N against (0, {top_load:.2}, 0)");
    assert!((f[1] / top_load - 1.0).abs() < 0.05, "box y {f:?}");
    assert!(
        f[0].abs() < 0.02 * top_load.abs() && f[2].abs() < 0.02 * top_load.abs(),
        "{f:?}"
    );
    assert!((beside - h).abs() < 0.01, "beside the box {beside}");
    // The snapshots carry z: nothing entered the box, the VTU points are 3D.
    let last = |ext: &str| {
        std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|q| q.extension().is_some_and(|e| e == ext))
            .filter(|q| {
                q.file_name()
                    .unwrap()
                    .to_string_lossy()
                    .starts_with("particles_")
            })
            .max()
            .unwrap()
    };
    let snap = read_snapshot(&last("csv")).unwrap();
    let vtu = read_vtu(&last("vtu")).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    assert_eq!(snap.z.len(), snap.len());
    assert_eq!(vtu.z, snap.z);
    for i in 0..snap.len() {
        let (x, y, z) = (snap.x[i], snap.y[i], snap.z[i]);
        let inside = x > 0.065 && x < 0.115 && y < 0.045 && z > 0.035 && z < 0.065;
        assert!(
            !(snap.kind[i] == Kind::Fluid && inside),
            "fluid particle {i} at ({x}, {y}, {z}) is inside the box"
        );
    }
    assert_eq!(out.summary.retired, 0);
}

#[test]
fn a_3d_run_gives_the_same_bits_on_two_threads_and_when_resumed() {
    let case = resting_water_3d(0.0, 0.02);
    let one = run(&case, &RunOptions::quiet(0.02)).unwrap();
    let mut opts = RunOptions::quiet(0.02);
    opts.threads = Some(2);
    let two = run(&case, &opts).unwrap();
    assert_eq!(one.summary.digest, two.summary.digest);
    let dir = std::env::temp_dir().join(format!("mps-3d-resume-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let mut opts = RunOptions::quiet(0.02);
    opts.out = Some(dir.clone());
    opts.checkpoint_every = Some(10);
    let whole = run(&case, &opts).unwrap();
    assert_eq!(whole.summary.digest, one.summary.digest);
    std::fs::remove_file(dir.join("checkpoint_000020.bin")).unwrap();
    let resumed = mps_host::run::resume(
        &dir,
        &mps_host::run::ResumeOptions {
            quiet: true,
            ..Default::default()
        },
    )
    .unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    assert_eq!(resumed.summary.resumed_from_step, Some(10));
    assert_eq!(resumed.summary.digest, one.summary.digest);
}

/// The message of the case `text` with `edit` applied, which must be refused.
fn refusal(case: &str, sets: &[&str]) -> String {
    let text = Case::load(case)
        .map(|c| toml::to_string(&c).unwrap())
        .unwrap();
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    match Case::from_toml_with(&text, &sets) {
        Ok(_) => panic!("{case} with {sets:?} was accepted"),
        Err(e) => format!("{e:#}"),
    }
}

#[test]
fn keys_of_one_dimension_are_refused_in_the_other_naming_the_key() {
    let text = toml::to_string(&resting_water_3d(0.0, 0.01)).unwrap();
    let flat = text.replace("tank_depth = 0.1\n", "");
    let e = format!("{:#}", Case::from_toml(&flat).unwrap_err());
    assert!(e.contains("`geometry.obstacles[0].z` is a 3D key"), "{e}");
    for (set, key) in [
        ("model.boundary=mirror", "model.boundary"),
        ("model.wall_pressure=extrapolated", "model.wall_pressure"),
    ] {
        let e = refusal("dam_break_dry_3d", &[set]);
        assert!(e.contains(&format!("`{key}` is 2D only")), "{e}");
    }
    let e = refusal("dam_break_dry_3d", &["geometry.tank_depth=0.005"]);
    assert!(e.contains("geometry.tank_depth / l0"), "{e}");
    let e = refusal("kleefsman_2005", &["geometry.tank_depth=0.5"]);
    assert!(
        e.contains("geometry.columns[0].depth") || e.contains("geometry.obstacles[0]"),
        "{e}"
    );
    // A gauge without z, and two boxes that overlap in 3D; boxes apart in z are fine
    // even where their 2D outlines overlap.
    let no_z = text.replace(
        "name = \"over\"\nx = 0.09\nz = 0.05\n",
        "name = \"over\"\nx = 0.09\n",
    );
    let e = format!("{:#}", Case::from_toml(&no_z).unwrap_err());
    assert!(e.contains("`gauge[0].z` is missing"), "{e}");
    let second = |z: f64| {
        format!(
            "{text}\n[[geometry.obstacles]]\nx = 0.08\ny = 0.0\nwidth = 0.02\nheight = 0.02\nz = {z}\ndepth = 0.02\n"
        )
    };
    let e = format!("{:#}", Case::from_toml(&second(0.04)).unwrap_err());
    assert!(e.contains("overlap"), "{e}");
    assert!(Case::from_toml(&second(0.075)).is_ok());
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

#[test]
fn spheric_test_2_in_3d_starts_with_the_measured_water() {
    let case = Case::load("kleefsman_2005").unwrap();
    let counts = case.counts();
    assert_eq!(
        counts.fluid,
        38 * 17 * 31,
        "the column fills 38 x 17 x 31 nodes"
    );
    let ap = mps_host::reference::applies::Applicable::of(Some(&case));
    assert!(ap.kleefsman.is_ok(), "{:?}", ap.kleefsman);
    let out = run(&case, &RunOptions::quiet(case.time.dt)).unwrap();
    assert!(out.error.is_none(), "{:?}", out.error);
    let p = out.probes.unwrap();
    let at0 = |g: &str| p.column(&format!("h_{g}")).unwrap()[0];
    eprintln!(
        "H1-H4 at t = 0: {} {} {} {}",
        at0("H1"),
        at0("H2"),
        at0("H3"),
        at0("H4")
    );
    for g in ["H1", "H2", "H3"] {
        assert_eq!(at0(g), 0.0, "{g} starts dry");
    }
    assert!((at0("H4") - 0.55).abs() < 0.01, "H4 = {}", at0("H4"));
}

/// What the escape check says of one fluid particle at `at` in the 3D case `case`.
fn escape_of(case: &Case, at: [f64; 3]) -> Option<String> {
    let p = case.params();
    let cap = mps_nostd::Capacity::for_particles(1, &p);
    let (mut fa, mut ua) = (vec![0.0; cap.f64_words()], vec![0; cap.u32_words()]);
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
