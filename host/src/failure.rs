//! What the command line reports when it cannot do its job, and with which exit status.
//!
//! | status | meaning |
//! |---|---|
//! | 0 | done |
//! | 1 | an I/O failure (a file could not be written) |
//! | 2 | a bad input: the message names the parameter, the value and the valid range |
//! | 3 | valid inputs, but the problem has no solution (no wave, a profile that ends early, no transcritical flow) |

use std::fmt;
use talus_kernel::Error;
use talus_kernel::error::Number;

/// A failure of a command: one line of text and an exit status.
#[derive(Debug, Clone, PartialEq)]
pub struct Failure {
    /// Exit status (1, 2 or 3).
    pub code: i32,
    /// The one line printed on stderr.
    pub message: String,
}

impl Failure {
    /// A bad input (exit status 2).
    pub fn input(message: impl Into<String>) -> Self {
        Failure {
            code: 2,
            message: message.into(),
        }
    }

    /// No solution (exit status 3).
    pub fn no_solution(message: impl Into<String>) -> Self {
        Failure {
            code: 3,
            message: message.into(),
        }
    }

    /// An I/O failure (exit status 1).
    pub fn io(message: impl Into<String>) -> Self {
        Failure {
            code: 1,
            message: message.into(),
        }
    }
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for Failure {}

impl Failure {
    /// A kernel error about a value read from a file (a scene, a station file): a bad value is
    /// named by its key in the file (`invalid depth in the scene: ... (valid: ...)`), not by a
    /// command-line flag as the conversion `From<Error>` does for the steady commands.
    pub fn in_file(e: Error, file: &str) -> Self {
        match e {
            Error::InvalidParameter { name, value, valid } => Failure::input(format!(
                "invalid {name} in the {file}: {} (valid: {valid})",
                Number(value)
            )),
            other => Failure::from(other),
        }
    }
}

/// The command-line spelling of a kernel parameter name.
pub fn flag_name(name: &str) -> String {
    match name {
        "bc_s" => "--bc (s)".to_string(),
        "bc_y" => "--bc (y)".to_string(),
        "chi" => "--chi-max".to_string(),
        "xs" => "--points".to_string(),
        other => format!("--{}", other.replace('_', "-")),
    }
}

impl From<Error> for Failure {
    fn from(e: Error) -> Self {
        match e {
            Error::InvalidParameter { name, value, valid } => Failure::input(format!(
                "invalid {}: {} (valid: {})",
                flag_name(name),
                Number(value),
                valid
            )),
            Error::NoSolution(n) => Failure::no_solution(format!("no solution: {n}")),
            Error::Storage { .. } => Failure::input(format!("{e}")),
        }
    }
}

impl From<std::io::Error> for Failure {
    fn from(e: std::io::Error) -> Self {
        Failure::io(format!("I/O error: {e}"))
    }
}
