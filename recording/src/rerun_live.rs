//! Where a Rerun recording goes: a `.rrd` file, a live viewer (spawned, or one already running
//! and reached over gRPC), or both at once through one [`TeeSink`], so the live stream carries
//! exactly what the file holds (blueprint, timeline, entities).
//!
//! The live side never holds the simulation back: messages for the viewer wait in a queue of at
//! most [`LIVE_QUEUE`] messages and [`LIVE_QUEUE_BYTES`] in front of the gRPC client, and when
//! that queue is full (a viewer slower than the run) the newest message is dropped and counted.
//! A viewer closed mid-run ends the stream, not the run: what follows is counted as dropped.
//! Closing waits at most 2 × [`LIVE_FLUSH_S`] + 2 s for a viewer that stopped reading. The file
//! side keeps the SDK's own back-pressure (a disk is not allowed to lose data).

use std::fmt;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::mpsc::{Receiver, SyncSender, TrySendError, sync_channel};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use rerun::blueprint::Blueprint;
use rerun::external::re_uri::{ProxyUri, RedapUri};
use rerun::log::{ChunkBatcherConfig, LogMsg};
use rerun::sink::{FileSink, GrpcSink, GrpcSinkConnectionState, LogSink, SinkFlushError};
use rerun::{RecordingStream, RecordingStreamBuilder};

use crate::RecordingError;

/// Messages (Arrow chunks, a few kB to a few MB each) queued for the viewer before the newest
/// is dropped.
pub const LIVE_QUEUE: usize = 1024;
/// Bytes of Arrow data queued for the viewer before the newest message is dropped (the
/// default job's whole stream is about 25 MB of Arrow data).
pub const LIVE_QUEUE_BYTES: u64 = 64 << 20;
/// Longest wait for a spawned viewer to listen, s.
const SPAWN_WAIT_S: u64 = 10;
/// Longest wait for a viewer to take what is queued when a recording closes, s.
pub const LIVE_FLUSH_S: u64 = 5;

/// A live Rerun viewer to stream to.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum RerunLive {
    /// Start a viewer (`rerun` on the PATH), or use the one already listening on its port.
    Spawn,
    /// A viewer (or `rerun --serve-grpc`) already running at this gRPC proxy URL.
    Connect(String),
}

impl RerunLive {
    /// `--connect` with a port (`9877`) or a URL (`rerun+http://host:port/proxy`); a bad one is
    /// refused with what is allowed.
    pub fn connect(value: &str) -> Result<Self, String> {
        let url = match value.parse::<u16>() {
            Ok(port) => format!("rerun+http://127.0.0.1:{port}/proxy"),
            Err(_) => value.to_string(),
        };
        proxy_uri(&url)?;
        Ok(Self::Connect(url))
    }

    /// The viewer's gRPC URL, spawning it first for [`Self::Spawn`].
    fn uri(&self) -> Result<ProxyUri, String> {
        match self {
            Self::Spawn => {
                // The SDK's own wait for the viewer's port debug-asserts when the viewer cannot
                // start (no display): wait here instead, and report it.
                let port = rerun::spawn(&rerun::SpawnOptions::default())
                    .map_err(|e| e.to_string())?
                    .port;
                let start = Instant::now();
                while std::net::TcpStream::connect(("127.0.0.1", port)).is_err() {
                    if start.elapsed() > Duration::from_secs(SPAWN_WAIT_S) {
                        return Err(format!(
                            "the spawned Rerun viewer did not listen on port {port} within \
                             {SPAWN_WAIT_S} s (no display? see its messages above)"
                        ));
                    }
                    std::thread::sleep(Duration::from_millis(50));
                }
                proxy_uri(&format!("rerun+http://127.0.0.1:{port}/proxy"))
            }
            Self::Connect(url) => proxy_uri(url),
        }
    }
}

fn proxy_uri(url: &str) -> Result<ProxyUri, String> {
    match url.parse::<RedapUri>() {
        Ok(RedapUri::Proxy(uri)) => Ok(uri),
        _ => Err(format!(
            "{url}: not a Rerun viewer address; give a port (9876) or \
             rerun+http://HOST:PORT/proxy"
        )),
    }
}

/// What a live stream delivered, reported when its recording closes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LiveReport {
    /// The stream: its kind and address.
    pub target: String,
    /// Messages handed to the client library (delivered unless the stream `ended` early).
    pub sent: u64,
    /// Messages dropped: the queue full, the client gone, or left queued for a viewer that
    /// stopped reading.
    pub dropped: u64,
    /// How the stream ended when not cleanly (the viewer closed, a flush timed out).
    pub ended: Option<String>,
}

impl fmt::Display for LiveReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}: {} messages sent, {} dropped",
            self.target, self.sent, self.dropped
        )?;
        if let Some(why) = &self.ended {
            write!(f, " ({why})")?;
        }
        Ok(())
    }
}

/// The reports of the live streams of a command's runs, collected as each recording closes.
#[derive(Debug, Clone, Default)]
pub struct LiveLog(Arc<Mutex<Vec<LiveReport>>>);

impl LiveLog {
    /// Adds a closed stream's report.
    pub fn push(&self, report: LiveReport) {
        self.0.lock().expect("no panic holds the log").push(report);
    }

    /// The reports so far, emptying the log.
    pub fn take(&self) -> Vec<LiveReport> {
        std::mem::take(&mut *self.0.lock().expect("no panic holds the log"))
    }
}

/// A command for the thread feeding the viewer.
enum Cmd {
    /// A message and its size, bytes.
    Msg(LogMsg, u64),
    /// Flush the client, then answer whether it emptied within the timeout.
    Flush(SyncSender<Result<(), String>>),
}

/// Counters shared with the feeding thread.
#[derive(Default)]
struct Counts {
    sent: AtomicU64,
    dropped: AtomicU64,
    /// Bytes queued and not yet handed to the client.
    queued_bytes: AtomicU64,
    /// Messages queued and not yet handed to the client.
    queued: AtomicU64,
}

/// The Arrow data a message carries, bytes.
fn size(msg: &LogMsg) -> u64 {
    match msg {
        LogMsg::ArrowMsg(_, m) => m.batch.get_array_memory_size() as u64,
        _ => 0,
    }
}

/// The live half of a [`TeeSink`]: the bounded queue and the thread that feeds the client.
struct Live {
    target: String,
    queue: SyncSender<Cmd>,
    counts: Arc<Counts>,
    thread: Mutex<Option<JoinHandle<Option<String>>>>,
    /// Why the stream ended early, once known.
    ended: Mutex<Option<String>>,
}

fn feed(client: GrpcSink, commands: Receiver<Cmd>, counts: Arc<Counts>) -> Option<String> {
    let gone = |c: &GrpcSink| matches!(c.status(), GrpcSinkConnectionState::Disconnected(_));
    for cmd in commands {
        match cmd {
            Cmd::Msg(msg, bytes) => {
                if gone(&client) {
                    counts.dropped.fetch_add(1, Ordering::Relaxed);
                } else {
                    client.send(msg);
                    counts.sent.fetch_add(1, Ordering::Relaxed);
                }
                counts.queued_bytes.fetch_sub(bytes, Ordering::Relaxed);
                counts.queued.fetch_sub(1, Ordering::Relaxed);
            }
            Cmd::Flush(answer) => {
                let result = client
                    .flush_blocking(Duration::from_secs(LIVE_FLUSH_S))
                    .map_err(|e| e.to_string());
                let _ = answer.send(result);
            }
        }
    }
    if gone(&client) {
        // Dropping a disconnected client returns at once; a connected one waits for it.
        return Some("the viewer closed the connection".into());
    }
    drop(client);
    None
}

impl Live {
    fn start(live: &RerunLive) -> Result<Self, String> {
        let uri = live.uri()?;
        let target = format!("live Rerun stream to {uri}");
        let client = GrpcSink::new(uri);
        let (queue, commands) = sync_channel(LIVE_QUEUE);
        let counts = Arc::new(Counts::default());
        let thread = std::thread::Builder::new()
            .name("rerun_live".into())
            .spawn({
                let counts = counts.clone();
                move || feed(client, commands, counts)
            })
            .map_err(|e| e.to_string())?;
        Ok(Self {
            target,
            queue,
            counts,
            thread: Mutex::new(Some(thread)),
            ended: Mutex::new(None),
        })
    }

    fn send(&self, msg: LogMsg) {
        let bytes = size(&msg);
        let queued = self.counts.queued_bytes.fetch_add(bytes, Ordering::Relaxed);
        self.counts.queued.fetch_add(1, Ordering::Relaxed);
        if queued + bytes > LIVE_QUEUE_BYTES || self.queue.try_send(Cmd::Msg(msg, bytes)).is_err() {
            self.counts.queued_bytes.fetch_sub(bytes, Ordering::Relaxed);
            self.counts.queued.fetch_sub(1, Ordering::Relaxed);
            self.counts.dropped.fetch_add(1, Ordering::Relaxed);
        }
    }

    /// Asks the client to deliver what is queued, waiting at most [`LIVE_FLUSH_S`] for room in
    /// the queue, then as long again (and a second) for the client's own flush.
    fn flush(&self) -> Result<(), String> {
        let deadline = Instant::now() + Duration::from_secs(LIVE_FLUSH_S);
        let (answer, done) = sync_channel(1);
        let mut cmd = Cmd::Flush(answer);
        loop {
            match self.queue.try_send(cmd) {
                Ok(()) => break,
                Err(TrySendError::Full(c)) if Instant::now() < deadline => {
                    cmd = c;
                    std::thread::sleep(Duration::from_millis(10));
                }
                Err(_) => return Err("the viewer did not take the queued data in time".into()),
            }
        }
        match done.recv_timeout(Duration::from_secs(LIVE_FLUSH_S + 1)) {
            Ok(r) => r,
            Err(_) => Err("the viewer did not take the queued data in time".into()),
        }
    }

    fn report(&self) -> LiveReport {
        LiveReport {
            target: self.target.clone(),
            sent: self.counts.sent.load(Ordering::Relaxed),
            dropped: self.counts.dropped.load(Ordering::Relaxed),
            ended: self.ended.lock().expect("no panic holds it").clone(),
        }
    }
}

/// A Rerun sink writing a file, a live stream, or both; dropped, it closes the file (its footer)
/// and ends the stream, then reports the stream to its [`LiveLog`].
pub struct TeeSink {
    file: Option<FileSink>,
    live: Option<Live>,
    log: LiveLog,
}

impl TeeSink {
    /// Opens `file` and starts streaming to `live`, as asked; `name` names the recording in
    /// errors (the file, or the viewer's address).
    pub fn open(
        file: Option<&Path>,
        live: Option<&RerunLive>,
        log: &LiveLog,
    ) -> Result<(Self, PathBuf), RecordingError> {
        let file_sink = file
            .map(|p| FileSink::new(p).map_err(|e| RecordingError::open(p, e)))
            .transpose()?;
        let live = live
            .map(|l| Live::start(l).map_err(|e| RecordingError::open(Path::new("Rerun viewer"), e)))
            .transpose()?;
        let name = match (file, &live) {
            (Some(p), _) => p.to_path_buf(),
            (None, Some(l)) => PathBuf::from(&l.target),
            (None, None) => PathBuf::new(),
        };
        Ok((
            Self {
                file: file_sink,
                live,
                log: log.clone(),
            },
            name,
        ))
    }
}

impl LogSink for TeeSink {
    fn send(&self, msg: LogMsg) {
        match (&self.file, &self.live) {
            (Some(f), Some(l)) => {
                // Arrow data is shared, so the copy is a few reference counts.
                l.send(msg.clone());
                f.send(msg);
            }
            (Some(f), None) => f.send(msg),
            (None, Some(l)) => l.send(msg),
            (None, None) => {}
        }
    }

    fn flush_blocking(&self, timeout: Duration) -> Result<(), SinkFlushError> {
        if let Some(l) = &self.live
            && let Err(why) = l.flush()
        {
            // A live stream that cannot keep up is reported, never a failed recording.
            *l.ended.lock().expect("no panic holds it") = Some(why);
        }
        match &self.file {
            Some(f) => f
                .flush_blocking(timeout)
                .map_err(|e| SinkFlushError::failed(e.to_string())),
            None => Ok(()),
        }
    }

    fn default_batcher_config(&self) -> ChunkBatcherConfig {
        match (&self.file, &self.live) {
            (None, Some(_)) => ChunkBatcherConfig::LOW_LATENCY,
            _ => ChunkBatcherConfig::DEFAULT,
        }
    }

    fn defers_finalization_to_shutdown(&self) -> bool {
        self.file.is_some()
    }
}

impl Drop for TeeSink {
    fn drop(&mut self) {
        let Some(live) = self.live.take() else {
            return;
        };
        let mut report = live.report();
        let flushed = report.ended.is_none();
        let thread = live.thread.lock().expect("no panic holds it").take();
        drop(live.queue);
        // Joined only when the viewer took everything: a hung viewer must not hang the exit.
        if let Some(thread) = thread.filter(|_| flushed) {
            report.ended = thread.join().ok().flatten();
        }
        report.sent = live.counts.sent.load(Ordering::Relaxed);
        report.dropped = live.counts.dropped.load(Ordering::Relaxed);
        if !flushed {
            // Left in the queue of a viewer that stopped reading: never delivered.
            report.dropped += live.counts.queued.load(Ordering::Relaxed);
        }
        self.log.push(report);
    }
}

/// A recording named `title` with `blueprint`, to `file`, `live` or both; also gives the name
/// its errors carry (the file, else the viewer's address).
pub(crate) fn open_stream(
    file: Option<&Path>,
    live: Option<&RerunLive>,
    log: &LiveLog,
    title: &str,
    blueprint: Blueprint,
) -> Result<(RecordingStream, PathBuf), RecordingError> {
    let (sink, name) = TeeSink::open(file, live, log)?;
    let sinks: Vec<Box<dyn LogSink>> = vec![Box::new(sink)];
    let rec = RecordingStreamBuilder::new("uatv")
        .recording_name(title)
        .with_blueprint(blueprint)
        .set_sinks(sinks)
        .map_err(|e| RecordingError::open(&name, e))?;
    Ok((rec, name))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn connect_takes_a_port_or_a_proxy_url_and_refuses_the_rest() {
        assert_eq!(
            RerunLive::connect("9877"),
            Ok(RerunLive::Connect(
                "rerun+http://127.0.0.1:9877/proxy".into()
            ))
        );
        let url = "rerun+http://10.0.0.2:9876/proxy";
        assert_eq!(RerunLive::connect(url), Ok(RerunLive::Connect(url.into())));
        let err = RerunLive::connect("http://host:9876").unwrap_err();
        assert!(err.contains("rerun+http://HOST:PORT/proxy"), "{err}");
    }

    /// A viewer that stops reading (here a port whose listener never accepts: the kernel takes
    /// the connection, nobody reads it) costs the recording data, counted, never time: logging
    /// goes on at full speed and closing waits 2 × `LIVE_FLUSH_S` + 2 s at most.
    #[test]
    fn a_viewer_that_stops_reading_loses_data_not_time() {
        let listener = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
        let port = listener.local_addr().unwrap().port();
        let live = RerunLive::connect(&port.to_string()).unwrap();
        let log = LiveLog::default();
        let blueprint = Blueprint::new(rerun::blueprint::Vertical::new([]));
        let (rec, _) = open_stream(None, Some(&live), &log, "stalled", blueprint).unwrap();
        // 400 messages of 1.2 MB: 480 MB, far beyond what the queue and the socket hold.
        let points = vec![[0.5f32; 3]; 100_000];
        let start = Instant::now();
        for k in 0..400 {
            rec.set_duration_secs("t", f64::from(k));
            rec.log(format!("p{}", k % 4), &rerun::Points3D::new(points.clone()))
                .unwrap();
        }
        let logged = start.elapsed();
        rec.flush_blocking().unwrap();
        rec.disconnect();
        let closing = start.elapsed() - logged;
        let report = log.take().pop().expect("a report");
        eprintln!("{report}; logging {logged:?}, closing {closing:?}");
        assert!(report.dropped > 0, "{report}");
        assert!(report.ended.is_some(), "{report}");
        assert!(logged < Duration::from_secs(30), "logging took {logged:?}");
        assert!(
            closing < Duration::from_secs(2 * LIVE_FLUSH_S + 3),
            "closing took {closing:?}"
        );
        drop(listener);
    }
}
