//! The hole erosion test in a periodic pipe (`sph hole-erosion`): the pipe of `sph pipe`
//! (body-fitted rings, wall elements on the cylinder), periodic along its axis and body-forced,
//! its wall erodible with the pipe's curvature (an element's area grows with the radius).
//! Force balance holds the wall shear at `G R / 2`, so the radius grows as
//! `R_c + (R0 - R_c) exp(t / t_er)` with `R_c = 2 tau_c / G` and `t_er = 2 rho_d / (k_er G)`.
//! Lengths in the initial radius `R0`, times in `R0^2 / nu`.

use super::run::{erode, Geometry};
use super::{SlotErosion, SlotErosionReport};
use crate::cases::{AleOnly, Case, RunOptions};
use crate::models::FrameChoice;
use crate::CaseError;
use serde::{Deserialize, Serialize};
use sph_boundaries::Pipe;
use sph_kernel::{
    Domain, ErodibleWalls, ExcessShear, Frame, Kernel, Limiter, RiemannSolver, Vector, Viscosity, WallSweep,
};
use sph_solvers::Models;
use std::sync::Arc;

/// Parameters of the hole erosion run: those of the slot ([`SlotErosion`]) for a pipe of
/// initial radius `R0`, with the defaults of a 3D run.
#[derive(Clone, Debug, PartialEq, clap::Args, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
#[group(id = "hole-erosion-parameters")]
pub struct HoleErosion {
    /// Reynolds number rho U (2 R0) / mu on the initial mean velocity U and diameter 2 R0.
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    pub re: f64,
    /// Particles across the initial diameter 2 R0 (at least 6).
    #[arg(long, default_value_t = 8)]
    pub resolution: usize,
    /// Length of the periodic pipe, in R0 (at least two kernel supports).
    #[arg(long, default_value_t = 2.0, allow_negative_numbers = true)]
    pub length: f64,
    /// The soil's dry density over the fluid's.
    #[arg(long, default_value_t = 1.6, allow_negative_numbers = true)]
    pub dry_density: f64,
    /// The critical shear stress over the initial wall shear G R0 / 2.
    #[arg(long, default_value_t = 0.5, allow_negative_numbers = true)]
    pub critical: f64,
    /// The erosion time 2 rho_d / (k_er G), in viscous times R0^2 / nu.
    #[arg(long, default_value_t = 200.0, allow_negative_numbers = true)]
    pub erosion_time: f64,
    /// The run ends when the radius is this many times its initial value.
    #[arg(long, default_value_t = 2.0, allow_negative_numbers = true)]
    pub stop: f64,
    /// Soil beyond the wall, in R0.
    #[arg(long, default_value_t = 2.0, allow_negative_numbers = true)]
    pub soil_depth: f64,
    /// Sound speed over the largest velocity the run reaches (at the stop radius).
    #[arg(long, default_value_t = 10.0, allow_negative_numbers = true)]
    pub c0_over_u: f64,
    /// Smoothing length over particle spacing.
    #[arg(long, default_value_t = 1.5, allow_negative_numbers = true)]
    pub h_over_dx: f64,
    /// Acoustic CFL number [default: 0.8; 0.6 with --integrator heun, 0.2 with ab3].
    #[arg(long, allow_negative_numbers = true)]
    pub cfl: Option<f64>,
    /// Longest run, in erosion times.
    #[arg(long, default_value_t = 3.0, allow_negative_numbers = true)]
    pub t_max: f64,
}

impl Default for HoleErosion {
    fn default() -> Self {
        crate::defaults()
    }
}

impl HoleErosion {
    /// The same run's parameters in the slot's form, which the shared run reads.
    fn common(&self) -> SlotErosion {
        SlotErosion {
            re: self.re,
            resolution: self.resolution,
            length: Some(self.length),
            dry_density: self.dry_density,
            critical: self.critical,
            erosion_time: self.erosion_time,
            stop: Some(self.stop),
            soil_depth: self.soil_depth,
            c0_over_u: self.c0_over_u,
            h_over_dx: self.h_over_dx,
            cfl: self.cfl,
            t_max: self.t_max,
            weak_layer: 0.0,
            weak_critical: self.critical,
            open: false,
            entry: 3.0,
            taper: 1.0,
        }
    }

    /// Checks the parameters, naming the first bad one.
    pub fn validate(&self) -> Result<(), CaseError> {
        if self.resolution < 6 {
            return Err(CaseError::input(
                "resolution",
                format!("{} is below 6 particles across the diameter", self.resolution),
            ));
        }
        let c = SlotErosion {
            resolution: self.resolution + self.resolution % 2,
            ..self.common()
        };
        c.validate()?;
        crate::particle_budget(
            "resolution",
            self.length * (self.resolution as f64).powi(3) * self.stop.powi(2),
        )
    }
}

impl Case<f64, 3> for HoleErosion {
    const NAME: &'static str = "hole-erosion";
    const FIXED_REASON: &'static str =
        "the pipe's wall recedes: it runs in the ALE frame only (--frame ale, the default)";
    const DEFAULT_FRAME: FrameChoice = FrameChoice::Ale;
    const WALL_SWEEP: WallSweep = WallSweep::Normal;
    type Params = HoleErosion;
    type Report = SlotErosionReport;
    type Frames = AleOnly;

    fn run<K, F, R, L, V>(
        p: &HoleErosion,
        models: &Models<R, L, V>,
        options: &RunOptions,
    ) -> Result<SlotErosionReport, CaseError>
    where
        K: Kernel,
        F: Frame,
        R: RiemannSolver<f64>,
        L: Limiter,
        V: Viscosity<f64, 3>,
    {
        p.validate()?;
        options.validate()?;
        let c = p.common();
        super::super::refuse_state_outputs(options, &c.refusal("hole"), true)?;
        let g = c.gradient(8.0);
        let tau0 = 0.5 * g;
        let k_er = 2.0 * p.dry_density / (p.erosion_time * g);
        let pipe = Pipe {
            length: p.length,
            diameter: 2.0,
            resolution: p.resolution,
            h_over_dx: p.h_over_dx,
            inlet_velocity: 0.0,
            outlet_pressure: 0.0,
            inlet_rho0: None,
            periodic: true,
        };
        let set = pipe.build::<K>().map_err(|e| CaseError::input("length", e))?;
        let length = p.length;
        let reach = 1.0 + p.soil_depth;
        let mut domain = Domain::open(Vector([0.0, -reach, -reach]), Vector([length, reach, reach]));
        domain.periodic = [true, false, false];
        let h = p.h_over_dx * set.dx;
        let m = set.walls.len();
        let ring = m / pipe.slices();
        let law = Arc::new(ExcessShear {
            coefficient: k_er,
            critical_stress: p.critical * tau0,
        });
        // The wall's curvature 1/R0 round the pipe (an element's area grows with the radius);
        // the shear averaged over a kernel support.
        let sets = vec![ErodibleWalls::plane(0..m, p.dry_density, law)
            .with_curvatures(vec![[1.0, 0.0]; m])
            .with_smoothing(K::radius(h))];
        let velocity = set
            .x
            .iter()
            .map(|q| Vector([0.25 * g * (1.0 - q[1] * q[1] - q[2] * q[2]), 0.0, 0.0]))
            .collect();
        let geometry = Geometry {
            case: "hole-erosion",
            pressure: vec![0.0; set.x.len()],
            n_active: set.x.len(),
            boundary: (),
            pressure_drop: 0.0,
            measured: Vec::new(),
            reference: None,
            x: set.x,
            vol: set.vol,
            velocity,
            walls: set.walls,
            sets,
            domain,
            h,
            dx: set.dx,
            gravity: Vector([g, 0.0, 0.0]),
            tau0,
            critical: p.critical,
            erosion_time: p.erosion_time,
            inertia: 0.5,
            section: Box::new(move |a, _| std::f64::consts::PI * a * a * length),
            // Per slice: its position, the mean depth round it and the spread of depths.
            profile: Box::new(move |w, depth| {
                depth
                    .chunks(ring.max(1))
                    .enumerate()
                    .map(|(i, d)| {
                        let mean = d.iter().sum::<f64>() / d.len() as f64;
                        let (lo, hi) = d.iter().fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)));
                        [w.x[i * ring][0], mean, hi - lo]
                    })
                    .collect()
            }),
            layer: (0..0, Vec::new()),
            // The fastest flow, at the stop radius: U_max = G R^2 / (4 mu).
            u_top: 0.25 * g * p.stop.max(1.0).powi(2),
            nearest_wall_plane: true,
        };
        erode::<3, K, F, R, L, V, _>(&c, geometry, models, options)
    }
}
