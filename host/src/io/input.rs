//! Input files, read with bounds: every file Talus reads (a scene, a DEM or release raster, a
//! CSV of readings or a channel profile, a station file, a polygon file) is a regular file no
//! larger than the cap of its kind, checked before its bytes are read, and every raster has at
//! most [`MAX_CELLS`] cells, checked before anything is allocated for it. A device node
//! (`/dev/zero`), a FIFO or a directory given as an input is refused at once, so no input can
//! make Talus read or allocate without bound.

use crate::failure::Failure;
use std::io::Read;
use std::path::Path;
use talus_kernel::error::Number;

/// The most cells of a grid or a raster: 5e7, the largest grid a scene may have.
pub const MAX_CELLS: usize = 50_000_000;

/// The largest scene, station or polygon file (bytes): 64 MiB, far above any hand-written or
/// generated scene (a polygon file of a million vertices is about 40 MB).
pub const MAX_TEXT_BYTES: u64 = 64 << 20;

/// The largest raster or CSV file (bytes): 2 GiB, [`MAX_CELLS`] values of up to 40 characters.
pub const MAX_DATA_BYTES: u64 = 2 << 30;

/// The bytes of the regular file `path`, refused (exit 2) if it is not a regular file or holds
/// more than `max` bytes; `what` names the kind of file in the message.
pub fn read_bytes(path: &Path, what: &str, max: u64) -> Result<Vec<u8>, Failure> {
    let cannot = |e: &dyn std::fmt::Display| {
        Failure::input(format!("cannot read {what} {}: {e}", path.display()))
    };
    let meta = std::fs::metadata(path).map_err(|e| cannot(&e))?;
    if !meta.is_file() {
        let kind = if meta.is_dir() {
            "a directory"
        } else {
            "a device, FIFO or socket"
        };
        return Err(Failure::input(format!(
            "cannot read {what} {}: it is {kind} (valid: a regular file)",
            path.display()
        )));
    }
    let too_big = |len: u64| {
        Failure::input(format!(
            "cannot read {what} {}: {len} bytes (valid: at most {max} bytes)",
            path.display()
        ))
    };
    if meta.len() > max {
        return Err(too_big(meta.len()));
    }
    let file = std::fs::File::open(path).map_err(|e| cannot(&e))?;
    // The file may grow between the check and the read: read at most one byte past the cap.
    let mut bytes = Vec::with_capacity(usize::try_from(meta.len()).unwrap_or(0));
    file.take(max.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(|e| cannot(&e))?;
    if bytes.len() as u64 > max {
        return Err(too_big(bytes.len() as u64));
    }
    Ok(bytes)
}

/// The text of the regular file `path` ([`read_bytes`]), refused if it is not UTF-8.
pub fn read_text(path: &Path, what: &str, max: u64) -> Result<String, Failure> {
    String::from_utf8(read_bytes(path, what, max)?).map_err(|e| {
        Failure::input(format!(
            "cannot read {what} {}: not UTF-8 text ({e})",
            path.display()
        ))
    })
}

/// The cell count of a raster or grid of `ncols` × `nrows`, each as written in `source`
/// (possibly not an integer, or huge), refused unless both are whole numbers ≥ 1 and the product
/// is at most [`MAX_CELLS`]. Checked before anything is allocated for the raster.
pub fn cells(source: &str, ncols: f64, nrows: f64) -> Result<(usize, usize), Failure> {
    let whole = |v: f64| v >= 1.0 && v.fract() == 0.0 && v <= MAX_CELLS as f64;
    if !(whole(ncols) && whole(nrows) && ncols * nrows <= MAX_CELLS as f64) {
        return Err(Failure::input(format!(
            "{source}: ncols {}, nrows {} (valid: whole numbers >= 1 with ncols * nrows <= \
             {MAX_CELLS} cells)",
            count(ncols),
            count(nrows)
        )));
    }
    // Both are whole numbers in [1, MAX_CELLS]: exact as usize.
    Ok((ncols as usize, nrows as usize))
}

/// A count as written: a whole number below 1e16 in full (`4294967296`), else as
/// [`Number`] writes it (`1e20`, `2.5`, `inf`).
fn count(v: f64) -> String {
    if v.fract() == 0.0 && v.abs() < 1e16 {
        format!("{v:.0}")
    } else {
        Number(v).to_string()
    }
}

/// `text` as it may be printed on a terminal: every control character (ESC, a vertical tab, a
/// newline, ...) written as its escape (`\u{1b}`, `\u{b}`, `\n`), everything else as it is, so
/// that a message can quote input as written without the terminal acting on it.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        if c.is_control() {
            out.extend(c.escape_default());
        } else {
            out.push(c);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn non_regular_and_oversized_inputs_are_refused_before_reading() {
        let e = read_bytes(Path::new("/dev/zero"), "scene", MAX_TEXT_BYTES).expect_err("device");
        assert_eq!(e.code, 2);
        assert!(
            e.message.contains("a device, FIFO or socket"),
            "{}",
            e.message
        );
        let dir = std::env::temp_dir();
        let e = read_bytes(&dir, "scene", MAX_TEXT_BYTES).expect_err("directory");
        assert!(e.message.contains("a directory"), "{}", e.message);
        let p = dir.join(format!("talus-input-{}.txt", std::process::id()));
        std::fs::write(&p, b"0123456789").expect("write");
        let e = read_bytes(&p, "scene", 9).expect_err("ten bytes over a cap of nine");
        assert!(
            e.message.contains("10 bytes (valid: at most 9 bytes)"),
            "{}",
            e.message
        );
        assert_eq!(
            read_text(&p, "scene", 10).expect("at the cap"),
            "0123456789"
        );
        std::fs::remove_file(&p).expect("remove");
    }

    #[test]
    fn control_characters_are_escaped() {
        assert_eq!(
            escape("a\u{1b}[31mb\u{b}c\nd é"),
            "a\\u{1b}[31mb\\u{b}c\\nd é"
        );
    }

    #[test]
    fn cell_counts_are_checked_without_overflow() {
        assert_eq!(cells("a", 3.0, 2.0).expect("small"), (3, 2));
        assert_eq!(
            cells("a", MAX_CELLS as f64, 1.0).expect("at the limit"),
            (MAX_CELLS, 1)
        );
        for (c, r) in [
            (4294967296.0, 1.0),
            (3e9, 3e9),
            (1e20, 1.0),
            (1e300, 1e300),
            (f64::INFINITY, 1.0),
            (f64::NAN, 1.0),
            (0.0, 5.0),
            (2.5, 2.0),
            (7072.0, 7072.0),
        ] {
            let e = cells("dem.asc", c, r).expect_err("refused");
            assert_eq!(e.code, 2);
            assert!(e.message.contains("<= 50000000 cells"), "{}", e.message);
        }
    }
}
