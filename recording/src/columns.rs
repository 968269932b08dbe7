//! Rows of one Rerun entity held back and sent as columns (`send_columns`).
//!
//! Logging row by row costs a serialised Arrow batch and a trip through the SDK's batcher
//! per row and entity; at the beach tow's 50–70× real time that cost more than the physics.
//! Buffered rows are sent [`FLUSH_ROWS`] at a time as one chunk, or once the oldest has waited
//! [`FLUSH_AGE`] of wall-clock time (so a live viewer is never more than that behind, however
//! slowly the simulation runs), and whatever is left when the recording is finished (also
//! after an error or Ctrl-C).

use std::time::{Duration, Instant};

use rerun::{
    RecordingStream, RecordingStreamError, SerializationResult, SerializedComponentColumn,
    TimeColumn,
};

/// Rows buffered per entity before they are sent as one chunk.
pub const FLUSH_ROWS: usize = 500;
/// Wall-clock time after which buffered rows are sent however few (a live viewer's lag).
pub const FLUSH_AGE: Duration = Duration::from_millis(250);

/// Turns the flattened items of the buffered rows, and each row's item count, into component
/// columns.
pub type Encode<T> = fn(Vec<T>, &[usize]) -> SerializationResult<Vec<SerializedComponentColumn>>;

/// Buffered rows of one entity on the timeline `timeline` (simulated seconds).
pub struct Rows<T> {
    path: String,
    timeline: &'static str,
    encode: Encode<T>,
    times: Vec<f64>,
    lengths: Vec<usize>,
    items: Vec<T>,
    /// When the oldest buffered row came.
    since: Option<Instant>,
}

impl<T> Rows<T> {
    /// An empty buffer for the entity at `path`.
    pub fn new(path: impl Into<String>, timeline: &'static str, encode: Encode<T>) -> Self {
        Self {
            path: path.into(),
            timeline,
            encode,
            times: Vec::with_capacity(FLUSH_ROWS),
            lengths: Vec::with_capacity(FLUSH_ROWS),
            items: Vec::new(),
            since: None,
        }
    }

    /// Adds one row of `items` at `time_s`, s; sends the buffer once it holds [`FLUSH_ROWS`]
    /// or its oldest row is [`FLUSH_AGE`] old.
    pub fn push(
        &mut self,
        rec: &RecordingStream,
        time_s: f64,
        items: impl IntoIterator<Item = T>,
    ) -> Result<(), RecordingStreamError> {
        let before = self.items.len();
        self.items.extend(items);
        self.lengths.push(self.items.len() - before);
        self.times.push(time_s);
        let since = *self.since.get_or_insert_with(Instant::now);
        if self.times.len() >= FLUSH_ROWS || since.elapsed() >= FLUSH_AGE {
            self.send(rec)
        } else {
            Ok(())
        }
    }

    /// Sends the buffered rows as one chunk and empties the buffer.
    pub fn send(&mut self, rec: &RecordingStream) -> Result<(), RecordingStreamError> {
        self.since = None;
        if self.times.is_empty() {
            return Ok(());
        }
        let times = TimeColumn::new_duration_secs(self.timeline, self.times.drain(..));
        let columns = (self.encode)(std::mem::take(&mut self.items), &self.lengths);
        self.lengths.clear();
        rec.send_columns(self.path.as_str(), [times], columns?)
    }
}
