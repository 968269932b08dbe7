//! What every fuzz target asserts of its parser's answer to arbitrary input.

use std::fmt::Display;
use std::path::{Path, PathBuf};

/// Where the fuzzed text claims to come from: beside the shipped assets of `folder`, so that
/// relative references (a URDF's sidecar, a beach's soil files) resolve as for the real files.
pub fn origin(folder: &str, file: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../assets")
        .join(folder)
        .join(file)
}

/// An accepted input holds only finite `numbers`; a rejected one's error contains `name`.
pub fn check<T>(result: Result<T, impl Display>, numbers: impl Fn(&T) -> Vec<f64>, name: &str) {
    match result {
        Ok(value) => {
            let numbers = numbers(&value);
            assert!(
                numbers.iter().all(|v| v.is_finite()),
                "accepted non-finite numbers {numbers:?}"
            );
        }
        Err(e) => {
            let message = e.to_string();
            assert!(message.contains(name), "error does not name {name}: {message}");
        }
    }
}
