//! `uatv recover FILE.mcap`: rewrites an MCAP recording cut short by a kill with the summary
//! that seeking readers need (`recording::recover`).

use std::path::PathBuf;

use clap::Args;

use crate::error::Error;

/// Flags of `uatv recover`.
#[derive(Debug, Args)]
pub struct RecoverArgs {
    /// The MCAP file of a killed run.
    pub mcap: PathBuf,
    /// Where to write the recovered file; default: in place of the input (atomic rename).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Runs `uatv recover`.
pub fn run(args: &RecoverArgs) -> Result<(), Error> {
    let out = args.out.clone().unwrap_or_else(|| args.mcap.clone());
    let r = recording::recover::recover_mcap(&args.mcap, &out)
        .map_err(|e| Error::flag("uatv recover", e))?;
    let to = r
        .last_time_s
        .map_or("no message".to_string(), |t| format!("t = {t:.3} s"));
    if r.was_complete {
        crate::say!(
            "{} was whole: {} messages to {to} rewritten to {}",
            args.mcap.display(),
            r.messages,
            out.display()
        );
    } else {
        crate::say!(
            "recovered {} messages to {to} from {} ({}) into {}",
            r.messages,
            args.mcap.display(),
            r.cut_short.as_deref().unwrap_or("no summary"),
            out.display()
        );
    }
    Ok(())
}
