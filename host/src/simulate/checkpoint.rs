//! Checkpoints: a run's whole state in one file, `checkpoint.bin` in the output directory, from
//! which `talus run --resume DIR` continues to the result of the uninterrupted run, bit for bit.
//!
//! # When
//!
//! With `[run] checkpoint_interval = S` (s of simulated time), at the first record time (a probe
//! or snapshot time) at least S after the previous checkpoint (the first at least S after
//! t = 0); and, whatever the interval, when the run stops early (a signal, the step budget, a
//! stalled or non-finite step), with its last good state. Checkpoints are only taken at record
//! times, where the steps land anyway, so asking for them changes no step of the run. A run that
//! reaches t_end removes the checkpoint from its output directory: there is nothing to resume.
//! Each checkpoint replaces the previous one atomically ([`write_atomic`]): a run killed while
//! writing one leaves the previous one whole.
//!
//! # What
//!
//! Everything the continuation depends on: the grid's carried state ([`Carried`]: time, cells,
//! erodible layer, the nonhydrostatic solve's warm start and residuals) and the run's
//! ([`RunState`]: step counters, Δt statistics, outflow, initial volumes, the flow depth, every
//! peak field, the arrival times, the probes and snapshots recorded, the next record and
//! checkpoint times); and where the run came from ([`Origin`]): the scene's text, the absolute
//! path of its file and the directory its relative paths resolve against, the SHA-256 of the
//! text and of every input file it names (see [`input_files`]).
//!
//! # Format
//!
//! The header (the magic `TALUSCKP`, [`FORMAT`], the talus version) then the checkpoint, both in
//! postcard (f64 as its 8 little-endian bytes, so every value comes back to the bit, NaN
//! included), then the SHA-256 of all that precedes it. A file with another magic, another format
//! or version, a wrong checksum, or written for another scene text or other input files is
//! refused with an error that says which.

use crate::failure::Failure;
use crate::fv::Carried;
use crate::io::output::write_atomic;
use crate::scene::{Built, Scene};
use crate::simulate::RunState;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};

/// The name of the checkpoint file in an output directory.
pub const FILE: &str = "checkpoint.bin";

/// The version of the file's layout; a change of [`Checkpoint`] or what it holds raises it.
pub const FORMAT: u32 = 1;

/// The first bytes of a checkpoint file.
const MAGIC: [u8; 8] = *b"TALUSCKP";

/// Bytes of the trailing SHA-256.
const DIGEST: usize = 32;

/// The SHA-256 of `bytes`.
pub fn sha256(bytes: &[u8]) -> [u8; 32] {
    Sha256::digest(bytes).into()
}

/// The header, decoded first so that another format or version is named as such.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Header {
    magic: [u8; 8],
    format: u32,
    version: String,
}

/// An input file a scene read, with the SHA-256 of its bytes.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct InputFile {
    /// The path as the scene resolves it (joined to [`Origin::base`] where relative).
    pub path: PathBuf,
    /// SHA-256 of its content.
    pub sha256: [u8; 32],
}

/// Where a run's scene came from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Origin {
    /// The scene file's text.
    pub text: String,
    /// The scene file's absolute path (for messages, and to read it again).
    pub path: PathBuf,
    /// The absolute directory the scene's relative paths resolve against.
    pub base: PathBuf,
    /// SHA-256 of [`Self::text`].
    pub sha256: [u8; 32],
    /// The input files the scene names, in path order.
    pub inputs: Vec<InputFile>,
}

impl Origin {
    /// Reads the scene file at `path`: its origin and the parsed scene.
    pub fn read(path: &Path) -> Result<(Origin, Scene), Failure> {
        let text = crate::io::input::read_text(path, "scene", crate::io::input::MAX_TEXT_BYTES)?;
        let scene = Scene::from_toml(&text, &path.display().to_string())?;
        let path = std::path::absolute(path)
            .map_err(|e| Failure::io(format!("cannot resolve {}: {e}", path.display())))?;
        let base = match path.parent() {
            Some(d) => d.to_path_buf(),
            None => PathBuf::from("/"),
        };
        let inputs = input_files(&scene, &base)?;
        let sha256 = sha256(text.as_bytes());
        Ok((
            Origin {
                text,
                path,
                base,
                sha256,
                inputs,
            },
            scene,
        ))
    }
}

/// Side files that go with an input file of the same stem (`dem.prj` for `dem.asc`, a
/// shapefile's index and attributes, a world file).
pub const SIDE_FILES: [&str; 8] = ["prj", "shx", "dbf", "cpg", "qpj", "tfw", "tifw", "aux.xml"];

/// The input files of `scene` with their SHA-256: every string value of the scene that names
/// an existing file (resolved against `base` where relative), and the side files beside each
/// ([`SIDE_FILES`], also `NAME.aux.xml`), sorted by path.
pub fn input_files(scene: &Scene, base: &Path) -> Result<Vec<InputFile>, Failure> {
    let value = toml::Value::try_from(scene)
        .map_err(|e| Failure::io(format!("cannot list the scene's input files: {e}")))?;
    let mut strings = Vec::new();
    collect_strings(&value, &mut strings);
    let mut paths: Vec<PathBuf> = Vec::new();
    for s in strings {
        let p = base.join(s);
        if !p.is_file() {
            continue;
        }
        let mut side: Vec<PathBuf> = SIDE_FILES.iter().map(|ext| p.with_extension(ext)).collect();
        if let Some(name) = p.file_name() {
            let mut aux = name.to_os_string();
            aux.push(".aux.xml");
            side.push(p.with_file_name(aux));
        }
        paths.push(p);
        paths.extend(side.into_iter().filter(|q| q.is_file()));
    }
    paths.sort();
    paths.dedup();
    paths
        .into_iter()
        .map(|path| {
            let bytes = crate::io::input::read_bytes(
                &path,
                "input file",
                crate::io::input::MAX_DATA_BYTES,
            )?;
            Ok(InputFile {
                sha256: sha256(&bytes),
                path,
            })
        })
        .collect()
}

fn collect_strings<'a>(v: &'a toml::Value, out: &mut Vec<&'a str>) {
    match v {
        toml::Value::String(s) => out.push(s),
        toml::Value::Array(a) => a.iter().for_each(|x| collect_strings(x, out)),
        toml::Value::Table(t) => t.values().for_each(|x| collect_strings(x, out)),
        _ => {}
    }
}

/// A run's whole state: where it came from, the grid's and the run's.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Checkpoint {
    /// The scene and its inputs.
    pub origin: Origin,
    /// The grid's carried state.
    pub grid: Carried,
    /// The run's state.
    pub run: RunState,
}

impl Checkpoint {
    /// The checkpoint of `built` (grid holding the state that goes with `run`) run from `origin`.
    pub fn of(origin: &Origin, built: &Built, run: &RunState) -> Checkpoint {
        Checkpoint {
            origin: origin.clone(),
            grid: built.grid.carried(),
            run: run.clone(),
        }
    }

    /// The file's bytes (module documentation).
    pub fn to_bytes(&self) -> Result<Vec<u8>, Failure> {
        let fail = |e: postcard::Error| Failure::io(format!("cannot encode the checkpoint: {e}"));
        let header = Header {
            magic: MAGIC,
            format: FORMAT,
            version: env!("CARGO_PKG_VERSION").to_string(),
        };
        let mut bytes = postcard::to_stdvec(&header).map_err(fail)?;
        bytes.extend(postcard::to_stdvec(self).map_err(fail)?);
        let digest = sha256(&bytes);
        bytes.extend_from_slice(&digest);
        Ok(bytes)
    }

    /// A checkpoint from a file's bytes; `source` names it in errors. Refuses another magic,
    /// format or version and a wrong checksum.
    pub fn from_bytes(bytes: &[u8], source: &str) -> Result<Checkpoint, Failure> {
        let refuse = |why: String| Failure::input(format!("cannot resume from {source}: {why}"));
        if !bytes.starts_with(&MAGIC) {
            return Err(refuse("not a talus checkpoint".into()));
        }
        let Some(split) = bytes.len().checked_sub(DIGEST) else {
            return Err(refuse("the file is truncated".into()));
        };
        let (body, digest) = bytes.split_at(split);
        if sha256(body) != digest {
            return Err(refuse(
                "the file is corrupt (its SHA-256 does not match its content)".into(),
            ));
        }
        let (header, rest) = postcard::take_from_bytes::<Header>(body)
            .map_err(|e| refuse(format!("its header cannot be read: {e}")))?;
        let version = env!("CARGO_PKG_VERSION");
        if header.format != FORMAT || header.version != version {
            return Err(refuse(format!(
                "it was written by talus {} (checkpoint format {}), this is talus {version} (format {FORMAT}); resume with that version or start the run again",
                header.version, header.format
            )));
        }
        postcard::from_bytes(rest).map_err(|e| refuse(format!("it cannot be decoded: {e}")))
    }

    /// Reads the checkpoint file in `dir`.
    pub fn read(dir: &Path) -> Result<Checkpoint, Failure> {
        let path = dir.join(FILE);
        let bytes = std::fs::read(&path).map_err(|e| match e.kind() {
            std::io::ErrorKind::NotFound => Failure::input(format!(
                "cannot resume from {}: there is no {FILE} (a run writes one when it stops early, and at [run] checkpoint_interval; a complete run removes it)",
                dir.display()
            )),
            _ => Failure::input(format!("cannot read {}: {e}", path.display())),
        })?;
        Checkpoint::from_bytes(&bytes, &path.display().to_string())
    }

    /// Writes it into `dir` (which must exist) as [`FILE`], atomically.
    pub fn write(&self, dir: &Path) -> Result<(), Failure> {
        write_atomic(&dir.join(FILE), &self.to_bytes()?)
    }

    /// Checks that `origin` (the scene as it is now, read again) is the one this checkpoint was
    /// written for: the same text and the same input files, byte for byte; `source` names the
    /// checkpoint in errors.
    pub fn check_origin(&self, origin: &Origin, source: &str) -> Result<(), Failure> {
        let refuse = |why: String| Failure::input(format!("cannot resume from {source}: {why}"));
        let mine = &self.origin;
        if origin.sha256 != mine.sha256 {
            let why = if origin.path == mine.path {
                format!("{} has changed since", mine.path.display())
            } else {
                format!(
                    "{} is not {}, the scene the run started from",
                    origin.path.display(),
                    mine.path.display()
                )
            };
            return Err(refuse(format!(
                "it was written for another scene: {why} (run it without --resume to start again)"
            )));
        }
        for f in &mine.inputs {
            match origin.inputs.iter().find(|g| g.path == f.path) {
                None => {
                    return Err(refuse(format!(
                        "the input file {} is missing",
                        f.path.display()
                    )));
                }
                Some(g) if g.sha256 != f.sha256 => {
                    return Err(refuse(format!(
                        "the input file {} has changed since the checkpoint was written",
                        f.path.display()
                    )));
                }
                Some(_) => {}
            }
        }
        if let Some(g) = origin.inputs.iter().find(|g| !mine.inputs.contains(g)) {
            return Err(refuse(format!(
                "the scene now reads {}, which the run did not",
                g.path.display()
            )));
        }
        Ok(())
    }

    /// Puts the state into `built` (the scene of [`Self::origin`], built afresh) and returns the
    /// run's state to continue from ([`crate::simulate::simulate_from`]); `source` names the
    /// checkpoint in errors.
    pub fn restore(self, built: &mut Built, source: &str) -> Result<RunState, Failure> {
        let refuse = |why: String| Failure::input(format!("cannot resume from {source}: {why}"));
        if !self.run.fits(built.grid.cells().len()) {
            return Err(refuse("its state does not fit the scene's grid".into()));
        }
        built
            .grid
            .restore(&self.grid)
            .map_err(|e| refuse(format!("its state does not fit the scene's grid: {e}")))?;
        Ok(self.run)
    }
}
