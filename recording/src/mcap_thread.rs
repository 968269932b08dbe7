//! An MCAP file written on a thread of its own: the simulation thread hands each message
//! over and returns to the physics, while JSON encoding, zstd compression and the file
//! writes run on the other core. Messages go over in batches of [`BATCH`] (one thread wake-up
//! per batch) and keep their order; the queue is bounded so a slow disk holds the simulation
//! back instead of filling memory.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::sync::mpsc::{Receiver, SyncSender, sync_channel};
use std::thread::JoinHandle;

use mcap::McapError;
use mcap::records::MessageHeader;
use serde::Serialize;

use crate::RecordingError;
use crate::foxglove::Time;

/// Messages handed over at once.
const BATCH: usize = 64;
/// Simulated time after which a batch is handed over even when not full, s.
const HANDOVER_S: f64 = 0.1;
/// Simulated time after which the writer closes its chunk and flushes the file, s: a process
/// killed outright (SIGKILL, power cut) leaves a file whose messages a reader recovers to
/// within `HANDOVER_S + FLUSH_S` of simulated time before the kill (`recover`).
const FLUSH_S: f64 = 0.25;
/// Batches queued for the writer thread before the simulation waits for it.
const QUEUE: usize = 16;

type Writer = mcap::Writer<BufWriter<File>>;

/// A new MCAP file whose schemas and channels are being declared.
pub struct McapSetup {
    writer: Writer,
    path: PathBuf,
}

impl McapSetup {
    /// Creates `path`: chunked, zstd-compressed.
    pub fn create(path: &Path) -> Result<Self, RecordingError> {
        let file = File::create(path).map_err(|e| RecordingError::open(path, e))?;
        // zstd at its fastest level: JSON compresses about tenfold at any level, and the
        // default level took a third of the beach tow's real-time factor when compression
        // still ran on the simulation thread; here it would load the writer's core instead.
        let writer = mcap::WriteOptions::new()
            .compression(Some(mcap::Compression::Zstd))
            .compression_level(1)
            .create(BufWriter::new(file))
            .map_err(|e| RecordingError::open(path, e))?;
        Ok(Self {
            writer,
            path: path.to_path_buf(),
        })
    }

    /// Declares a JSON channel on `topic` whose messages follow the JSON Schema `schema`
    /// named `name` (Foxglove recognises its well-known schemas by name); returns its id.
    pub fn channel(
        &mut self,
        name: &str,
        schema: &serde_json::Value,
        topic: &str,
    ) -> Result<u16, RecordingError> {
        let wrap = |e: McapError| RecordingError::write(&self.path, e);
        let id = self
            .writer
            .add_schema(name, "jsonschema", schema.to_string().as_bytes())
            .map_err(wrap)?;
        self.writer
            .add_channel(id, topic, "json", &BTreeMap::new())
            .map_err(wrap)
    }

    /// Starts the writer thread; messages go to it from then on.
    pub fn start(self) -> McapThread {
        let (queue, jobs) = sync_channel(QUEUE);
        let writer = self.writer;
        let thread = std::thread::Builder::new()
            .name("mcap_writer".into())
            .spawn(move || run(writer, jobs))
            .expect("the OS starts a thread");
        McapThread {
            queue: Some(queue),
            thread: Some(thread),
            batch: Vec::with_capacity(BATCH),
            path: self.path,
            sequence: 0,
            handed_at: 0,
            stopped: false,
        }
    }
}

/// Writes a message body as JSON into the buffer it is given.
type Encode = Box<dyn FnOnce(&mut Vec<u8>) + Send>;

/// A message: its header and how to encode its body.
struct Job {
    header: MessageHeader,
    encode: Encode,
}

fn run(mut writer: Writer, batches: Receiver<Vec<Job>>) -> Result<(), McapError> {
    let mut buffer = Vec::new();
    let flush_ns = Time::from_secs(FLUSH_S).nanos();
    let mut flushed_to = 0;
    for job in batches.into_iter().flatten() {
        buffer.clear();
        (job.encode)(&mut buffer);
        writer.write_to_known_channel(&job.header, &buffer)?;
        if job.header.log_time >= flushed_to + flush_ns {
            // Ends the chunk and flushes the file: what is on disk is readable to here.
            writer.flush()?;
            flushed_to = job.header.log_time;
        }
    }
    writer.finish().map(drop)
}

/// An MCAP file open for messages, written by its own thread. Dropped without [`Self::finish`]
/// (a panic unwinding through the simulation, say), it still writes what is queued and the
/// summary and closes the file, so a crash does not leave a truncated recording.
pub struct McapThread {
    /// Gone once the file is closed.
    queue: Option<SyncSender<Vec<Job>>>,
    thread: Option<JoinHandle<Result<(), McapError>>>,
    batch: Vec<Job>,
    path: PathBuf,
    sequence: u32,
    /// Log time of the last hand-over, ns.
    handed_at: u64,
    /// The thread stopped on a write error (which [`Self::finish`] returns).
    stopped: bool,
}

impl McapThread {
    /// Queues `message` on `channel` with log and publish time `t`.
    pub fn write(&mut self, channel: u16, t: Time, message: impl Serialize + Send + 'static) {
        if self.stopped {
            return;
        }
        self.sequence += 1;
        let header = MessageHeader {
            channel_id: channel,
            sequence: self.sequence,
            log_time: t.nanos(),
            publish_time: t.nanos(),
        };
        let encode = Box::new(move |buffer: &mut Vec<u8>| {
            serde_json::to_writer(buffer, &message).expect("messages serialise");
        });
        let log_time = header.log_time;
        self.batch.push(Job { header, encode });
        if self.batch.len() >= BATCH
            || log_time >= self.handed_at + Time::from_secs(HANDOVER_S).nanos()
        {
            self.handed_at = log_time;
            self.hand_over();
        }
    }

    fn hand_over(&mut self) {
        let batch = std::mem::replace(&mut self.batch, Vec::with_capacity(BATCH));
        self.stopped = match &self.queue {
            Some(queue) => queue.send(batch).is_err(),
            None => true,
        };
    }

    /// Writes what is queued, then the summary, and closes the file; reports the first write
    /// error.
    pub fn finish(mut self) -> Result<PathBuf, RecordingError> {
        self.close()?;
        Ok(std::mem::take(&mut self.path))
    }

    /// Hands over the last batch, ends the writer thread's queue and waits for it to write
    /// the summary (once; later calls do nothing).
    fn close(&mut self) -> Result<(), RecordingError> {
        let Some(thread) = self.thread.take() else {
            return Ok(());
        };
        if !self.stopped {
            self.hand_over();
        }
        self.queue = None;
        match thread.join() {
            Ok(Ok(())) => Ok(()),
            Ok(Err(e)) => Err(RecordingError::write(&self.path, e)),
            Err(_) => Err(RecordingError::write(
                &self.path,
                "the MCAP writer thread panicked",
            )),
        }
    }
}

impl Drop for McapThread {
    fn drop(&mut self) {
        // Nobody is left to report a write error to: the file is closed as well as it can be.
        let _ = self.close();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A recording dropped mid-run (as by a panic's unwinding) is still a whole MCAP file:
    /// every message written before, then the summary.
    #[test]
    fn a_dropped_recording_is_closed_with_its_summary() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("dropped.mcap");
        let mut setup = McapSetup::create(&path).unwrap();
        let schema = serde_json::json!({"type": "object"});
        let channel = setup.channel("test.Value", &schema, "/value").unwrap();
        let mut file = setup.start();
        for k in 0..(3 * BATCH as u32 + 5) {
            file.write(
                channel,
                Time::from_secs(f64::from(k)),
                serde_json::json!({"k": k}),
            );
        }
        let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(move || {
            let _recording = file;
            panic!("a simulation fails while recording");
        }));
        assert!(result.is_err());
        let bytes = std::fs::read(&path).unwrap();
        let summary = mcap::Summary::read(&bytes).unwrap().expect("a summary");
        let stats = summary.stats.expect("statistics");
        assert_eq!(stats.message_count, 3 * BATCH as u64 + 5);
        let last = mcap::MessageStream::new(&bytes)
            .unwrap()
            .last()
            .unwrap()
            .unwrap();
        assert_eq!(
            last.log_time,
            Time::from_secs(f64::from(3 * BATCH as u32 + 4)).nanos()
        );
    }
}
