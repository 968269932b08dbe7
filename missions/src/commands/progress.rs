//! Mission progress shown as an indicatif progress bar.

use indicatif::ProgressBar;

use crate::progress::Progress;

impl Progress for ProgressBar {
    fn start(&self, total: u64) {
        self.set_length(total);
    }

    fn advance(&self, n: u64) {
        self.inc(n);
    }

    fn stage(&self, text: &str) {
        self.set_message(text.to_string());
    }

    fn finish(&self) {
        self.finish_and_clear();
    }
}
