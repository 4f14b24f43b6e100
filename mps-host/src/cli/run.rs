//! `mps run` and `mps resume`.

use crate::exit::{tag, Exit};
use crate::run::{self, Outcome, ResumeOptions, RunOptions};
use anyhow::Result;
use clap::Args;
use std::path::{Path, PathBuf};

/// Arguments of `mps run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// Case file or bundled case name.
    case: String,
    /// Output folder (default `out/<case name>`).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Particle spacing in metres, overriding the case (dt scales with it).
    #[arg(long, allow_negative_numbers = true)]
    l0: Option<f64>,
    /// End time in seconds (counted after `time.settle`), overriding the case.
    #[arg(long, allow_negative_numbers = true)]
    end_time: Option<f64>,
    /// Delete output files in the folder that no mps manifest lists (an old run's,
    /// written before manifests) instead of refusing.
    #[arg(long)]
    force: bool,
    #[command(flatten)]
    shown: Shown,
    #[command(flatten)]
    threads: ThreadsArg,
    /// Write the state digest every K steps to `digests.csv`.
    #[arg(
        long,
        value_name = "K",
        default_value_t = 0,
        allow_negative_numbers = true
    )]
    digest_every: u64,
    /// Write a checkpoint every K steps for `mps resume` (overrides the case's
    /// `time.checkpoint_every`; 0: none).
    #[arg(long, value_name = "K", allow_negative_numbers = true)]
    checkpoint_every: Option<u64>,
    /// Start from the particles (and velocities) of this `.prof` file instead of the
    /// case's columns and tank (overrides `geometry.initial`).
    #[arg(long, value_name = "FILE.prof")]
    initial: Option<PathBuf>,
    /// Override one case key before the checks, `--set model.source=mixed`
    /// (repeatable; keys as in `cases/README.md`).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    sets: Vec<String>,
}

/// Arguments of `mps resume`.
#[derive(Debug, Args)]
pub struct ResumeArgs {
    /// Output folder of the run (with `checkpoint_NNNNNN.bin`).
    dir: PathBuf,
    #[command(flatten)]
    shown: Shown,
    #[command(flatten)]
    threads: ThreadsArg,
}

/// `--threads N`.
#[derive(Debug, Args)]
pub struct ThreadsArg {
    /// Threads for the per-particle phases (default: the machine's cores from 4 000
    /// particles on, else 1); the results are the same bits for any number.
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    threads: Option<i64>,
}

impl ThreadsArg {
    /// The count asked for (`None`: the run's default); bad input below 1 or above 1024.
    pub fn count(&self) -> Result<Option<usize>> {
        match self.threads {
            None => Ok(None),
            Some(n @ 1..=1024) => Ok(Some(n as usize)),
            Some(n) => Err(tag(
                Exit::BadInput,
                anyhow::anyhow!("--threads {n}: allowed 1 to 1024"),
            )),
        }
    }
}

/// What a run or resume shows while it runs.
#[derive(Debug, Args)]
pub struct Shown {
    /// No progress bar and no summary line.
    #[arg(long)]
    quiet: bool,
    /// Seconds between progress lines when stderr is not a terminal (a batch job's
    /// log); 0 for none.
    #[arg(
        long,
        value_name = "SECONDS",
        default_value_t = 5.0,
        allow_negative_numbers = true
    )]
    progress_every: f64,
}

/// `--progress-every` must be a number of seconds, 0 or more.
fn check_every(s: f64) -> Result<()> {
    if s.is_finite() && s >= 0.0 {
        return Ok(());
    }
    Err(tag(
        Exit::BadInput,
        anyhow::anyhow!("--progress-every {s}: allowed 0 (none) or more seconds"),
    ))
}

pub(super) fn run(a: RunArgs) -> Result<()> {
    check_every(a.shown.progress_every)?;
    let c = super::load(&a.case, a.l0, &a.sets)?;
    if let (Some(note), false) = (c.depth_note(), a.shown.quiet) {
        eprintln!("note: {note}");
    }
    if let (Some(note), false) = (c.step_note(), a.shown.quiet) {
        eprintln!("warning: {note}");
    }
    let out = a.out.unwrap_or_else(|| PathBuf::from("out").join(&c.name));
    let o = run::run(
        &c,
        &RunOptions {
            out: Some(out.clone()),
            quiet: a.shown.quiet,
            progress_every: a.shown.progress_every,
            end_time: a.end_time,
            digest_every: a.digest_every,
            checkpoint_every: a.checkpoint_every,
            initial: a.initial,
            force: a.force,
            inputs: crate::provenance::case_input(&a.case).into_iter().collect(),
            threads: a.threads.count()?,
        },
    )?;
    report(&o, &out, a.shown.quiet)
}

pub(super) fn resume(a: ResumeArgs) -> Result<()> {
    check_every(a.shown.progress_every)?;
    let o = run::resume(
        &a.dir,
        &ResumeOptions {
            quiet: a.shown.quiet,
            progress_every: a.shown.progress_every,
            threads: a.threads.count()?,
        },
    )?;
    report(&o, &a.dir, a.shown.quiet)
}

/// Prints the summary line of a run and turns a failed run into an error.
fn report(o: &Outcome, out: &Path, quiet: bool) -> Result<()> {
    let s = &o.summary;
    if !quiet {
        println!(
            "{}: {} steps, t = {:.4} s, {} particles, {:.3e} particle-steps/s, CG {:.1} iterations/step (max {}), digest {}",
            s.case,
            s.steps,
            s.time,
            s.counts.total,
            s.particle_steps_per_second,
            s.cg_iterations_mean,
            s.cg_iterations_max,
            s.digest
        );
        let f = &s.fluid_at_end;
        println!(
            "fluid particles: {} at start; at the end {} in the tank, {} outside it, {} left the domain (retired); {} wall particles removed, {} put back across mirror walls",
            s.counts.fluid,
            f.in_tank,
            f.outside_tank,
            f.retired,
            s.walls_removed,
            s.put_back
        );
        println!("output in {}", out.display());
    }
    if let Some(e) = &o.error {
        let kind = if o.stopped_by_output {
            Exit::Io
        } else {
            Exit::RunFailed
        };
        let e = anyhow::anyhow!("run stopped: {e}; output so far kept in {}", out.display());
        return Err(tag(kind, e));
    }
    Ok(())
}
