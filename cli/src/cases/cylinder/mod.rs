//! Flow past a fixed circular or square cylinder, the paper's section 3 (Tables 1 and 2):
//! Eulerian particles refined near the body, a periodic top and bottom `H = 16D` apart, a
//! non-reflecting velocity inlet (or, with [`Inlet::Velocity`], one that reflects acoustic
//! waves) and a non-reflecting outlet at `p = 0`. Everything is in units of the
//! diameter `D`, the free-stream velocity `U` and the density `rho0`.
//!
//! Loads are the momentum the fluid loses through the body's wall elements, split into
//! pressure and viscous parts; `C_p` is referenced to the static pressure at the inlet
//! (the outlet's `p = 0` would bias it by about `C_D D / H`). The run stops by itself once the
//! flow is steady, or once the statistics of two consecutive windows of `cycles` shedding
//! cycles agree; the reported statistics cover both windows, an integer number of cycles.
//!
//! Outputs besides the tables: VTK particle snapshots every N steps, a bit-exact checkpoint of
//! the final state, a restart from one, the last good state after a blow-up, and a Rerun
//! recording ([`crate::visual`]). A restarted run goes on from the checkpoint's time and step
//! with the state bit for bit, but the force history before the checkpoint is not stored: its
//! monitors, stopping rules and statistics start afresh at the restart time
//! ([`CylinderReport::restarted_at`]). A resume ([`super::resume`]) does keep them: periodic
//! checkpoints and the one written on a signal hold the monitors too, and a resumed run ends
//! as the uninterrupted one.
//!
//! In the carried frame ([`sph_kernel::Carried`], `sph towed`: [`super::towed`]) the same
//! scene runs as the body towed at `U` along `-x` through fluid at rest: the particles start at
//! rest in the laboratory, and the box, its inlet and outlet travel with the body.
//!
//! The case runs in `f32` or `f64` ([`super::run_case`]; the command line runs `f64`): the
//! geometry is built in `f64` and rounded to the run's type, so both run the same particles,
//! and the monitors take the loads and pressures in `f64`. A Rerun recording needs `f64`.

use super::outputs::{Outputs, Recording};
use super::{Case, FixedFrame, RunOptions};
use crate::{CaseError, Progress};
use serde::{Deserialize, Serialize};
use sph_boundaries::Body;
use sph_io::run::{CaseInfo, Session};
use sph_kernel::WallLoad;
use sph_kernel::{
    Eos, Frame, Kernel, Limiter, Real, RiemannSolver, SphAle, State, Tait, Translation, Vector, Viscosity,
};
use sph_solvers::monitors::{self, cp_at, fold_cp, lift_cycles, periodic_windows, section_mean, window_stats};
use sph_solvers::monitors::{BodyLoads, PressureHistory};
use sph_solvers::{Flow, Models, RunConfig, Simulation, SteadyState};

mod params;
mod report;
pub use params::{parse_vertices, Cylinder, Damping, Inlet, Shape, Vertices, DEFAULT_CFL};
pub use report::{acoustic_coupling, cp_figure, forces_figure, table, write_outputs, CylinderReport, Sample, Stats};

/// What the run has measured and its stopping rules remember: what a checkpoint keeps, so
/// that a resumed run decides and reports as the uninterrupted one.
#[derive(Serialize, Deserialize)]
struct Monitors {
    /// The force samples, every 10 steps.
    history: Vec<Sample>,
    /// Wall pressure samples (every ~0.1 D/U) for the mean C_p.
    cp_history: PressureHistory<f64>,
    steady: SteadyState,
    /// When the periodicity test runs next.
    next_check: f64,
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / a.abs().max(b.abs()).max(1e-12)
}

/// The particles' positions in `f64` in the body's window (`offset`: how far it has travelled),
/// for the monitors.
fn positions<T: Real>(s: &State<T, 2>, offset: Vector<f64, 2>) -> Vec<Vector<f64, 2>> {
    s.x.iter().map(|x| x.cast() - offset).collect()
}

/// The towing velocity in the carried frame (the body moves at `U` along `-x`), zero in a
/// fixed one.
fn towing<F: Frame>() -> Vector<f64, 2> {
    if F::RIGID {
        Vector([-1.0, 0.0])
    } else {
        Vector::zero()
    }
}

/// The geometry is built in `f64` and rounded to `T` for the run, so that every float type
/// runs the same particles; the monitors take the run's values in `f64`.
impl<T: Real> Case<T> for Cylinder {
    const NAME: &'static str = "cylinder";
    const FIXED_REASON: &'static str =
        "the cylinder case needs fixed particles (inlet, outlet, refinement): use --frame eulerian";
    type Params = Cylinder;
    type Report = CylinderReport;
    type Frames = FixedFrame;

    fn run<K, F, R, L, V>(
        c: &Cylinder,
        models: &Models<R, L, V>,
        options: &RunOptions,
    ) -> Result<CylinderReport, CaseError>
    where
        K: Kernel,
        F: Frame,
        R: RiemannSolver<T>,
        L: Limiter,
        V: Viscosity<T, 2>,
    {
        c.validate()?;
        options.validate()?;
        let cfl = c.cfl.unwrap_or_else(|| models.integrator.default_cfl(DEFAULT_CFL));
        crate::models::check_cfl(models.integrator, cfl)?;
        crate::cases::recordable::<T>(options)?;
        let lit = T::lit;
        let scene = c.scene()?;
        // The geometry in f64 (the monitors' walls, angles and spacings), the run's copy in T.
        let set = scene.build::<K>().map_err(|m| CaseError::input("geometry", m))?;
        let run_set = set.cast::<T>();
        let n = set.x.len();
        let n_active = set.n_active;
        let (upstream, _, _) = set.extent;
        let mu = 1.0 / c.re;
        let eos = Tait::new(T::one(), lit(c.c0_over_u));
        // Free stream with a transverse blob behind the body to break the symmetry, in the
        // laboratory frame (at rest far from a towed body).
        let tow = towing::<F>();
        let v0: Vec<Vector<T, 2>> = set
            .x
            .iter()
            .map(|x| {
                let r2 = (x[0] - 1.5).powi(2) + x[1].powi(2);
                Vector([lit(1.0 + tow[0]), lit(c.kick * (-r2 / 0.25).exp())])
            })
            .collect();
        let state = State::from_primitive(run_set.x, run_set.vol, &vec![T::one(); n], &v0);
        let builder = SphAle::builder(eos, run_set.domain, run_set.h)
            .kernel(K::default())
            .frame(F::default());
        let mut op = models
            .operator(builder, lit(mu))
            .ghosts(n_active)
            .walls(run_set.walls)
            .build();
        if F::RIGID {
            op = op.with_carrier(std::sync::Arc::new(Translation {
                start: Vector::zero(),
                velocity: tow.cast(),
            }));
        }
        let case = if F::RIGID { "towed" } else { "cylinder" };
        let mut sim = Simulation::new(op, run_set.open, state);
        if let Some(d) = c.damping() {
            sph_solvers::FrequencyDamping::new(lit(d.gain), lit(d.width))
                .and_then(|sfd| sim.set_damping(Some(sfd)))
                .map_err(|e| CaseError::input("steady", e))?;
        }
        let names = models.names_in::<T, 2, K, F>();
        let info = CaseInfo {
            name: case,
            parameters: c,
            models: &names,
            time_unit: 1.0,
            unit: "D/U",
        };
        let (mut session, resumed) =
            Session::open::<Monitors, _, _, _, 2, _, _, _, _, _, _, _>(&mut sim, options, &info)?;
        let mut ds = State::zeros(n);
        sim.op.rhs(sim.t, &sim.state, &mut sim.bc, &mut ds);
        let closure = sim.op.closure_stats;

        let walls = &set.walls;
        let m = walls.len();
        let theta: Vec<f64> = (0..m).map(|k| scene.body.theta(&walls.x[k]).to_degrees()).collect();
        let q = 0.5; // dynamic pressure 1/2 rho0 U^2, reference length D = 1
        let coarse = set.spacing[..n_active].iter().copied().fold(0.0, f64::max);
        let x_ref = -upstream + 0.5 * coarse;

        let t_stop = c.t_end.unwrap_or(c.t_max);
        let every = 10;
        let cfg = RunConfig {
            cfl: lit(cfl),
            ..RunConfig::until(lit(t_stop), eos.c0())
        };
        let visual = crate::visual::Recorder::open(options.visual.as_ref(), || {
            let (up, down, _) = set.extent;
            let centre = scene.body.centre().0;
            let outline = match &scene.body {
                Body::Polygon { vertices } => {
                    let mut v: Vec<[f64; 2]> = vertices.iter().map(|p| p.0).collect();
                    v.push(v[0]);
                    v
                }
                Body::Circle { .. } => crate::visual::contour(&walls.x.iter().map(|p| p.0).collect::<Vec<_>>(), centre),
            };
            let (y0, y1) = (set.domain.lo[1], set.domain.hi[1]);
            crate::visual::Scene2D {
                case: format!("cylinder ({}, Re = {})", c.shape.name(), c.re),
                units: "lengths in D (body at the origin), pressure in rho U^2 (outlet 0), speed in U, \
                        vorticity in U/D, time in D/U"
                    .into(),
                n_active,
                radii: set.spacing[..n_active].iter().map(|d| 0.5 * d).collect(),
                walls: walls.clone(),
                normal_length: 1.0 / c.resolution as f64,
                outline: vec![outline],
                boundary: crate::visual::box_edges([-up, y0], [down, y1]),
                domain: set.domain,
                h: set.h.clone(),
                eos: Tait::new(1.0, c.c0_over_u),
                scales: crate::visual::Scales {
                    pressure: crate::visual::Range { lo: -0.75, hi: 0.75 },
                    speed: crate::visual::Range { lo: 0.0, hi: 1.5 },
                    vorticity: crate::visual::Range { lo: -5.0, hi: 5.0 },
                },
                monitors: vec!["C_Dp", "C_Dv", "C_Lp", "C_Lv", "C_Dp_surface", "p_inlet"],
            }
        })?;
        let mut outputs =
            Outputs::new(options, n_active, eos, 1.0, visual).geometry::<f64, K, 2>(&set.domain, &set.h, walls);
        if options.resume.is_some() {
            outputs.resumed_at(sim.step);
        }
        outputs.record::<T, K, 2>(sim.t, sim.step, &sim.state);
        let progress = Progress::new(options.progress, t_stop, &format!("{case} {}", c.shape.name()));
        let mut mon = Monitors {
            history: Vec::new(),
            cp_history: PressureHistory::new(m, 0.1),
            steady: SteadyState::new(c.steady_tol, 5.0, 1.0),
            next_check: 10.0,
        };
        if let Some(r) = resumed {
            mon = r;
        }
        // The wall loads at the last sample (the final state), for the separation angles.
        let mut last_loads = None;
        let mut regime = "unconverged";
        let mut windows: Option<(Stats, Stats)> = None;
        let mut recording = Recording::<_, K>::new(&mut outputs);
        let run = session.run(
            &mut sim,
            models.integrator,
            &cfg,
            every,
            c.max_steps,
            &mut recording,
            |sim, recording, ck| {
                sim.op.rhs(sim.t, &sim.state, &mut sim.bc, &mut ds);
                let t = sim.t.to_f64_();
                let loads: Vec<WallLoad<f64, 2>> = sim.op.wall_loads(&sim.state).iter().map(WallLoad::cast).collect();
                let prim = &sim.op.prim;
                let window = sim.op.window(sim.t).0.cast();
                let p_inlet = section_mean(&positions(&sim.state, window), n_active, 0, x_ref, coarse, |i| {
                    prim.p[i].to_f64_()
                })
                .unwrap_or(0.0);
                let body = BodyLoads::new(&loads, walls, 0..m, p_inlet, q);
                let s = body.sample(t);
                mon.history.push(s);
                recording.outputs.visual.monitors(
                    t,
                    sim.step,
                    &[
                        ("C_Dp", s.cd_p),
                        ("C_Dv", s.cd_v),
                        ("C_Lp", s.cl_p),
                        ("C_Lv", s.cl_v),
                        ("C_Dp_surface", s.cd_surface),
                        ("p_inlet", s.p_ref),
                    ],
                );
                mon.cp_history.record(t, body.cp);
                last_loads = Some(loads);
                progress.set(t);
                progress.message(match sim.damping() {
                    Some(d) => format!(
                        "C_D {:.4} C_L {:+.4} |v - v_filtered| {:.1e}",
                        s.cd_p,
                        s.cl_p,
                        d.residual(&sim.state, n_active).to_f64_()
                    ),
                    None => format!("C_D {:.4} C_L {:+.4}", s.cd_p, s.cl_p),
                });
                // The stopping rules, but at the end of the run (which the driver stops).
                if t >= t_stop * (1.0 - 1e-12) || c.max_steps.is_some_and(|m| sim.step >= m) {
                    return Flow::Continue;
                }
                if c.t_end.is_none() && t >= 20.0 {
                    // Judged on 2 D/U running means, so that decaying acoustic ringing does
                    // not hold the run.
                    let from = mon.history.partition_point(|h| h.t < t - 2.0);
                    let recent = window_stats(&mon.history[from..], t - 2.0, t, 0);
                    if progress.is_steady(&mut mon.steady, t, vec![recent.cdp, recent.cl_mean]) {
                        regime = "steady";
                        return Flow::Stop;
                    }
                    if t >= mon.next_check {
                        mon.next_check = t + 1.0;
                        if let Some((a, b)) = periodic_windows(&mon.history, c.cycles, 0.5 * t) {
                            // Shedding, not acoustic ringing: a lift amplitude of 1 % of the
                            // dynamic pressure at least.
                            let amplitude = a.cl_rms > 1e-2;
                            if amplitude
                                && rel(a.st, b.st) < c.periodic_tol
                                && rel(a.cdp, b.cdp) < c.periodic_tol
                                && rel(a.cl_rms, b.cl_rms) < c.periodic_tol
                            {
                                regime = "periodic";
                                windows = Some((a, b));
                                return Flow::Stop;
                            }
                        }
                    }
                }
                ck.maybe_write(sim, &mon);
                Flow::Continue
            },
        );
        outputs.finish(&sim, &run);
        // A stop request that came with the run converged is no interruption.
        let run = run.map(|mut s| {
            s.interrupted = s.interrupted && regime == "unconverged";
            s
        });
        let stats = session.finish(&sim, run, &mon)?;
        if stats.interrupted {
            regime = "interrupted";
        }
        let steps = session.steps(sim.step);
        let wall = session.wall_time();
        let rate = session.rate(n, &stats);
        let Monitors {
            history, cp_history, ..
        } = mon;
        progress.finish();
        let t = sim.t.to_f64_();
        // The statistics window: two agreeing windows of cycles; else the last cycles of the
        // second half; else the last 5 D/U, or as much of them as the history holds (after a
        // restart it starts at the checkpoint's time, and the window is labelled from there).
        let first = history.first().map_or(0.0, |s| s.t);
        let stats = match windows {
            Some((a, b)) => window_stats(&history, b.t0, a.t1, a.cycles + b.cycles),
            None => {
                let up = lift_cycles(&history, 0.5 * t);
                let cycles = (regime != "steady" && up.len() >= 3)
                    .then(|| window_stats(&history, up[0], up[up.len() - 1], up.len() - 1))
                    // The same amplitude test as the stopping rule: ringing is not shedding.
                    .filter(|w| w.cl_rms > 1e-2);
                cycles.unwrap_or_else(|| window_stats(&history, (t - 5.0).max(first), t, 0))
            }
        };
        // Mean C_p over the window, folded onto 0-180 degrees. A polygon need not be symmetric
        // about the stream axis: its C_p stays unfolded.
        let cp = fold_cp(&theta, &cp_history.mean(stats.t0, stats.t1), c.shape != Shape::Polygon);
        // The closed wake of a steady flow, from the final state.
        let wake = (regime == "steady").then(|| {
            let (centre, downstream) = (scene.body.centre(), Vector([1.0, 0.0]));
            let rear = monitors::rear_distance(&walls.x, centre, downstream);
            let s = &sim.state;
            let window = sim.op.window(sim.t).0.cast();
            let profile = monitors::axis_profile(
                &positions(s, window),
                &set.spacing,
                n_active,
                centre,
                downstream,
                (rear, set.extent.1 - coarse, 0.5 / c.resolution as f64),
                |i| (s.mom[i] / s.mass[i]).cast() - tow,
            );
            let shear = monitors::wall_shear(last_loads.as_deref().unwrap_or_default(), walls);
            (
                monitors::recirculation_length(&profile, rear),
                monitors::separation(&theta, &shear).mean(),
            )
        });
        let at = |deg: f64| cp_at(&cp, deg);
        let damping_residual = sim.damping().map(|d| d.residual(&sim.state, n_active).to_f64_());
        Ok(CylinderReport {
            case,
            shape: c.shape,
            vertices: c.vertices.0.clone(),
            re: c.re,
            resolution: c.resolution,
            particles: n_active,
            per_level: set.per_level.clone(),
            extent: set.extent,
            c0_over_u: c.c0_over_u,
            inlet: c.inlet,
            inlet_relaxation: c.far_field_relaxation(),
            steps,
            evaluations: sim.evaluations,
            pairs: sim.op.pair_count(),
            wall_time_s: wall,
            stages: crate::stage_times(sim.stage_times.as_ref()),
            particle_steps_per_s: rate,
            t_end: t,
            regime,
            damping: c.damping(),
            damping_residual,
            cdp: stats.cdp,
            cdv: stats.cdv,
            cdp_surface: stats.cdp_surface,
            cl_rms: stats.cl_rms,
            cl_max: stats.cl_max,
            cl_peak: stats.cl_peak,
            cd_total: stats.cd_total,
            cl_rms_total: stats.cl_rms_total,
            cl_max_total: stats.cl_max_total,
            cp0: at(0.0),
            cp180: at(180.0),
            st: (stats.st > 0.0).then_some(stats.st),
            recirculation_length: wake.and_then(|w| w.0),
            separation_angle: wake.and_then(|w| w.1),
            stats,
            cp,
            closure_iterations: closure.iterations,
            closure_residual: (closure.before, closure.after),
            models: models.names_in::<T, 2, K, F>(),
            cfl,
            restarted_at: session.restarted_at(),
            warnings: acoustic_coupling(set.extent.2, c.c0_over_u, stats.st)
                .into_iter()
                .chain(damping_failed(c.damping(), regime, damping_residual))
                .collect(),
            history,
        })
    }
}

/// A warning when selective frequency damping did not bring the run to a steady state: the
/// flow is then most likely unstable at a growth rate above what the gain holds, and the
/// statistics are those of neither the steady nor the physical unsteady flow.
pub fn damping_failed(damping: Option<Damping>, regime: &str, residual: Option<f64>) -> Option<String> {
    let d = damping?;
    (regime != "steady").then(|| {
        format!(
            "selective frequency damping (gain {} U/D) did not hold the flow steady (max |v - v_filtered| = {:.2} U \
             at the end): the flow is probably unstable, and these statistics describe neither its steady base flow \
             nor its physical unsteady state. Raise --damping-gain (above about twice the instability's growth rate) \
             for the base flow, or run without --steady for the unsteady flow",
            d.gain,
            residual.unwrap_or(f64::NAN)
        )
    })
}

named_entry_points!(Cylinder, CylinderReport);
