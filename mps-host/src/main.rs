//! The `mps` command.

use clap::Parser;

fn main() -> std::process::ExitCode {
    let cli = mps_host::cli::Cli::parse();
    match mps_host::cli::execute(cli) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            std::process::ExitCode::from(mps_host::exit::code(&e))
        }
    }
}
