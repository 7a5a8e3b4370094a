//! The open slot (`sph slot-erosion --open`): the slot erosion test driven by a pressure drop
//! between an inlet and an outlet, as in the laboratory, instead of a body force along a
//! periodic slot. The slot of half-height `h0 = 1` has rigid walls over `entry` at each end
//! and the erodible sample between them, whose erodibility rises over `taper` from each end
//! (so that the wall stays continuous where the sample meets the rigid walls). A pressure is
//! held at each end ([`OpenKind::Pressure`]); the particles move with the shift alone
//! ([`sph_kernel::Ale::follow_flow`] off: a through-flow's particles would pile up at the
//! outlet), and those the open boundaries' ghosts take their states from stay in place
//! ([`sph_kernel::OpenBand`]).
//!
//! The pressure drop is that of the periodic slot's gradient `G` over the whole length, so
//! that the uniform-shear solution of the same `t_er` and `h_c` is the reference it is
//! reported against; the rigid ends throttle the widening sample, and the lubrication model
//! ([`super::lubrication`]) gives the history that follows from that.

use super::lubrication::Lubrication;
use super::run::{sound_speed, Geometry};
use super::SlotErosion;
use crate::CaseError;
use sph_boundaries::open::{OpenBoundaries, OpenKind, OpenZone};
use sph_boundaries::{lattice::cartesian, walls::segment};
use sph_kernel::{Domain, ErodibleWalls, ExcessShear, Kernel, Tait, Vector};
use std::sync::Arc;

/// The open slot's particles, ghosts, walls, soils, boundaries and reference model.
pub(super) fn geometry<K: Kernel>(p: &SlotErosion) -> Result<Geometry<2, OpenBoundaries<f64, 2>>, CaseError> {
    let g = p.gradient(3.0);
    let tau0 = g;
    let k_er = p.dry_density / (p.erosion_time * g);
    let ny = p.resolution;
    let dx = 2.0 / ny as f64;
    let h = p.h_over_dx * dx;
    let na = (p.entry / dx).round().max(1.0) as usize;
    let ns = (p.sample_length() / dx).round().max(1.0) as usize;
    let nx = ns + 2 * na;
    let (length, a) = (nx as f64 * dx, na as f64 * dx);
    let dp = g * length;
    let layers = (K::radius(h) / dx).ceil() as usize;
    let x0 = -(layers as f64) * dx;
    let x1 = length + layers as f64 * dx;
    let mut x = cartesian(Vector([0.0, -1.0]), [nx, ny], dx);
    let n_active = x.len();
    let inlet: Vec<usize> = (x.len()..x.len() + layers * ny).collect();
    x.extend(cartesian(Vector([x0, -1.0]), [layers, ny], dx));
    let outlet: Vec<usize> = (x.len()..x.len() + layers * ny).collect();
    x.extend(cartesian(Vector([length, -1.0]), [layers, ny], dx));
    let n = x.len();
    // Each wall: rigid through the inlet's ghosts to the sample, the sample, rigid through the
    // outlet's ghosts; the sample's elements are the erodible ones.
    let wall = |y: f64| {
        let normal = Vector([0.0, y]);
        let mut w = segment(Vector([x0, y]), Vector([a, y]), dx, normal);
        let start = w.len();
        w.extend(&segment(Vector([a, y]), Vector([length - a, y]), dx, normal));
        let end = w.len();
        w.extend(&segment(Vector([length - a, y]), Vector([x1, y]), dx, normal));
        (w, start..end)
    };
    let (mut walls, lower) = wall(-1.0);
    let (upper_walls, upper) = wall(1.0);
    let offset = walls.len();
    walls.extend(&upper_walls);
    let upper = upper.start + offset..upper.end + offset;
    // The erodibility: a smoothstep from 0 at each rigid end to 1 a taper inside.
    let erodibility = |xk: f64| {
        let from_end = (xk - a).min(length - a - xk).max(0.0);
        if p.taper <= 0.0 || from_end >= p.taper {
            1.0
        } else {
            let s = from_end / p.taper;
            s * s * (3.0 - 2.0 * s)
        }
    };
    let factors: Vec<f64> = lower.clone().map(|k| erodibility(walls.x[k][0])).collect();
    let law = Arc::new(ExcessShear {
        coefficient: k_er,
        critical_stress: p.critical * tau0,
    });
    let sets = [lower.clone(), upper]
        .into_iter()
        .map(|r| {
            ErodibleWalls::plane(r, p.dry_density, law.clone())
                .with_smoothing(K::radius(h))
                .with_erodibility(factors.clone())
        })
        .collect();
    // The opening is the mean over the sample's untapered middle, on both walls.
    let middle: Vec<usize> = (0..ns).filter(|&j| factors[j] == 1.0).collect();
    let measured = middle.iter().copied().chain(middle.iter().map(|&j| j + ns)).collect();
    let u_top = 0.5 * g * p.stop().max(1.0).powi(2);
    let c0 = sound_speed(p.c0_over_u, u_top, dp);
    let eos = Tait::new(1.0, c0);
    // The initial state: the Poiseuille flow of the initial slot under the linear pressure.
    let pressure: Vec<f64> = x.iter().map(|q| dp * (1.0 - q[0] / length)).collect();
    let velocity = x.iter().map(|q| Vector([0.5 * g * (1.0 - q[1] * q[1]), 0.0])).collect();
    // The pressure held at each end; its reference velocity follows the flow over one
    // acoustic transit of the slot.
    let relaxation = length / c0;
    let hv = vec![h; n];
    let zone = |pressure: f64, at: f64, normal: f64, ghosts: Vec<usize>| {
        OpenZone::new::<K>(
            OpenKind::Pressure { pressure, relaxation },
            Vector([at, 0.0]),
            Vector([normal, 0.0]),
            ghosts,
            &x,
            &hv,
            n_active,
        )
        .map_err(|e| CaseError::input("resolution", e))
    };
    let boundary = OpenBoundaries {
        zones: vec![zone(dp, 0.0, -1.0, inlet)?, zone(0.0, length, 1.0, outlet)?],
    };
    let reach = 1.0 + p.soil_depth;
    let pad = (layers + 1) as f64 * dx;
    let domain = Domain::open(Vector([x0 - pad, -reach]), Vector([x1 + pad, reach]));
    // The lubrication model on the same cells along the slot: rigid, the sample, rigid.
    let mut cells = vec![0.0; nx];
    for (j, &f) in factors.iter().enumerate() {
        cells[na + j] = f;
    }
    let mut model = Lubrication {
        dx,
        depth: vec![0.0; nx],
        flux: None,
        factor: cells,
        p_in: dp,
        p_out: 0.0,
        rate: k_er / p.dry_density,
        critical_stress: p.critical * tau0,
        erosion_time: p.erosion_time,
        eos,
        t: 0.0,
    };
    let reference = Box::new(move |t: f64| {
        model.advance(t);
        let sample = &model.depth[na..na + ns];
        sample.iter().chain(sample).copied().collect()
    });
    let bottom = lower.clone();
    Ok(Geometry {
        case: "slot-erosion",
        pressure,
        velocity,
        vol: vec![dx * dx; n],
        n_active,
        boundary,
        pressure_drop: dp,
        x,
        walls,
        sets,
        domain,
        h,
        dx,
        gravity: Vector([0.0, 0.0]),
        tau0,
        critical: p.critical,
        erosion_time: p.erosion_time,
        inertia: 1.0,
        // The whole slot, with the sample's elements' depths on both walls.
        section: Box::new(move |_, depth| 2.0 * length + dx * depth.iter().sum::<f64>()),
        measured,
        reference: Some(reference),
        profile: Box::new(move |w, depth| {
            (0..ns)
                .map(|j| {
                    [
                        w.x[bottom.start + j][0],
                        depth[j],
                        depth.get(ns + j).copied().unwrap_or(0.0),
                    ]
                })
                .collect()
        }),
        layer: (0..0, Vec::new()),
        u_top,
        nearest_wall_plane: false,
    })
}
