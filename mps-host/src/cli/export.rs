//! `mps plot` and `mps export-prof`: a run's output turned into pictures or another
//! code's particle file.

use crate::output::prof::{self, Dialect};
use crate::output::vtk;
use crate::plot::{self, Format, PlotOptions};
use anyhow::Result;
use clap::Args;
use std::path::PathBuf;

/// Arguments of `mps plot`.
#[derive(Debug, Args)]
pub struct PlotArgs {
    /// Output folder of a run.
    dir: PathBuf,
    /// Also draw each snapshot, fluid coloured by pressure.
    #[arg(long)]
    snapshots: bool,
    /// Only the snapshots closest to these times in seconds (implies --snapshots).
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
    times: Option<Vec<f64>>,
    /// Also write `movie.gif`: every snapshot, coloured by pressure, with its time.
    #[arg(long)]
    movie: bool,
    /// Frames per second of the movie.
    #[arg(
        long,
        default_value_t = 10,
        requires = "movie",
        allow_negative_numbers = true
    )]
    fps: u32,
    /// File format of the charts and snapshot pictures.
    #[arg(long, value_enum, default_value_t = Format::Png)]
    format: Format,
    /// The pressure colour scale `LO,HI` in Pa of every picture and movie frame (by
    /// default the pictures of one call share the largest of their 98th percentiles).
    #[arg(long, value_name = "LO,HI", allow_hyphen_values = true)]
    range: Option<String>,
}

/// Arguments of `mps export-prof`.
#[derive(Debug, Args)]
pub struct ExportProfArgs {
    /// Snapshot CSV.
    snapshot: PathBuf,
    /// `.prof` file to write.
    out: PathBuf,
    /// Time written on the first line (default: from `particles.pvd` or `summary.json`
    /// beside the snapshot, else 0).
    #[arg(long, allow_negative_numbers = true)]
    time: Option<f64>,
    /// Numbering of particle types: `textbook` (fluid 0, wall 2, dummy 3, ghost -1) or
    /// `mps-basic` (fluid 1, wall 2, dummy 3, ghost 0).
    #[arg(long, value_enum, default_value_t = Dialect::Textbook)]
    dialect: Dialect,
}

pub(super) fn plot(a: PlotArgs) -> Result<()> {
    let opts = PlotOptions {
        snapshots: a.snapshots,
        times: a.times,
        movie_fps: a.movie.then_some(a.fps),
        format: a.format,
        range: a
            .range
            .as_deref()
            .map(plot::snapshot::parse_range)
            .transpose()
            .map_err(|e| crate::exit::tag(crate::exit::Exit::BadInput, e))?,
    };
    for f in plot::run(&a.dir, &opts)? {
        println!("{}", f.display());
    }
    Ok(())
}

pub(super) fn export_prof(a: ExportProfArgs) -> Result<()> {
    let snap = crate::output::read_snapshot(&a.snapshot)?;
    if snap.is_empty() {
        anyhow::bail!(
            "{} holds no particles: nothing to export",
            a.snapshot.display()
        );
    }
    if !snap.z.is_empty() {
        return Err(crate::exit::tag(
            crate::exit::Exit::BadInput,
            anyhow::anyhow!(
                "{} is a 3D snapshot: a `.prof` file starts a 2D run (`geometry.initial`), so its z would be lost",
                a.snapshot.display()
            ),
        ));
    }
    let t = a.time.or_else(|| vtk::snapshot_time(&a.snapshot));
    if t.is_none() {
        eprintln!("note: time of {} unknown, writing 0", a.snapshot.display());
    }
    let particles = prof::from_snapshot(&snap);
    prof::write(&a.out, t.unwrap_or(0.0), &particles, a.dialect)?;
    println!(
        "{} particles written to {}",
        particles.len(),
        a.out.display()
    );
    Ok(())
}
