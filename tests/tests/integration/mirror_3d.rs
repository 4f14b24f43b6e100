//! Mirror planes across the depth in 3D (`geometry.side_walls = "mirror"`, eq. 16 on
//! the planes z = 0 and z = depth): still water between them rests hydrostatic and
//! the same at every z; nothing crosses them; the same bits on any number of threads
//! and through a checkpoint;
//! a box across the depth between them carries the water above it; a half tank with a
//! plane of symmetry (`"symmetry"`) runs as the whole; the key refused in 2D, beside a
//! gate, under a wall probe on a plane and for a gauge whose column reaches past both
//! planes.

use crate::three_d_cases::tail_mean;
use mps_host::case::Case;
use mps_host::output::read_snapshot;
use mps_host::run::{run, RunOptions};
use mps_nostd::Kind;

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
