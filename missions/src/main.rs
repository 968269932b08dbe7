use clap::Parser;
use missions::commands::exit;

fn main() -> std::process::ExitCode {
    let cli = match missions::commands::Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => return missions::commands::clap_exit(&e),
    };
    match missions::commands::run(cli) {
        // A command that stops early on Ctrl-C keeps what it has done and says so.
        Ok(()) if recording::interrupt::requested() => {
            eprintln!("interrupted: what is written covers the part that ran");
            std::process::ExitCode::from(exit::INTERRUPTED)
        }
        Ok(()) => std::process::ExitCode::from(exit::SUCCESS),
        Err(e) => {
            if !matches!(e, missions::Error::BrokenPipe) {
                eprintln!("error: {e}");
            }
            std::process::ExitCode::from(exit::status(&e))
        }
    }
}
