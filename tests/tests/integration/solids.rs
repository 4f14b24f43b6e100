//! Solid bodies in the tank (`geometry.obstacles`, `geometry.polygons`): the particles
//! they become, still water resting on them with hydrostatic pressure and nothing
//! getting inside, and the bundled SPHERIC Test 2 section against the measured heights.

use mps_host::case::Case;
use mps_host::output::read_snapshot;
use mps_host::reference::kleefsman;
use mps_host::run::{run, RunOptions};
use mps_nostd::Kind;

/// Still water 0.2 m deep across a tank 0.4 m long over a box (0.06 m) and a slope
/// (0.08 m over 0.15 m), l0 = 0.01, settled 0.3 s, then left alone for `free` s; a
/// wall probe on the box's top face, a gauge over it and the loads on both solids.
fn resting_water(free: f64) -> Case {
    let text = format!(
        r#"
name = "resting"
[geometry]
l0 = 0.01
tank_width = 0.4
tank_height = 0.3
[[geometry.columns]]
x = 0.0
y = 0.0
width = 0.4
height = 0.2
[[geometry.obstacles]]
x = 0.1
y = 0.0
width = 0.06
height = 0.06
[[geometry.polygons]]
points = [[0.25, 0.0], [0.4, 0.0], [0.4, 0.08]]
[model]
source = "mixed"
gradient_correction = true
[time]
dt = 1.0e-3
end = {free}
settle = 0.3
output_interval = 0.01
snapshot_interval = {free}
[[probe]]
name = "top"
x = 0.13
y = 0.06
radius = 0.02
on = "wall"
[[gauge]]
name = "over"
x = 0.13
[[solid_load]]
name = "box"
solid = "geometry.obstacles[0]"
[[solid_load]]
name = "slope"
solid = "geometry.polygons[0]"
"#
    );
    Case::from_toml(&text).unwrap()
}

/// Whether `(x, y)` lies more than `margin` inside the box or under the slope of
/// [`resting_water`].
fn inside_solid(x: f64, y: f64, margin: f64) -> bool {
    let in_box = x > 0.1 + margin && x < 0.16 - margin && y < 0.06 - margin;
    let under_slope = x > 0.25 && y < 0.08 * (x - 0.25) / 0.15 - margin;
    in_box || under_slope
}

#[test]
fn solids_become_wall_and_dummy_particles_and_the_water_leaves_them_empty() {
    let case = resting_water(0.1);
    let parts = case.particles().unwrap();
    mps_host::case::particles::refuse_stacked(&parts, 0.01).unwrap();
    let solid = |k: Kind| k == Kind::Wall || k == Kind::Dummy;
    for p in &parts {
        let interior = p.x > 0.0 && p.x < 0.4 && p.y > 0.0;
        if p.kind == Kind::Fluid {
            assert!(!inside_solid(p.x, p.y, 0.0), "fluid at ({}, {})", p.x, p.y);
        } else if interior {
            assert!(solid(p.kind) && inside_solid(p.x, p.y, 0.0), "{p:?}");
        }
    }
    // The box is 6 x 6 nodes: walls within two nodes of its three open faces (6 x 2 on
    // top, 2 x 4 on each side), dummies in the 2 x 4 core.
    let in_box = |k: Kind| {
        parts
            .iter()
            .filter(|p| p.kind == k && p.x > 0.1 && p.x < 0.16 && p.y > 0.0)
            .count()
    };
    assert_eq!((in_box(Kind::Wall), in_box(Kind::Dummy)), (28, 8));
    let fluid = parts.iter().filter(|p| p.kind == Kind::Fluid).count();
    assert_eq!(fluid, case.counts().fluid);
    assert!(fluid < 40 * 20 - 36, "{fluid} fluid particles");
}

#[test]
fn still_water_rests_hydrostatic_on_a_box_and_a_slope_and_never_enters_them() {
    let free = 0.3;
    let case = resting_water(free);
    let (out, dir) = crate::run_into_temp(&case, free, "solids");
    let at_release = out.front.iter().rfind(|r| r.t_star <= 0.0).unwrap();
    let last = out.front.last().unwrap();
    eprintln!("resting water: at the release {at_release:?}; at the end {last:?}");
    assert!(at_release.u_rms < 0.01, "{at_release:?}");
    // Undamped, the rest jitters at 0.014-0.021 sqrt(g H) in every scheme (docs/validation.md).
    assert!(last.u_rms < 0.03, "left alone: {last:?}");
    // The box's top face carries the water above it: rho g (h - y) at its first layer
    // of wall particles (l0/2 below the face), over the last 0.1 s.
    let probes = out.probes.unwrap();
    let (t, p) = (probes.column("t").unwrap(), probes.column("p_top").unwrap());
    let h = probes.column("h_over").unwrap();
    let tail: Vec<usize> = (0..t.len()).filter(|&k| t[k] > 0.3 + free - 0.1).collect();
    let mean = |v: &[f64]| tail.iter().map(|&k| v[k]).sum::<f64>() / tail.len() as f64;
    let expected = 1000.0 * 9.81 * (0.2 - 0.055);
    eprintln!(
        "box top: {:.1} Pa against rho g (h - y) = {expected:.1} Pa; depth over it {:.4} m",
        mean(&p),
        mean(&h)
    );
    assert!((mean(&p) / expected - 1.0).abs() < 0.05, "{} Pa", mean(&p));
    assert!(
        (mean(&h) - 0.14).abs() < 0.01,
        "{} m over the box",
        mean(&h)
    );
    // The loads per metre: the box's top carries the water over it (its sides cancel,
    // its bottom is on the floor); the slope carries the water over it down and pushes
    // the slope against the far wall with rho g (h y1 - y1^2 / 2). Held to 5 % of these
    // exact loads: the first wall layer reads the pressure up to a spacing behind a face
    // (half of one under the box's top: +3.6 %).
    let rho_g: f64 = 1000.0 * 9.81;
    let force = |c: &str| mean(&probes.column(c).unwrap());
    let (bx, by) = (force("Fx_box"), force("Fy_box"));
    let box_y = -rho_g * (0.2 - 0.06) * 0.06;
    let (sx, sy) = (force("Fx_slope"), force("Fy_slope"));
    let slope_y = -rho_g * (0.2 - 0.04) * 0.15;
    let slope_x = rho_g * (0.2 * 0.08 - 0.08 * 0.08 / 2.0);
    eprintln!(
        "box ({bx:.2}, {by:.2}) N/m against (0, {box_y:.2}); slope ({sx:.2}, {sy:.2}) against ({slope_x:.2}, {slope_y:.2})"
    );
    assert!(bx.abs() < 0.02 * box_y.abs(), "box x {bx}");
    assert!((by / box_y - 1.0).abs() < 0.05, "box y {by} vs {box_y}");
    assert!(
        (sx / slope_x - 1.0).abs() < 0.05,
        "slope x {sx} vs {slope_x}"
    );
    assert!(
        (sy / slope_y - 1.0).abs() < 0.05,
        "slope y {sy} vs {slope_y}"
    );
    let last_snapshot = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "csv"))
        .filter(|p| {
            p.file_name()
                .unwrap()
                .to_string_lossy()
                .starts_with("particles_")
        })
        .max()
        .unwrap();
    let snap = read_snapshot(&last_snapshot).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    // The slope is a staircase of nodes: water may sit in its notches, up to l0/2 below
    // the line, never deeper.
    for i in 0..snap.x.len() {
        if snap.kind[i] == Kind::Fluid {
            assert!(
                !inside_solid(snap.x[i], snap.y[i], 0.005),
                "fluid particle {i} at ({}, {}) is inside a solid",
                snap.x[i],
                snap.y[i]
            );
        }
    }
    assert_eq!(out.summary.retired, 0);
}

/// The bundled SPHERIC Test 2 section at l0 = 0.025 m to 0.6 s: the surge reaches the
/// gauges before the box (H3, H2) within 0.05 s of the measurement, and the reservoir
/// gauge H4 falls with the measured one (docs/validation.md has the bundled resolution).
#[test]
fn spheric_test_2_section_reaches_the_upstream_gauges_on_time() {
    let mut case = Case::load("kleefsman_2005_2d").unwrap();
    case.refine(0.025).unwrap();
    let out = run(&case, &RunOptions::quiet(0.6)).unwrap();
    assert!(out.error.is_none(), "{:?}", out.error);
    let gauges = kleefsman::compare(&out.probes.unwrap()).unwrap();
    eprint!("{}", kleefsman::report(&gauges));
    let g = |n: &str| gauges.iter().find(|g| g.name == n).unwrap();
    for name in ["H3", "H2"] {
        let (run, measured) = (
            g(name).arrival_run.unwrap(),
            g(name).arrival_measured.unwrap(),
        );
        assert!(
            (run - measured).abs() < 0.05,
            "{name}: {run} s vs {measured} s"
        );
    }
    let (_, err, peak) = g("H4").errors[0];
    assert!(err < 0.05 * peak, "H4: mean error {err} m of {peak} m");
}

/// A bed profile read from a CSV file next to the case (comments, unit headers, no
/// final newline), inlined into the case, hashed into the run's inputs; bad files are
/// refused naming the key and the file.
#[test]
fn a_polygon_is_read_from_a_csv_file_beside_the_case() {
    let dir = std::env::temp_dir().join(format!("mps-polygon-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let bed = "# a beach, 1 in 5\nx_m,y_m\n0.2,0.0\n0.6,0.0\n0.6,0.08";
    std::fs::write(dir.join("bed.csv"), bed).unwrap();
    let text = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../cases/dam_break_dry.toml"),
    )
    .unwrap();
    let write = |extra: &str| {
        let path = dir.join("case.toml");
        std::fs::write(&path, format!("{text}\n{extra}")).unwrap();
        Case::load(path.to_str().unwrap())
    };
    let case = write("[[geometry.polygons]]\nfile = \"bed.csv\"\n").unwrap();
    let poly = &case.geometry.polygons[0];
    assert_eq!(poly.points, [[0.2, 0.0], [0.6, 0.0], [0.6, 0.08]]);
    assert!(poly.file.is_none(), "the points are inlined");
    let inputs = mps_host::provenance::case_files(&case).unwrap();
    assert_eq!(inputs.len(), 1);
    assert_eq!(inputs[0].role, "polygon");
    assert_eq!(inputs[0].bytes, bed.len() as u64);
    let shown = toml::to_string(&case).unwrap();
    assert!(
        shown.contains("points") && !shown.contains("bed.csv"),
        "{shown}"
    );
    assert!(case.counts().wall > Case::load("dam_break_dry").unwrap().counts().wall);
    let err = |extra: &str| format!("{:#}", write(extra).unwrap_err());
    let missing = err("[[geometry.polygons]]\nfile = \"none.csv\"\n");
    assert!(
        missing.contains("geometry.polygons[0].file") && missing.contains("none.csv"),
        "{missing}"
    );
    let both = err("[[geometry.polygons]]\nfile = \"bed.csv\"\npoints = [[0.2, 0.0], [0.6, 0.0], [0.6, 0.1]]\n");
    assert!(both.contains("both `points` and `file`"), "{both}");
    std::fs::write(dir.join("bad.csv"), "x,z\n0.2,0\n0.6,0\n0.6,0.1\n").unwrap();
    let column = err("[[geometry.polygons]]\nfile = \"bad.csv\"\n");
    assert!(column.contains("no column y or y_m"), "{column}");
    let neither = err("[[geometry.polygons]]\n");
    assert!(neither.contains("has no vertices"), "{neither}");
    let _ = std::fs::remove_dir_all(&dir);
}
