//! The MCAP file written on a thread of its own: the simulation thread hands each message
//! over and returns to the physics, while JSON encoding, zstd compression and the file
//! writes run on the other core. Messages keep their order; the queue is bounded so a slow
//! disk holds the simulation back instead of filling memory.

use std::fs::File;
use std::io::BufWriter;
use std::sync::mpsc::{Receiver, SyncSender, sync_channel};
use std::thread::JoinHandle;

use mcap::McapError;
use mcap::records::MessageHeader;
use serde::Serialize;

/// Messages queued for the writer thread before the simulation waits for it.
const QUEUE: usize = 1024;

/// A message: its header and how to encode its body as JSON.
struct Job {
    header: MessageHeader,
    encode: Box<dyn FnOnce(&mut Vec<u8>) + Send>,
}

/// An MCAP writer running on its own thread.
pub struct McapThread {
    queue: SyncSender<Job>,
    thread: JoinHandle<Result<(), McapError>>,
}

fn run(mut writer: mcap::Writer<BufWriter<File>>, jobs: Receiver<Job>) -> Result<(), McapError> {
    let mut buffer = Vec::new();
    for job in jobs {
        buffer.clear();
        (job.encode)(&mut buffer);
        writer.write_to_known_channel(&job.header, &buffer)?;
    }
    writer.finish().map(drop)
}

impl McapThread {
    /// Starts the thread that writes to `writer` (schemas and channels already added).
    pub fn spawn(writer: mcap::Writer<BufWriter<File>>) -> Self {
        let (queue, jobs) = sync_channel(QUEUE);
        let thread = std::thread::Builder::new()
            .name("mcap_writer".into())
            .spawn(move || run(writer, jobs))
            .expect("the OS starts a thread");
        Self { queue, thread }
    }

    /// Queues `message` under `header`; false once the thread has stopped on a write error
    /// (which [`Self::finish`] returns).
    pub fn send(&self, header: MessageHeader, message: impl Serialize + Send + 'static) -> bool {
        let encode = Box::new(move |buffer: &mut Vec<u8>| {
            serde_json::to_writer(buffer, &message).expect("messages serialise");
        });
        self.queue.send(Job { header, encode }).is_ok()
    }

    /// Writes what is queued, then the summary, and closes the file.
    pub fn finish(self) -> Result<(), String> {
        drop(self.queue);
        match self.thread.join() {
            Ok(result) => result.map_err(|e| e.to_string()),
            Err(_) => Err("the MCAP writer thread panicked".into()),
        }
    }
}
