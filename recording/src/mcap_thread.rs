//! An MCAP file, a live Foxglove server, or both, written on a thread of its own: the
//! simulation thread hands each message over and returns to the physics, while JSON encoding,
//! zstd compression, the file writes and the sends to WebSocket clients run on the other core.
//! One message stream fans out to both, so the server carries exactly the file's topics and
//! messages. Messages go over in batches of [`BATCH`] (one thread wake-up per batch) and keep
//! their order; the queue is bounded. With a file, a full queue holds the simulation back (a
//! slow disk may not lose data); with only the server, a batch that finds the queue full is
//! dropped and counted (the newest data goes, the simulation never waits for a viewer).

use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::sync::mpsc::{Receiver, SyncSender, TrySendError, sync_channel};
use std::thread::JoinHandle;

use mcap::McapError;
use mcap::records::MessageHeader;
use serde::Serialize;

use crate::RecordingError;
use crate::foxglove::Time;
use crate::foxglove_live::FoxgloveLive;
use crate::rerun_live::{LiveLog, LiveReport};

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

/// A new MCAP file and/or live server whose schemas and channels are being declared.
pub struct McapSetup {
    writer: Option<Writer>,
    live: Option<FoxgloveLive>,
    /// The file's channel id of each channel, by index.
    file_ids: Vec<u16>,
    /// The file, or the server's address (errors name it).
    path: PathBuf,
    /// Whether a file is written.
    to_file: bool,
    log: LiveLog,
}

impl McapSetup {
    /// [`Self::create`] for the MCAP file and Foxglove server of `targets`.
    pub fn for_targets(targets: &crate::Targets) -> Result<Self, RecordingError> {
        Self::create(
            targets.mcap.as_deref(),
            targets.foxglove.as_deref(),
            &targets.log,
        )
    }

    /// Creates `file` (chunked, zstd-compressed) and starts a Foxglove server on `foxglove`
    /// (`HOST:PORT`), as asked; live streams report to `log` when closed.
    pub fn create(
        file: Option<&Path>,
        foxglove: Option<&str>,
        log: &LiveLog,
    ) -> Result<Self, RecordingError> {
        let writer = file
            .map(|path| {
                let f = File::create(path).map_err(|e| RecordingError::open(path, e))?;
                // zstd at its fastest level: JSON compresses about tenfold at any level, and
                // the default level took a third of the beach tow's real-time factor when
                // compression still ran on the simulation thread; here it would load the
                // writer's core instead.
                mcap::WriteOptions::new()
                    .compression(Some(mcap::Compression::Zstd))
                    .compression_level(1)
                    .create(BufWriter::new(f))
                    .map_err(|e| RecordingError::open(path, e))
            })
            .transpose()?;
        let live = foxglove
            .map(|a| FoxgloveLive::new(a).map_err(|e| RecordingError::open(Path::new(a), e)))
            .transpose()?;
        let path = match (file, &live) {
            (Some(p), _) => p.to_path_buf(),
            (None, Some(l)) => PathBuf::from(l.address()),
            (None, None) => PathBuf::new(),
        };
        Ok(Self {
            to_file: writer.is_some(),
            writer,
            live,
            file_ids: Vec::new(),
            path,
            log: log.clone(),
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
        let path = &self.path;
        let wrap = |e: McapError| RecordingError::write(path, e);
        let bytes = schema.to_string();
        let file_id = match &mut self.writer {
            Some(w) => {
                let id = w
                    .add_schema(name, "jsonschema", bytes.as_bytes())
                    .map_err(wrap)?;
                w.add_channel(id, topic, "json", &BTreeMap::new())
                    .map_err(wrap)?
            }
            None => 0,
        };
        if let Some(live) = &mut self.live {
            live.channel(name, bytes.as_bytes(), topic)
                .map_err(|e| RecordingError::open(path, e))?;
        }
        self.file_ids.push(file_id);
        Ok((self.file_ids.len() - 1) as u16)
    }

    /// Starts the live server (its channels all declared) and the writer thread; messages go
    /// to it from then on.
    pub fn start(mut self) -> Result<McapThread, RecordingError> {
        if let Some(live) = &mut self.live {
            live.serve()
                .map_err(|e| RecordingError::open(&self.path, e))?;
        }
        let (queue, jobs) = sync_channel(QUEUE);
        let terrain_wanted = self.live.as_ref().map(FoxgloveLive::terrain_wanted);
        let live_target = self
            .live
            .as_ref()
            .map(|l| format!("live Foxglove server at {}", l.address()));
        let out = Outputs {
            writer: self.writer,
            live: self.live,
            file_ids: self.file_ids,
        };
        let thread = std::thread::Builder::new()
            .name("mcap_writer".into())
            .spawn(move || run(out, jobs))
            .expect("the OS starts a thread");
        Ok(McapThread {
            queue: Some(queue),
            thread: Some(thread),
            batch: Vec::with_capacity(BATCH),
            path: self.path,
            to_file: self.to_file,
            sequence: 0,
            handed_at: 0,
            stopped: false,
            dropped: 0,
            terrain_wanted,
            live_target,
            log: self.log,
        })
    }
}

/// Where the writer thread sends each message.
struct Outputs {
    writer: Option<Writer>,
    live: Option<FoxgloveLive>,
    file_ids: Vec<u16>,
}

/// Writes a message body as JSON into the buffer it is given.
type Encode = Box<dyn FnOnce(&mut Vec<u8>) + Send>;

/// A message: its header (channel by index), how to encode its body, and whether it is for
/// the live server only (the ground re-sent to a client that joined late).
struct Job {
    header: MessageHeader,
    encode: Encode,
    live_only: bool,
}

/// Writes and sends every job; returns the messages sent to the server.
fn run(mut out: Outputs, batches: Receiver<Vec<Job>>) -> Result<u64, McapError> {
    let mut buffer = Vec::new();
    let flush_ns = Time::from_secs(FLUSH_S).nanos();
    let mut flushed_to = 0;
    let mut sent = 0;
    for batch in batches {
        let mut last_ns = None;
        for mut job in batch {
            buffer.clear();
            (job.encode)(&mut buffer);
            if let Some(live) = &out.live {
                live.log(
                    usize::from(job.header.channel_id),
                    job.header.log_time,
                    &buffer,
                );
                sent += 1;
            }
            last_ns = Some(job.header.log_time);
            let Some(writer) = out.writer.as_mut().filter(|_| !job.live_only) else {
                continue;
            };
            job.header.channel_id = out.file_ids[usize::from(job.header.channel_id)];
            writer.write_to_known_channel(&job.header, &buffer)?;
            if job.header.log_time >= flushed_to + flush_ns {
                // Ends the chunk and flushes the file: what is on disk is readable to here.
                writer.flush()?;
                flushed_to = job.header.log_time;
            }
        }
        if let (Some(live), Some(ns)) = (&out.live, last_ns) {
            live.broadcast_time(ns);
        }
    }
    if let Some(live) = &mut out.live {
        live.stop();
    }
    match out.writer {
        Some(mut w) => w.finish().map(|_| sent),
        None => Ok(sent),
    }
}

/// An MCAP file and/or live server open for messages, written by its own thread. Dropped
/// without [`Self::finish`] (a panic unwinding through the simulation, say), it still writes
/// what is queued and the summary and closes the file, so a crash does not leave a truncated
/// recording.
pub struct McapThread {
    /// Gone once the file is closed.
    queue: Option<SyncSender<Vec<Job>>>,
    thread: Option<JoinHandle<Result<u64, McapError>>>,
    batch: Vec<Job>,
    path: PathBuf,
    /// Whether a file is written (then a full queue waits instead of dropping).
    to_file: bool,
    sequence: u32,
    /// Log time of the last hand-over, ns.
    handed_at: u64,
    /// The thread stopped on a write error (which [`Self::finish`] returns).
    stopped: bool,
    /// Messages dropped because the queue was full (live server only).
    dropped: u64,
    terrain_wanted: Option<Arc<AtomicBool>>,
    /// The live server, as reported.
    live_target: Option<String>,
    log: LiveLog,
}

impl McapThread {
    /// Queues `message` on `channel` with log and publish time `t`.
    pub fn write(&mut self, channel: u16, t: Time, message: impl Serialize + Send + 'static) {
        self.queue_job(channel, t, message, false);
    }

    /// Queues `message` for the live server only (not the file).
    pub fn write_live(&mut self, channel: u16, t: Time, message: impl Serialize + Send + 'static) {
        self.queue_job(channel, t, message, true);
    }

    /// Whether a client of the live server has asked for the ground since the last call.
    pub fn take_terrain_wanted(&self) -> bool {
        self.terrain_wanted
            .as_ref()
            .is_some_and(|w| w.swap(false, std::sync::atomic::Ordering::Relaxed))
    }

    fn queue_job(
        &mut self,
        channel: u16,
        t: Time,
        message: impl Serialize + Send + 'static,
        live_only: bool,
    ) {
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
        self.batch.push(Job {
            header,
            encode,
            live_only,
        });
        if self.batch.len() >= BATCH
            || log_time >= self.handed_at + Time::from_secs(HANDOVER_S).nanos()
        {
            self.handed_at = log_time;
            self.hand_over();
        }
    }

    fn hand_over(&mut self) {
        let batch = std::mem::replace(&mut self.batch, Vec::with_capacity(BATCH));
        let Some(queue) = &self.queue else {
            self.stopped = true;
            return;
        };
        if self.to_file {
            self.stopped = queue.send(batch).is_err();
            return;
        }
        match queue.try_send(batch) {
            Ok(()) => {}
            Err(TrySendError::Full(b)) => self.dropped += b.len() as u64,
            Err(TrySendError::Disconnected(_)) => self.stopped = true,
        }
    }

    /// Writes what is queued, then the summary, and closes the file (the file, or `None` with
    /// only a live server); reports the first write error.
    pub fn finish(mut self) -> Result<Option<PathBuf>, RecordingError> {
        self.close()?;
        Ok(Some(std::mem::take(&mut self.path)).filter(|_| self.to_file))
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
        let result = thread.join();
        if let Some(target) = self.live_target.take() {
            self.log.push(LiveReport {
                target,
                sent: result
                    .as_ref()
                    .ok()
                    .and_then(|r| r.as_ref().ok())
                    .copied()
                    .unwrap_or(0),
                dropped: self.dropped,
                ended: None,
            });
        }
        match result {
            Ok(Ok(_)) => Ok(()),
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
        let mut setup = McapSetup::create(Some(&path), None, &LiveLog::default()).unwrap();
        let schema = serde_json::json!({"type": "object"});
        let channel = setup.channel("test.Value", &schema, "/value").unwrap();
        let mut file = setup.start().unwrap();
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
