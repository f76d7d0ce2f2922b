//! The progress bar on stderr: the cases done and the simulated seconds over every plan of a run
//! (a study's variants, points and samples together), and each running case's.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::collections::BTreeMap;
use std::io::IsTerminal;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// The progress bar: simulated seconds over all runs, and the simulated time of each mode that
/// is running.
pub(super) struct Progress {
    bar: ProgressBar,
    runs: usize,
    done: AtomicUsize,
    total_s: f64,
    /// Running modes: label → (simulated, total) \[s\].
    running: Mutex<BTreeMap<String, (f64, f64)>>,
}

impl Progress {
    /// Resolution of the bar: a millisecond of simulated time.
    const UNITS_PER_S: f64 = 1000.0;

    /// A bar over cases that simulate `durations_s` each.
    pub(super) fn new(durations_s: &[f64], wanted: bool) -> Self {
        let runs = durations_s.len();
        let total_s = durations_s.iter().sum::<f64>();
        let bar = ProgressBar::with_draw_target(
            Some((total_s * Self::UNITS_PER_S) as u64),
            if wanted && std::io::stderr().is_terminal() {
                ProgressDrawTarget::stderr()
            } else {
                ProgressDrawTarget::hidden()
            },
        );
        bar.set_style(
            ProgressStyle::with_template("{elapsed_precise} {bar:30} {msg}")
                .expect("the template is valid"),
        );
        let progress = Self {
            bar,
            runs,
            done: AtomicUsize::new(0),
            total_s,
            running: Mutex::new(BTreeMap::new()),
        };
        progress.show(&BTreeMap::new());
        progress
    }

    fn show(&self, running: &BTreeMap<String, (f64, f64)>) {
        let modes: Vec<String> = running
            .iter()
            .map(|(label, (done, total))| format!("{label} {done:.0}/{total:.0} s"))
            .collect();
        self.bar.set_message(format!(
            "{}/{} done, {:.0}/{:.0} s simulated{}{}",
            self.done.load(Ordering::Relaxed),
            self.runs,
            self.bar.position() as f64 / Self::UNITS_PER_S,
            self.total_s,
            if modes.is_empty() { "" } else { " | " },
            modes.join(", ")
        ));
    }

    fn running(&self) -> std::sync::MutexGuard<'_, BTreeMap<String, (f64, f64)>> {
        // A poisoned lock means another mode panicked; its progress entry is still usable.
        self.running.lock().unwrap_or_else(|e| e.into_inner())
    }

    pub(super) fn started(&self, label: &str, total_s: f64) {
        let mut running = self.running();
        running.insert(label.into(), (0.0, total_s));
        self.show(&running);
    }

    pub(super) fn simulated(&self, label: &str, seconds: f64) {
        self.bar.inc((seconds * Self::UNITS_PER_S) as u64);
        let mut running = self.running();
        if let Some(entry) = running.get_mut(label) {
            entry.0 += seconds;
        }
        self.show(&running);
    }

    pub(super) fn mode_done(&self, label: &str) {
        self.done.fetch_add(1, Ordering::Relaxed);
        let mut running = self.running();
        running.remove(label);
        self.show(&running);
    }

    pub(super) fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_bar_counts_every_case_and_its_seconds() {
        let progress = Progress::new(&[3.0, 3.0, 3.0], false);
        assert_eq!(progress.runs, 3);
        assert!((progress.total_s - 9.0).abs() < 1e-12);
        progress.started("b/pto540-g01", 3.0);
        progress.started("pto540-g01", 3.0);
        // The same mode of two plans is two cases.
        assert_eq!(progress.running().len(), 2);
        progress.mode_done("b/pto540-g01");
        assert_eq!(progress.done.load(Ordering::Relaxed), 1);
    }
}
