//! How long mission code reports its progress, without knowing how it is shown (the command
//! layer shows it as a progress bar; tests and benches pass [`Silent`]).

/// A receiver of progress reports; shared across the threads of parallel work.
pub trait Progress: Sync {
    /// The work ahead is `total` units (steps, points, cases).
    fn start(&self, total: u64);
    /// `n` more units are done.
    fn advance(&self, n: u64);
    /// What runs now, in a few words.
    fn stage(&self, text: &str);
    /// The work is over (done or abandoned).
    fn finish(&self);
}

/// Progress that goes nowhere.
#[derive(Debug, Clone, Copy, Default)]
pub struct Silent;

impl Progress for Silent {
    fn start(&self, _total: u64) {}
    fn advance(&self, _n: u64) {}
    fn stage(&self, _text: &str) {}
    fn finish(&self) {}
}
