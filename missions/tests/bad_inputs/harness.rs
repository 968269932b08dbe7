//! Running one case: its files written to a fresh folder, `uatv` started there under a memory
//! limit and a time limit, and its exit status and stderr checked against the case.

use std::io::Read;
use std::os::unix::process::ExitStatusExt;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::RwLock;
use std::time::{Duration, Instant};

/// How long one case may take before it is killed, s: every case is refused at load or
/// runs a tiny mission, so a case still running after this started a real simulation.
const CASE_TIMEOUT_S: u64 = 60;

/// Address-space limit of the program under test, KiB (8 GiB): an input that makes it
/// allocate tens of GB then fails at once (and shows as an abort) instead of exhausting the
/// shared machine.
const MEMORY_LIMIT_KIB: u64 = 8 * 1024 * 1024;

/// Held shared while a case's child is spawned, and exclusively by a closed-stdout case from
/// its pipe's creation to its child's exit. A child spawned on another thread holds copies of
/// every open pipe end between its fork and its exec; were that window to overlap a
/// closed-stdout case, the case's stdout would still have a reader and its writes would succeed
/// (status 0, seen in CI).
static SPAWNING: RwLock<()> = RwLock::new(());

/// What the program's stdout is connected to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stdout {
    /// A pipe read to its end.
    Captured,
    /// A pipe whose reading end is closed before the program writes (`uatv … | head`).
    Closed,
}

/// A check on the case folder after the run.
#[derive(Debug, Clone)]
pub enum After {
    /// This path (relative to the case folder, or absolute) must not exist.
    Absent(String),
    /// This file must hold the same bytes as before the run.
    Unchanged(String),
    /// This file must exist and contain the text.
    Contains(String, String),
}

/// One bad input and what the program must do with it.
#[derive(Debug, Clone)]
pub struct Case {
    /// Stable identifier, e.g. `mission-dp-belt_speed_m_s-nan`.
    pub id: String,
    /// Group in the table (mission, urdf, sidecar, soil, …).
    pub category: &'static str,
    /// What was done, one line.
    pub input: String,
    /// Files written into the case folder first: (relative path, contents; `{dir}` in UTF-8
    /// contents stands for the case folder).
    pub files: Vec<(String, Vec<u8>)>,
    /// `uatv` arguments; `{dir}` stands for the case folder.
    pub args: Vec<String>,
    /// Where stdout goes.
    pub stdout: Stdout,
    /// Expected exit status (a death by signal s counts as 128 + s, as a shell shows it).
    pub status: i32,
    /// Texts stderr must contain: file, field or flag, allowed range or values.
    pub stderr_has: Vec<String>,
    /// Texts stderr must not contain (besides "panicked", checked for every case).
    pub stderr_lacks: Vec<String>,
    /// Checks on the folder afterwards.
    pub after: Vec<After>,
}

impl Case {
    /// A case expecting exit status 2 (bad input) and nothing else yet.
    pub fn new(id: impl Into<String>, category: &'static str, input: impl Into<String>) -> Self {
        Self {
            id: id.into(),
            category,
            input: input.into(),
            files: Vec::new(),
            args: Vec::new(),
            stdout: Stdout::Captured,
            status: 2,
            stderr_has: Vec::new(),
            stderr_lacks: Vec::new(),
            after: Vec::new(),
        }
    }

    /// Adds a file to write into the case folder.
    pub fn file(mut self, name: &str, contents: impl Into<Vec<u8>>) -> Self {
        self.files.push((name.to_string(), contents.into()));
        self
    }

    /// Sets the command line.
    pub fn args(mut self, args: &[&str]) -> Self {
        self.args = args.iter().map(|a| a.to_string()).collect();
        self
    }

    /// Sets the expected status and the texts stderr must contain (empty ones are skipped).
    pub fn expect(mut self, status: i32, has: &[&str]) -> Self {
        self.status = status;
        self.stderr_has = has
            .iter()
            .filter(|s| !s.is_empty())
            .map(|s| s.to_string())
            .collect();
        self
    }

    /// Texts stderr must not contain.
    pub fn lacks(mut self, lacks: &[&str]) -> Self {
        self.stderr_lacks = lacks.iter().map(|s| s.to_string()).collect();
        self
    }

    /// Closes stdout's reading end before the program writes.
    pub fn closed_stdout(mut self) -> Self {
        self.stdout = Stdout::Closed;
        self
    }

    /// Adds a check on the folder afterwards.
    pub fn after(mut self, check: After) -> Self {
        self.after.push(check);
        self
    }
}

/// What happened when a case ran.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// Exit status (128 + signal for a death by signal; -1 when killed on the time limit).
    pub status: i32,
    /// Whether every check held.
    pub pass: bool,
    /// The checks that failed, `; `-separated (empty on a pass).
    pub why: String,
    /// The program's stderr.
    pub stderr: String,
    /// Wall time, s.
    pub seconds: f64,
}

fn resolve(dir: &Path, p: &str) -> PathBuf {
    let p = p.replace("{dir}", &dir.display().to_string());
    dir.join(p)
}

fn read_all(mut r: impl Read + Send + 'static) -> std::thread::JoinHandle<Vec<u8>> {
    std::thread::spawn(move || {
        let mut buf = Vec::new();
        let _ = r.read_to_end(&mut buf);
        buf
    })
}

/// Runs `case` in a new folder `root/<id>` and checks it.
pub fn run(case: &Case, root: &Path) -> Outcome {
    let dir = root.join(&case.id);
    std::fs::create_dir_all(&dir).unwrap();
    let folder = dir.display().to_string();
    for (name, contents) in &case.files {
        let path = resolve(&dir, name);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        let bytes = match std::str::from_utf8(contents) {
            Ok(t) => t.replace("{dir}", &folder).into_bytes(),
            Err(_) => contents.clone(),
        };
        std::fs::write(&path, bytes).unwrap();
    }
    let before: Vec<(String, Vec<u8>)> = case
        .after
        .iter()
        .filter_map(|a| match a {
            After::Unchanged(p) => Some((p.clone(), std::fs::read(resolve(&dir, p)).unwrap())),
            _ => None,
        })
        .collect();
    let args: Vec<String> = case
        .args
        .iter()
        .map(|a| a.replace("{dir}", &dir.display().to_string()))
        .collect();
    let exclusive = (case.stdout == Stdout::Closed).then(|| SPAWNING.write().unwrap());
    let shared = exclusive.is_none().then(|| SPAWNING.read().unwrap());
    let start = Instant::now();
    // A closed stdout is a pipe whose reading end is gone before the child exists: closed
    // after the spawn, a child that writes at once (`--help`) could beat the close on a
    // loaded machine and exit 0 (seen in CI and under load here).
    let stdout = match case.stdout {
        Stdout::Captured => Stdio::piped(),
        Stdout::Closed => {
            let (reader, writer) = std::io::pipe().unwrap();
            drop(reader);
            Stdio::from(writer)
        }
    };
    let mut child = Command::new("/bin/sh")
        .arg("-c")
        .arg(format!(
            "ulimit -v {MEMORY_LIMIT_KIB} && exec \"$0\" \"$@\""
        ))
        .arg(env!("CARGO_BIN_EXE_uatv"))
        .args(&args)
        .current_dir(&dir)
        .env("NO_COLOR", "1")
        .stdin(Stdio::null())
        .stdout(stdout)
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(shared);
    let out_reader = child.stdout.take().map(read_all);
    let err_reader = read_all(child.stderr.take().unwrap());
    let deadline = start + Duration::from_secs(CASE_TIMEOUT_S);
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s.code().unwrap_or_else(|| 128 + s.signal().unwrap_or(0));
        }
        if Instant::now() > deadline {
            let _ = child.kill();
            let _ = child.wait();
            break -1;
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    drop(exclusive);
    let seconds = start.elapsed().as_secs_f64();
    if let Some(r) = out_reader {
        r.join().unwrap();
    }
    let stderr = String::from_utf8_lossy(&err_reader.join().unwrap()).into_owned();
    let mut why = Vec::new();
    if status == -1 {
        why.push(format!(
            "still running after {CASE_TIMEOUT_S} s (not refused at load)"
        ));
    } else if status != case.status {
        why.push(format!("status {status}, expected {}", case.status));
    }
    if matches!(status, 101 | 134) || stderr.contains("panicked") {
        why.push("panicked or aborted".into());
    }
    for s in &case.stderr_has {
        if !stderr.contains(s.as_str()) {
            why.push(format!("stderr lacks `{s}`"));
        }
    }
    for s in &case.stderr_lacks {
        if stderr.contains(s.as_str()) {
            why.push(format!("stderr has `{s}`"));
        }
    }
    for a in &case.after {
        match a {
            After::Absent(p) => {
                if resolve(&dir, p).exists() {
                    why.push(format!("{p} was written"));
                }
            }
            After::Unchanged(p) => {
                let old = &before.iter().find(|(q, _)| q == p).unwrap().1;
                if std::fs::read(resolve(&dir, p)).ok().as_ref() != Some(old) {
                    why.push(format!("{p} was changed"));
                }
            }
            After::Contains(p, text) => {
                let body = std::fs::read_to_string(resolve(&dir, p)).unwrap_or_default();
                if !body.contains(text.as_str()) {
                    why.push(format!("{p} lacks `{text}`"));
                }
            }
        }
    }
    Outcome {
        status,
        pass: why.is_empty(),
        why: why.join("; "),
        stderr,
        seconds,
    }
}
