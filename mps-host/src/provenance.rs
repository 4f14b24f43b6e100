//! What built this `mps` and what a run read: the build (version, git commit and dirty
//! flag, rustc, target, profile; set by `build.rs`), the command line, the UTC start
//! time and the SHA-256 of every input file, all written into `summary.json`.

use crate::input::Input;
use serde::Serialize;
use std::path::Path;

/// The build of this binary.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Build {
    /// Crate version.
    pub version: &'static str,
    /// Git commit of the source tree (`unknown` outside a git checkout).
    pub commit: &'static str,
    /// Whether tracked files differed from the commit (`true`, `false`, `unknown`).
    pub dirty: &'static str,
    /// `rustc --version` of the compiler.
    pub rustc: &'static str,
    /// Target triple.
    pub target: &'static str,
    /// Cargo profile (`debug` or `release`).
    pub profile: &'static str,
}

/// This binary's build.
pub const BUILD: Build = Build {
    version: env!("CARGO_PKG_VERSION"),
    commit: env!("MPS_BUILD_COMMIT"),
    dirty: env!("MPS_BUILD_DIRTY"),
    rustc: env!("MPS_BUILD_RUSTC"),
    target: env!("MPS_BUILD_TARGET"),
    profile: env!("MPS_BUILD_PROFILE"),
};

/// `mps --version`'s long text.
pub const LONG_VERSION: &str = concat!(
    env!("CARGO_PKG_VERSION"),
    "\ncommit:  ",
    env!("MPS_BUILD_COMMIT"),
    "\ndirty:   ",
    env!("MPS_BUILD_DIRTY"),
    "\nrustc:   ",
    env!("MPS_BUILD_RUSTC"),
    "\ntarget:  ",
    env!("MPS_BUILD_TARGET"),
    "\nprofile: ",
    env!("MPS_BUILD_PROFILE"),
);

impl Build {
    /// One line: version, short commit (with `+dirty`), target and profile.
    pub fn version_line(&self) -> String {
        let short = &self.commit[..self.commit.len().min(12)];
        let dirty = if self.dirty == "true" { "+dirty" } else { "" };
        format!(
            "{} ({short}{dirty}, {}, {})",
            self.version, self.target, self.profile
        )
    }
}

/// The case input named `spec` on the command line: the file, or the bundled case's
/// text as `bundled:NAME`; `None` when it is neither.
pub fn case_input(spec: &str) -> Option<Input> {
    let path = Path::new(spec);
    if path.is_file() {
        return Input::of_file("case", path).ok();
    }
    crate::case::BUNDLED
        .iter()
        .find(|(n, _)| *n == spec)
        .map(|(n, text)| Input::of_bytes("case", &format!("bundled:{n}"), text.as_bytes()))
}

/// The inputs of a run of `case` besides its case file: its `geometry.initial` file and
/// the files its polygons were read from.
pub fn case_files(case: &crate::case::Case) -> anyhow::Result<Vec<Input>> {
    let g = &case.geometry;
    let initial = g.initial.iter().map(|p| ("initial", Path::new(p.as_str())));
    let polygons = g
        .polygons
        .iter()
        .filter_map(|p| p.read_from.as_deref())
        .map(|p| ("polygon", p));
    let surfaces = g
        .surfaces
        .iter()
        .filter_map(|s| s.read_from.as_deref())
        .map(|p| ("surface", p));
    initial
        .chain(polygons)
        .chain(surfaces)
        .map(|(role, p)| Input::of_file(role, p))
        .collect()
}

/// What a session of a run was started with (`summary.json`).
#[derive(Clone, Debug, Serialize)]
pub struct Provenance {
    /// The build of `mps` that ran it.
    pub build: Build,
    /// The command line, one argument per entry.
    pub command_line: Vec<String>,
    /// Start time of the session, UTC, RFC 3339.
    pub started_utc: String,
    /// The input files and their hashes.
    pub inputs: Vec<Input>,
}

impl Provenance {
    /// This process's command line and the time now, with `inputs`.
    pub fn now(inputs: Vec<Input>) -> Self {
        Provenance {
            build: BUILD,
            command_line: std::env::args().collect(),
            started_utc: humantime::format_rfc3339_seconds(std::time::SystemTime::now())
                .to_string(),
            inputs,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_build_is_known() {
        assert_eq!(BUILD.version, env!("CARGO_PKG_VERSION"));
        assert_ne!(BUILD.target, "unknown");
        assert!(BUILD.rustc.starts_with("rustc "), "{}", BUILD.rustc);
        assert!(["debug", "release"].contains(&BUILD.profile));
    }
}
