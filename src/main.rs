//! The `hexapod` command-line tool.

use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    let cli = hexapod::cli::Cli::parse();
    match hexapod::cli::run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            // In batch mode every failed line already printed its JSON error.
            if e.kind != "batch" {
                println!("{}", e.to_json());
            }
            eprintln!("hexapod: {e}");
            ExitCode::FAILURE
        }
    }
}
