//! The defects a hostile user found, each as the command that showed it: memory beyond
//! the machine, a run that lost its fluid, two writers on one folder, stale files of an
//! earlier run, lattices past their rectangle, a path for a name, a mistyped path, range
//! checks without slack, unreadable numbers, a full disk, `check` passing what `run`
//! refuses, a misleading end-time message, empty windows, checkpoint fallbacks, negative
//! numbers on the command line and `resume` deleting files it does not own. Then a
//! generated corpus: bit-flipped and truncated checkpoints, and mutated `.prof` files.

use super::{mps, scratch, summary};
use std::ffi::OsStr;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// `mps` with string arguments.
fn run(args: &[&str]) -> Output {
    let a: Vec<&OsStr> = args.iter().map(OsStr::new).collect();
    mps(&a)
}

/// Exit code of bad input.
const BAD_INPUT: i32 = 2;
/// Exit code of a run that failed.
const RUN_FAILED: i32 = 3;
/// Exit code of I/O trouble.
const IO: i32 = 4;

/// A command refused as bad input (exit 2): an `error:` line containing every needle,
/// no panic.
fn refused(o: &Output, needles: &[&str]) -> String {
    failed(o, BAD_INPUT, needles)
}

/// A failed command: exit `code`, an `error:` line containing every needle, no panic.
fn failed(o: &Output, code: i32, needles: &[&str]) -> String {
    let e = stderr(o);
    assert_eq!(o.status.code(), Some(code), "exit {:?}: {e}", o.status);
    assert!(!e.contains("panicked"), "{e}");
    for n in needles {
        assert!(e.contains(n), "stderr does not contain {n:?}: {e}");
    }
    e
}

fn p(path: &Path) -> &str {
    path.to_str().unwrap()
}

#[test]
fn memory_beyond_the_limit_is_refused_by_check_and_run_before_allocating() {
    let big = [
        "--l0",
        "0.02",
        "--set",
        "geometry.tank_width=200",
        "--set",
        "geometry.tank_height=200",
    ];
    let mut check = vec!["check", "dam_break_dry"];
    check.extend(big);
    refused(
        &run(&check),
        &["101.3 GB", "8.0 GB", "coarse band", "solver.max_memory_gb"],
    );
    let (dir, _) = scratch("memory", str::to_string);
    let out = dir.join("o");
    let mut r = vec!["run", "dam_break_dry", "--quiet", "--out", p(&out)];
    r.extend(big);
    refused(&run(&r), &["101.3 GB"]);
    assert!(!out.exists(), "nothing written for a refused case");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_run_that_loses_all_its_fluid_fails_and_writes_no_infinity() {
    let (dir, _) = scratch("no-fluid", str::to_string);
    let out = dir.join("o");
    let o = run(&[
        "run",
        "dam_break_dry",
        "--quiet",
        "--out",
        p(&out),
        "--set",
        "time.dt=0.2",
        "--set",
        "time.output_interval=0.2",
        "--set",
        "time.snapshot_interval=0",
    ]);
    failed(
        &o,
        RUN_FAILED,
        &["only 0 of 1800 fluid particles remain in the tank"],
    );
    assert!(summary(&out).contains("\"status\": \"failed: only 0 of"));
    for f in ["front.csv", "summary.json"] {
        let text = std::fs::read_to_string(out.join(f)).unwrap().to_lowercase();
        assert!(
            !text.contains("inf") && !text.contains("nan"),
            "{f}: {text}"
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Starts `args` in the background and waits until `file` exists in `dir`.
fn start_and_wait(args: &[&str], file: &Path) -> std::process::Child {
    let mut child = Command::new(env!("CARGO_BIN_EXE_mps"))
        .args(args)
        .spawn()
        .unwrap();
    let t = std::time::Instant::now();
    while !file.exists() {
        assert!(
            t.elapsed().as_secs() < 60,
            "{} never appeared",
            file.display()
        );
        if let Some(s) = child.try_wait().unwrap() {
            panic!("the first writer ended ({s}) before the second could start");
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    child
}

#[test]
fn a_second_writer_on_one_folder_is_refused_with_the_holders_pid() {
    let (dir, case) = scratch("two-writers", |c| c.replace("end = 0.3", "end = 3.0"));
    let out = dir.join("o");
    let args = [
        "run",
        "--quiet",
        "--checkpoint-every",
        "20",
        "--out",
        p(&out),
        p(&case),
    ];
    let mut first = start_and_wait(&args, &out.join("checkpoint_000020.bin"));
    let pid = first.id().to_string();
    let second = run(&args);
    failed(&second, IO, &["being written by another mps process", &pid]);
    let resume = run(&["resume", p(&out)]);
    failed(&resume, IO, &[&pid]);
    first.kill().unwrap();
    first.wait().unwrap();
    // The lock died with its holder: resume now works.
    let o = run(&["resume", "--quiet", p(&out)]);
    assert!(o.status.success(), "{}", stderr(&o));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_reused_folder_keeps_nothing_of_the_earlier_run() {
    let (dir, case) = scratch("reuse", str::to_string);
    let out = dir.join("o");
    let a = run(&[
        "run",
        "--quiet",
        "--digest-every",
        "10",
        "--out",
        p(&out),
        p(&case),
    ]);
    assert!(a.status.success(), "{}", stderr(&a));
    assert!(out.join("digests.csv").exists() && out.join("particles_000500.csv").exists());
    // A shorter run without digests: nothing of the first may be read as its own.
    let b = run(&[
        "run",
        "--quiet",
        "--end-time",
        "0.01",
        "--out",
        p(&out),
        p(&case),
    ]);
    assert!(b.status.success(), "{}", stderr(&b));
    assert!(!out.join("digests.csv").exists(), "stale digests.csv");
    assert!(!out.join("particles_000500.csv").exists(), "stale snapshot");
    assert!(summary(&out).contains("\"steps\": 20"));
    // Outputs that no manifest lists are refused, and removed only with --force.
    std::fs::remove_file(out.join("mps-manifest.txt")).unwrap();
    std::fs::write(out.join("notes.txt"), "mine").unwrap();
    let c = run(&[
        "run",
        "--quiet",
        "--end-time",
        "0.01",
        "--out",
        p(&out),
        p(&case),
    ]);
    failed(&c, IO, &["no mps manifest lists", "front.csv", "--force"]);
    let d = run(&[
        "run",
        "--quiet",
        "--force",
        "--end-time",
        "0.01",
        "--out",
        p(&out),
        p(&case),
    ]);
    assert!(d.status.success(), "{}", stderr(&d));
    assert!(
        out.join("notes.txt").exists(),
        "a file that is not an output was deleted"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn columns_are_checked_as_the_lattice_they_fill() {
    refused(
        &run(&["check", "dam_break_dry_gate", "--l0", "0.02"]),
        &["geometry.columns[0]", "0.16", "geometry.gate"],
    );
    refused(
        &run(&["check", "dam_break_wet_janosi", "--l0", "0.0075"]),
        &["geometry.columns[0]", "0.3825"],
    );
    // Flush with the far wall is allowed: 0.45 + 0.15 = 0.6 in floating point.
    let o = run(&[
        "check",
        "dam_break_dry",
        "--set",
        "geometry.columns=[{x = 0.45, y = 0.0, width = 0.15, height = 0.3}]",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = run(&[
        "check",
        "dam_break_dry",
        "--set",
        "geometry.columns=[{x = 0.0, y = 0.0, width = 0.15, height = 0.3}, {x = 0.1, y = 0.0, width = 0.1, height = 0.1}]",
    ]);
    refused(
        &o,
        &["geometry.columns[0]", "geometry.columns[1]", "overlap"],
    );
}

#[test]
fn keys_bounded_by_the_spacing_are_checked_at_the_spacing_of_l0() {
    // 0.015 m is 1.5 spacings at the case's 0.01 m and 3 at 0.005 m.
    let sets = ["--set", "geometry.tank_depth=0.015"];
    let o = run(&[&["check", "dam_break_dry_3d", "--l0", "0.005"][..], &sets].concat());
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("(3D)"), "{}", stdout(&o));
    refused(
        &run(&[&["check", "dam_break_dry_3d"][..], &sets].concat()),
        &["geometry.tank_depth / l0", "1.5"],
    );
}

#[test]
fn the_relaxation_time_scales_with_l0_and_an_empty_set_value_removes_it() {
    // `--l0` doubles the step and T together: the weight stays 0.0050, and check says so.
    let o = run(&["check", "zhou_1999", "--l0", "0.02"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let said = stdout(&o);
    assert!(
        said.contains("relaxation time 0.08 s")
            && said.contains("SPS C_s 0.12")
            && said.contains("density weight dt / T = 0.0050 at dt"),
        "{said}"
    );
    // The Zhou case weighs its mixed source by a relaxation time; another source refuses
    // the key and says how to remove it.
    refused(
        &run(&["check", "zhou_1999", "--set", "model.source=hs"]),
        &[
            "model.density_relaxation_time",
            "--set model.density_relaxation_time=",
        ],
    );
    let o = run(&[
        "check",
        "zhou_1999",
        "--set",
        "model.source=hs",
        "--set",
        "model.density_relaxation_time=",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn the_case_name_is_a_file_name_and_a_missing_path_is_an_error() {
    for bad in ["\"../../x\"", "\"/some/folder\"", "\".hidden\"", "\"\""] {
        let set = format!("name={bad}");
        refused(
            &run(&["check", "dam_break_dry", "--set", &set]),
            &["`name`"],
        );
    }
    let o = run(&["run", "/nonexistent/dir/dam_break_dry.toml"]);
    refused(
        &o,
        &["/nonexistent/dir/dam_break_dry.toml", "does not exist"],
    );
    assert!(stdout(&o).is_empty(), "it ran something: {}", stdout(&o));
    refused(&run(&["check", "dam_break_dry.toml"]), &["does not exist"]);
    assert!(run(&["check", "dam_break_dry"]).status.success());
}

#[test]
fn messages_print_readable_numbers_and_name_what_they_are_about() {
    let e = refused(
        &run(&["check", "dam_break_dry", "--set", "geometry.l0=1e300"]),
        &["geometry.l0", "1e300"],
    );
    assert!(e.len() < 200, "{} characters: {e}", e.len());
    refused(
        &run(&["run", "dam_break_dry", "--end-time", "1e-9"]),
        &["time.end", "--end-time"],
    );
    // A negative number is a value, checked against its range, not an unknown flag.
    refused(
        &run(&["check", "dam_break_dry", "--l0", "-0.01"]),
        &["--l0", "-0.01"],
    );
    refused(
        &run(&["run", "dam_break_dry", "--end-time", "-1"]),
        &["time.end"],
    );
}

/// `mps check` states both collision distances and the wall contact: the fluid's
/// distance in 2D, 0.85 l0 in 3D, pair by pair, unless the case sets them; a wall
/// distance out of range and an unknown contact are refused by key.
#[test]
fn check_states_the_collision_distances() {
    let line = |args: &[&str]| {
        let o = run(args);
        assert!(o.status.success(), "{}", stderr(&o));
        let out = stdout(&o);
        out.lines()
            .find(|l| l.starts_with("collision:"))
            .unwrap()
            .to_string()
    };
    let from_walls = |l: &str| l.split(", ").nth(1).unwrap().to_string();
    let two = line(&["check", "dam_break_dry"]);
    assert_eq!(
        from_walls(&two),
        "0.5 l0 from wall and dummy particles (pair by pair)",
        "{two}"
    );
    let three = line(&["check", "dam_break_dry_3d"]);
    assert_eq!(
        from_walls(&three),
        "0.85 l0 from wall and dummy particles (pair by pair)"
    );
    let set = [
        "model.wall_collision_distance=0.6",
        "model.wall_contact=normal",
    ];
    let chosen = line(&[
        "check",
        "dam_break_dry_3d",
        "--set",
        set[0],
        "--set",
        set[1],
    ]);
    assert_eq!(
        from_walls(&chosen),
        "0.6 l0 from wall and dummy particles (along the wall normal)"
    );
    let normal = line(&[
        "check",
        "dam_break_dry",
        "--set",
        "model.wall_contact=normal",
    ]);
    assert!(normal.contains("(along the wall normal)"), "{normal}");
    let bad = "model.wall_collision_distance=1.5";
    refused(
        &run(&["check", "dam_break_dry", "--set", bad]),
        &["model.wall_collision_distance"],
    );
    refused(
        &run(&["check", "dam_break_dry", "--set", "model.wall_contact=glue"]),
        &["model.wall_contact"],
    );
}

#[test]
fn check_refuses_what_run_refuses_and_warns_on_the_courant_estimate() {
    let (dir, case) = scratch("check-run", str::to_string);
    let prof = dir.join("stacked.prof");
    let mut lines: Vec<String> = (0..200)
        .map(|k| {
            format!(
                "0 {} {} 0 0 0 0",
                0.005 + 0.01 * (k % 10) as f64,
                0.005 + 0.01 * (k / 10) as f64
            )
        })
        .collect();
    lines.push("0 0.005 0.005 0 0 0 0".into());
    std::fs::write(
        &prof,
        format!("0.0\n{}\n{}\n", lines.len(), lines.join("\n")),
    )
    .unwrap();
    let set = format!("geometry.initial={:?}", p(&prof));
    for cmd in ["check", "run"] {
        refused(
            &run(&[cmd, p(&case), "--set", &set]),
            &["stacked or overlapping"],
        );
    }
    lines.pop();
    lines.push("0 5.0 0.005 0 0 0 0".into());
    std::fs::write(
        &prof,
        format!("0.0\n{}\n{}\n", lines.len(), lines.join("\n")),
    )
    .unwrap();
    refused(
        &run(&["check", p(&case), "--set", &set]),
        &["outside the neighbour-grid domain"],
    );
    // dt = 1.2e-3 at l0 = 0.01: 0.24 at sqrt(2 g H0) = 1.98 m/s, above 0.2.
    let fast = ["check", p(&case), "--set", "time.dt=1.2e-3"];
    let o = run(&fast);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stdout(&o).contains("warning: the Courant estimate"),
        "{}",
        stdout(&o)
    );
    let mut strict = fast.to_vec();
    strict.push("--strict");
    refused(&run(&strict), &["Courant estimate", "--strict"]);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Water at rest (its columns fill the tank to one level) has no dam-break speed to
/// estimate the Courant number at; the same water with a free face has.
#[test]
fn check_estimates_no_speed_for_water_at_rest() {
    let o = run(&["check", "still_water", "--strict"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("water at rest"), "{}", stdout(&o));
    let narrow = "geometry.columns=[{x=0.0,y=0.0,width=0.3,height=0.48}]";
    let o = run(&["check", "still_water", "--strict", "--set", narrow]);
    refused(&o, &["Courant estimate", "--strict"]);
}

#[test]
fn empty_windows_are_errors() {
    refused(&run(&["bench", "--steps", "0"]), &["--steps"]);
    let (dir, case) = scratch("windows", str::to_string);
    let out = dir.join("o");
    assert!(run(&["run", "--quiet", "--out", p(&out), p(&case)])
        .status
        .success());
    refused(
        &run(&["compare", p(&out), "--from", "3", "--to", "1"]),
        &["--from"],
    );
    refused(
        &run(&["compare", p(&out), "--from", "50", "--to", "60"]),
        &["nothing to compare"],
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn compare_and_the_movie_refuse_rows_and_snapshots_a_run_does_not_write() {
    let (dir, case) = scratch("read-silently", str::to_string);
    let out = dir.join("o");
    assert!(run(&["run", "--quiet", "--out", p(&out), p(&case)])
        .status
        .success());
    let front = out.join("front.csv");
    let good = std::fs::read_to_string(&front).unwrap();
    let lines: Vec<&str> = good.lines().collect();
    // A row repeated (two runs' rows in one file).
    let mut twice = lines.clone();
    twice.insert(6, lines[5]);
    std::fs::write(&front, twice.join("\n") + "\n").unwrap();
    let e = refused(
        &run(&["compare", p(&out)]),
        &["front.csv line 7", "repeated"],
    );
    assert!(!e.contains("panicked"), "{e}");
    // A value that is not finite.
    let mut nan = lines.clone();
    let bad = lines[5].replacen(',', ",NaN,", 1);
    let bad = bad
        .split(',')
        .take(lines[0].split(',').count())
        .collect::<Vec<_>>()
        .join(",");
    nan[5] = &bad;
    std::fs::write(&front, nan.join("\n") + "\n").unwrap();
    refused(
        &run(&["compare", p(&out)]),
        &["front.csv line 6", "NaN", "not a finite number"],
    );
    std::fs::write(&front, &good).unwrap();
    assert!(run(&["compare", p(&out)]).status.success());
    // A snapshot with a particle at 1e300 m, then one cut short: the movie names each.
    let snap = out.join("particles_000100.csv");
    let text = std::fs::read_to_string(&snap).unwrap();
    let mut rows: Vec<String> = text.lines().map(String::from).collect();
    let mut f: Vec<String> = rows[3].split(',').map(String::from).collect();
    f[2] = "1e300".into();
    rows[3] = f.join(",");
    std::fs::write(&snap, rows.join("\n") + "\n").unwrap();
    refused(
        &run(&["plot", p(&out), "--movie"]),
        &["particles_000100.csv", "particle 2", "x = 1e300"],
    );
    std::fs::write(&snap, &text[..text.len() - 9]).unwrap();
    refused(
        &run(&["plot", p(&out), "--movie"]),
        &["particles_000100.csv", "cut short"],
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Runs the scratch case into a folder where the temporary file of `file` is
/// `/dev/full`, with `args` added: the run fails with exit 4 naming that file and
/// every one of `needles`, its summary says so, and the temporary file is gone. Skipped
/// where there is no `/dev/full`.
fn with_a_full_disk_at(name: &str, file: &str, args: &[&str], needles: &[&str]) {
    if !Path::new("/dev/full").exists() {
        eprintln!("no /dev/full here: skipped");
        return;
    }
    let (dir, case) = scratch(name, str::to_string);
    let out = dir.join("o");
    std::fs::create_dir_all(&out).unwrap();
    let tmp = out.join(format!("{file}.mps-tmp"));
    std::os::unix::fs::symlink("/dev/full", &tmp).unwrap();
    let mut all = vec!["run", "--quiet", "--out", p(&out), p(&case)];
    all.extend_from_slice(args);
    let o = run(&all);
    let mut named = vec![tmp.file_name().unwrap().to_str().unwrap()];
    named.extend_from_slice(needles);
    failed(&o, IO, &named);
    let s = summary(&out);
    assert!(s.contains("\"status\": \"failed: "), "{s}");
    for n in needles {
        assert!(s.contains(n), "{n} not in the summary: {s}");
    }
    // The failed write leaves no temporary file behind.
    assert!(std::fs::symlink_metadata(&tmp).is_err(), "{tmp:?} left");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_full_disk_mid_run_names_the_file_and_still_writes_the_summary() {
    // The checkpoint of step 40 goes through the temporary name.
    with_a_full_disk_at(
        "full-disk",
        "checkpoint_000040.bin",
        &["--checkpoint-every", "40"],
        &["No space left on device"],
    );
}

#[test]
fn a_write_that_fails_before_the_first_step_still_writes_the_summary() {
    // The snapshot of step 0 goes through the temporary name.
    with_a_full_disk_at(
        "full-disk-start",
        "particles_000000.vtu",
        &[],
        &["No space left on device", "before step 1"],
    );
}

/// A finished run with checkpoints every 50 steps (600 steps) in a fresh folder, and its
/// digest.
fn checkpointed_run(name: &str) -> (PathBuf, PathBuf, String) {
    let (dir, case) = scratch(name, str::to_string);
    let out = dir.join("o");
    let o = run(&[
        "run",
        "--quiet",
        "--checkpoint-every",
        "50",
        "--out",
        p(&out),
        p(&case),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let digest = super::digest_of(&summary(&out));
    (dir, out, digest)
}

#[test]
fn a_checkpoint_whose_case_is_not_the_folders_falls_back_to_the_older_one() {
    let (dir, out, digest) = checkpointed_run("ck-case");
    let newest = out.join("checkpoint_000600.bin");
    assert!(
        out.join("checkpoint_000550.bin").exists(),
        "the older checkpoint is kept"
    );
    let mut ck = mps_host::output::checkpoint::read(&newest).unwrap();
    ck.case_text = ck.case_text.replace("beta = 0.97", "beta = 5.0");
    assert!(ck.case_text.contains("beta = 5.0"), "{}", ck.case_text);
    std::fs::write(&newest, ck.encode().unwrap()).unwrap(); // a valid checksum
    let o = run(&["resume", p(&out)]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("another run"), "{}", stderr(&o));
    assert_eq!(super::digest_of(&summary(&out)), digest);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bit_flipped_and_truncated_checkpoints_are_refused_never_a_panic() {
    let (dir, out, _) = checkpointed_run("ck-corpus");
    let good = std::fs::read(out.join("checkpoint_000600.bin")).unwrap();
    std::fs::remove_file(out.join("checkpoint_000550.bin")).unwrap();
    let mut seed = 0x2545_f491_4f6c_dd1du64;
    let mut next = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        seed
    };
    for k in 0..12 {
        let mut bytes = good.clone();
        if k % 2 == 0 {
            let at = (next() as usize) % bytes.len();
            bytes[at] ^= 1 << (next() % 8);
        } else {
            bytes.truncate((next() as usize) % bytes.len());
        }
        std::fs::write(out.join("checkpoint_000600.bin"), &bytes).unwrap();
        let o = run(&["resume", "--quiet", p(&out)]);
        refused(&o, &["no valid checkpoint"]);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn mutated_prof_files_are_refused_by_check_never_a_panic() {
    let (dir, case) = scratch("prof-corpus", str::to_string);
    let block: Vec<String> = (0..100)
        .map(|k| {
            format!(
                "0 {} {} 0 0 0 0",
                0.005 + 0.01 * (k % 10) as f64,
                0.005 + 0.01 * (k / 10) as f64
            )
        })
        .collect();
    let body = block.join("\n");
    let bad = [
        format!(
            "0.0\n100\n{}\n0 nan 0.1 0 0 0 0\n",
            body.replacen("0 0.005 0.005", "0 NaN 0.005", 1)
        ),
        format!("0.0\n1000\n{body}\n"),
        format!("0.0\n-3\n{body}\n"),
        format!("zero\n100\n{body}\n"),
        format!(
            "0.0\n100\n{}\n",
            body.replacen("0 0.005 0.005 0 0 0 0", "7 0.005 0.005 0 0 0 0", 1)
        ),
        format!(
            "0.0\n100\n{}\n",
            body.replacen("0 0.005 0.005 0 0 0 0", "0 0.005", 1)
        ),
        format!("0.0\n100\n{}\n", body.replacen("0 0 0 0", "0 inf 0 0", 1)),
        String::new(),
    ];
    let prof = dir.join("bad.prof");
    let set = format!("geometry.initial={:?}", p(&prof));
    for (k, text) in bad.iter().enumerate() {
        std::fs::write(&prof, text).unwrap();
        let o = run(&["check", p(&case), "--set", &set]);
        let e = refused(&o, &[]);
        assert!(
            e.contains("bad.prof") || e.contains("geometry.initial"),
            "mutation {k}: {e}"
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `mps bench --depth` builds one column and the tank in 3D: a gate or a non-positive
/// depth is refused with the option named, and a coarse 3D box runs.
#[test]
fn bench_in_3d_refuses_what_it_cannot_build() {
    refused(
        &run(&[
            "bench",
            "dam_break_dry_gate",
            "--depth",
            "0.03",
            "--steps",
            "1",
        ]),
        &["--depth", "gate"],
    );
    refused(
        &run(&["bench", "--depth", "-1", "--steps", "1", "--l0", "0.02"]),
        &["--depth -1"],
    );
    let out = run(&["bench", "--depth", "0.04", "--steps", "2", "--l0", "0.02"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("(3D)") && text.contains("per particle"),
        "{text}"
    );
}
