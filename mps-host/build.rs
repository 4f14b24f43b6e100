//! Build provenance for `mps --version` and `summary.json`: the git commit and whether
//! the tree had uncommitted changes, the rustc version, the target triple and the
//! build profile, passed to the crate as `MPS_BUILD_*` environment variables.

use std::process::Command;

fn output(cmd: &str, args: &[&str]) -> Option<String> {
    let out = Command::new(cmd).args(args).output().ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
}

fn main() {
    let commit = output("git", &["rev-parse", "HEAD"]).unwrap_or_else(|| "unknown".into());
    // Tracked files only: build output and scratch files do not make a tree dirty.
    let dirty = match output("git", &["status", "--porcelain", "--untracked-files=no"]) {
        Some(s) if s.is_empty() => "false",
        Some(_) => "true",
        None => "unknown",
    };
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    let rustc = output(&rustc, &["--version"]).unwrap_or_else(|| "unknown".into());
    let target = std::env::var("TARGET").unwrap_or_else(|_| "unknown".into());
    let profile = std::env::var("PROFILE").unwrap_or_else(|_| "unknown".into());
    println!("cargo:rustc-env=MPS_BUILD_COMMIT={commit}");
    println!("cargo:rustc-env=MPS_BUILD_DIRTY={dirty}");
    println!("cargo:rustc-env=MPS_BUILD_RUSTC={rustc}");
    println!("cargo:rustc-env=MPS_BUILD_TARGET={target}");
    println!("cargo:rustc-env=MPS_BUILD_PROFILE={profile}");
    // Rebuilt when the commit, the index or any source of the workspace changes, so the
    // dirty flag follows edits.
    if let Some(git) = output("git", &["rev-parse", "--absolute-git-dir"]) {
        for f in ["HEAD", "index", "refs"] {
            println!("cargo:rerun-if-changed={git}/{f}");
        }
    }
    for p in [
        "src",
        "build.rs",
        "../mps-nostd/src",
        "cases",
        "../Cargo.toml",
    ] {
        println!("cargo:rerun-if-changed={p}");
    }
}
