use clap::Parser;
use std::process::ExitCode;
use touchdown::{app, cli::Cli};

fn main() -> ExitCode {
    let cli = Cli::parse();
    match app::run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            eprintln!("touchdown: {err}");
            ExitCode::from(err.exit_code())
        }
    }
}
