//! Recovering an MCAP recording cut short (SIGKILL, a power cut, a cluster's time limit):
//! every message in its complete chunks is rewritten with the summary and footer that
//! seeking readers (`mcap.reader.make_reader(f).get_summary()`, `iter_messages()`) need.
//!
//! The writer closes a chunk every 0.25 s of simulated time (`mcap_thread`), so a killed run
//! keeps its messages to within about 0.35 s of simulated time before the kill.

use std::io::BufWriter;
use std::path::{Path, PathBuf};

use mcap::read::Options;

use crate::RecordingError;

/// What [`recover_mcap`] found and wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct Recovered {
    /// The file written.
    pub path: PathBuf,
    /// Messages recovered.
    pub messages: u64,
    /// Log time of the last recovered message, s.
    pub last_time_s: Option<f64>,
    /// Whether the input already had its summary (a whole file: nothing was lost).
    pub was_complete: bool,
    /// Where reading stopped, when the file was cut short.
    pub cut_short: Option<String>,
}

/// Reads `input` as far as it is whole and writes its messages, with a summary, to `output`
/// (which may be `input`: the new file replaces it by an atomic rename).
pub fn recover_mcap(input: &Path, output: &Path) -> Result<Recovered, RecordingError> {
    let bytes = std::fs::read(input).map_err(|e| RecordingError::open(input, e))?;
    let was_complete = matches!(mcap::Summary::read(&bytes), Ok(Some(_)));
    let stream = mcap::MessageStream::new_with_options(&bytes, Options::IgnoreEndMagic.into())
        .map_err(|e| RecordingError::open(input, format!("not an MCAP file: {e}")))?;
    let dir = output
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let temp = tempfile::NamedTempFile::new_in(dir).map_err(|e| RecordingError::open(output, e))?;
    crate::make_readable(temp.as_file()).map_err(|e| RecordingError::open(output, e))?;
    let file = temp.reopen().map_err(|e| RecordingError::open(output, e))?;
    let mut writer = mcap::WriteOptions::new()
        .compression(Some(mcap::Compression::Zstd))
        .compression_level(1)
        .create(BufWriter::new(file))
        .map_err(|e| RecordingError::open(output, e))?;
    let (mut messages, mut last, mut cut_short) = (0, None, None);
    for message in stream {
        match message {
            Ok(m) => {
                writer
                    .write(&m)
                    .map_err(|e| RecordingError::write(output, e))?;
                messages += 1;
                last = Some(m.log_time as f64 * 1e-9);
            }
            // A truncated chunk or record: everything before it is kept.
            Err(e) => {
                cut_short = Some(e.to_string());
                break;
            }
        }
    }
    writer
        .finish()
        .map_err(|e| RecordingError::write(output, e))?;
    drop(writer);
    temp.persist(output)
        .map_err(|e| RecordingError::write(output, e))?;
    Ok(Recovered {
        path: output.to_path_buf(),
        messages,
        last_time_s: last,
        was_complete,
        cut_short,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::foxglove::Time;
    use crate::mcap_thread::McapSetup;

    /// A file cut at any byte is recovered to its last whole chunk, and the result has a
    /// summary that counts exactly the recovered messages.
    #[test]
    fn a_cut_file_is_recovered_to_its_last_whole_chunk() {
        let dir = tempfile::tempdir().unwrap();
        let whole = dir.path().join("whole.mcap");
        let mut setup = McapSetup::create(Some(&whole), None, &crate::LiveLog::default()).unwrap();
        let schema = serde_json::json!({"type": "object"});
        let channel = setup.channel("test.Value", &schema, "/value").unwrap();
        let mut file = setup.start().unwrap();
        // 10 s at 100 Hz: 40 chunks of 0.25 s.
        for k in 0..1000u32 {
            file.write(
                channel,
                Time::from_secs(f64::from(k) * 0.01),
                serde_json::json!({"k": k}),
            );
        }
        file.finish().unwrap();
        let bytes = std::fs::read(&whole).unwrap();
        let again = recover_mcap(&whole, &dir.path().join("again.mcap")).unwrap();
        assert!(again.was_complete && again.cut_short.is_none());
        assert_eq!(again.messages, 1000);
        for cut in [bytes.len() / 3, bytes.len() / 2, bytes.len() - 40] {
            let cut_path = dir.path().join("cut.mcap");
            std::fs::write(&cut_path, &bytes[..cut]).unwrap();
            assert!(
                mcap::Summary::read(&bytes[..cut]).is_err()
                    || !matches!(mcap::Summary::read(&bytes[..cut]), Ok(Some(_)))
            );
            let r = recover_mcap(&cut_path, &cut_path).unwrap();
            assert!(!r.was_complete);
            let fixed = std::fs::read(&cut_path).unwrap();
            let summary = mcap::Summary::read(&fixed).unwrap().expect("a summary");
            assert_eq!(summary.stats.unwrap().message_count, r.messages);
            // Whole chunks are kept: at most the last 0.25 s chunk (plus a partial one) is lost
            // against the bytes kept, which is about proportional to the cut.
            let kept_s = r.last_time_s.unwrap();
            let expected_s = 10.0 * cut as f64 / bytes.len() as f64;
            assert!(
                kept_s > expected_s - 1.0 && kept_s <= 9.99 + 1e-9,
                "cut {cut}: kept to {kept_s} s"
            );
        }
    }
}
