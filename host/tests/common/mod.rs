//! What the host's integration tests share: the `talus` binary run in a directory, and a scratch
//! directory of its own for each test. Each test binary compiles this module (`mod common;`) and
//! uses part of it.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::Command;

/// The outcome of one run of `talus`.
pub struct Run {
    /// The exit status (-1 when a signal ended the process).
    pub code: i32,
    pub stdout: String,
    pub stderr: String,
}

/// Runs `talus` with `args` in `dir`.
pub fn talus(dir: &Path, args: &[&str]) -> Run {
    talus_env(dir, args, &[])
}

/// Runs `talus` with `args` in `dir`, with the environment variables `env` set; the memory
/// limit of the runner's environment is removed, so that every run sees the default unless the
/// test sets it. Its output must be UTF-8.
pub fn talus_env(dir: &Path, args: &[&str], env: &[(&str, &str)]) -> Run {
    let mut c = Command::new(env!("CARGO_BIN_EXE_talus"));
    c.args(args)
        .current_dir(dir)
        .env_remove("TALUS_MEMORY_LIMIT");
    for (k, v) in env {
        c.env(k, v);
    }
    let out = c.output().expect("talus runs");
    Run {
        code: out.status.code().unwrap_or(-1),
        stdout: String::from_utf8(out.stdout).expect("stdout is UTF-8"),
        stderr: String::from_utf8(out.stderr).expect("stderr is UTF-8"),
    }
}

/// A directory of its own for one test (`talus-BINARY-PID-TEST` under the system's temporary
/// directory), made empty when created and removed when dropped, also when the test fails.
pub struct Scratch(pub PathBuf);

impl Scratch {
    pub fn new(test: &str) -> Self {
        let dir = std::env::temp_dir().join(format!(
            "talus-{}-{}-{test}",
            env!("CARGO_CRATE_NAME"),
            std::process::id()
        ));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("create the test directory");
        Scratch(dir)
    }

    pub fn path(&self) -> &Path {
        &self.0
    }

    pub fn file(&self, name: &str) -> PathBuf {
        self.0.join(name)
    }

    pub fn write(&self, name: &str, text: &str) {
        std::fs::write(self.file(name), text).expect("write");
    }

    /// The names in the subdirectory `sub` (sorted), hidden ones included.
    pub fn listing(&self, sub: &str) -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(self.0.join(sub))
            .expect("read the directory")
            .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}
