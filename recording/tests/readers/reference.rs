//! The reference readers, run from tests of any crate at the workspace's top level: the
//! Python scripts beside this file (`pip install mcap rerun-sdk`) and `rerun rrd verify`.

use std::path::Path;
use std::process::Command;

/// Whether the reference readers are installed. Outside CI a test without them says what to
/// install and is skipped; in CI (`CI` set, as `.ci/run` does) their absence fails the test.
pub fn available() -> bool {
    let python = Command::new("python3")
        .args(["-c", "import mcap, rerun"])
        .output()
        .is_ok_and(|o| o.status.success());
    let cli = Command::new("rerun")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    if python && cli {
        return true;
    }
    assert!(
        std::env::var_os("CI").is_none(),
        "the reference readers are missing in CI: .ci/run must install them"
    );
    eprintln!(
        "skipped: the reference readers are not installed \
         (python3 -m pip install rerun-sdk==0.46.1 mcap==1.6.0)"
    );
    false
}

/// Runs the reader `script` (in `recording/tests/readers`) on `file`; its JSON summary.
pub fn reader(script: &str, file: &Path) -> serde_json::Value {
    let script = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../recording/tests/readers")
        .join(script);
    let out = Command::new("python3")
        .arg(&script)
        .arg(file)
        .output()
        .expect("python3 runs");
    assert!(
        out.status.success(),
        "{}: {}",
        script.display(),
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("the reader prints JSON")
}

/// Asserts that `rerun rrd verify` accepts `file`.
pub fn verify_rrd(file: &Path) {
    let out = Command::new("rerun")
        .args(["rrd", "verify"])
        .arg(file)
        .output()
        .expect("the rerun CLI (pip install rerun-sdk) runs");
    assert!(
        out.status.success(),
        "rerun rrd verify {}: {}{}",
        file.display(),
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}
