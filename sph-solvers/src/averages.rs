//! Time averages over consecutive windows, and the statistical steady state they detect: a run
//! whose monitors keep fluctuating (particles that move, a flow with small unsteadiness) is
//! steady in the mean once two consecutive windows have the same means.

/// One completed window: its time span and the time-weighted means of the sampled values.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Window {
    /// Time of the window's first sample.
    pub from: f64,
    /// Time of its last sample.
    pub to: f64,
    /// Mean of each value over the window, each sample weighted by the time since the one
    /// before it.
    pub means: Vec<f64>,
}

/// Time-weighted means of a vector of values over consecutive windows of a given length.
///
/// Each sample is weighted by the time since the previous one (the rectangle rule on the
/// samples' right ends), so uneven sampling (a varying time step) does not bias the mean. The
/// first sample only opens the first window. A window closes at the first sample at least
/// `length` after it opened; the next opens there.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct WindowMeans {
    /// Length of each window, in time units.
    pub length: f64,
    open: Option<f64>,
    last_t: f64,
    weight: f64,
    sums: Vec<f64>,
    /// The window before the last one closed.
    pub previous: Option<Window>,
    /// The last window closed.
    pub last: Option<Window>,
}

impl WindowMeans {
    /// Windows of `length` time units (`length > 0`).
    pub fn new(length: f64) -> Self {
        WindowMeans {
            length,
            open: None,
            last_t: 0.0,
            weight: 0.0,
            sums: Vec::new(),
            previous: None,
            last: None,
        }
    }

    /// Records `values` at time `t` (times must increase; all samples must have the same
    /// length; values must be finite for a checkpoint's JSON to read them back). Returns true
    /// when this sample closed a window.
    pub fn push(&mut self, t: f64, values: &[f64]) -> bool {
        let Some(from) = self.open else {
            self.open = Some(t);
            self.last_t = t;
            self.sums = vec![0.0; values.len()];
            return false;
        };
        let dt = t - self.last_t;
        if dt.is_nan() || dt <= 0.0 {
            return false;
        }
        debug_assert_eq!(values.len(), self.sums.len(), "every sample must have the same values");
        for (s, v) in self.sums.iter_mut().zip(values) {
            *s += dt * v;
        }
        self.weight += dt;
        self.last_t = t;
        if t - from < self.length {
            return false;
        }
        let means = self.sums.iter().map(|s| s / self.weight).collect();
        self.previous = self.last.take();
        self.last = Some(Window { from, to: t, means });
        self.open = Some(t);
        self.weight = 0.0;
        self.sums.iter_mut().for_each(|s| *s = 0.0);
        true
    }

    /// The largest relative change of the means of the first `k` values between the last two
    /// windows, each relative to the last mean's magnitude or to `floor` when that is larger;
    /// `None` before two windows have closed.
    pub fn change(&self, k: usize, floor: f64) -> Option<f64> {
        let (a, b) = (self.previous.as_ref()?, self.last.as_ref()?);
        Some(
            a.means
                .iter()
                .zip(&b.means)
                .take(k)
                .map(|(x, y)| (y - x).abs() / y.abs().max(floor))
                .fold(0.0, f64::max),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_constant_has_its_own_mean_and_no_change() {
        let mut w = WindowMeans::new(1.0);
        let mut closed = 0;
        for k in 0..=40 {
            closed += usize::from(w.push(0.1 * k as f64, &[3.0, -2.0]));
        }
        assert_eq!(closed, 4);
        let last = w.last.as_ref().unwrap();
        assert!((last.means[0] - 3.0).abs() < 1e-15 && (last.means[1] + 2.0).abs() < 1e-15);
        assert!(w.change(2, 1e-12).unwrap() < 1e-15);
    }

    #[test]
    fn the_mean_of_a_sine_over_whole_periods_vanishes_and_uneven_steps_do_not_bias_it() {
        // sin(2 pi t) over windows of one period, sampled at steps alternating 0.001 and 0.003:
        // the rectangle rule's error is of the order of the step, the unweighted mean's of one.
        let mut w = WindowMeans::new(1.0);
        let (mut t, mut k) = (0.0, 0);
        while t < 3.0 {
            w.push(t, &[(2.0 * core::f64::consts::PI * t).sin() + 1.0, t]);
            t += if k % 2 == 0 { 0.001 } else { 0.003 };
            k += 1;
        }
        let last = w.last.as_ref().unwrap();
        assert!((last.means[0] - 1.0).abs() < 1e-2, "mean {}", last.means[0]);
        // The mean of t over the window is its midpoint.
        let mid = 0.5 * (last.from + last.to);
        assert!((last.means[1] - mid).abs() < 1e-2, "{} against {mid}", last.means[1]);
        // The sine's means agree between windows; t's do not (its change is about one window
        // over the mean).
        assert!(w.change(1, 1e-3).unwrap() < 2e-2);
        assert!(w.change(2, 1e-3).unwrap() > 0.3);
    }

    #[test]
    fn no_change_before_two_windows_and_repeated_times_are_skipped() {
        let mut w = WindowMeans::new(1.0);
        assert!(!w.push(0.0, &[1.0]));
        assert!(!w.push(0.0, &[100.0]));
        assert!(w.push(1.0, &[1.0]));
        assert_eq!(w.last.as_ref().unwrap().means, vec![1.0]);
        assert_eq!(w.change(1, 0.0), None);
    }
}
