//! The command line of `mps` (clap derive): one `Parser` with a subcommand enum; each
//! subcommand group's arguments and code live in their own module.

mod compare;
mod export;
mod export_core;
mod inspect;
mod run;
mod sweep;

use anyhow::Result;
use clap::{Parser, Subcommand};

/// Moving Particle Semi-implicit simulations of dam breaks.
#[derive(Debug, Parser)]
#[command(name = "mps", version, long_version = crate::provenance::LONG_VERSION, about)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// Subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run a case (a `.toml` path or a bundled case name) and write CSV output.
    Run(run::RunArgs),
    /// Continue a killed run from the newest valid checkpoint in its output folder,
    /// appending to its outputs; ends as the uninterrupted run would have.
    Resume(run::ResumeArgs),
    /// Find the first step at which two runs' `digests.csv` differ.
    Diverge(inspect::DivergeArgs),
    /// Check a case: particle counts, memory, dt and Courant estimate. Runs nothing.
    Check(inspect::CheckArgs),
    /// List the bundled cases, or print one (`--show NAME`) to start from.
    Cases(inspect::CasesArgs),
    /// Time the solver: particle-steps per second, time per phase, CG iterations.
    Bench(inspect::BenchArgs),
    /// Compare a run's `front.csv` with Koshizuka & Oka (1996) and Martin & Moyce (1952).
    Compare(compare::CompareArgs),
    /// Compare a run of `zhou_1999` (its `probes.csv`) with Zhou et al. (1999): P2
    /// arrival, first-impact peak (10 ms and 30 ms means) and plateau; H1/H2 depths;
    /// and the VOF reference of Abdolmaleki et al. (2004) under the same definitions.
    CompareZhou(compare::ZhouArgs),
    /// Draw `front.png` and `height.png` of a run's output folder, with reference data.
    Plot(export::PlotArgs),
    /// Run a case at several spacings (`--l0 a,b,c`) and write the convergence table of
    /// its comparison measures (`sweep.csv`, with the observed order) and their charts.
    Sweep(sweep::SweepArgs),
    /// Convert a `particles_NNNNNN.csv` snapshot into a textbook `.prof` file.
    ExportProf(export::ExportProfArgs),
    /// Write a case as the core starts it (`core.json`, `particles.csv`) for
    /// `tools/replay`, which runs it with the core in f64 or in f32.
    ExportCore(export_core::ExportCoreArgs),
    /// Print a shell completion script: `mps completions bash > ~/.local/share/bash-completion/completions/mps`.
    Completions {
        /// The shell.
        #[arg(value_enum)]
        shell: clap_complete::Shell,
    },
}

/// Runs the parsed command; the process exit code is non-zero on `Err`.
pub fn execute(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Run(a) => run::run(a),
        Command::Resume(a) => run::resume(a),
        Command::Diverge(a) => crate::exit::input_or_io(inspect::diverge(a)),
        // Everything `check` refuses is the input's fault.
        Command::Check(a) => crate::exit::bad_input(inspect::check(a)),
        Command::Cases(a) => inspect::cases(a),
        Command::Bench(a) => crate::exit::input_or_io(inspect::bench(a)),
        Command::Compare(a) => crate::exit::input_or_io(compare::compare(a)),
        Command::CompareZhou(a) => crate::exit::input_or_io(compare::zhou(a)),
        Command::Plot(a) => crate::exit::input_or_io(export::plot(a)),
        Command::ExportProf(a) => crate::exit::input_or_io(export::export_prof(a)),
        Command::ExportCore(a) => crate::exit::input_or_io(export_core::export_core(a)),
        Command::Sweep(a) => sweep::sweep(a),
        Command::Completions { shell } => {
            let mut cmd = <Cli as clap::CommandFactory>::command();
            clap_complete::generate(shell, &mut cmd, "mps", &mut std::io::stdout());
            Ok(())
        }
    }
}

/// Loads a case by path or bundled name, refined to `l0` when given.
fn load(case: &str, l0: Option<f64>, sets: &[String]) -> Result<crate::case::Case> {
    crate::exit::bad_input(crate::case::Case::load_at(case, sets, l0))
}
