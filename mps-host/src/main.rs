//! The `mps` command.

use clap::Parser;

fn main() -> std::process::ExitCode {
    quiet_on_closed_stdout();
    let cli = mps_host::cli::Cli::parse();
    match mps_host::cli::execute(cli) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            std::process::ExitCode::from(mps_host::exit::code(&e))
        }
    }
}

/// When the reader of stdout goes away (`mps check CASE | head -3`), `println!` panics
/// with "failed printing to stdout"; the command then stops quietly with 141, the status
/// of a process ended by SIGPIPE, instead of printing a panic. Other panics keep the
/// default report.
fn quiet_on_closed_stdout() {
    let report = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let p = info.payload();
        let msg = p
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| p.downcast_ref::<&str>().copied())
            .unwrap_or("");
        if msg.starts_with("failed printing to stdout") {
            std::process::exit(141);
        }
        report(info);
    }));
}
