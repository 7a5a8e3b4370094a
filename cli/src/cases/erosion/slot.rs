//! The slot erosion test's geometry: a periodic slot of half-height `h0 = 1` on a Cartesian
//! lattice between two plane erodible walls, the lower one with an optional weak layer (the
//! open slot, driven by a pressure drop, is in `open`).

use super::run::{erode, Geometry};
use super::{SlotErosion, SlotErosionReport};
use crate::cases::{AleOnly, Case, RunOptions};
use crate::models::FrameChoice;
use crate::CaseError;
use sph_boundaries::{lattice::cartesian, walls::segment};
use sph_kernel::{
    Domain, ErodibleWalls, ExcessShear, Frame, Kernel, Limiter, RiemannSolver, Vector, Viscosity, WallSweep,
};
use sph_solvers::Models;
use std::sync::Arc;

impl Case<f64> for SlotErosion {
    const NAME: &'static str = "slot-erosion";
    const FIXED_REASON: &'static str =
        "the slot's walls recede: it runs in the ALE frame only (--frame ale, the default)";
    const DEFAULT_FRAME: FrameChoice = FrameChoice::Ale;
    const WALL_SWEEP: WallSweep = WallSweep::Normal;
    type Params = SlotErosion;
    type Report = SlotErosionReport;
    type Frames = AleOnly;

    fn run<K, F, R, L, V>(
        p: &SlotErosion,
        models: &Models<R, L, V>,
        options: &RunOptions,
    ) -> Result<SlotErosionReport, CaseError>
    where
        K: Kernel,
        F: Frame,
        R: RiemannSolver<f64>,
        L: Limiter,
        V: Viscosity<f64, 2>,
    {
        p.validate()?;
        options.validate()?;
        super::super::refuse_state_outputs(options, &p.refusal("slot"), true)?;
        if p.open {
            let geometry = super::open::geometry::<K>(p)?;
            return erode::<2, K, F, R, L, V, _>(p, geometry, models, options);
        }
        let g = p.gradient(3.0);
        let tau0 = g;
        let k_er = p.dry_density / (p.erosion_time * g);
        let ny = p.resolution;
        let dx = 2.0 / ny as f64;
        let nx = (p.sample_length() / dx).round().max(1.0) as usize;
        let length = nx as f64 * dx;
        let x = cartesian(Vector([0.0, -1.0]), [nx, ny], dx);
        let n = x.len();
        let mut walls = segment(Vector([0.0, -1.0]), Vector([length, -1.0]), dx, Vector([0.0, -1.0]));
        let bottom = walls.len();
        walls.extend(&segment(
            Vector([0.0, 1.0]),
            Vector([length, 1.0]),
            dx,
            Vector([0.0, 1.0]),
        ));
        let reach = 1.0 + p.soil_depth;
        let mut domain = Domain::open(Vector([0.0, -reach]), Vector([length, reach]));
        domain.periodic = [true, false];
        let h = p.h_over_dx * dx;
        let law = |critical: f64| {
            Arc::new(ExcessShear {
                coefficient: k_er,
                critical_stress: critical * tau0,
            })
        };
        // The wall shear averaged over a kernel support along each wall; the weak layer (if
        // any) a set of its own in the lower wall.
        let smoothing = K::radius(h);
        let layer = weak_layer(&walls.x[..bottom], length, p.weak_layer);
        let set = |r: std::ops::Range<usize>, critical: f64| {
            ErodibleWalls::plane(r, p.dry_density, law(critical)).with_smoothing(smoothing)
        };
        let mut sets: Vec<_> = [0..layer.start, layer.clone(), layer.end..bottom]
            .into_iter()
            .zip([p.critical, p.weak_critical, p.critical])
            .filter(|(r, _)| !r.is_empty())
            .map(|(r, c)| set(r, c))
            .collect();
        sets.push(set(bottom..walls.len(), p.critical));
        let rest = (0..bottom).filter(|k| !layer.contains(k)).collect();
        let geometry = Geometry {
            case: "slot-erosion",
            // The steady Poiseuille flow of the initial slot, u = G (1 - y^2) / (2 mu).
            velocity: x.iter().map(|q| Vector([0.5 * g * (1.0 - q[1] * q[1]), 0.0])).collect(),
            vol: vec![dx * dx; n],
            pressure: vec![0.0; n],
            n_active: n,
            boundary: (),
            pressure_drop: 0.0,
            measured: Vec::new(),
            reference: None,
            x,
            walls,
            sets,
            domain,
            h,
            dx,
            gravity: Vector([g, 0.0]),
            tau0,
            critical: p.critical,
            erosion_time: p.erosion_time,
            inertia: 1.0,
            section: Box::new(move |a, _| 2.0 * a * length),
            profile: Box::new(move |w, depth| {
                (0..bottom)
                    .map(|k| [w.x[k][0], depth[k], depth.get(bottom + k).copied().unwrap_or(0.0)])
                    .collect()
            }),
            layer: (if layer.is_empty() { 0..0 } else { layer }, rest),
            // The fastest flow, at the stop opening: U_max = G h^2 / (2 mu).
            u_top: 0.5 * g * p.stop().max(1.0).powi(2),
            nearest_wall_plane: false,
        };
        erode::<2, K, F, R, L, V, _>(p, geometry, models, options)
    }
}

/// The elements of the lower wall `x` (ordered along the slot of length `length`) in its
/// centred fraction `fraction`: the weak layer.
fn weak_layer(x: &[Vector<f64, 2>], length: f64, fraction: f64) -> std::ops::Range<usize> {
    let (a, b) = (0.5 * length * (1.0 - fraction), 0.5 * length * (1.0 + fraction));
    let start = x.partition_point(|q| q[0] < a);
    let end = x.partition_point(|q| q[0] < b);
    if fraction > 0.0 {
        start..end.max(start + 1).min(x.len())
    } else {
        start..start
    }
}
