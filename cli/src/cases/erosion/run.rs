//! The erosion tests' run, the same for the slot (2D) and the hole (3D): the geometry of each
//! ([`Geometry`]) goes through one loop that splits the particles the walls stretch, samples the
//! opening against both solutions and reports.

use super::{inertial, Sample, SlotErosion, SlotErosionReport, CHUNK, DEFAULT_CFL, SPLIT_RATIO};
use crate::cases::outputs::{Outputs, Recording};
use crate::cases::RunOptions;
use crate::{CaseError, Progress};
use sph_io::visual::{Range as Colours, Scales, Scene};
use sph_kernel::erosion::{opening, time_to_open};
use sph_kernel::Walls;
use sph_kernel::{
    Boundary, Domain, Eos, ErodibleWalls, Frame, Kernel, Limiter, RiemannSolver, SphAle, State, Tait, Vector, Viscosity,
};
use sph_solvers::{Flow, Models, RunConfig, Simulation};
use std::ops::Range;

/// The walls' depths at the end as rows of three values, from the walls and the depths.
pub(super) type Profile<const D: usize> = dyn Fn(&Walls<f64, D>, &[f64]) -> Vec<[f64; 3]>;

/// The fluid's volume from the opening and the walls' depths.
pub(super) type Section = dyn Fn(f64, &[f64]) -> f64;

/// A reference model's depths of the eroding elements at a time.
pub(super) type Reference = dyn FnMut(f64) -> Vec<f64>;

/// The sound speed of an erosion test: ten times the fastest flow `u_top` (`c0_over_u`), and
/// fast enough that a pressure drop `dp` changes the density by at most 1 %
/// (`c^2 >= 100 dp / rho`, the fluid's density 1).
pub(super) fn sound_speed(c0_over_u: f64, u_top: f64, dp: f64) -> f64 {
    (c0_over_u * u_top).max((100.0 * dp).sqrt())
}

/// What differs between the erosion tests: the particles, walls and soils, the open
/// boundaries (`()` for a periodic test) and the opening's scales. Lengths are in the initial
/// opening `a0` (half-height or radius), times in viscous times `a0^2 / nu`, the fluid's
/// density and viscosity 1.
pub(super) struct Geometry<const D: usize, B = ()> {
    /// `"slot-erosion"` or `"hole-erosion"`.
    pub case: &'static str,
    /// Particle positions and volumes, and their initial velocities.
    pub x: Vec<Vector<f64, D>>,
    /// See `x`.
    pub vol: Vec<f64>,
    /// See `x`.
    pub velocity: Vec<Vector<f64, D>>,
    /// See `x` (zero unless a pressure drop drives the flow).
    pub pressure: Vec<f64>,
    /// The active particles (the first ones; the ghosts of the open boundaries after them).
    pub n_active: usize,
    /// The open boundaries.
    pub boundary: B,
    /// The pressure drop between the inlet and the outlet (0 without them), for the sound
    /// speed.
    pub pressure_drop: f64,
    /// The walls, all erodible, and their soils.
    pub walls: Walls<f64, D>,
    /// See `walls`.
    pub sets: Vec<ErodibleWalls<f64>>,
    /// The domain (the soil's extent on the axes across the opening).
    pub domain: Domain<f64, D>,
    /// Smoothing length and initial spacing.
    pub h: f64,
    /// See `h`.
    pub dx: f64,
    /// The body force along the opening.
    pub gravity: Vector<f64, D>,
    /// The wall shear of the force balance at `a = 1` (`G` for a slot, `G / 2` for a pipe).
    pub tau0: f64,
    /// The critical opening over `a0`, and the erosion time.
    pub critical: f64,
    /// See `critical`.
    pub erosion_time: f64,
    /// The fluid's inertia factor of the balance `a' = (a - a_c) / (t_er + inertia a^2)`: 1 for
    /// a slot, 1/2 for a pipe.
    pub inertia: f64,
    /// The fluid's volume at opening `a` and depths `d`.
    pub section: Box<Section>,
    /// The eroding elements (in the state's order) whose mean depth is the opening (empty:
    /// all of them).
    pub measured: Vec<usize>,
    /// A reference model of the walls (the open slot's lubrication theory): each eroding
    /// element's depth at a time, `None` where the analytic solution is the reference.
    pub reference: Option<Box<Reference>>,
    /// The walls' depths at the end, as rows `[position along the opening, depth, second
    /// value]` (the slot: the upper wall's depth above; the pipe: the spread round the slice).
    pub profile: Box<Profile<D>>,
    /// The weak layer's eroding elements (in the state's order) and those of the same wall
    /// outside it (empty without a weak layer).
    pub layer: (Range<usize>, Vec<usize>),
    /// The largest speed the run reaches (at the stop opening), for the sound speed.
    pub u_top: f64,
    /// Measure the wall shear's particle-wall distance to the nearest element's tangent plane
    /// (`Config::nearest_wall_plane`: the same on plane walls, the curved-wall correction of
    /// `sph pipe` in the pipe).
    pub nearest_wall_plane: bool,
}

/// Runs an erosion test with the parameters `p` and geometry `g`.
pub(super) fn erode<const D: usize, K, F, R, L, V, B>(
    p: &SlotErosion,
    mut g: Geometry<D, B>,
    models: &Models<R, L, V>,
    options: &RunOptions,
) -> Result<SlotErosionReport, CaseError>
where
    K: Kernel,
    F: Frame,
    R: RiemannSolver<f64>,
    L: Limiter,
    V: Viscosity<f64, D>,
    B: Boundary<f64, D>,
{
    let cfl = p.cfl.unwrap_or_else(|| models.integrator.default_cfl(DEFAULT_CFL));
    crate::models::check_cfl(models.integrator, cfl)?;
    let (rho0, mu) = (1.0, 1.0);
    let (ac, ter) = (g.critical, g.erosion_time);
    let n = g.x.len();
    let c0 = sound_speed(p.c0_over_u, g.u_top, g.pressure_drop);
    let eos = Tait::new(rho0, c0);
    // (Opened before the run takes the geometry apart.)
    let visual = sph_io::visual::Recorder::open(options.visual.as_ref(), || scene(p, &g, eos, n))?;
    let density: Vec<f64> = g.pressure.iter().map(|&p| eos.density(p)).collect();
    let mut state = State::from_primitive(g.x, g.vol, &density, &g.velocity);
    let builder = SphAle::builder(eos, g.domain, vec![g.h; n])
        .kernel(K::default())
        .ghosts(g.n_active)
        // Particles that followed a through-flow would pile up at its outlet
        // (`Ale::follow_flow`): beside ghosts they move with the shift alone.
        .frame(F::with_settings(&sph_kernel::Ale {
            follow_flow: g.n_active == n,
            ..models.ale
        }));
    let mut op = models
        .operator(builder, mu)
        .walls(g.walls.clone())
        .build()
        .with_erodible_walls(g.sets)
        .map_err(|e| CaseError::input("frame", e.to_string()))?;
    op.config.gravity = g.gravity;
    op.config.nearest_wall_plane = g.nearest_wall_plane;
    op.erosion_start(&mut state);
    let mut sim = Simulation::new(op, g.boundary, state);
    crate::cases::outputs::prepare(&mut sim, options)?;
    let names = models.names_in::<f64, D, K, F>();
    let t_end = p.t_max * ter;
    let run_cfg = RunConfig {
        cfl,
        ..RunConfig::until(t_end, c0)
    };
    let measured: Vec<usize> = if g.measured.is_empty() {
        (0..sim.op.eroding_elements().len()).collect()
    } else {
        g.measured.clone()
    };
    let m = measured.len();
    let mut reference = g.reference.take();
    let mut reference_depths = Vec::new();
    let section = &g.section;
    let inertia = g.inertia;
    // Each sample evaluates the right-hand side at the state, so that the wall shear is the
    // state's (the last evaluation of a step is one of its stages).
    let mut ds = State::zeros(n);
    // The balance with inertia, carried from one sample to the next.
    let mut balance = (0.0, 1.0);
    let mut sample = |sim: &mut Simulation<f64, D, K, Tait<f64>, R, L, V, F, B>| {
        // (The boundary's memory is the run's stages' to advance: it is put back.)
        let memory = sim.bc.memory();
        sim.op.rhs(sim.t, &sim.state, &mut sim.bc, &mut ds);
        sim.bc
            .restore_memory(&memory)
            .expect("a boundary takes back its own memory");
        let s = &sim.state;
        let t = sim.t;
        let n_active = sim.op.n_active;
        balance = (t, inertial(balance.0, balance.1, t, ac, ter, inertia));
        let depths = sim.op.erosion_depths(s);
        let a = 1.0 + measured.iter().map(|&k| depths[k]).sum::<f64>() / m as f64;
        let (shear, _) = sim.op.erosion_rates();
        let mean = measured.iter().map(|&k| shear[k]).sum::<f64>() / m as f64;
        let spread = measured.iter().map(|&k| (shear[k] - mean).abs()).fold(0.0, f64::max) / mean.max(1e-300);
        let reference = reference.as_mut().map(|f| {
            reference_depths = f(t);
            1.0 + measured.iter().map(|&k| reference_depths[k]).sum::<f64>() / m as f64
        });
        Sample {
            t,
            opening: a,
            reference,
            analytic: opening(t, 1.0, ac, ter),
            inertial: balance.1,
            shear: mean / g.tau0,
            shear_spread: spread,
            eroded: sim.op.eroded_soil(s),
            suspended: s.soil[..n_active].iter().sum(),
            outflow: sim.op.outflow_soil(s),
            mean_density: s.mass[..n_active].iter().sum::<f64>() / section(a, depths),
        }
    };
    let mut history = Vec::new();
    let progress = Progress::new(options.progress, t_end / ter, &g.case.replace('-', " "));
    // The walls as they recede, beside each snapshot and in the recording; no vorticity in the
    // snapshots (their smoothing lengths would not follow the particles that split).
    let mut out = Outputs::new(options, g.n_active, eos, 1.0, visual);
    out.walls_now(sim.t, sim.step, &sim.op.walls);
    out.record::<f64, K, D>(sim.t, sim.step, &sim.state);
    let mut opened = false;
    let mut eroded_through = None;
    let mut split_failed = None;
    let clock = std::time::Instant::now();
    let run = {
        let mut rec = Recording::<_, K>::new(&mut out);
        sim.run_monitored(models.integrator, &run_cfg, CHUNK, None, &mut rec, |sim, rec| {
            match sim.op.split_particles(&mut sim.state, SPLIT_RATIO, &mut sim.bc) {
                Ok(0) => {}
                Ok(_) => {
                    sim.workspace.reset();
                    rec.outputs.set_particles(sim.op.n_active, &sim.op.h);
                }
                Err(e) => {
                    split_failed = Some(e);
                    return Flow::Stop;
                }
            }
            let row = sample(sim);
            history.push(row);
            rec.outputs.walls_now(sim.t, sim.step, &sim.op.walls);
            rec.outputs.visual.monitors(
                sim.t,
                sim.step,
                &[
                    ("opening", row.opening),
                    ("analytic", row.analytic),
                    ("shear_over_balance", row.shear / row.opening),
                    ("eroded_soil", row.eroded),
                    ("suspended_soil", row.suspended),
                    ("outflow_soil", row.outflow),
                ],
            );
            progress.set(sim.t / ter);
            progress.message(format!(
                "a/a0 {:.4} (analytic {:.4}), wall shear / balance {:.4}",
                row.opening,
                row.analytic,
                row.shear / row.opening
            ));
            if let Err(e) = sim.op.erosion_check(&sim.state) {
                eroded_through = Some(e);
                return Flow::Stop;
            }
            if row.opening >= p.stop() {
                opened = true;
                return Flow::Stop;
            }
            Flow::Continue
        })
    };
    out.finish(&sim, &run);
    let wall_time_s = clock.elapsed().as_secs_f64();
    progress.finish();
    let stats = match run {
        Ok(stats) => stats,
        Err(b) => {
            return Err(crate::cases::outputs::save_last_good_as(
                &sim,
                options.last_good.as_deref(),
                b,
                false,
            ))
        }
    };
    if let Some(e) = split_failed {
        return Err(CaseError::input(
            "open",
            format!("{e} (at t = {:.4} viscous times)", sim.t),
        ));
    }
    if let Some(e) = eroded_through.as_ref().filter(|_| crate::is_root()) {
        eprintln!("warning: {e} at t = {:.4} viscous times: the run stopped there", sim.t);
    }
    let last = sample(&mut sim);
    history.push(last);
    let s = &sim.state;
    let rel = |a: f64, b: f64| (a - b).abs() / b;
    let worst = |f: &dyn Fn(&Sample) -> f64| history.iter().map(|r| rel(r.opening, f(r))).fold(0.0, f64::max);
    let depth = sim.op.erosion_depths(s);
    let mean = |v: &mut dyn Iterator<Item = f64>| {
        let (sum, count) = v.fold((0.0, 0usize), |(s, c), d| (s + d, c + 1));
        (count > 0).then(|| sum / count as f64)
    };
    let along = sim.op.eroding_elements();
    let (mut depth_min, mut depth_max, mut deepest_at) = (f64::INFINITY, f64::NEG_INFINITY, 0.0);
    for &j in &measured {
        depth_min = depth_min.min(depth[j]);
        if depth[j] > depth_max {
            depth_max = depth[j];
            deepest_at = sim.op.walls.x[along[j]][0];
        }
    }
    let (layer, rest) = &g.layer;
    let (weak_layer_depth, depth_elsewhere) = if layer.is_empty() {
        (None, None)
    } else {
        (
            mean(&mut depth[layer.clone()].iter().copied()),
            mean(&mut rest.iter().map(|&k| depth[k])),
        )
    };
    Ok(SlotErosionReport {
        case: g.case,
        re: p.re,
        resolution: p.resolution,
        particles: g.n_active,
        particles_end: sim.op.n_active,
        steps: sim.step,
        wall_time_s,
        particle_steps_per_s: g.n_active as f64 * sim.step as f64 / wall_time_s.max(1e-9),
        regime: if stats.interrupted {
            "interrupted"
        } else if eroded_through.is_some() {
            "eroded-through"
        } else if opened {
            "opened"
        } else {
            "unconverged"
        },
        t_end: sim.t,
        t_over_erosion_time: sim.t / ter,
        erosion_time: ter,
        critical_opening: ac,
        opening_ratio: last.opening,
        opening_error: worst(&|r| r.analytic),
        opening_error_inertial: worst(&|r| r.inertial),
        soil_mass_error: if last.eroded > 0.0 {
            rel(last.suspended + last.outflow, last.eroded)
        } else {
            (last.suspended + last.outflow).abs()
        },
        soil_eroded: last.eroded,
        soil_suspended: last.suspended,
        soil_outflow: last.outflow,
        pressure_drop: g.pressure_drop,
        swept_soil_error: if last.eroded > 0.0 {
            rel(sim.op.swept_soil(s), last.eroded)
        } else {
            0.0
        },
        mean_density_drift: history.iter().map(|r| (r.mean_density - 1.0).abs()).fold(0.0, f64::max),
        density_variation: (0..sim.op.n_active)
            .map(|i| (s.rho(i) / rho0 - 1.0).abs())
            .fold(0.0, f64::max),
        volume_growth: s.vol[..sim.op.n_active].iter().copied().fold(0.0, f64::max) / g.dx.powi(D as i32),
        shear_balance: last.shear / last.opening,
        analytic_stop_time: time_to_open(p.stop(), 1.0, ac, ter),
        weak_layer_depth,
        depth_elsewhere,
        models: names,
        cfl,
        wall_profile: (g.profile)(&sim.op.walls, depth),
        reference_profile: if reference_depths.is_empty() {
            Vec::new()
        } else {
            (g.profile)(&sim.op.walls, &reference_depths)
                .iter()
                .map(|row| row[1])
                .collect()
        },
        opening_reference: last.reference,
        opening_error_reference: last.reference.map(|_| {
            history
                .iter()
                .filter_map(|r| r.reference.map(|b| rel(r.opening, b)))
                .fold(0.0, f64::max)
        }),
        depth_min,
        depth_max,
        deepest_at,
        history,
    })
}

/// What the recording of an erosion test shows: its particles (one radius), its walls as they
/// start (and, logged as they go, as they recede), the box, and the opening's monitors.
fn scene<const D: usize, B>(p: &SlotErosion, g: &Geometry<D, B>, eos: Tait<f64>, n: usize) -> Scene<D> {
    let range = |lo: f64, hi: f64| Colours { lo, hi };
    // The wall vorticity of the slot's or pipe's flow at the stop opening: G a.
    let omega = g.tau0 * p.stop();
    Scene {
        case: format!("{} (Re = {} initially)", g.case, p.re),
        units: "lengths in the initial opening a0 (half-height or radius), times in a0^2/nu, speed in nu/a0, \
                pressure and wall shear in rho nu^2/a0^2 (the fluid's density and viscosity 1)"
            .into(),
        n_active: g.n_active,
        radii: vec![0.5 * g.dx],
        walls: g.walls.clone(),
        normal_length: g.dx,
        outline: Vec::new(),
        boundary: sph_io::visual::box_edges(g.domain.lo.0, g.domain.hi.0),
        domain: g.domain,
        h: vec![g.h; n],
        eos,
        scales: Scales {
            pressure: range(-g.tau0, g.pressure_drop.max(g.tau0)),
            speed: range(0.0, g.u_top),
            vorticity: if D == 2 {
                range(-omega, omega)
            } else {
                range(0.0, omega)
            },
        },
        monitors: vec![
            "opening",
            "analytic",
            "shear_over_balance",
            "eroded_soil",
            "suspended_soil",
            "outflow_soil",
        ],
    }
}
