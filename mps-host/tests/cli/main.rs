//! The real `mps` binary on bad case files: a non-zero exit, the key named on stderr,
//! and no panic; kill and resume; and, in [`hostile`], the defects a hostile user found.

mod hostile;
mod outputs;
mod runs_own;

use std::path::PathBuf;
use std::process::Command;

fn bad_case(stem: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../tests/bad_cases")
        .join(format!("{stem}.toml"))
}

fn check_refused(stem: &str, key: &str) {
    let out = Command::new(env!("CARGO_BIN_EXE_mps"))
        .arg("check")
        .arg(bad_case(stem))
        .output()
        .expect("running mps");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{stem}: exit status {}", out.status);
    assert_eq!(
        out.status.code(),
        Some(2),
        "{stem}: {stderr} (2: bad input)"
    );
    assert!(
        stderr.contains(key),
        "{stem}: stderr does not name `{key}`: {stderr}"
    );
    assert!(stderr.starts_with("error: "), "{stem}: {stderr}");
    assert!(
        !stderr.contains("panicked") && !stderr.contains("RUST_BACKTRACE"),
        "{stem}: {stderr}"
    );
    assert!(out.stdout.is_empty(), "{stem}: printed {:?}", out.stdout);
}

#[test]
fn check_refuses_beta_above_one() {
    check_refused("beta_above_one", "model.beta");
}

#[test]
fn check_refuses_a_column_outside_the_tank() {
    check_refused("column_outside_tank", "geometry.columns[0].x");
}

#[test]
fn check_refuses_a_syntax_error() {
    check_refused("syntax_error", "line 2");
}

#[test]
fn run_refuses_a_bad_case_before_writing_anything() {
    let dir = std::env::temp_dir().join(format!("mps-cli-test-{}", std::process::id()));
    let out = Command::new(env!("CARGO_BIN_EXE_mps"))
        .args(["run", "--quiet", "--out"])
        .arg(&dir)
        .arg(bad_case("tiny_l0"))
        .output()
        .expect("running mps");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(stderr.contains("geometry.l0"), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(!dir.exists(), "output folder created for a refused case");
}

#[test]
fn export_prof_and_plot_work_on_a_short_run() {
    let dir = std::env::temp_dir().join(format!("mps-cli-run-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let case = dir.with_extension("toml");
    let text = mps_host::case::BUNDLED[0]
        .1
        .replace("end = 0.28", "end = 0.002")
        .replace("output_interval = 0.004", "output_interval = 0.001")
        .replace("snapshot_interval = 0.04", "snapshot_interval = 0.001");
    std::fs::write(&case, text).unwrap();
    let mps = env!("CARGO_BIN_EXE_mps");
    let ok = |args: &[&std::ffi::OsStr]| {
        let out = Command::new(mps).args(args).output().expect("running mps");
        assert!(
            out.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    };
    ok(&[
        "run".as_ref(),
        "--quiet".as_ref(),
        "--out".as_ref(),
        dir.as_os_str(),
        case.as_os_str(),
    ]);
    for f in [
        "particles_000000.vtu",
        "particles_000004.vtu",
        "particles_000008.vtu",
        "particles.pvd",
    ] {
        assert!(dir.join(f).is_file(), "{f} missing");
    }
    let pvd = std::fs::read_to_string(dir.join("particles.pvd")).unwrap();
    assert_eq!(pvd.matches("<DataSet").count(), 3, "{pvd}");
    let prof = dir.join("p.prof");
    ok(&[
        "export-prof".as_ref(),
        dir.join("particles_000008.csv").as_os_str(),
        prof.as_os_str(),
    ]);
    let p = mps_host::output::prof::read(&prof).unwrap();
    assert!((p.time - 0.002).abs() < 1e-12, "{}", p.time);
    assert_eq!(p.particles.len(), 3032);
    ok(&[
        "plot".as_ref(),
        dir.as_os_str(),
        "--times".as_ref(),
        "0.001".as_ref(),
    ]);
    for f in ["front.png", "height.png", "particles_000004.png"] {
        assert!(dir.join(f).is_file(), "{f} missing");
    }
    std::fs::remove_dir_all(&dir).unwrap();
    std::fs::remove_file(&case).unwrap();
}

/// A coarse dam break (632 particles, 600 steps of 0.5 ms), about a second per run.
const COARSE: &str = r#"
name = "coarse"
[geometry]
l0 = 0.01
tank_width = 0.4
tank_height = 0.3
[[geometry.columns]]
x = 0.0
y = 0.0
width = 0.1
height = 0.2
[time]
dt = 5e-4
end = 0.3
output_interval = 0.005
snapshot_interval = 0.05
[[probe]]
name = "far"
x = 0.4
y = 0.03
radius = 0.02
[[wall_load]]
name = "far_wall"
x0 = 0.4
y0 = 0.0
x1 = 0.4
y1 = 0.3
"#;

/// A fresh folder under the temp dir for test `name`, with the coarse case written in
/// it as `case.toml` (with `edit` applied).
fn scratch(name: &str, edit: impl Fn(&str) -> String) -> (PathBuf, PathBuf) {
    let dir = std::env::temp_dir().join(format!("mps-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let case = dir.join("case.toml");
    std::fs::write(&case, edit(COARSE)).unwrap();
    (dir, case)
}

fn mps(args: &[&std::ffi::OsStr]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_mps"))
        .args(args)
        .output()
        .expect("running mps")
}

fn summary(dir: &std::path::Path) -> String {
    std::fs::read_to_string(dir.join("summary.json")).unwrap()
}

fn digest_of(summary: &str) -> String {
    let start = summary.find("\"digest\": \"").expect("digest in summary") + 11;
    summary[start..start + 16].to_string()
}

#[test]
fn a_killed_run_resumes_to_the_uninterrupted_digest_and_outputs() {
    let (dir, case) = scratch("resume", str::to_string);
    let (a, b) = (dir.join("a"), dir.join("b"));
    let run_args = |out: &PathBuf| -> Vec<std::ffi::OsString> {
        [
            "run",
            "--quiet",
            "--checkpoint-every",
            "50",
            "--digest-every",
            "10",
            "--out",
        ]
        .iter()
        .map(Into::into)
        .chain([out.into(), case.clone().into()])
        .collect()
    };
    let whole = Command::new(env!("CARGO_BIN_EXE_mps"))
        .args(run_args(&a))
        .output()
        .unwrap();
    assert!(
        whole.status.success(),
        "{}",
        String::from_utf8_lossy(&whole.stderr)
    );

    // The same run, killed once its checkpoint of step 150 exists.
    let mut child = Command::new(env!("CARGO_BIN_EXE_mps"))
        .args(run_args(&b))
        .spawn()
        .unwrap();
    let started = std::time::Instant::now();
    while !b.join("checkpoint_000150.bin").exists() {
        assert!(started.elapsed().as_secs() < 60, "no checkpoint after 60 s");
        if let Some(status) = child.try_wait().unwrap() {
            panic!("run ended ({status}) before it could be killed");
        }
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(
        !b.join("summary.json").exists(),
        "the run finished before the kill: nothing was interrupted"
    );
    let front_a = std::fs::read_to_string(a.join("front.csv")).unwrap();
    let front_b = std::fs::read_to_string(b.join("front.csv")).unwrap();
    assert!(
        front_b.len() < front_a.len(),
        "killed run wrote the whole front"
    );
    // The rows written before the kill are whole rows of the uninterrupted run.
    assert!(front_b.ends_with('\n') && front_a.starts_with(&front_b));
    // A crash in the middle of a row and of an atomic write, for resume to clean up.
    let mut f = std::fs::OpenOptions::new()
        .append(true)
        .open(b.join("front.csv"))
        .unwrap();
    std::io::Write::write_all(&mut f, b"0.987,torn").unwrap();
    std::fs::write(b.join("particles_999999.csv.mps-tmp"), "half").unwrap();
    // Not mps's: resume must leave it.
    std::fs::write(b.join("notes.tmp"), "mine").unwrap();

    let out = mps(&["resume".as_ref(), b.as_os_str()]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let (sa, sb) = (summary(&a), summary(&b));
    let digest = digest_of(&sa);
    assert_eq!(digest_of(&sb), digest, "resumed digest differs");
    assert!(stdout.contains(&format!("digest {digest}")), "{stdout}");
    assert!(sb.contains("\"resumed_from_step\": "), "{sb}");
    assert!(sb.contains("\"steps\": 600"), "{sb}");
    for f in [
        "front.csv",
        "digests.csv",
        "particles.pvd",
        "particles_000300.csv",
        "particles_000600.vtu",
    ] {
        assert_eq!(
            std::fs::read(a.join(f)).unwrap(),
            std::fs::read(b.join(f)).unwrap(),
            "{f} differs after resume"
        );
    }
    assert!(!b.join("particles_999999.csv.mps-tmp").exists());
    assert!(
        b.join("notes.tmp").exists(),
        "resume deleted a file it does not own"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn resume_refuses_a_folder_without_checkpoints() {
    let (dir, _) = scratch("resume-none", str::to_string);
    let out = mps(&["resume".as_ref(), dir.as_os_str()]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("no checkpoint_*.bin"), "{stderr}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_run_starts_from_an_exported_prof_file_particle_by_particle() {
    let (dir, case) = scratch("prof", |c| c.replace("end = 0.3", "end = 0.05"));
    let first = dir.join("first");
    let out = mps(&[
        "run".as_ref(),
        "--quiet".as_ref(),
        "--out".as_ref(),
        first.as_os_str(),
        case.as_os_str(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let snap = first.join("particles_000100.csv");
    let prof = dir.join("start.prof");
    let out = mps(&["export-prof".as_ref(), snap.as_os_str(), prof.as_os_str()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // A case file naming the .prof relative to itself, run from another folder.
    let case2 = dir.join("from_prof.toml");
    std::fs::write(
        &case2,
        COARSE
            .replace(
                "tank_height = 0.3",
                "tank_height = 0.3\ninitial = \"start.prof\"",
            )
            .replace("end = 0.3", "end = 0.01"),
    )
    .unwrap();
    let second = dir.join("second");
    let out = Command::new(env!("CARGO_BIN_EXE_mps"))
        .current_dir(std::env::temp_dir())
        .args(["run", "--quiet", "--out"])
        .arg(&second)
        .arg(&case2)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let a = mps_host::output::snapshot::Snapshot::read_csv(&snap).unwrap();
    let b = mps_host::output::snapshot::Snapshot::read_csv(&second.join("particles_000000.csv"))
        .unwrap();
    assert_eq!(a.len(), 632);
    assert_eq!(a.kind, b.kind);
    assert_eq!(a.x, b.x, "positions");
    assert_eq!(a.y, b.y);
    assert_eq!(a.u, b.u, "velocities");
    assert_eq!(a.v, b.v);
    assert!(a.u.iter().any(|&u| u != 0.0), "the source state was moving");
    let s = summary(&second);
    assert!(s.contains("\"status\": \"completed\""), "{s}");
    assert!(s.contains("start.prof"), "{s}");
    // The same start through --initial, from a case without the key.
    let third = dir.join("third");
    let out = mps(&[
        "run".as_ref(),
        "--quiet".as_ref(),
        "--end-time".as_ref(),
        "0.01".as_ref(),
        "--initial".as_ref(),
        prof.as_os_str(),
        "--out".as_ref(),
        third.as_os_str(),
        case.as_os_str(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(digest_of(&summary(&third)), digest_of(&s));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Runs the coarse case edited by `edit`, expecting a failure whose message and
/// `summary.json` status contain every one of `needles`.
fn check_failure(name: &str, edit: impl Fn(&str) -> String, needles: &[&str]) {
    let (dir, case) = scratch(name, edit);
    let out_dir = dir.join("out");
    let out = mps(&[
        "run".as_ref(),
        "--quiet".as_ref(),
        "--out".as_ref(),
        out_dir.as_os_str(),
        case.as_os_str(),
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(
        out.status.code(),
        Some(3),
        "{name}: {stderr} (3: the run failed)"
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
    let s = summary(&out_dir);
    assert!(s.contains("\"status\": \"failed: "), "{s}");
    for n in needles {
        assert!(stderr.contains(n), "{name}: stderr lacks `{n}`: {stderr}");
        assert!(s.contains(n), "{name}: summary lacks `{n}`: {s}");
    }
    assert!(out_dir.join("front.csv").is_file());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn cg_hitting_its_cap_stops_the_run_naming_step_time_and_particle() {
    check_failure(
        "cg-cap",
        |c| format!("{c}[solver]\ncg_max_iterations = 2\n"),
        &[
            "conjugate gradient did not converge at step 0",
            "after 2 iterations",
            "largest residual at particle ",
            "t = 0.000000 s",
        ],
    );
}

#[test]
fn a_time_step_beyond_the_courant_limit_stops_the_run_naming_the_particle() {
    check_failure(
        "courant",
        |c| c.replace("dt = 5e-4", "dt = 4e-3"),
        &[
            "Courant number ",
            "of particle ",
            "exceeds the limit 0.2 at step ",
            "t = 0.0",
        ],
    );
}
#[test]
fn zhou_run_writes_probes_csv_and_compare_zhou_refuses_a_short_run() {
    let dir = std::env::temp_dir().join(format!("mps-cli-zhou-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let mps = env!("CARGO_BIN_EXE_mps");
    let out = Command::new(mps)
        .args([
            "run",
            "zhou_1999",
            "--quiet",
            "--l0",
            "0.04",
            "--end-time",
            "0.04",
        ])
        .arg("--out")
        .arg(&dir)
        .output()
        .expect("running mps");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let s = mps_host::measure::monitor::Samples::read(&dir.join("probes.csv")).unwrap();
    // Units in the header; the columns are found by their names without them too.
    assert_eq!(
        s.columns,
        [
            "t_s",
            "p_P2_Pa",
            "p_P2_shifted_Pa",
            "p_P584_Pa",
            "p_P584_shifted_Pa",
            "F_downstream_N_per_m",
            "I_downstream_N_s_per_m",
            "F_under_P2_N_per_m",
            "I_under_P2_N_s_per_m",
            "F_upstream_N_per_m",
            "I_upstream_N_s_per_m",
            "Mx_fluid_N_s_per_m",
            "My_fluid_N_s_per_m",
            "h_H1_m",
            "h_H2_m",
            "hbed_H1_m",
            "hbed_H2_m"
        ]
    );
    assert_eq!(s.column("p_P2"), s.column("p_P2_Pa"));
    assert!(s.column("p_P2").is_some());
    let summary = std::fs::read_to_string(dir.join("summary.json")).unwrap();
    let steps = summary
        .split("\"steps\": ")
        .nth(1)
        .and_then(|r| r.split(',').next())
        .and_then(|v| v.trim().parse::<usize>().ok())
        .unwrap();
    assert_eq!(s.rows.len(), steps + 1, "one row per step plus t = 0");
    // The front has not arrived: P2 never rose, so the comparison is refused by name.
    let out = Command::new(mps)
        .arg("compare-zhou")
        .arg(&dir)
        .output()
        .expect("running mps");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("never reaches"), "{stderr}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `mps export-core` writes the core's parameters and the prepared particles of a case
/// (what tools/replay runs), and refuses to write over files already there.
#[test]
fn export_core_writes_the_start_and_never_over_an_earlier_one() {
    let (dir, case) = scratch("export_core", |c| c.to_string());
    let out_dir = dir.join("core");
    let args = [
        "export-core".as_ref(),
        case.as_os_str(),
        out_dir.as_os_str(),
    ];
    let first = mps(&args);
    assert!(
        first.status.success(),
        "{}",
        String::from_utf8_lossy(&first.stderr)
    );
    let json = std::fs::read_to_string(out_dir.join("core.json")).unwrap();
    assert!(
        json.contains("\"params\"") && json.contains("\"start_digest\""),
        "{json}"
    );
    let csv = std::fs::read_to_string(out_dir.join("particles.csv")).unwrap();
    assert_eq!(csv.lines().next(), Some("kind,x,y,z,u,v,w"));
    assert!(csv.lines().count() > 100, "{} rows", csv.lines().count());
    let again = mps(&args);
    assert!(!again.status.success());
    let err = String::from_utf8_lossy(&again.stderr);
    assert!(err.contains("core.json exists"), "{err}");
    assert_eq!(
        std::fs::read_to_string(out_dir.join("core.json")).unwrap(),
        json
    );
}
