//! Every output a user reads, from the real binary: the provenance in `summary.json` and
//! `--version`, the runnable `case.toml`, units in the CSV headers, compressed VTU with
//! the `id` array, the plain progress line, case-aware charts (PNG and SVG, checked for
//! the references they must and must not draw), the movie, the exit codes and the shell
//! completions.

use std::ffi::OsStr;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_mps"))
        .args(args.iter().map(OsStr::new))
        .output()
        .expect("running mps")
}

fn ok(o: &Output) -> String {
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "exit {:?}: {e}", o.status);
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("mps-out-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn p(path: &Path) -> &str {
    path.to_str().unwrap()
}

fn json(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

/// A coarse, short dry run (l0 = 0.02: a few hundred particles) into `dir/name`.
fn dry_run(dir: &Path, name: &str, extra: &[&str]) -> PathBuf {
    let out = dir.join(name);
    let mut args = vec![
        "run",
        "dam_break_dry",
        "--quiet",
        "--l0",
        "0.02",
        "--out",
        p(&out),
    ];
    args.extend_from_slice(extra);
    ok(&run(&args));
    out
}

/// The PNG at `path`: width, height, RGB pixels.
fn png(path: &Path) -> (u32, u32, Vec<u8>) {
    let d = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
    let mut r = d.read_info().unwrap();
    let mut buf = vec![0; r.output_buffer_size()];
    let info = r.next_frame(&mut buf).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgb, "{}", path.display());
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

/// Pixels of exactly `rgb` in an RGB buffer.
fn count(buf: &[u8], rgb: [u8; 3]) -> usize {
    buf.chunks_exact(3).filter(|c| *c == rgb).count()
}

/// A picture with content: not blank, many colours.
fn drawn(path: &Path, min_size: (u32, u32)) -> Vec<u8> {
    let (w, h, buf) = png(path);
    assert!(
        w >= min_size.0 && h >= min_size.1,
        "{}: {w} x {h}",
        path.display()
    );
    let inked = buf
        .chunks_exact(3)
        .filter(|c| *c != [255, 255, 255])
        .count();
    let share = inked as f64 / (w * h) as f64;
    assert!(
        share > 0.02,
        "{}: only {:.3} % drawn",
        path.display(),
        100.0 * share
    );
    let mut colours: Vec<[u8; 3]> = buf.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
    colours.sort_unstable();
    colours.dedup();
    assert!(
        colours.len() > 16,
        "{}: {} colours",
        path.display(),
        colours.len()
    );
    buf
}

const RUN_BLUE: [u8; 3] = [0, 90, 200];
const REFERENCE_RED: [u8; 3] = [220, 50, 32];

#[test]
fn version_and_summary_carry_the_build_the_command_line_and_input_hashes() {
    let v = ok(&run(&["--version"]));
    for key in [
        "mps 0.1.0",
        "commit:",
        "dirty:",
        "rustc:",
        "target:",
        "profile:",
    ] {
        assert!(v.contains(key), "--version lacks {key}: {v}");
    }
    let dir = scratch("provenance");
    let case = dir.join("dry.toml");
    let text = ok(&run(&["cases", "--show", "dam_break_dry"]));
    std::fs::write(&case, &text).unwrap();
    let out = dir.join("o");
    ok(&run(&[
        "run",
        p(&case),
        "--quiet",
        "--l0",
        "0.02",
        "--out",
        p(&out),
    ]));
    let s = json(&out);
    let b = &s["build"];
    assert_eq!(b["version"], "0.1.0");
    assert_eq!(b["commit"].as_str().unwrap().len(), 40, "{b}");
    assert!(
        ["true", "false"].contains(&b["dirty"].as_str().unwrap()),
        "{b}"
    );
    assert!(b["rustc"].as_str().unwrap().starts_with("rustc 1."), "{b}");
    assert!(!b["target"].as_str().unwrap().is_empty());
    assert!(["debug", "release"].contains(&b["profile"].as_str().unwrap()));
    let cmd: Vec<&str> = s["command_line"]
        .as_array()
        .unwrap()
        .iter()
        .map(|a| a.as_str().unwrap())
        .collect();
    assert_eq!(&cmd[1..3], ["run", p(&case)]);
    let started = s["started_utc"].as_str().unwrap();
    assert!(
        started.starts_with("20") && started.ends_with('Z') && started.len() == 20,
        "{started}"
    );
    let input = &s["inputs"][0];
    assert_eq!(input["role"], "case");
    assert_eq!(input["bytes"], text.len() as u64);
    let sha = Command::new("sha256sum").arg(&case).output();
    if let Ok(sha) = sha {
        let hex = String::from_utf8_lossy(&sha.stdout);
        assert_eq!(
            input["sha256"].as_str().unwrap(),
            hex.split(' ').next().unwrap()
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_resolved_case_toml_runs_again_to_the_same_digest() {
    let dir = scratch("case-toml");
    let a = dry_run(&dir, "a", &["--set", "model.beta=0.96"]);
    let written = std::fs::read_to_string(a.join("case.toml")).unwrap();
    assert!(
        written.starts_with("# The case as run by mps 0.1.0"),
        "{written}"
    );
    // Every default is filled in, and the override is in it.
    for key in [
        "skin =",
        "courant_max =",
        "cg_tolerance =",
        "max_memory_gb =",
        "compress =",
        "settle =",
        "beta = 0.96",
    ] {
        assert!(written.contains(key), "case.toml lacks `{key}`");
    }
    let b = dir.join("b");
    ok(&run(&[
        "run",
        p(&a.join("case.toml")),
        "--quiet",
        "--out",
        p(&b),
    ]));
    assert_eq!(json(&a)["digest"], json(&b)["digest"]);
    assert_eq!(json(&a)["parameters"], json(&b)["parameters"]);
    // A bundled case to start from, and an unknown name refused as bad input.
    let shown = ok(&run(&["cases", "--show", "zhou_1999"]));
    assert!(shown.contains("name = \"zhou_1999\"") && shown.contains("[[probe]]"));
    let o = run(&["cases", "--show", "nope"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("dam_break_dry"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn csv_headers_carry_units_and_vtu_carries_ids_compressed_or_not() {
    let dir = scratch("units");
    let plain = dry_run(&dir, "plain", &["--digest-every", "10"]);
    let first_line = |f: &str| {
        std::fs::read_to_string(plain.join(f))
            .unwrap()
            .lines()
            .next()
            .unwrap()
            .to_string()
    };
    assert!(first_line("front.csv").starts_with("t_s,T,Z_over_L,H_over_H0"));
    assert_eq!(first_line("digests.csv"), "step,t_s,digest");
    assert_eq!(
        first_line("particles_000000.csv"),
        "id,kind,x_m,y_m,u_m_s,v_m_s,p_Pa,n,surface"
    );
    let vtu = std::fs::read_to_string(plain.join("particles_000000.vtu")).unwrap();
    assert!(vtu.contains("Name=\"id\"") && !vtu.contains("compressor"));
    let packed = dry_run(
        &dir,
        "packed",
        &[
            "--set",
            "output.compress=true",
            "--set",
            "output.csv_snapshots=false",
        ],
    );
    let names: Vec<String> = std::fs::read_dir(&packed)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert!(
        !names
            .iter()
            .any(|n| n.starts_with("particles_") && n.ends_with(".csv")),
        "{names:?}"
    );
    let z = std::fs::read_to_string(packed.join("particles_000000.vtu")).unwrap();
    assert!(z.contains("compressor=\"vtkZLibDataCompressor\"") && z.contains("Name=\"id\""));
    assert!(
        z.len() * 2 < vtu.len(),
        "compressed {} vs {} bytes",
        z.len(),
        vtu.len()
    );
    // The same particles either way, read back from the VTU by `plot`.
    let a = mps_host::output::vtu_read::read_vtu(&plain.join("particles_000000.vtu")).unwrap();
    let b = mps_host::output::vtu_read::read_vtu(&packed.join("particles_000000.vtu")).unwrap();
    assert_eq!(a, b);
    let files = ok(&run(&["plot", p(&packed), "--times", "0"]));
    assert!(files.contains("particles_000000.png"), "{files}");
    drawn(&packed.join("particles_000000.png"), (800, 300));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_batch_job_sees_a_progress_line_and_quiet_or_zero_silences_it() {
    let dir = scratch("progress");
    let out = dir.join("o");
    let args = |every: &'static str| {
        vec![
            "run",
            "dam_break_dry",
            "--l0",
            "0.02",
            "--end-time",
            "0.05",
            "--force",
            "--progress-every",
            every,
            "--out",
            p(&out),
        ]
        .into_iter()
        .map(String::from)
        .collect::<Vec<_>>()
    };
    let o = Command::new(env!("CARGO_BIN_EXE_mps"))
        .args(args("1e-9"))
        .output()
        .unwrap();
    ok(&o);
    let e = String::from_utf8_lossy(&o.stderr);
    let lines = e
        .lines()
        .filter(|l| l.starts_with("mps dam_break_dry: step "))
        .count();
    assert!(lines > 10, "{lines} progress lines: {e}");
    assert!(e.contains("s elapsed, about"), "{e}");
    let o = Command::new(env!("CARGO_BIN_EXE_mps"))
        .args(args("0"))
        .output()
        .unwrap();
    ok(&o);
    assert!(!String::from_utf8_lossy(&o.stderr).contains(": step "));
    let o = run(&["run", "dam_break_dry", "--progress-every", "-1"]);
    assert_eq!(o.status.code(), Some(2));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn plots_of_a_dry_run_draw_its_references_in_png_and_svg_with_a_movie() {
    let dir = scratch("plot-dry");
    let out = dry_run(&dir, "o", &[]);
    let files = ok(&run(&["plot", p(&out), "--snapshots", "--movie"]));
    assert!(
        files.contains("front.png") && files.contains("height.png") && files.contains("movie.gif")
    );
    let front = drawn(&out.join("front.png"), (900, 600));
    assert!(count(&front, RUN_BLUE) > 200, "the run's curve");
    assert!(
        count(&front, REFERENCE_RED) > 200,
        "Koshizuka & Oka's curve"
    );
    let snap = drawn(&out.join("particles_000000.png"), (800, 300));
    assert!(
        count(&snap, [110, 110, 110]) > 100 && count(&snap, [205, 205, 205]) > 100,
        "walls, dummies"
    );
    // The movie: one frame per snapshot, each drawn.
    let snapshots = std::fs::read_dir(&out)
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .file_name()
                .to_string_lossy()
                .ends_with(".vtu")
        })
        .count();
    let mut opts = gif::DecodeOptions::new();
    opts.set_color_output(gif::ColorOutput::RGBA);
    let mut d = opts
        .read_info(std::fs::File::open(out.join("movie.gif")).unwrap())
        .unwrap();
    let (w, h) = (d.width(), d.height());
    assert!(w >= 600 && h >= 250, "{w} x {h}");
    let mut frames = 0;
    while let Some(f) = d.read_next_frame().unwrap() {
        let white = f
            .buffer
            .chunks_exact(4)
            .filter(|c| c[..3] == [255, 255, 255])
            .count();
        assert!(
            white < f.buffer.len() / 4 * 98 / 100,
            "frame {frames} is blank"
        );
        // The water of every frame after the first (at rest, P = 0) shows a field: many
        // colours, few of them the top one (one scale for the whole movie).
        let fluid: Vec<[u8; 3]> = f
            .buffer
            .chunks_exact(4)
            .enumerate()
            .filter(|(k, _)| (*k as u16 % w) < w - 180)
            .map(|(_, c)| [c[0], c[1], c[2]])
            .filter(|c| c[0].abs_diff(c[1]) > 12 || c[1].abs_diff(c[2]) > 12)
            .collect();
        let distinct: std::collections::BTreeSet<_> = fluid.iter().collect();
        let top = fluid
            .iter()
            .filter(|c| c[0] > 200 && c[1] > 200 && c[2] < 90)
            .count();
        assert!(
            top * 5 < fluid.len().max(1),
            "frame {frames} saturated: {top} of {}",
            fluid.len()
        );
        if frames > 0 {
            assert!(
                distinct.len() >= 8,
                "frame {frames}: {} colours",
                distinct.len()
            );
        }
        frames += 1;
    }
    assert_eq!(frames, snapshots);
    // SVG: the same charts as vector drawings, titled with the case, l0 and scheme.
    ok(&run(&["plot", p(&out), "--format", "svg"]));
    let svg = std::fs::read_to_string(out.join("front.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.len() > 10_000);
    for needle in [
        "Surge front",
        "dam_break_dry",
        "l0 = 0.02 m",
        "mixed source",
        "Martin &amp; Moyce",
    ] {
        assert!(svg.contains(needle), "front.svg lacks {needle}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_zhou_run_gets_its_pressure_and_gauge_charts_and_no_dry_reference() {
    let dir = scratch("plot-zhou");
    let out = dir.join("o");
    ok(&run(&[
        "run",
        "zhou_1999",
        "--quiet",
        "--l0",
        "0.04",
        "--end-time",
        "0.9",
        "--out",
        p(&out),
    ]));
    let files = ok(&run(&["plot", p(&out)]));
    for f in [
        "front.png",
        "height.png",
        "probes.png",
        "wall_loads.png",
        "gauges.png",
    ] {
        assert!(files.contains(f), "{f} missing: {files}");
    }
    let front = drawn(&out.join("front.png"), (900, 600));
    assert_eq!(
        count(&front, REFERENCE_RED),
        0,
        "no Koshizuka & Oka curve for H/L = 0.5"
    );
    let probes = drawn(&out.join("probes.png"), (900, 600));
    assert!(count(&probes, REFERENCE_RED) > 100, "the VOF reference");
    assert!(count(&probes, [0, 0, 0]) > 500, "the measurement");
    // `compare` refuses the dry references with exit 2 and names the one that applies.
    let o = run(&["compare", p(&out)]);
    assert_eq!(o.status.code(), Some(2));
    let said = String::from_utf8_lossy(&o.stdout);
    assert!(
        said.contains("does not apply: Koshizuka & Oka") && said.contains("H/L = 0.500"),
        "{said}"
    );
    assert!(String::from_utf8_lossy(&o.stderr).contains("compare-zhou"));
    let said = ok(&run(&["compare-zhou", p(&out)]));
    assert!(
        said.contains("interior fluid particles at P = 0, rise to rise + 0.7 s")
            && said.contains("all fluid particles at P = 0 (surface included)")
            && said.contains("deep holes (interior particles more than 3 l0"),
        "{said}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn exit_codes_tell_bad_input_from_a_failed_run_and_completions_are_printed() {
    assert_eq!(run(&["run", "no_such_case"]).status.code(), Some(2));
    assert_eq!(
        run(&["run", "dam_break_dry", "--l0", "x"]).status.code(),
        Some(2),
        "clap"
    );
    assert_eq!(run(&["plot", "/nonexistent-folder"]).status.code(), Some(2));
    assert_eq!(
        run(&["run", "dam_break_dry", "--threads", "0"])
            .status
            .code(),
        Some(2)
    );
    let dir = scratch("exit");
    let dry = dry_run(&dir, "dry", &[]);
    assert_eq!(run(&["compare-zhou", p(&dry)]).status.code(), Some(2));
    // Two threads: the same digest, and the summary says how many ran.
    let two = dry_run(&dir, "two", &["--threads", "2"]);
    assert_eq!(json(&two)["digest"], json(&dry)["digest"]);
    assert_eq!(json(&two)["threads"], 2);
    let said = ok(&run(&["compare", p(&dry)]));
    assert!(said.starts_with("applies: Koshizuka & Oka"), "{said}");
    for shell in ["bash", "zsh", "fish"] {
        let script = ok(&run(&["completions", shell]));
        assert!(
            script.contains("compare-zhou") && script.len() > 1000,
            "{shell}"
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_sweep_writes_the_convergence_table_and_its_charts() {
    let dir = scratch("sweep");
    let out = dir.join("s");
    let o = run(&[
        "sweep",
        "dam_break_dry",
        "--quiet",
        "--l0",
        "0.01,0.02",
        "--out",
        p(&out),
    ]);
    let text = ok(&o);
    let csv = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    assert_eq!(
        text.lines().next(),
        csv.lines().next(),
        "the table is printed"
    );
    let lines: Vec<&str> = csv.lines().collect();
    assert!(lines[0].contains("max |Z - Z_KO1996|") && lines[0].contains("Martin & Moyce"));
    assert!(
        lines[1].starts_with("0.02,456,") && lines[2].starts_with("0.01,"),
        "{csv}"
    );
    assert!(
        lines[3].starts_with("order,"),
        "two spacings give no order: {csv}"
    );
    let front_error: f64 = lines[1].split(',').nth(4).unwrap().parse().unwrap();
    assert!(front_error > 0.0 && front_error < 0.15, "{csv}");
    for k in 1..=3 {
        drawn(&out.join(format!("sweep_{k}.png")), (900, 600));
    }
    assert!(out.join("l0_0.01").join("summary.json").is_file());
    let bad = run(&[
        "sweep",
        "dam_break_dry",
        "--l0",
        "0.01,-1",
        "--out",
        p(&out),
    ]);
    assert_eq!(
        bad.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&bad.stderr)
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
