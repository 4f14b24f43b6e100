//! The command line of `mps` (clap derive).

use crate::case::{Case, BUNDLED};
use crate::run::{self, RunOptions};
use anyhow::Result;
use clap::{Parser, Subcommand};
use mps_nostd::Capacity;
use std::path::PathBuf;

/// Moving Particle Semi-implicit simulations of dam breaks.
#[derive(Debug, Parser)]
#[command(name = "mps", version, about)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// Subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run a case (a `.toml` path or a bundled case name) and write CSV output.
    Run {
        /// Case file or bundled case name.
        case: String,
        /// Output folder (default `out/<case name>`).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Particle spacing in metres, overriding the case (dt scales with it).
        #[arg(long)]
        l0: Option<f64>,
        /// End time in seconds, overriding the case.
        #[arg(long)]
        end_time: Option<f64>,
        /// No progress bar and no summary line.
        #[arg(long)]
        quiet: bool,
    },
    /// Check a case: particle counts, memory, dt and Courant estimate. Runs nothing.
    Check {
        /// Case file or bundled case name.
        case: String,
        /// Particle spacing override.
        #[arg(long)]
        l0: Option<f64>,
    },
    /// List the bundled cases.
    Cases,
}

fn load(case: &str, l0: Option<f64>) -> Result<Case> {
    let mut c = Case::load(case)?;
    if let Some(l0) = l0 {
        c.refine(l0)?;
    }
    Ok(c)
}

/// Runs the parsed command; the process exit code is non-zero on `Err`.
pub fn execute(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Run {
            case,
            out,
            l0,
            end_time,
            quiet,
        } => {
            let c = load(&case, l0)?;
            let out = out.unwrap_or_else(|| PathBuf::from("out").join(&c.name));
            let o = run::run(
                &c,
                &RunOptions {
                    out: Some(out.clone()),
                    quiet,
                    end_time,
                },
            )?;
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
                println!("output in {}", out.display());
            }
            if let Some(e) = o.error {
                anyhow::bail!("run stopped: {e}; output so far kept in {}", out.display());
            }
            Ok(())
        }
        Command::Check { case, l0 } => {
            let c = load(&case, l0)?;
            let n = c.counts();
            let p = c.params();
            let cap = Capacity::for_particles(n.iter().sum(), &p);
            let vscale = (2.0 * c.fluid.gravity * c.reference_height()).sqrt();
            println!("case {}: {}", c.name, c.description);
            println!(
                "particles: fluid {}, wall {}, dummy {}, total {}",
                n[0],
                n[1],
                n[2],
                n.iter().sum::<usize>()
            );
            println!(
                "capacity: {} neighbours/particle, {} grid cells; memory {} bytes",
                cap.neighbours,
                cap.cells,
                cap.bytes()
            );
            println!(
                "dt = {:e} s, {} steps to t = {} s; Courant estimate at sqrt(2 g H0) = {:.2} m/s: {:.3} (limit {}); diffusion number nu dt/l0^2 = {:.2e}",
                p.dt,
                (c.time.end / p.dt).round(),
                c.time.end,
                vscale,
                p.dt * vscale / p.l0,
                p.courant_max,
                p.viscosity * p.dt / (p.l0 * p.l0)
            );
            Ok(())
        }
        Command::Cases => {
            for (name, text) in BUNDLED {
                let d = Case::from_toml(text)
                    .map(|c| c.description)
                    .unwrap_or_default();
                println!("{name:24} {d}");
            }
            Ok(())
        }
    }
}
