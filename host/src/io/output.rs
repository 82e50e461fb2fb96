//! Output files, written whole or not at all.
//!
//! Every command renders its whole output in memory first; [`write_atomic`] then writes it to a
//! temporary file in the destination's directory and renames it into place, so a reader never
//! sees a half-written file and a failed command leaves no file behind. A set of files
//! ([`write_all_atomic`]) is staged in full before the first rename, and its last file is its
//! marker: the old marker is removed before the first rename and the new one renamed last, so a
//! set whose marker is present is whole, from one command (a run's `summary.json`).
//!
//! Only regular files are replaced: a destination that exists and is a directory, a device
//! node, a FIFO or a socket is refused before anything is written (`--out /dev/null` would
//! otherwise replace the device); `-` writes to stdout where a command's output may go there
//! ([`emit`]). Temporaries left by a killed command (`.NAME.tmpPID` of a process that is gone)
//! are removed when NAME is next written.

use crate::failure::Failure;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Writes `bytes` to `path` atomically (temporary file and rename in the same directory).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), Failure> {
    write_all_atomic(&[(path, bytes)])
}

/// The directory of `path` (`.` for a bare name).
fn directory(path: &Path) -> PathBuf {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// The prefix `.NAME.tmp` of the temporaries of `path`.
fn temporary_prefix(path: &Path) -> Result<std::ffi::OsString, Failure> {
    let name = path
        .file_name()
        .ok_or_else(|| Failure::input(format!("invalid output path: {}", path.display())))?;
    let mut tmp_name = std::ffi::OsString::from(".");
    tmp_name.push(name);
    tmp_name.push(".tmp");
    Ok(tmp_name)
}

/// The temporary sibling `.NAME.tmpPID` of `path`.
fn temporary(path: &Path) -> Result<PathBuf, Failure> {
    let mut tmp_name = temporary_prefix(path)?;
    tmp_name.push(std::process::id().to_string());
    Ok(directory(path).join(tmp_name))
}

/// Removes the temporaries `.NAME.tmpPID` of `path` whose process no longer runs (a command
/// killed while writing); only where `/proc` tells which processes run.
fn remove_stale_temporaries(path: &Path) -> Result<(), Failure> {
    if !Path::new("/proc/self").exists() {
        return Ok(());
    }
    let prefix = temporary_prefix(path)?;
    let prefix = prefix.to_string_lossy();
    let Ok(entries) = std::fs::read_dir(directory(path)) else {
        return Ok(());
    };
    for entry in entries.flatten() {
        let name = entry.file_name();
        let name = name.to_string_lossy();
        let Some(pid) = name.strip_prefix(prefix.as_ref()) else {
            continue;
        };
        let gone = !pid.is_empty()
            && pid.bytes().all(|b| b.is_ascii_digit())
            && !Path::new("/proc").join(pid).exists();
        if gone && entry.file_type().is_ok_and(|t| t.is_file()) {
            let _ = std::fs::remove_file(entry.path());
        }
    }
    Ok(())
}

/// Refuses, before anything is written, a destination that exists and is not a regular file,
/// and two destinations that are the same file.
fn check_destinations(files: &[(&Path, &[u8])]) -> Result<(), Failure> {
    let mut seen: Vec<PathBuf> = Vec::with_capacity(files.len());
    for (path, _) in files {
        if let Ok(meta) = std::fs::metadata(path)
            && !meta.is_file()
        {
            // A directory keeps the status of the I/O failure its rename would be.
            if meta.is_dir() {
                return Err(Failure::io(format!(
                    "cannot write {}: it is a directory",
                    path.display()
                )));
            }
            return Err(Failure::input(format!(
                "cannot write {}: it is a device, FIFO or socket (valid: a regular file, or a new \
                 one; - for stdout where the command can write there)",
                path.display()
            )));
        }
        // The same file under two spellings (`a.csv`, `./a.csv`): its directory resolved.
        let dir = directory(path);
        let dir = std::fs::canonicalize(&dir).unwrap_or(dir);
        let key = dir.join(path.file_name().unwrap_or_default());
        if seen.contains(&key) {
            return Err(Failure::input(format!(
                "cannot write {}: it is given for two outputs (valid: a different file for each)",
                path.display()
            )));
        }
        seen.push(key);
    }
    Ok(())
}

/// Writes several files as one: every file is first written in full to a temporary sibling, and
/// only when all of them are staged are they renamed into place, the last one (the set's
/// marker) after the others and after its old version is removed. If any cannot be staged, none
/// is written and no temporary is left behind.
pub fn write_all_atomic(files: &[(&Path, &[u8])]) -> Result<(), Failure> {
    write_all_with(files, |from, to| std::fs::rename(from, to))
}

/// [`write_all_atomic`] with the rename `rename` (a test's failing one).
fn write_all_with(
    files: &[(&Path, &[u8])],
    mut rename: impl FnMut(&Path, &Path) -> std::io::Result<()>,
) -> Result<(), Failure> {
    check_destinations(files)?;
    for (path, _) in files {
        remove_stale_temporaries(path)?;
    }
    let mut staged: Vec<(PathBuf, &Path)> = Vec::with_capacity(files.len());
    let cleanup = |staged: &[(PathBuf, &Path)]| {
        for (tmp, _) in staged {
            let _ = std::fs::remove_file(tmp);
        }
    };
    for (path, bytes) in files {
        let tmp = match temporary(path) {
            Ok(t) => t,
            Err(e) => {
                cleanup(&staged);
                return Err(e);
            }
        };
        let written = (|| -> std::io::Result<()> {
            let mut f = std::fs::File::create(&tmp)?;
            f.write_all(bytes)?;
            f.sync_all()
        })();
        if let Err(e) = written {
            let _ = std::fs::remove_file(&tmp);
            cleanup(&staged);
            return Err(Failure::io(format!("cannot write {}: {e}", path.display())));
        }
        staged.push((tmp, path));
    }
    if staged.len() > 1
        && let Some((_, marker)) = staged.last()
    {
        match std::fs::remove_file(marker) {
            Ok(()) => {}
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(e) => {
                cleanup(&staged);
                return Err(Failure::io(format!(
                    "cannot replace {}: {e}",
                    marker.display()
                )));
            }
        }
    }
    for (i, (tmp, path)) in staged.iter().enumerate() {
        if let Err(e) = rename(tmp, path) {
            cleanup(&staged[i..]);
            return Err(Failure::io(format!("cannot write {}: {e}", path.display())));
        }
    }
    Ok(())
}

/// Writes `bytes` to `path`, or to stdout when `path` is `None` or `-`.
pub fn emit(path: Option<&Path>, bytes: &[u8]) -> Result<(), Failure> {
    match path {
        Some(p) if p != Path::new("-") => write_atomic(p, bytes),
        _ => {
            let mut out = std::io::stdout().lock();
            out.write_all(bytes)?;
            out.flush()?;
            Ok(())
        }
    }
}

/// A CSV table with a header, rendered in memory; numbers are written in their shortest exact
/// form for the scalar they were computed in.
pub struct Table {
    writer: csv::Writer<Vec<u8>>,
    f32_values: bool,
}

impl Table {
    /// A table with the given header. `f32_values` writes each number as the shortest `f32`
    /// that round-trips (for results computed in `f32`).
    pub fn new(header: &[&str], f32_values: bool) -> Self {
        let mut writer = csv::Writer::from_writer(Vec::new());
        // Writing to a Vec cannot fail.
        let _ = writer.write_record(header);
        Table { writer, f32_values }
    }

    /// Appends a row.
    pub fn row(&mut self, values: &[f64]) {
        let cells: Vec<String> = values
            .iter()
            .map(|v| {
                if self.f32_values {
                    format!("{}", *v as f32)
                } else {
                    format!("{v}")
                }
            })
            .collect();
        let _ = self.writer.write_record(&cells);
    }

    /// The rendered CSV.
    pub fn into_bytes(self) -> Vec<u8> {
        self.writer.into_inner().unwrap_or_default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn atomic_write_leaves_no_temporary_behind() {
        let dir = std::env::temp_dir().join(format!("talus-out-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("a.csv");
        write_atomic(&p, b"x,y\n1,2\n").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"x,y\n1,2\n");
        let names: Vec<_> = std::fs::read_dir(&dir).unwrap().collect();
        assert_eq!(names.len(), 1);
        assert!(write_atomic(&dir.join("missing/b.csv"), b"x").is_err());
        // Two files as one: the second cannot be staged, so the first is not written either.
        let c = dir.join("c.json");
        assert!(write_all_atomic(&[(&c, b"{}"), (&dir.join("missing/d.csv"), b"x")]).is_err());
        assert!(!c.exists());
        let names: Vec<_> = std::fs::read_dir(&dir).unwrap().collect();
        assert_eq!(names.len(), 1);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn non_regular_and_repeated_destinations_are_refused_before_writing() {
        let dir = std::env::temp_dir().join(format!("talus-dest-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("dir");
        let a = dir.join("a.csv");
        for device in ["/dev/null", "/dev/full"] {
            let e = write_all_atomic(&[(&a, b"1"), (Path::new(device), b"x")]).expect_err(device);
            assert_eq!(e.code, 2);
            assert!(
                e.message.contains("a device, FIFO or socket"),
                "{}",
                e.message
            );
        }
        let e = write_atomic(&dir, b"x").expect_err("a directory");
        assert!(e.message.contains("it is a directory"), "{}", e.message);
        let again = dir.join(".").join("a.csv");
        let e = write_all_atomic(&[(&a, b"1"), (&again, b"2")]).expect_err("twice");
        assert!(e.message.contains("given for two outputs"), "{}", e.message);
        // Nothing was written by any refused set.
        assert_eq!(std::fs::read_dir(&dir).expect("list").count(), 0);
        std::fs::remove_dir_all(&dir).expect("remove");
    }

    #[test]
    fn a_set_interrupted_between_renames_has_no_marker_and_stale_temporaries_go() {
        let dir = std::env::temp_dir().join(format!("talus-set-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("dir");
        let (a, b, m) = (
            dir.join("a.asc"),
            dir.join("b.asc"),
            dir.join("summary.json"),
        );
        write_all_atomic(&[(&a, b"old a"), (&b, b"old b"), (&m, b"old")]).expect("first set");
        // A temporary left by a killed writer (no process has this id: above Linux's pid_max).
        let stale = dir.join(".a.asc.tmp99999999");
        std::fs::write(&stale, b"half").expect("stale");
        // The second set fails at its second rename, as a kill there would stop it.
        let mut renames = 0;
        let e = write_all_with(
            &[(&a, b"new a"), (&b, b"new b"), (&m, b"new")],
            |from, to| {
                renames += 1;
                if renames == 2 {
                    return Err(std::io::Error::other("interrupted"));
                }
                std::fs::rename(from, to)
            },
        )
        .expect_err("interrupted");
        assert_eq!(e.code, 1);
        assert!(!stale.exists(), "the stale temporary is removed");
        // The new a.asc beside the old b.asc, and no marker: the set is known incomplete.
        assert_eq!(std::fs::read(&a).expect("a"), b"new a");
        assert_eq!(std::fs::read(&b).expect("b"), b"old b");
        assert!(!m.exists(), "no summary beside a mixed set");
        let mut names: Vec<_> = std::fs::read_dir(&dir)
            .expect("list")
            .map(|e| e.expect("entry").file_name())
            .collect();
        names.sort();
        assert_eq!(names, ["a.asc", "b.asc"], "no temporary left");
        write_all_atomic(&[(&a, b"new a"), (&b, b"new b"), (&m, b"new")]).expect("again");
        assert_eq!(std::fs::read(&m).expect("marker"), b"new");
        std::fs::remove_dir_all(&dir).expect("remove");
    }

    #[test]
    fn tables_render_shortest_numbers() {
        let mut t = Table::new(&["a", "b"], false);
        t.row(&[0.1, 2.0]);
        assert_eq!(String::from_utf8(t.into_bytes()).unwrap(), "a,b\n0.1,2\n");
        let mut t = Table::new(&["a"], true);
        t.row(&[0.1_f32 as f64]);
        assert_eq!(String::from_utf8(t.into_bytes()).unwrap(), "a\n0.1\n");
    }
}
