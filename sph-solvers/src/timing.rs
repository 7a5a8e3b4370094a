//! Wall time per stage of the operator's right-hand side, collected through the kernel's
//! [`StageTimer`] hook (the kernel is `no_std` and has no clock; this is the `std` one).

use core::fmt;
use sph_kernel::{Stage, StageTimer};
use std::time::{Duration, Instant};

/// Accumulated wall time and number of calls of each [`Stage`].
///
/// Set [`crate::Simulation::stage_times`] to `Some(StageTimes::default())` to time a run; each
/// evaluation then reads the clock twice per stage (about 0.1 us in all, against milliseconds
/// for the evaluation itself).
#[derive(Clone, Debug, Default)]
pub struct StageTimes {
    total: [Duration; Stage::ALL.len()],
    calls: [u64; Stage::ALL.len()],
    open: Option<(Stage, Instant)>,
}

/// The stage's slot: `Stage::ALL` lists the variants in declaration order.
fn index(stage: Stage) -> usize {
    stage as usize
}

impl StageTimes {
    /// Total wall time spent in `stage`.
    pub fn time(&self, stage: Stage) -> Duration {
        self.total[index(stage)]
    }
    /// How many times `stage` ran.
    pub fn calls(&self, stage: Stage) -> u64 {
        self.calls[index(stage)]
    }
    /// Wall time of all stages together.
    pub fn sum(&self) -> Duration {
        self.total.iter().sum()
    }
    /// `(stage, total time, calls)` for every stage, in evaluation order.
    pub fn rows(&self) -> impl Iterator<Item = (Stage, Duration, u64)> + '_ {
        Stage::ALL.iter().map(|&s| (s, self.time(s), self.calls(s)))
    }
    /// Forgets everything measured so far.
    pub fn reset(&mut self) {
        *self = StageTimes::default();
    }
}

impl StageTimer for StageTimes {
    #[inline]
    fn begin(&mut self, stage: Stage) {
        self.open = Some((stage, Instant::now()));
    }
    #[inline]
    fn end(&mut self, stage: Stage) {
        if let Some((open, t0)) = self.open.take() {
            // Stages do not nest; an `end` without its `begin` is ignored.
            if open == stage {
                let k = index(stage);
                self.total[k] += t0.elapsed();
                self.calls[k] += 1;
            }
        }
    }
}

/// One line per stage: total milliseconds, share of the sum, and calls.
impl fmt::Display for StageTimes {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let sum = self.sum().as_secs_f64().max(f64::MIN_POSITIVE);
        writeln!(f, "{:<12} {:>12} {:>7} {:>9}", "stage", "time (ms)", "share", "calls")?;
        for (stage, t, calls) in self.rows() {
            let s = t.as_secs_f64();
            writeln!(
                f,
                "{:<12} {:>12.3} {:>6.1}% {:>9}",
                stage.name(),
                1e3 * s,
                100.0 * s / sum,
                calls
            )?;
        }
        Ok(())
    }
}

/// Wall time of one stage of the operator's right-hand side over a whole run, as the reports
/// carry it (from [`StageTimes`]).
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct StageTime {
    /// Stage name ([`sph_kernel::Stage::name`]).
    pub stage: &'static str,
    /// Total wall time (s).
    pub seconds: f64,
    /// How many times it ran.
    pub calls: u64,
}

/// The stages of a run, in evaluation order (empty when none were timed).
pub fn stage_times(times: Option<&StageTimes>) -> Vec<StageTime> {
    times
        .map(|t| {
            t.rows()
                .map(|(stage, d, calls)| StageTime {
                    stage: stage.name(),
                    seconds: d.as_secs_f64(),
                    calls,
                })
                .collect()
        })
        .unwrap_or_default()
}

/// One line for the text reports: each stage's share of the timed right-hand sides, largest
/// first, e.g. `pair_fluxes 61.2 %, gradients 27.9 %, ...`.
pub fn stage_line(stages: &[StageTime]) -> String {
    let sum: f64 = stages.iter().map(|s| s.seconds).sum();
    if sum <= 0.0 {
        return String::from("not timed");
    }
    let mut sorted: Vec<&StageTime> = stages.iter().filter(|s| s.calls > 0).collect();
    sorted.sort_by(|a, b| b.seconds.total_cmp(&a.seconds));
    let parts: Vec<String> = sorted
        .iter()
        .map(|s| format!("{} {:.1} %", s.stage, 100.0 * s.seconds / sum))
        .collect();
    format!("{} (of {:.1} s)", parts.join(", "), sum)
}

#[cfg(test)]
mod tests {

    #[test]
    fn stage_line_orders_by_share_and_skips_stages_that_never_ran() {
        let st = |stage, seconds, calls| StageTime { stage, seconds, calls };
        let stages = [st("build", 0.0, 0), st("gradients", 1.0, 3), st("pair_fluxes", 3.0, 3)];
        assert_eq!(stage_line(&stages), "pair_fluxes 75.0 %, gradients 25.0 % (of 4.0 s)");
        assert_eq!(stage_line(&[]), "not timed");
        assert!(stage_times(None).is_empty());
    }
    use super::*;

    #[test]
    fn every_stage_has_its_own_slot() {
        for (k, &stage) in Stage::ALL.iter().enumerate() {
            assert_eq!(index(stage), k, "{}", stage.name());
        }
    }

    #[test]
    fn accumulates_matched_stages_only() {
        let mut t = StageTimes::default();
        t.begin(Stage::Gradients);
        std::thread::sleep(Duration::from_millis(2));
        t.end(Stage::Gradients);
        // A mismatched end and an unopened end are ignored.
        t.begin(Stage::Gather);
        t.end(Stage::PairFluxes);
        t.end(Stage::Gather);
        assert_eq!(t.calls(Stage::Gradients), 1);
        assert_eq!(t.calls(Stage::Gather), 0);
        assert_eq!(t.calls(Stage::PairFluxes), 0);
        assert!(t.time(Stage::Gradients) >= Duration::from_millis(2));
        assert_eq!(t.sum(), t.time(Stage::Gradients));
        let table = t.to_string();
        assert!(table.contains("gradients") && table.contains("100.0%"), "{table}");
        t.reset();
        assert_eq!(t.sum(), Duration::ZERO);
    }
}
