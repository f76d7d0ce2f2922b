//! Ctrl-C (SIGINT) and SIGTERM: once [`install`]ed, the first signal is noted and every running
//! case stops at its next block ([`check`]), so that the run unwinds, its staging folder is
//! removed and the output folder stays as it was; the process then exits 130 or 143. A second
//! signal exits at once.

use signal_hook::consts::{SIGINT, SIGTERM};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// The signal received, 0 for none.
static RECEIVED: AtomicUsize = AtomicUsize::new(0);

/// Set by the first signal: a second one exits without waiting.
static ARMED: AtomicBool = AtomicBool::new(false);

/// A signal that stops a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interruption {
    /// SIGINT, Ctrl-C.
    Interrupt,
    /// SIGTERM, as a scheduler sends at a time limit.
    Terminate,
}

impl Interruption {
    /// The exit status a shell gives a process stopped by the signal, 128 + its number.
    pub fn exit_status(self) -> u8 {
        match self {
            Interruption::Interrupt => 130,
            Interruption::Terminate => 143,
        }
    }

    /// `SIGINT` or `SIGTERM`.
    pub fn name(self) -> &'static str {
        match self {
            Interruption::Interrupt => "SIGINT",
            Interruption::Terminate => "SIGTERM",
        }
    }
}

/// Handle SIGINT and SIGTERM from now on (the command line does, before it runs anything).
pub fn install() -> std::io::Result<()> {
    for signal in [SIGINT, SIGTERM] {
        // The order matters: the exit is armed by the first signal's flag, set after it.
        signal_hook::flag::register_conditional_shutdown(signal, 128 + signal, &ARMED)?;
        signal_hook::flag::register_usize(signal, &RECEIVED, signal as usize)?;
        signal_hook::flag::register(signal, &ARMED)?;
    }
    Ok(())
}

/// The signal received since [`install`], if any.
pub fn received() -> Option<Interruption> {
    match RECEIVED.load(Ordering::SeqCst) {
        0 => None,
        s if s == SIGTERM as usize => Some(Interruption::Terminate),
        _ => Some(Interruption::Interrupt),
    }
}

/// `Err` once a signal has come: what every case checks between blocks.
pub(crate) fn check() -> Result<(), crate::run::RunError> {
    match received() {
        Some(signal) => Err(crate::run::RunError::Interrupted(signal)),
        None => Ok(()),
    }
}
