//! Progress of a long command on stderr, shared by `talus run`, `talus report` and `talus replay`:
//! a bar on a terminal, shown once the work has taken [`BAR_AFTER`]; otherwise a plain line at
//! most every [`LINES_EVERY`], each with what is done of what, the elapsed time and an ETA; off
//! with `--quiet`. The closing line is the command's own ([`Progress::close`]).
//!
//! The work reports the fraction done (0 to 1) and a message as often as it likes
//! ([`Progress::update`]); the message is only built when it is shown, at most every
//! [`UPDATE_EVERY`], so a step loop can report after every step.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::time::{Duration, Instant};

/// Updates are at least this far apart.
pub const UPDATE_EVERY: Duration = Duration::from_millis(250);

/// Plain progress lines (stderr not a terminal) are at least this far apart.
pub const LINES_EVERY: Duration = Duration::from_secs(5);

/// A bar is only shown once the work has taken this long (short work stays silent).
pub const BAR_AFTER: Duration = Duration::from_millis(500);

/// Resolution of the bar (per mille of the work).
const BAR_LENGTH: u64 = 1000;

/// How progress is shown.
enum Kind {
    Off,
    /// A bar on a terminal, made once the work has taken [`BAR_AFTER`].
    Bar(Option<ProgressBar>),
    /// Plain lines; the time of the last one.
    Lines(Instant),
}

/// Progress reporting on stderr for one command (named in its lines, e.g. `talus run`).
pub struct Progress {
    kind: Kind,
    command: &'static str,
    started: Instant,
    last_update: Instant,
    /// The fraction that was done when the clock started (a resumed run's).
    offset: f64,
}

impl Progress {
    /// Progress of `command`, shown if `on` (a bar when stderr is a terminal, else lines). The
    /// clock starts now.
    pub fn new(on: bool, command: &'static str) -> Self {
        let kind = match (on, std::io::stderr().is_terminal()) {
            (false, _) => Kind::Off,
            (true, true) => Kind::Bar(None),
            (true, false) => Kind::Lines(Instant::now()),
        };
        let now = Instant::now();
        Progress {
            kind,
            command,
            started: now,
            last_update: now,
            offset: 0.0,
        }
    }

    /// The same, for work of which `fraction` (0 to 1) was done before the clock started (a
    /// resumed run): the ETA is then from the rate since.
    pub fn resumed_at(self, fraction: f64) -> Self {
        let offset = if fraction.is_finite() {
            fraction.clamp(0.0, 1.0)
        } else {
            0.0
        };
        Progress { offset, ..self }
    }

    /// Whether anything is shown (not `--quiet`).
    pub fn is_on(&self) -> bool {
        !matches!(self.kind, Kind::Off)
    }

    /// Wall-clock time since [`Self::new`] (s).
    pub fn elapsed(&self) -> f64 {
        self.started.elapsed().as_secs_f64()
    }

    /// The work is `fraction` (0 to 1) done; `message` says what of what (built only when shown).
    pub fn update(&mut self, fraction: f64, message: impl FnOnce() -> String) {
        if matches!(self.kind, Kind::Off) || self.last_update.elapsed() < UPDATE_EVERY {
            return;
        }
        self.last_update = Instant::now();
        let fraction = if fraction.is_finite() {
            fraction.clamp(0.0, 1.0)
        } else {
            0.0
        };
        let elapsed = self.started.elapsed();
        match &mut self.kind {
            Kind::Off => {}
            Kind::Bar(bar) => {
                if bar.is_none() && elapsed >= BAR_AFTER {
                    let b = ProgressBar::with_draw_target(
                        Some(BAR_LENGTH),
                        ProgressDrawTarget::stderr_with_hz(4),
                    );
                    let style = ProgressStyle::with_template(
                        "{elapsed_precise} [{wide_bar}] {percent:>3}% {msg} (eta {eta})",
                    )
                    .unwrap_or_else(|_| ProgressStyle::default_bar());
                    b.set_style(style.progress_chars("=> "));
                    *bar = Some(b.with_elapsed(elapsed));
                }
                if let Some(b) = bar {
                    b.set_message(message());
                    b.set_position((fraction * BAR_LENGTH as f64) as u64);
                }
            }
            Kind::Lines(last) => {
                if last.elapsed() >= LINES_EVERY {
                    *last = Instant::now();
                    let secs = elapsed.as_secs_f64();
                    let since = fraction - self.offset;
                    let eta = if since > 0.0 {
                        format!("{:.0} s", secs * (1.0 - fraction) / since)
                    } else {
                        "-".to_string()
                    };
                    eprintln!(
                        "{}: {} ({:.0} %), {secs:.1} s, eta {eta}",
                        self.command,
                        message(),
                        100.0 * fraction
                    );
                }
            }
        }
    }

    /// Clears the bar (if one is shown), then prints `line` unless progress is off: the
    /// command's closing line.
    pub fn close(self, line: impl FnOnce() -> String) {
        if let Kind::Bar(Some(b)) = &self.kind {
            b.finish_and_clear();
        }
        if self.is_on() {
            eprintln!("{}: {}", self.command, line());
        }
    }

    /// Clears the bar (if one is shown), without a closing line.
    pub fn finish(self) {
        if let Kind::Bar(Some(b)) = &self.kind {
            b.finish_and_clear();
        }
    }
}
