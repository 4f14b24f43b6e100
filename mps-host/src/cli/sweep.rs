//! `mps sweep`: a case at several spacings and the convergence table of its measures.

use crate::sweep::{self, SweepOptions};
use anyhow::Result;
use clap::Args;
use std::path::PathBuf;

/// Arguments of `mps sweep`.
#[derive(Debug, Args)]
pub struct SweepArgs {
    /// A `.toml` path or a bundled case name.
    case: String,
    /// The spacings in metres, comma-separated (`--l0 0.01,0.005,0.0025`).
    #[arg(
        long,
        value_delimiter = ',',
        required = true,
        allow_negative_numbers = true
    )]
    l0: Vec<f64>,
    /// Override one case key at every spacing (repeatable), as `mps run --set`.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    sets: Vec<String>,
    /// Folder of the study (default `out/<case>_sweep`): a folder per spacing,
    /// `sweep.csv` and the charts.
    #[arg(long)]
    out: Option<PathBuf>,
    /// End time in seconds, overriding the case's.
    #[arg(long, allow_negative_numbers = true)]
    end_time: Option<f64>,
    /// Threads of each run (the same bits for any count).
    #[arg(long)]
    threads: Option<usize>,
    /// Passed to each run (`mps run --force`).
    #[arg(long)]
    force: bool,
    /// No line per run on stderr.
    #[arg(long)]
    quiet: bool,
}

pub(super) fn sweep(a: SweepArgs) -> Result<()> {
    let name = std::path::Path::new(&a.case)
        .file_stem()
        .map_or_else(|| a.case.clone(), |s| s.to_string_lossy().into_owned());
    let out = a
        .out
        .unwrap_or_else(|| PathBuf::from("out").join(format!("{name}_sweep")));
    let opts = SweepOptions {
        l0: a.l0,
        sets: a.sets,
        out: out.clone(),
        end_time: a.end_time,
        threads: a.threads,
        force: a.force,
        quiet: a.quiet,
    };
    let rows = sweep::sweep(&a.case, &opts)?;
    print!("{}", sweep::table(&rows));
    println!("written: {}", out.join("sweep.csv").display());
    Ok(())
}
