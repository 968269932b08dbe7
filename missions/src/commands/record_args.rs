//! `--rrd FILE` and `--mcap FILE`, the live streams `--spawn`, `--connect [URL]` and
//! `--foxglove [HOST:PORT]`, shared by every command that simulates, and the report of the
//! files written and the streams sent.

use std::path::PathBuf;

use clap::Args;
use recording::{RerunLive, Targets};

use crate::error::Error;
use crate::record::Recordings;

/// The Rerun viewer's default gRPC address (`rerun` listens there).
const DEFAULT_VIEWER: &str = "rerun+http://127.0.0.1:9876/proxy";
/// The Foxglove WebSocket server's default address (Foxglove's app suggests this port).
const DEFAULT_FOXGLOVE: &str = "127.0.0.1:8765";

/// Recording flags.
#[derive(Debug, Clone, Default, Args)]
pub struct RecordArgs {
    /// Write a Rerun recording here (open it with `rerun FILE.rrd`).
    #[arg(long, value_name = "FILE.rrd")]
    pub rrd: Option<PathBuf>,
    /// Write a Foxglove MCAP recording here (open it in Foxglove).
    #[arg(long, value_name = "FILE.mcap")]
    pub mcap: Option<PathBuf>,
    /// Start a Rerun viewer (`rerun` 0.36.3 on the PATH) and stream the run into it as it
    /// goes; with `--rrd`, the file is written too.
    #[arg(long, conflicts_with = "connect")]
    pub spawn: bool,
    /// Stream the run to a Rerun viewer already running (`rerun`, 0.36.3), at a port or a
    /// gRPC URL (default rerun+http://127.0.0.1:9876/proxy); with `--rrd`, the file too.
    #[arg(long, value_name = "URL|PORT", num_args = 0..=1, default_missing_value = DEFAULT_VIEWER,
          value_parser = RerunLive::connect)]
    pub connect: Option<RerunLive>,
    /// Serve the run live to Foxglove over WebSocket (Foxglove app: Open connection → Foxglove
    /// WebSocket → ws://HOST:PORT), the MCAP file's topics and schemas (default 127.0.0.1:8765).
    #[arg(long, value_name = "HOST:PORT", num_args = 0..=1, default_missing_value = DEFAULT_FOXGLOVE,
          value_parser = foxglove_address)]
    pub foxglove: Option<String>,
}

/// `HOST:PORT` with a port from 0 to 65535 (0 picks a free one).
fn foxglove_address(value: &str) -> Result<String, String> {
    match value.rsplit_once(':') {
        Some((host, port)) if !host.is_empty() && port.parse::<u16>().is_ok() => {
            Ok(value.to_string())
        }
        _ => Err(format!(
            "{value}: give HOST:PORT with a port from 0 to 65535 (e.g. {DEFAULT_FOXGLOVE})"
        )),
    }
}

impl RecordArgs {
    /// The recordings the flags ask for.
    pub fn recordings(&self) -> Recordings {
        Recordings {
            asked: Targets {
                rrd: self.rrd.clone(),
                mcap: self.mcap.clone(),
                rerun_live: if self.spawn {
                    Some(RerunLive::Spawn)
                } else {
                    self.connect.clone()
                },
                foxglove: self.foxglove.clone(),
                log: recording::LiveLog::default(),
            },
        }
    }
}

/// Prints where the files of finished recordings are.
pub fn print_written(files: &[PathBuf]) -> Result<(), Error> {
    for f in files {
        crate::say!("wrote recording {}", f.display());
    }
    Ok(())
}

/// Prints what each live stream of `recordings` delivered (messages sent and dropped).
pub fn print_live(recordings: &Recordings) -> Result<(), Error> {
    for r in recordings.asked.log.take() {
        crate::say!("{r}");
    }
    Ok(())
}
