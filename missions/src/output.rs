//! Output paths: folders checked writable before anything runs, names that stay file names,
//! and two outputs never sharing one file.

use std::path::{Path, PathBuf};

use crate::error::Error;

/// Longest name accepted where a name becomes a file or folder name, characters.
pub const MAX_NAME_LEN: usize = 64;

/// Checks that `name` (the value of `field`) is a plain file name: 1 to [`MAX_NAME_LEN`]
/// letters, digits, `-`, `_` or `.`, not starting with `.`, so no name reaches outside
/// the output folder (`../x`, `/abs`) or hides itself.
pub fn check_name(field: &str, name: &str) -> Result<(), String> {
    let allowed = |c: char| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.');
    if (1..=MAX_NAME_LEN).contains(&name.len())
        && !name.starts_with('.')
        && name.chars().all(allowed)
    {
        return Ok(());
    }
    Err(format!(
        "field `{field}` = {name:?}: allowed a file name of 1 to {MAX_NAME_LEN} letters, digits, \
         '-', '_' or '.', not starting with '.' (it names the output folder)"
    ))
}

/// `label` made a file-name part: every character outside letters, digits, `-`, `_` and `.`
/// becomes `_` (a vehicle given as `dir/v.urdf` records as `…dir_v.urdf.rrd`).
pub fn file_part(label: &str) -> String {
    label
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.') {
                c
            } else {
                '_'
            }
        })
        .collect::<String>()
        .trim_start_matches('.')
        .to_string()
}

/// Creates the output folder `dir` (given by `flag`) and proves it writable with a probe file,
/// before any simulation: a run never ends on an output folder it cannot write.
pub fn prepare_dir(flag: &str, dir: &Path) -> Result<(), Error> {
    let refuse = |e: std::io::Error| {
        Error::flag(
            format!("{flag} {}: output folder not writable", dir.display()),
            e,
        )
    };
    std::fs::create_dir_all(dir).map_err(refuse)?;
    // A probe of a name of its own (parallel sweep cases prepare one folder at once), removed
    // when dropped.
    tempfile::NamedTempFile::new_in(dir)
        .map(drop)
        .map_err(refuse)
}

/// Creates `dir` (and parents).
pub fn create_dir(dir: &Path) -> Result<(), Error> {
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))
}

/// Writes `text` to `path`.
pub fn write_file(path: &Path, text: &str) -> Result<(), Error> {
    std::fs::write(path, text).map_err(|e| Error::io(path, e))
}

/// Writes `text` to `path` through a temporary file in the same folder and an atomic rename:
/// a reader (or a kill) sees the old file or the new one, never half of one.
pub fn write_atomic(path: &Path, text: &str) -> Result<(), Error> {
    use std::io::Write as _;
    let dir = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let mut temp = tempfile::NamedTempFile::new_in(dir).map_err(|e| Error::io(path, e))?;
    recording::make_readable(temp.as_file()).map_err(|e| Error::io(path, e))?;
    temp.write_all(text.as_bytes())
        .map_err(|e| Error::io(path, e))?;
    temp.persist(path).map_err(|e| Error::io(path, e.error))?;
    Ok(())
}

/// The path as compared for sameness: absolute, with `.` and `..` folded, symlinks resolved
/// where the file's folder exists.
fn identity(p: &Path) -> PathBuf {
    let abs = std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf());
    let mut folded = PathBuf::new();
    for c in abs.components() {
        match c {
            std::path::Component::ParentDir => {
                folded.pop();
            }
            std::path::Component::CurDir => {}
            other => folded.push(other),
        }
    }
    match (folded.parent().map(Path::canonicalize), folded.file_name()) {
        (Some(Ok(dir)), Some(name)) => dir.join(name),
        _ => folded,
    }
}

/// Refuses two outputs (flag, path) that name one file, which would silently overwrite one
/// with the other.
pub fn check_distinct(outputs: &[(&str, &Path)]) -> Result<(), Error> {
    for (k, (flag_a, a)) in outputs.iter().enumerate() {
        for (flag_b, b) in &outputs[k + 1..] {
            if identity(a) == identity(b) {
                return Err(Error::Usage(format!(
                    "{flag_a} and {flag_b} both name {}: give each output its own file",
                    a.display()
                )));
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_that_leave_the_folder_are_refused() {
        for bad in [
            "../x",
            "/abs/path",
            "a/b",
            "",
            ".hidden",
            "a b",
            &"x".repeat(65),
        ] {
            let e = check_name("name", bad).unwrap_err();
            assert!(e.contains("field `name`") && e.contains("allowed"), "{e}");
        }
        for good in ["beach-tow", "dp_0.3", "x"] {
            check_name("name", good).unwrap();
        }
        assert_eq!(file_part("dir/v.urdf"), "dir_v.urdf");
        assert_eq!(file_part("../x"), "_x");
    }

    #[test]
    fn one_file_by_two_spellings_is_caught() {
        let a = Path::new("out/x.rrd");
        let e = check_distinct(&[("--rrd", a), ("--mcap", Path::new("out/../out/./x.rrd"))]);
        assert!(e.unwrap_err().to_string().contains("--rrd and --mcap"));
        check_distinct(&[("--rrd", a), ("--mcap", Path::new("out/x.mcap"))]).unwrap();
    }
}
