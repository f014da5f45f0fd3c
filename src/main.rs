use std::process::ExitCode;
use touchdown::{app, cli};

fn main() -> ExitCode {
    // Output piped into a reader that stops early (`| head`) ends the process like any Unix
    // tool's, rather than as a panic of the next `println!`.
    #[cfg(unix)]
    // SAFETY: restoring the default disposition of one signal, before any thread starts.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let cli = cli::parse();
    match app::run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            eprintln!("touchdown: {err}");
            ExitCode::from(err.exit_code())
        }
    }
}
