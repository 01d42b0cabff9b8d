//! A terminal progress bar for long runs (feature `progress`): shown on stderr once a run has
//! taken a second, only when stderr is a terminal.

use std::io::IsTerminal;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressStyle};

/// Call [`update`](Self::update) after every step; the bar appears only when it helps.
pub struct TerminalProgress {
    enabled: bool,
    start: Instant,
    bar: Option<ProgressBar>,
}

impl TerminalProgress {
    /// `wanted = false` (or a stderr that is not a terminal) keeps it silent.
    pub fn new(wanted: bool) -> Self {
        Self { enabled: wanted && std::io::stderr().is_terminal(), start: Instant::now(), bar: None }
    }

    /// Reports simulated time `t` of `t_end`.
    pub fn update(&mut self, t: f64, t_end: f64) {
        if self.enabled && self.bar.is_none() && self.start.elapsed() > Duration::from_secs(1) {
            let b = ProgressBar::new(1000);
            if let Ok(style) = ProgressStyle::with_template("{bar:40} t = {msg} s  [{elapsed} < {eta}]") {
                b.set_style(style);
            }
            self.bar = Some(b);
        }
        if let Some(b) = &self.bar {
            b.set_position((1000.0 * t / t_end.max(f64::MIN_POSITIVE)).min(1000.0) as u64);
            b.set_message(format!("{t:.3}"));
        }
    }

    /// Removes the bar.
    pub fn finish(self) {
        if let Some(b) = self.bar {
            b.finish_and_clear();
        }
    }
}
