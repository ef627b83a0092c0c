//! Progress of a run, for an observer on another thread. It lives with the
//! integrators, at the bottom of the run layers, so that a scenario (config)
//! can carry one without importing the runs above it.

use std::sync::atomic::{AtomicU64, Ordering};

/// How far the current run has got, for a progress bar drawn by another
/// thread: the run stores its simulated time at each tick (a relaxed
/// atomic store, no allocation), the reader polls.
#[derive(Debug, Default)]
pub struct RunProgress {
    simulated_s_bits: AtomicU64,
    duration_s_bits: AtomicU64,
    runs_started: AtomicU64,
}

impl RunProgress {
    pub(crate) fn start(&self, duration_s: f64) {
        self.simulated_s_bits.store(0.0_f64.to_bits(), Ordering::Relaxed);
        self.duration_s_bits.store(duration_s.to_bits(), Ordering::Relaxed);
        self.runs_started.fetch_add(1, Ordering::Relaxed);
    }

    pub(crate) fn advance(&self, time_s: f64) {
        self.simulated_s_bits.store(time_s.to_bits(), Ordering::Relaxed);
    }

    /// (runs started so far, simulated time of the current one s, its
    /// duration s).
    pub fn read(&self) -> (u64, f64, f64) {
        (
            self.runs_started.load(Ordering::Relaxed),
            f64::from_bits(self.simulated_s_bits.load(Ordering::Relaxed)),
            f64::from_bits(self.duration_s_bits.load(Ordering::Relaxed)),
        )
    }
}
