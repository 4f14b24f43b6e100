//! `mps export-core`: a case as the core starts it, its parameters and its particles, so
//! that a build of the core in the other precision can run the same start
//! (`tools/replay`, which builds `mps-nostd` with or without its `f32` feature).

use anyhow::{bail, Context, Result};
use clap::Args;
use mps_nostd::{Params, Solver};
use serde::Serialize;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Arguments of `mps export-core`.
#[derive(Debug, Args)]
pub struct ExportCoreArgs {
    /// Case file or bundled case name.
    case: String,
    /// Folder to write `core.json` and `particles.csv` into (created; files already
    /// there are not overwritten).
    out: PathBuf,
    /// Particle spacing override.
    #[arg(long, allow_negative_numbers = true)]
    l0: Option<f64>,
    /// Override one case key, as for `mps run` (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    sets: Vec<String>,
}

/// `core.json`: the core's parameters and what a replay needs to run and scale the case.
#[derive(Serialize)]
struct CoreFile {
    /// The case's name.
    case: String,
    /// Space dimensions.
    dimension: usize,
    /// The core parameters the run starts with.
    params: Params,
    /// End time of the run (s).
    end: f64,
    /// The interval of the front rows (s).
    output_interval: f64,
    /// The release time (s): `T = (t - release) sqrt(2 g / L)`.
    release: f64,
    /// The reference width `L` of the dimensionless front and time (m).
    length: f64,
    /// Gravity (m/s^2).
    gravity: f64,
    /// The first water column `[x, y, width, height]` (m): where the floor pressure is
    /// read against `rho g h` ([`crate::measure::rest::floor_pressure_ratio`]).
    column: Option<[f64; 4]>,
    /// The digest of the prepared state (before the first step).
    start_digest: String,
}

/// Writes the case's start for `tools/replay`.
pub fn export_core(a: ExportCoreArgs) -> Result<()> {
    let c = super::load(&a.case, a.l0, &a.sets)?;
    for f in ["core.json", "particles.csv"] {
        let path = a.out.join(f);
        if path.exists() {
            bail!("{} exists: export-core writes into a new folder or beside other files, never over them", path.display());
        }
    }
    std::fs::create_dir_all(&a.out).with_context(|| format!("creating {}", a.out.display()))?;
    let mut arenas = crate::run::arenas_for(&c)?;
    match c.dimension() {
        3 => write(&c, &crate::run::start::<3>(&c, &mut arenas)?, &a.out),
        _ => write(&c, &crate::run::start::<2>(&c, &mut arenas)?, &a.out),
    }
}

/// `core.json` and `particles.csv` of the prepared solver `s` of case `c` in `dir`.
fn write<const D: usize>(c: &crate::case::Case, s: &Solver<D>, dir: &Path) -> Result<()> {
    let file = CoreFile {
        case: c.name.clone(),
        dimension: D,
        params: *s.params(),
        end: c.time.run_end(),
        output_interval: c.time.output_interval,
        release: c.release_time(),
        length: c.reference_width(),
        gravity: c.fluid.gravity,
        column: c
            .geometry
            .columns
            .first()
            .map(|k| [k.x, k.y, k.width, k.height]),
        start_digest: format!("{:016x}", s.digest()),
    };
    let json = serde_json::to_string_pretty(&file)?;
    std::fs::write(dir.join("core.json"), json + "\n")?;
    // Rust prints the shortest decimal that reads back to the same f64: the replay's
    // f64 build starts from the same bits.
    let mut csv = String::from("kind,x,y,z,u,v,w\n");
    let three = |a: &[f64], i: usize| a.get(i).copied().unwrap_or(0.0);
    for i in 0..s.len() {
        // The core's own code (`Kind::from_code` reads it back).
        let kind = s.kind(i) as u32;
        let (x, y, u, v) = (s.x()[i], s.y()[i], s.u()[i], s.v()[i]);
        let (z, w) = (three(s.z(), i), three(s.w(), i));
        writeln!(csv, "{kind},{x:?},{y:?},{z:?},{u:?},{v:?},{w:?}")?;
    }
    std::fs::write(dir.join("particles.csv"), csv)?;
    println!(
        "{}: {} particles, start digest {} -> {}",
        c.name,
        s.len(),
        file.start_digest,
        dir.display()
    );
    Ok(())
}
