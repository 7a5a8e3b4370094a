//! Progress of a run on stderr: a bar on a terminal, a plain line in a log.

use sph_solvers::SteadyState;
use std::cell::Cell;

/// Progress on stderr over simulated time: a bar when stderr is a terminal, otherwise (a log
/// file, a pipe) a plain line at most every 30 s of wall time. A run that stops at a steady
/// state reports its steady-state test too ([`Progress::steady`]), so that the bar moves toward
/// the run's own end, not only toward `t_end`.
pub struct Progress {
    bar: Option<indicatif::ProgressBar>,
    log: Option<std::cell::RefCell<LogLine>>,
    t_end: f64,
    /// The last time set, the first relative change the steady-state test measured, and the
    /// fraction of the way to its tolerance reached so far.
    t: Cell<f64>,
    first_change: Cell<Option<f64>>,
    steady: Cell<f64>,
}

/// How far a steady-state test has come, from 0 to 1: the fraction of the way, on a log scale,
/// from the first relative change measured (`first`) down to the tolerance `tol`. 1 when the
/// change is at or below the tolerance; 0 while it is at or above the first.
pub fn steady_fraction(first: f64, change: f64, tol: f64) -> f64 {
    if change.is_nan() {
        return 0.0;
    }
    if change <= tol {
        return 1.0;
    }
    if first <= tol || change >= first {
        return 0.0;
    }
    ((first / change).ln() / (first / tol).ln()).clamp(0.0, 1.0)
}

struct LogLine {
    label: String,
    last: std::time::Instant,
    start: std::time::Instant,
    msg: String,
}

impl Progress {
    /// Progress from 0 to `t_end`; nothing when `show` is false.
    pub fn new(show: bool, t_end: f64, label: &str) -> Self {
        use std::io::IsTerminal;
        // The ranks other than 0 of an MPI run stay silent.
        let show = show && super::writes();
        let tty = std::io::stderr().is_terminal();
        let bar = (show && tty).then(|| {
            let b = indicatif::ProgressBar::new(1000);
            b.set_style(
                indicatif::ProgressStyle::with_template(
                    "{prefix} [{elapsed_precise}] {wide_bar} {percent}% eta {eta} {msg}",
                )
                .expect("valid progress template"),
            );
            b.set_prefix(label.to_string());
            b
        });
        let now = std::time::Instant::now();
        let log = (show && !tty).then(|| {
            std::cell::RefCell::new(LogLine {
                label: label.to_string(),
                last: now,
                start: now,
                msg: String::new(),
            })
        });
        Progress {
            bar,
            log,
            t_end,
            t: Cell::new(0.0),
            first_change: Cell::new(None),
            steady: Cell::new(0.0),
        }
    }
    /// The fraction done at simulated time `t`: of the time to `t_end`, or of the way to the
    /// steady state where that is further.
    fn fraction(&self, t: f64) -> f64 {
        (t / self.t_end).max(self.steady.get()).clamp(0.0, 1.0)
    }
    /// Records the steady-state test's latest relative change `change` against its tolerance
    /// `tol` (see [`steady_fraction`]; the first change recorded is the start of the scale).
    pub fn steady(&self, change: f64, tol: f64) {
        let first = self.first_change.get().unwrap_or(change);
        self.first_change.set(Some(first));
        self.steady
            .set(self.steady.get().max(steady_fraction(first, change, tol)));
        self.set(self.t.get());
    }
    /// Runs the steady-state test `test` on the monitors `values` at time `t` (in the test's
    /// time unit) and records its change ([`Progress::steady`]): true when the run is steady.
    /// The same verdict as [`SteadyState::is_steady`].
    pub fn is_steady(&self, test: &mut SteadyState, t: f64, values: Vec<f64>) -> bool {
        let change = test.push(t, values);
        if let Some(c) = change {
            self.steady(c, test.tol);
        }
        change.is_some_and(|c| c < test.tol)
    }
    /// Moves the bar to simulated time `t`.
    pub fn set(&self, t: f64) {
        self.t.set(t);
        let done = self.fraction(t);
        if let Some(b) = &self.bar {
            b.set_position((1000.0 * done) as u64);
        }
        if let Some(l) = &self.log {
            let mut l = l.borrow_mut();
            if l.last.elapsed().as_secs_f64() >= 30.0 {
                l.last = std::time::Instant::now();
                eprintln!(
                    "{}: t = {:.3} of {:.3} ({:.1} % done), {:.0} s elapsed {}",
                    l.label,
                    t,
                    self.t_end,
                    100.0 * done,
                    l.start.elapsed().as_secs_f64(),
                    l.msg
                );
            }
        }
    }
    /// Sets the message shown after the bar.
    pub fn message(&self, msg: String) {
        if let Some(b) = &self.bar {
            b.set_message(msg);
        } else if let Some(l) = &self.log {
            l.borrow_mut().msg = msg;
        }
    }
    /// Removes the bar.
    pub fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_steady_fraction_runs_on_a_log_scale_from_the_first_change_to_the_tolerance() {
        assert_eq!(steady_fraction(1e-1, 1e-1, 1e-4), 0.0);
        assert!((steady_fraction(1e-1, 1e-2, 1e-4) - 1.0 / 3.0).abs() < 1e-12);
        assert!((steady_fraction(1e-1, 1e-3, 1e-4) - 2.0 / 3.0).abs() < 1e-12);
        assert_eq!(steady_fraction(1e-1, 1e-4, 1e-4), 1.0);
        assert_eq!(steady_fraction(1e-1, 0.5, 1e-4), 0.0);
        assert_eq!(steady_fraction(1e-5, 1e-3, 1e-4), 0.0);
        assert_eq!(steady_fraction(1e-1, f64::NAN, 1e-4), 0.0);
        // The bar takes the larger of the two fractions and never moves back.
        let p = Progress::new(false, 10.0, "t");
        p.set(1.0);
        assert_eq!(p.fraction(1.0), 0.1);
        p.steady(1e-1, 1e-4);
        p.steady(1e-3, 1e-4);
        assert!((p.fraction(1.0) - 2.0 / 3.0).abs() < 1e-12);
        p.steady(1e-2, 1e-4);
        assert!((p.fraction(2.0) - 2.0 / 3.0).abs() < 1e-12);
        assert_eq!(p.fraction(9.0), 0.9);
    }
}
