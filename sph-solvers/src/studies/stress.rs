//! The sections of the stress study that run on the periodic box: the CFL sweep on the
//! perturbed lattice, the long run, disordered particles, high Reynolds and low Mach numbers,
//! f32 against f64; and the comparison of a disturbed-inflow history with the undisturbed one.
//!
//! Every vortex run uses [`recommended_run`]'s models, SSP-RK3 at CFL 0.5. Each row says what
//! its outcome was expected to be ([`Expected`]), so that a blow-up the study predicts (the
//! ordered Lagrangian vortex without shifting) is a finding, and one it does not is a failure.

use super::lattice::Lattice;
use super::vortex::{recommended_run, Vortex, VortexOutcome};
use super::U;
use crate::stability::bisect_cfl;
use crate::Scheme;
use sph_kernel::{Eulerian, FaceGradient, Lagrangian, RiemannSolver, VanLeer, WendlandC4};

/// What a row's run was expected to do.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
pub enum Expected {
    /// Stay bounded: a blow-up is a failure of the study.
    Bounded,
    /// Either outcome is the finding (disordered particles, extreme parameters).
    Open,
    /// Blow up: the known instability the row documents, a finding, not a failure.
    BlowUp,
}

/// One row of a vortex table.
#[derive(Clone, Debug)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct VortexRow {
    /// What the row varies.
    pub label: String,
    /// The run's parameters.
    pub vortex: Vortex,
    /// What the run was expected to do.
    pub expected: Expected,
    /// What it gave.
    pub outcome: VortexOutcome,
}

impl VortexRow {
    /// Whether the run blew up although it should have stayed bounded.
    pub fn failed(&self) -> bool {
        self.expected == Expected::Bounded && self.outcome.error.is_some()
    }
}

/// The f32-against-f64 comparison.
#[derive(Clone, Debug)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct PrecisionRow {
    /// The run in f64.
    pub f64: VortexOutcome,
    /// The run in f32.
    pub f32: VortexOutcome,
    /// Largest `|v_f32 - v_f64| / U` at the end.
    pub velocity_difference: f64,
    /// The run's parameters.
    pub vortex: Vortex,
}

/// The largest stable CFL of each [`Scheme`] on the perturbed lattice `lat` with `riemann`,
/// van Leer and face-gradient viscosity: `(scheme, max_cfl, runs)`, each from a bisection
/// over runs of `steps` steps to the relative width `tolerance`.
pub fn periodic_cfl_sweep<R: RiemannSolver<f64>>(
    lat: &Lattice,
    riemann: R,
    steps: u64,
    tolerance: f64,
) -> Vec<(Scheme, f64, usize)> {
    let (op, base) = lat.build(WendlandC4, riemann, VanLeer, FaceGradient);
    let start = lat.perturbed(&base);
    Scheme::ALL
        .iter()
        .map(|&scheme| {
            let stable = |cfl: f64| lat.stable_run(&op, &start, scheme, cfl, steps);
            let (max_cfl, runs) = bisect_cfl(stable, 0.25, 8.0, tolerance);
            (scheme, max_cfl, runs)
        })
        .collect()
}

/// The vortex at `resolution` advected by `U (0.5, 0.25)`, for `steps` steps.
fn advected(resolution: usize, steps: u64) -> Vortex {
    Vortex {
        resolution,
        drift: [0.5, 0.25],
        t_end: f64::MAX,
        max_steps: steps,
        ..Vortex::default()
    }
}

/// The vortex advected by `U (0.5, 0.25)` for `steps` steps at `resolution`, Eulerian: it must
/// stay bounded, with the kinetic energy at most its start.
pub fn long_run(resolution: usize, steps: u64) -> VortexRow {
    let v = advected(resolution, steps);
    let outcome = recommended_run::<f64, _>(&v, Eulerian);
    VortexRow {
        label: "eulerian".into(),
        vortex: v,
        expected: Expected::Bounded,
        outcome,
    }
}

/// The vortex on the lattice and disordered by 0.3 dx, each in the Eulerian and the Lagrangian
/// frame, to `t_end`; `note` hears each run's name before it starts. The ordered Lagrangian run
/// is expected to blow up (particles clump along the stretching direction without shifting),
/// the ordered Eulerian one to stay bounded; the disordered ones are findings either way.
pub fn disorder_rows(resolution: usize, t_end: f64, mut note: impl FnMut(&str)) -> Vec<VortexRow> {
    [(0.0, false), (0.0, true), (0.3, false), (0.3, true)]
        .into_iter()
        .map(|(disorder, lagrangian)| {
            note(&format!("disorder {disorder}, lagrangian {lagrangian}"));
            let v = Vortex {
                resolution,
                disorder,
                t_end,
                ..Vortex::default()
            };
            let outcome = if lagrangian {
                recommended_run::<f64, _>(&v, Lagrangian)
            } else {
                recommended_run::<f64, _>(&v, Eulerian)
            };
            let label = format!(
                "{} {}",
                if disorder > 0.0 { "disordered 0.3 dx" } else { "lattice" },
                if lagrangian { "lagrangian" } else { "eulerian" }
            );
            let expected = match (disorder == 0.0, lagrangian) {
                (true, false) => Expected::Bounded,
                (true, true) => Expected::BlowUp,
                (false, _) => Expected::Open,
            };
            VortexRow {
                label,
                vortex: v,
                expected,
                outcome,
            }
        })
        .collect()
}

/// The vortex at each Reynolds number of `reynolds` (`c0 = 10 U`), then at each sound speed of
/// `c0_over_u` (Re = 100), Eulerian, to `t_end`; `note` hears each run's label first.
pub fn extremes_rows(
    resolution: usize,
    reynolds: &[f64],
    c0_over_u: &[f64],
    t_end: f64,
    mut note: impl FnMut(&str),
) -> Vec<VortexRow> {
    let mut cases: Vec<(String, f64, f64)> = reynolds.iter().map(|&re| (format!("Re = {re:e}"), re, 10.0)).collect();
    cases.extend(
        c0_over_u
            .iter()
            .map(|&c| (format!("Ma = {:.3} (c0 = {c} U)", 1.0 / c), 100.0, c)),
    );
    cases
        .into_iter()
        .map(|(label, re, c0)| {
            note(&label);
            let v = Vortex {
                resolution,
                re,
                c0_over_u: c0,
                t_end,
                ..Vortex::default()
            };
            let outcome = recommended_run::<f64, _>(&v, Eulerian);
            VortexRow {
                label,
                vortex: v,
                expected: Expected::Open,
                outcome,
            }
        })
        .collect()
}

/// The vortex advected by `U (0.5, 0.25)` for `steps` steps in f64 and in f32 (both must stay
/// bounded), and the largest velocity difference at the end.
pub fn precision_row(resolution: usize, steps: u64) -> PrecisionRow {
    let v = advected(resolution, steps);
    let a = recommended_run::<f64, _>(&v, Eulerian);
    let b = recommended_run::<f32, _>(&v, Eulerian);
    let diff = a
        .velocity
        .iter()
        .zip(&b.velocity)
        .map(|(p, q)| (p[0] - q[0]).hypot(p[1] - q[1]) / U)
        .fold(0.0, f64::max);
    PrecisionRow {
        f64: a,
        f32: b,
        velocity_difference: diff,
        vortex: v,
    }
}

/// `history` (rows `[t, ...]`, times increasing) linearly interpolated to `t`; `None` outside
/// its time range.
pub fn interpolate(history: &[[f64; 4]], t: f64) -> Option<[f64; 4]> {
    let k = history.partition_point(|h| h[0] < t);
    let (a, b) = (history.get(k.checked_sub(1)?)?, history.get(k)?);
    let w = if b[0] > a[0] { (t - a[0]) / (b[0] - a[0]) } else { 0.0 };
    Some(core::array::from_fn(|i| a[i] + w * (b[i] - a[i])))
}

/// A disturbed run's history (rows `[t, _, f_D, u_c]`) against the undisturbed `reference`
/// interpolated to each sample's time (their time steps differ): the largest
/// `|f_D / f_D,ref - 1|` before `duration`, and the largest `|u_c - u_c,ref|` after
/// `late` (samples in between count for neither).
pub fn inflow_response(reference: &[[f64; 4]], history: &[[f64; 4]], duration: f64, late: f64) -> (f64, f64) {
    let (mut response, mut centre) = (0.0f64, 0.0f64);
    for h in history {
        let Some(g) = interpolate(reference, h[0]) else {
            continue;
        };
        if h[0] < duration {
            response = response.max((h[2] / g[2] - 1.0).abs());
        } else if h[0] > late {
            centre = centre.max((h[3] - g[3]).abs());
        }
    }
    (response, centre)
}

/// Half the range of `u_c` (column 3) over the samples of `history` after `late`: the noise
/// floor of a settled run; NaN when there are none.
pub fn late_half_range(history: &[[f64; 4]], late: f64) -> f64 {
    let values = history.iter().filter(|h| h[0] > late).map(|h| h[3]);
    let (lo, hi) = values.fold((f64::MAX, f64::MIN), |(lo, hi), u| (lo.min(u), hi.max(u)));
    if hi >= lo {
        0.5 * (hi - lo)
    } else {
        f64::NAN
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolation_and_the_inflow_comparison() {
        let reference = [[0.0, 0.0, 1.0, 1.0], [1.0, 0.0, 2.0, 1.0], [2.0, 0.0, 2.0, 1.0]];
        assert_eq!(interpolate(&reference, 0.5), Some([0.5, 0.0, 1.5, 1.0]));
        assert_eq!(interpolate(&reference, 2.5), None);
        let run = [[0.5, 0.0, 3.0, 1.0], [1.8, 0.0, 2.0, 1.25]];
        let (response, centre) = inflow_response(&reference, &run, 1.0, 1.5);
        assert_eq!((response, centre), (1.0, 0.25));
        assert_eq!(late_half_range(&run, 0.0), 0.125);
        assert!(late_half_range(&run, 5.0).is_nan());
    }
}
