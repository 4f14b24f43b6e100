//! What a run reads and what it owns: a device where a file is read is refused, a
//! checkpoint resumes only in the folder of its run, a new run never removes its own
//! inputs or a user's pictures, a resume needs no input it does not read and refuses
//! one that changed, and a folder that is not a run's is left as it was.

use super::{digest_of, mps, scratch, summary};
use std::ffi::OsStr;
use std::path::Path;
use std::process::Output;

fn run(args: &[&str]) -> Output {
    let a: Vec<&OsStr> = args.iter().map(OsStr::new).collect();
    mps(&a)
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn p(path: &Path) -> &str {
    path.to_str().unwrap()
}

/// Exit `code`, no panic, every needle on stderr.
fn failed(o: &Output, code: i32, needles: &[&str]) {
    let e = stderr(o);
    assert_eq!(o.status.code(), Some(code), "exit {:?}: {e}", o.status);
    assert!(!e.contains("panicked"), "{e}");
    for n in needles {
        assert!(e.contains(n), "stderr does not contain {n:?}: {e}");
    }
}

fn ok(o: &Output) {
    assert!(o.status.success(), "{}", stderr(o));
}

#[test]
fn a_manifest_that_is_a_device_is_refused_not_read() {
    let (dir, case) = scratch("manifest-device", |c| c.replace("end = 0.3", "end = 0.005"));
    let out = dir.join("o");
    std::fs::create_dir_all(&out).unwrap();
    std::os::unix::fs::symlink("/dev/full", out.join("mps-manifest.txt")).unwrap();
    let o = run(&["run", "--quiet", "--out", p(&out), p(&case)]);
    failed(&o, 4, &["mps-manifest.txt", "not a regular file"]);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_checkpoint_resumes_only_in_the_folder_of_its_run() {
    let edit = |c: &str| c.replace("end = 0.3", "end = 0.05");
    let (dir, case) = scratch("ck-foreign", edit);
    let (a, b) = (dir.join("a"), dir.join("b"));
    ok(&run(&[
        "run",
        "--quiet",
        "--checkpoint-every",
        "40",
        "--out",
        p(&a),
        p(&case),
    ]));
    let set = "fluid.gravity=5";
    let args = [
        "run",
        "--quiet",
        "--checkpoint-every",
        "40",
        "--set",
        set,
        "--out",
        p(&b),
    ];
    ok(&run(&[&args[..], &[p(&case)]].concat()));
    let front_b = std::fs::read(b.join("front.csv")).unwrap();
    for (_, f) in mps_host::output::checkpoint::list(&b).unwrap() {
        std::fs::remove_file(f).unwrap();
    }
    std::fs::copy(
        a.join("checkpoint_000080.bin"),
        b.join("checkpoint_000080.bin"),
    )
    .unwrap();
    let o = run(&["resume", "--quiet", p(&b)]);
    failed(&o, 2, &["another run", "case.toml", "no valid checkpoint"]);
    assert_eq!(
        std::fs::read(b.join("front.csv")).unwrap(),
        front_b,
        "b untouched"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Runs `case` for 0.05 s into `out` and exports its snapshot at step 100 as `prof`.
fn run_and_export(case: &Path, out: &Path, prof: &Path) {
    ok(&run(&["run", "--quiet", "--out", p(out), p(case)]));
    let snap = out.join("particles_000100.csv");
    ok(&run(&["export-prof", p(&snap), p(prof)]));
}

#[test]
fn a_run_keeps_its_own_inputs_and_a_users_pictures_in_its_folder() {
    let (dir, case) = scratch("keeps-inputs", |c| c.replace("end = 0.3", "end = 0.05"));
    let out = dir.join("r");
    let prof = out.join("restart.prof");
    run_and_export(&case, &out, &prof);
    let prof_bytes = std::fs::read(&prof).unwrap();
    let args = ["run", "--quiet", "--end-time", "0.01", "--out", p(&out)];
    ok(&run(
        &[&args[..], &["--initial", p(&prof), p(&case)]].concat()
    ));
    assert_eq!(
        std::fs::read(&prof).unwrap(),
        prof_bytes,
        "the .prof it read stays"
    );
    std::fs::write(out.join("mine.png"), "a user's picture").unwrap();
    ok(&run(&[
        &args[..],
        &["--force", "--initial", p(&prof), p(&case)],
    ]
    .concat()));
    assert!(prof.exists(), "an input stays with --force");
    assert!(
        out.join("mine.png").exists(),
        "a picture no manifest lists stays"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_resume_needs_no_initial_file_and_refuses_a_changed_one() {
    let (dir, case) = scratch("resume-inputs", |c| c.replace("end = 0.3", "end = 0.05"));
    let prof = dir.join("start.prof");
    run_and_export(&case, &dir.join("first"), &prof);
    let (out, moved) = (dir.join("o"), dir.join("moved.prof"));
    let args = [
        "run",
        "--quiet",
        "--checkpoint-every",
        "20",
        "--end-time",
        "0.03",
    ];
    ok(&run(&[
        &args[..],
        &["--initial", p(&prof), "--out", p(&out), p(&case)],
    ]
    .concat()));
    let digest = digest_of(&summary(&out));
    // The newest checkpoint is the end; drop it so that the resume steps.
    let list = mps_host::output::checkpoint::list(&out).unwrap();
    std::fs::remove_file(&list[0].1).unwrap();
    std::fs::rename(&prof, &moved).unwrap();
    ok(&run(&["resume", "--quiet", p(&out)]));
    assert_eq!(
        digest_of(&summary(&out)),
        digest,
        "the same run without its .prof"
    );
    let s = summary(&out);
    assert!(
        s.contains("start.prof"),
        "the input recorded with its hash: {s}"
    );
    // Changed: refused before a step, naming the file.
    let text = std::fs::read_to_string(&moved).unwrap();
    std::fs::write(&prof, text + "\n").unwrap();
    let o = run(&["resume", "--quiet", p(&out)]);
    failed(&o, 2, &["start.prof", "changed since the run started"]);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn resume_leaves_a_folder_that_is_not_a_runs_and_a_users_snapshot_names_alone() {
    let (dir, case) = scratch("resume-foreign", |c| c.replace("end = 0.3", "end = 0.05"));
    let plain = dir.join("plain");
    std::fs::create_dir_all(&plain).unwrap();
    failed(&run(&["resume", p(&plain)]), 2, &["no checkpoint"]);
    assert!(!plain.join(".mps.lock").exists(), "no lock left behind");
    let out = dir.join("o");
    ok(&run(&[
        "run",
        "--quiet",
        "--checkpoint-every",
        "40",
        "--out",
        p(&out),
        p(&case),
    ]));
    let mine = out.join("particles_000999.csv");
    std::fs::write(&mine, "a user's file of that name").unwrap();
    ok(&run(&["resume", "--quiet", p(&out)]));
    assert!(mine.exists(), "a snapshot name the run did not write stays");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_case_without_gravity_is_refused_by_check_naming_the_key() {
    let o = run(&["check", "dam_break_dry", "--set", "fluid.gravity=0"]);
    failed(&o, 2, &["fluid.gravity"]);
}

#[test]
fn a_3d_depth_the_spacing_does_not_divide_is_named_by_check_and_run() {
    let o = run(&["check", "dam_break_dry_3d", "--l0", "0.023"]);
    ok(&o);
    let text = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(
        text.contains("warning: `geometry.tank_depth` = 0.06 m") && text.contains("0.069 m deep"),
        "{text}"
    );
    let o = run(&["check", "--strict", "dam_break_dry_3d", "--l0", "0.023"]);
    failed(&o, 2, &["geometry.tank_depth", "--strict"]);
    let o = run(&["check", "dam_break_dry_3d"]);
    assert!(
        !String::from_utf8_lossy(&o.stdout).contains("tank_depth"),
        "divides: no note"
    );
}

#[test]
fn a_prof_start_past_the_particle_cap_is_refused_before_it_is_read() {
    let (dir, case) = scratch("prof-cap", str::to_string);
    let prof = dir.join("big.prof");
    std::fs::write(&prof, "0.0\n4100000\n0 0 0 0 0 0 0\n").unwrap();
    let o = run(&[
        "check",
        p(&case),
        "--set",
        &format!("geometry.initial=\"{}\"", p(&prof)),
    ]);
    failed(&o, 2, &["big.prof", "4100000 particles", "at most 4000000"]);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_input_to_the_reading_commands_exits_2_naming_it() {
    let (dir, case) = scratch("exit-codes", |c| c.replace("end = 0.3", "end = 0.02"));
    let (r, plain, junk, bare) = (
        dir.join("r"),
        dir.join("plain"),
        dir.join("junk"),
        dir.join("bare"),
    );
    ok(&run(&["run", "--quiet", "--out", p(&r), p(&case)]));
    for d in [&plain, &junk, &bare] {
        std::fs::create_dir_all(d).unwrap();
    }
    std::fs::write(junk.join("front.csv"), "t_s,T,Z_over_L\nx,y,z\n").unwrap();
    let (empty_snap, prof) = (bare.join("particles_000000.csv"), dir.join("x.prof"));
    std::fs::write(&empty_snap, "id,kind,x,y,u,v,p,n,surface\n").unwrap();
    let vtu = std::fs::read(r.join("particles_000000.vtu")).unwrap();
    std::fs::write(plain.join("particles_000010.vtu"), &vtu[..vtu.len() / 2]).unwrap();
    let cases: [(&[&str], &str); 11] = [
        (&["bench", "--l0", "-0.01"], "l0"),
        (&["bench", "--tolerance", "nan"], "tolerance"),
        (&["plot", p(&r), "--times", "nan"], "--times"),
        (&["plot", p(&r), "--movie", "--fps", "0"], "--fps"),
        (&["plot", p(&r), "--snapshots", "--range", "5,1"], "--range"),
        (&["plot", p(&bare), "--snapshots"], "particles_000000.csv"),
        (&["plot", p(&plain), "--snapshots"], "particles_000010.vtu"),
        (&["export-prof", p(&empty_snap), p(&prof)], "no particles"),
        (&["compare", p(&junk)], "front.csv"),
        (&["compare", p(&plain)], "front.csv"),
        (&["diverge", p(&plain), p(&r)], "digests.csv"),
    ];
    for (args, needle) in cases {
        failed(&run(args), 2, &[needle]);
    }
    failed(&run(&["compare-zhou", p(&plain)]), 2, &["probes.csv"]);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_core_parameter_out_of_range_names_the_case_key_in_readable_numbers() {
    let o = run(&["check", "dam_break_dry", "--set", "time.settle=1e-300"]);
    failed(
        &o,
        2,
        &[
            "`time.settle",
            "damping.time_constant = 5e-302",
            "[1e-9, 1e9]",
        ],
    );
    let o = run(&["check", "dam_break_dry", "--set", "time.dt=1e-300"]);
    failed(&o, 2, &["`time.dt` gives dt = 1e-300"]);
}
