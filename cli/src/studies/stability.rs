//! `sph stability`: the linear stability analysis of the semi-discrete operator on a small
//! periodic lattice, against the largest stable CFL numbers of actual runs.
//!
//! A small periodic lattice in uniform flow `v = U (0.8, 0.6)`, `rho = rho0` is an exact steady
//! state of the Eulerian operator. The
//! finite-difference Jacobian `J = d(rhs)/d(m, q)` at that state (central differences, one
//! column per mass and momentum component) is the operator of small perturbations; faer gives
//! its eigenvalues. An explicit Runge-Kutta scheme applied to `du/dt = J u` multiplies each
//! eigenmode by `R(dt lambda)` per step, with `R` the scheme's stability polynomial (the Taylor
//! polynomial of `exp` of degree 1 to 4 for Euler, Heun, SSP-RK3 and RK4), so the largest stable
//! step is the largest `dt` for which every `dt lambda` lies in `|R(z)| <= 1`. It is reported
//! as a CFL number in the definition of `SphAle::stable_dt`, `dt = CFL h / (c + |v|)`.
//!
//! **Empirical check.** The same lattice with a random perturbation (relative amplitude
//! `1e-6`, deterministic seed) is run for a fixed number of steps at a given CFL; the run is
//! stable when the perturbation energy
//! `E' = sum_i w_i [rho0 |v_i - U|^2 + c0^2 (rho_i - rho0)^2 / rho0] / 2` has not grown and the
//! run did not blow up. A bisection over the CFL finds the largest stable one.
//!
//! The linearisation is exact for the first-order and the unlimited reconstructions (both are
//! linear in the state); the TVD limiters are homogeneous but not linear, so their
//! finite-difference Jacobian is not the operator of small perturbations.
//!
//! The analysis itself (stability functions, Jacobian, spectrum, empirical runs, bisection) is
//! `sph_solvers::stability`; this module sets up the lattice and reports. The eigenvalues need
//! faer, which this crate's `stability` feature brings in (off by default, like Rerun: faer
//! and its matrix kernels are a seventh of a cold build); without it, [`run`] checks its
//! parameters and then says how to rebuild.

#[cfg(feature = "stability")]
use crate::models::CaseKernel;
use crate::models::{RiemannChoice, ViscosityChoice};
use crate::CaseError;
use clap::ValueEnum;
use serde::Serialize;
#[cfg(feature = "stability")]
use sph_kernel::{AnyLimiter, Limiter, RiemannSolver, State, Viscosity};
#[cfg(feature = "stability")]
use sph_solvers::stability::{acoustic_unit, bisect_cfl, eigenvalues, jacobian, max_stable_dt};
pub use sph_solvers::studies::lattice::{Lattice, Op};
#[cfg(feature = "stability")]
use sph_solvers::studies::{RHO0, U};
use sph_solvers::Scheme;
use std::path::Path;
#[cfg(feature = "stability")]
use std::time::Instant;

/// Reconstruction choice of the analysis.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Reconstruction {
    /// No reconstruction (linear: the Jacobian is exact).
    FirstOrder,
    /// Unlimited linear reconstruction (linear: the Jacobian is exact).
    Unlimited,
    /// Van Leer limiter (not linear: the Jacobian is only a directional derivative).
    VanLeer,
}

/// Parameters of `sph stability`.
#[derive(Clone, Debug, PartialEq)]
pub struct Stability {
    /// The lattice.
    pub lattice: Lattice,
    /// Riemann solver.
    pub riemann: RiemannChoice,
    /// Reconstruction.
    pub reconstruction: Reconstruction,
    /// Viscous model.
    pub viscosity: ViscosityChoice,
    /// Steps of each empirical run.
    pub steps: u64,
    /// Relative width at which the bisection stops.
    pub tolerance: f64,
}

impl Default for Stability {
    fn default() -> Self {
        Stability {
            lattice: Lattice::default(),
            riemann: RiemannChoice::Acoustic,
            reconstruction: Reconstruction::FirstOrder,
            viscosity: ViscosityChoice::Morris,
            steps: 2000,
            tolerance: 0.005,
        }
    }
}

/// One integrator's row of the stability table.
#[derive(Clone, Debug, Serialize)]
pub struct IntegratorStability {
    /// Integrator name.
    pub name: &'static str,
    /// Right-hand-side evaluations per step.
    pub stages: usize,
    /// Largest stable step from the spectrum.
    pub predicted_max_dt: f64,
    /// The same as a CFL number (`dt (c + |v|) / h`).
    pub predicted_max_cfl: f64,
    /// Largest stable CFL of the bisection over actual runs.
    pub empirical_max_cfl: f64,
    /// `empirical / predicted - 1`.
    pub difference: f64,
    /// Runs the bisection took.
    pub runs: usize,
}

/// What `sph stability` measured.
#[derive(Clone, Debug, Serialize)]
pub struct StabilityReport {
    /// Always `"stability"`.
    pub case: &'static str,
    /// The lattice.
    pub lattice: Lattice,
    /// Particle count.
    pub particles: usize,
    /// Unknowns of the Jacobian (mass and two momentum components per particle).
    pub unknowns: usize,
    /// Riemann solver.
    pub riemann: RiemannChoice,
    /// Reconstruction.
    pub reconstruction: Reconstruction,
    /// Viscous model.
    pub viscosity: ViscosityChoice,
    /// Whether the operator is linear in the perturbation, so that the Jacobian is exact.
    pub linear: bool,
    /// Largest `|rhs|` of the uniform state relative to the largest flux scale (should be round-off).
    pub base_residual: f64,
    /// Largest `|lambda|`.
    pub spectral_radius: f64,
    /// Largest real part of the spectrum (relative to the spectral radius).
    pub max_real_part: f64,
    /// `min h / (c + |v|)`: the step at CFL 1.
    pub acoustic_unit_dt: f64,
    /// Steps of each empirical run.
    pub steps: u64,
    /// One row per integrator.
    pub integrators: Vec<IntegratorStability>,
    /// The spectrum `(re, im)` (in the CSV, not in the JSON).
    #[serde(skip)]
    pub eigenvalues: Vec<(f64, f64)>,
    /// Seconds spent on the Jacobian and the eigenvalues.
    pub analysis_time_s: f64,
    /// Seconds spent on the empirical runs.
    pub sweep_time_s: f64,
}

impl Stability {
    /// Checks the parameters, naming the first bad one.
    pub fn validate(&self) -> Result<(), CaseError> {
        self.lattice.validate()?;
        if !(10..=1_000_000).contains(&self.steps) {
            return Err(CaseError::input(
                "steps",
                format!("{} is outside 10..=1000000", self.steps),
            ));
        }
        crate::range("tolerance", self.tolerance, 1e-4, 0.5)?;
        Ok(())
    }
}

/// Linear analysis and empirical sweep with concrete model types (feature `stability`).
#[cfg(feature = "stability")]
pub fn analyse<R, L, V>(case: &Stability, riemann: R, limiter: L, viscosity: V) -> Result<StabilityReport, CaseError>
where
    R: RiemannSolver<f64>,
    L: Limiter,
    V: Viscosity<f64, 2>,
{
    case.validate()?;
    let lat = &case.lattice;
    let c0 = lat.c0_over_u * U;
    let start = Instant::now();
    let (mut op, base) = lat.build(CaseKernel::default(), riemann, limiter, viscosity);
    let mut ds = State::zeros(base.len());
    op.rhs(0.0, &base, &mut (), &mut ds);
    // Flux scale of a particle: w rho c0 |v| / h.
    let scale = base.vol[0] * RHO0 * c0 * U / op.h[0];
    let base_residual = (0..base.len())
        .map(|i| ds.mass[i].abs().max(ds.mom[i].norm()))
        .fold(0.0, f64::max)
        / scale;
    let (n, jac) = jacobian(&mut op, &base, c0);
    let eigs = eigenvalues(n, &jac).map_err(|e| CaseError::input("resolution", format!("eigenvalues: {e}")))?;
    let analysis_time_s = start.elapsed().as_secs_f64();
    let radius = eigs.iter().map(|&(a, b)| a.hypot(b)).fold(0.0, f64::max);
    let max_real = eigs.iter().map(|e| e.0).fold(f64::NEG_INFINITY, f64::max);
    let unit = acoustic_unit(&op, &base);
    let perturbed = lat.perturbed(&base);
    let start = Instant::now();
    let mut rows = Vec::new();
    for scheme in Scheme::ALL {
        let dt = max_stable_dt(scheme, &eigs, 1e-9);
        let predicted = dt / unit;
        let stable = |cfl: f64| lat.stable_run(&op, &perturbed, scheme, cfl, case.steps);
        let (empirical, runs) = bisect_cfl(stable, 0.25, 8.0, case.tolerance);
        rows.push(IntegratorStability {
            name: scheme.name(),
            stages: scheme.stages(),
            predicted_max_dt: dt,
            predicted_max_cfl: predicted,
            empirical_max_cfl: empirical,
            difference: empirical / predicted - 1.0,
            runs,
        });
    }
    Ok(StabilityReport {
        case: "stability",
        lattice: lat.clone(),
        particles: base.len(),
        unknowns: n,
        riemann: case.riemann,
        reconstruction: case.reconstruction,
        viscosity: case.viscosity,
        linear: case.reconstruction != Reconstruction::VanLeer,
        base_residual,
        spectral_radius: radius,
        max_real_part: max_real / radius,
        acoustic_unit_dt: unit,
        steps: case.steps,
        integrators: rows,
        eigenvalues: eigs,
        analysis_time_s,
        sweep_time_s: start.elapsed().as_secs_f64(),
    })
}

/// Runs `sph stability` with the chosen models (the limiter and the viscous model as
/// run-time values, as [`crate::models::dispatch`] does).
pub fn run(case: &Stability) -> Result<StabilityReport, CaseError> {
    case.validate()?;
    #[cfg(not(feature = "stability"))]
    {
        Err(CaseError::input(
            "stability",
            "this `sph` was built without the eigenvalue analysis; rebuild with the `stability` feature \
             (faer): cargo run --release -p cli --features stability -- stability ..."
                .into(),
        ))
    }
    #[cfg(feature = "stability")]
    {
        let limiter = match case.reconstruction {
            Reconstruction::FirstOrder => AnyLimiter::FirstOrder,
            Reconstruction::Unlimited => AnyLimiter::Unlimited,
            Reconstruction::VanLeer => AnyLimiter::VanLeer,
        };
        analyse(case, case.riemann.model(), limiter, case.viscosity.model())
    }
}

/// The predicted-against-empirical table.
pub fn stability_table(r: &StabilityReport) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    let lat = &r.lattice;
    let _ = writeln!(
        s,
        "Linear stability, {n}x{n} periodic lattice in uniform flow, Re = {}, c0 = {} U, h = {} dx",
        lat.re,
        lat.c0_over_u,
        lat.h_over_dx,
        n = lat.resolution
    );
    let _ = writeln!(
        s,
        "models: riemann {:?}, reconstruction {:?}, viscosity {:?}, Eulerian{}",
        r.riemann,
        r.reconstruction,
        r.viscosity,
        if r.linear {
            " (linear: the Jacobian is exact)"
        } else {
            " (NOT linear: the Jacobian is a directional derivative only)"
        }
    );
    let _ = writeln!(
        s,
        "{} eigenvalues, spectral radius {:.4e} (dt at CFL 1: {:.4e}), max Re(lambda)/radius {:.2e}, \
         base residual {:.1e}",
        r.unknowns, r.spectral_radius, r.acoustic_unit_dt, r.max_real_part, r.base_residual
    );
    let _ = writeln!(
        s,
        "{:<10} {:>16} {:>16} {:>10} {:>6}",
        "integrator", "predicted CFL", "empirical CFL", "diff %", "runs"
    );
    for row in &r.integrators {
        let _ = writeln!(
            s,
            "{:<10} {:>16.4} {:>16.4} {:>10.2} {:>6}",
            row.name,
            row.predicted_max_cfl,
            row.empirical_max_cfl,
            100.0 * row.difference,
            row.runs
        );
    }
    let _ = writeln!(
        s,
        "empirical: bisection to {} steps per run from a 1e-6 perturbation; analysis {:.2} s, sweep {:.2} s",
        r.steps, r.analysis_time_s, r.sweep_time_s
    );
    s
}

/// Writes `spectrum.csv`, `summary.json` and `stability-spectrum.svg` into `dir`.
pub fn write_stability_outputs(r: &StabilityReport, dir: &Path) -> std::io::Result<()> {
    let mut csv = sph_io::Csv::new(&["re_lambda", "im_lambda"]);
    for &(a, b) in &r.eigenvalues {
        csv.push(vec![a, b]);
    }
    csv.write(&dir.join("spectrum.csv"))?;
    spectrum_figure(r, &dir.join("stability-spectrum.svg"))?;
    sph_io::write_atomic(&dir.join("summary.json"), sph_io::to_json(r).as_bytes())
}

/// Draws, for each integrator, the spectrum scaled by its predicted largest step against its
/// stability region boundary (SVG, 3 x 2 panels).
pub fn spectrum_figure(r: &StabilityReport, path: &Path) -> std::io::Result<()> {
    use sph_io::plot::{Colour, Figure, Layout, Legend, Panel, Series};
    let mut figure = Figure::new(1350, 800)
        .layout(Layout::Grid { columns: 3 })
        .title(format!(
            "dt*lambda at each integrator's predicted largest dt ({}x{}, {:?}, {:?})",
            r.lattice.resolution, r.lattice.resolution, r.riemann, r.reconstruction
        ));
    for (scheme, row) in Scheme::ALL.iter().zip(&r.integrators) {
        let dt = row.predicted_max_dt;
        let spectrum = r.eigenvalues.iter().map(|&(a, b)| (dt * a, dt * b));
        figure = figure.panel(
            Panel::new("Re(dt lambda)", "Im(dt lambda)")
                .title(format!("{}: CFL {:.3}", row.name, row.predicted_max_cfl))
                .x_range(-3.2, 0.8)
                .y_range(-3.2, 3.2)
                .legend(Legend::UpperLeft)
                .series(
                    Series::line(scheme.region_boundary(720))
                        .label("|R(z)| = 1")
                        .colour(Colour::BLACK),
                )
                .series(Series::markers(spectrum).size(2).label("dt lambda").colour(Colour::RED)),
        );
    }
    figure.write_svg(path)
}
