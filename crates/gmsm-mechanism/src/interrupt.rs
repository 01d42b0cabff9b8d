//! A request to stop, from a signal (the command line's SIGINT and SIGTERM) or from Python's
//! Ctrl-C: process-wide, as signals are. Every run checks it between its steps and stops with
//! [`SimError::Interrupted`](crate::error::SimError::Interrupted), its rows so far kept; the
//! error estimate's companions and a tolerance search's attempts stop with it, and a load path
//! between its points.

use std::sync::atomic::{AtomicBool, AtomicI32, Ordering};

/// The signal that asked to stop, 0 when none did.
static REQUESTED: AtomicI32 = AtomicI32::new(0);

/// Work is in progress that stops by itself at a request, after a whole step.
static STOPS_BETWEEN_STEPS: AtomicBool = AtomicBool::new(false);

/// SIGINT's number, what Python's Ctrl-C is reported as.
pub const SIGINT: i32 = 2;
/// SIGTERM's number.
pub const SIGTERM: i32 = 15;

/// Asks every run to stop after its current step; `signal` says why (SIGINT, SIGTERM).
pub fn request(signal: i32) {
    REQUESTED.store(signal.max(1), Ordering::SeqCst);
}

/// The signal that asked to stop, if one did.
pub fn requested() -> Option<i32> {
    match REQUESTED.load(Ordering::SeqCst) {
        0 => None,
        s => Some(s),
    }
}

/// Forgets a request (a new run from Python after a Ctrl-C).
pub fn clear() {
    REQUESTED.store(0, Ordering::SeqCst);
}

/// A signal's name, for messages.
pub fn name(signal: i32) -> String {
    match signal {
        SIGINT => "SIGINT (Ctrl-C)".into(),
        SIGTERM => "SIGTERM".into(),
        s => format!("signal {s}"),
    }
}

/// Whether the work in progress stops by itself at a request ([`StopsBetweenSteps`]): when it
/// does not (a static solve, the modes: nothing to keep part way), a signal stops the process
/// at once.
pub fn stops_between_steps() -> bool {
    STOPS_BETWEEN_STEPS.load(Ordering::SeqCst)
}

/// While it lives, the work in progress stops by itself at a request: a dynamic run, a load
/// path, a sweep.
#[derive(Debug)]
pub struct StopsBetweenSteps(());

impl StopsBetweenSteps {
    /// Says that the work from now on stops between its steps.
    pub fn begin() -> Self {
        STOPS_BETWEEN_STEPS.store(true, Ordering::SeqCst);
        Self(())
    }
}

impl Drop for StopsBetweenSteps {
    fn drop(&mut self) {
        STOPS_BETWEEN_STEPS.store(false, Ordering::SeqCst);
    }
}
