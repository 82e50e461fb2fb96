//! Output files, written whole or not at all.
//!
//! Every command renders its whole output in memory first; [`write_atomic`] then writes it to a
//! temporary file in the destination's directory and renames it into place, so a reader never
//! sees a half-written file and a failed command leaves no file behind.

use crate::failure::Failure;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Writes `bytes` to `path` atomically (temporary file and rename in the same directory).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), Failure> {
    write_all_atomic(&[(path, bytes)])
}

/// The temporary sibling `.NAME.tmpPID` of `path`.
fn temporary(path: &Path) -> Result<PathBuf, Failure> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = path
        .file_name()
        .ok_or_else(|| Failure::input(format!("invalid output path: {}", path.display())))?;
    let mut tmp_name = std::ffi::OsString::from(".");
    tmp_name.push(name);
    tmp_name.push(format!(".tmp{}", std::process::id()));
    Ok(dir.join(tmp_name))
}

/// Writes several files as one: every file is first written in full to a temporary sibling, and
/// only when all of them are staged are they renamed into place. If any cannot be staged, none is
/// written and no temporary is left behind.
pub fn write_all_atomic(files: &[(&Path, &[u8])]) -> Result<(), Failure> {
    // A destination that is a directory would fail at its rename, after earlier files were
    // already in place: refuse before writing anything.
    for (path, _) in files {
        if path.is_dir() {
            return Err(Failure::io(format!(
                "cannot write {}: it is a directory",
                path.display()
            )));
        }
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
    for (i, (tmp, path)) in staged.iter().enumerate() {
        if let Err(e) = std::fs::rename(tmp, path) {
            cleanup(&staged[i..]);
            return Err(Failure::io(format!("cannot write {}: {e}", path.display())));
        }
    }
    Ok(())
}

/// Writes `bytes` to `path`, or to stdout when `path` is `None`.
pub fn emit(path: Option<&Path>, bytes: &[u8]) -> Result<(), Failure> {
    match path {
        Some(p) => write_atomic(p, bytes),
        None => {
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
    fn tables_render_shortest_numbers() {
        let mut t = Table::new(&["a", "b"], false);
        t.row(&[0.1, 2.0]);
        assert_eq!(String::from_utf8(t.into_bytes()).unwrap(), "a,b\n0.1,2\n");
        let mut t = Table::new(&["a"], true);
        t.row(&[0.1_f32 as f64]);
        assert_eq!(String::from_utf8(t.into_bytes()).unwrap(), "a\n0.1\n");
    }
}
