use clap::Parser;

fn main() -> std::process::ExitCode {
    let cli = missions::commands::Cli::parse();
    match missions::commands::run(cli) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::ExitCode::FAILURE
        }
    }
}
