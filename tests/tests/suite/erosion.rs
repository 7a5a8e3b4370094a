//! Erodible walls in the operator: a bad set is refused with what is wrong, a shear below the
//! critical stress moves nothing, and above it the walls recede with the fluid and the soil that
//! fill the opened volume conserved.

use sph_boundaries::{cartesian, segment};
use sph_kernel::erosion::ErosionError;
use sph_kernel::*;
use sph_solvers::{RunConfig, Simulation, SspRk3};
use std::sync::Arc;

/// The slot's simulation in frame `F`.
type Slot<F> = Simulation<f64, 2, WendlandC4, Tait<f64>, LowDissipation, VanLeer, FaceGradient, F, ()>;

/// A periodic slot of half-height 1 with `ny` particles across, body-forced at `g`, its two
/// walls erodible by the excess-shear law (`k_er`, `tau_c`) in `frame`.
fn slot<F: Frame>(ny: usize, g: f64, k_er: f64, tau_c: f64, frame: F) -> Result<Slot<F>, ErosionError> {
    let dx = 2.0 / ny as f64;
    let nx = 8;
    let lx = nx as f64 * dx;
    let x = cartesian(Vector([0.0, -1.0]), [nx, ny], dx);
    let mut walls = segment(Vector([0.0, -1.0]), Vector([lx, -1.0]), dx, Vector([0.0, -1.0]));
    let bottom = walls.len();
    walls.extend(&segment(Vector([0.0, 1.0]), Vector([lx, 1.0]), dx, Vector([0.0, 1.0])));
    let mut domain = Domain::open(Vector([0.0, -3.0]), Vector([lx, 3.0]));
    domain.periodic = [true, false];
    let m = x.len();
    let u: Vec<Vector<f64, 2>> = x.iter().map(|p| Vector([0.5 * g * (1.0 - p[1] * p[1]), 0.0])).collect();
    let mut s = State::from_primitive(x, vec![dx * dx; m], &vec![1.0; m], &u);
    let law: Arc<dyn ErosionLaw<f64>> = Arc::new(ExcessShear {
        coefficient: k_er,
        critical_stress: tau_c,
    });
    let mut op = SphAle::builder(Tait::new(1.0, 10.0 * g), domain, vec![1.5 * dx; m])
        .frame(frame)
        .mu(1.0)
        .walls(walls.clone())
        .build()
        .with_erodible_walls(vec![
            ErodibleWalls::plane(0..bottom, 1.6, law.clone()),
            ErodibleWalls::plane(bottom..walls.len(), 1.6, law),
        ])?;
    op.config.gravity = Vector([g, 0.0]);
    op.erosion_start(&mut s);
    Ok(Simulation::new(op, (), s))
}

#[test]
fn bad_erodible_walls_are_refused_with_what_is_wrong() {
    assert!(matches!(
        slot(8, 1.0, 0.1, 0.5, Eulerian).err(),
        Some(ErosionError::Frame("eulerian"))
    ));
    assert!(matches!(
        slot(8, 1.0, -0.1, 0.5, Ale::default()).err(),
        Some(ErosionError::Law { .. })
    ));
    let sim = slot(8, 1.0, 0.1, 0.5, Ale::default()).unwrap();
    let law = sim.op.erodible_walls()[0].law.clone();
    let shared = sim.op.clone().with_erodible_walls(vec![
        ErodibleWalls::plane(0..3, 1.6, law.clone()),
        ErodibleWalls::plane(2..4, 1.6, law.clone()),
    ]);
    // The operator already has its sets: the new ones replace them, and share element 2.
    assert_eq!(shared.err(), Some(ErosionError::Shared(2)));
    let dry = sim
        .op
        .clone()
        .with_erodible_walls(vec![ErodibleWalls::plane(0..3, -1.0, law.clone())]);
    assert_eq!(dry.err(), Some(ErosionError::DryDensity(-1.0)));
    let curved = sim.op.clone().with_erodible_walls(vec![
        ErodibleWalls::plane(0..3, 1.6, law.clone()).with_curvatures(vec![[1.0, 0.0]; 2])
    ]);
    assert_eq!(curved.err(), Some(ErosionError::Curvatures { given: 2, elements: 3 }));
    let beyond = sim
        .op
        .clone()
        .with_erodible_walls(vec![ErodibleWalls::plane(0..99, 1.6, law)]);
    assert!(matches!(beyond.err(), Some(ErosionError::Elements { end: 99, .. })));
    // The messages say what is wrong.
    assert!(ErosionError::Frame("eulerian").to_string().contains("ALE frame"));
    assert!(ErosionError::Law {
        shear: 1.0,
        rate: -0.05
    }
    .to_string()
    .contains("negative"));
}

#[test]
fn below_the_critical_stress_nothing_erodes_and_above_it_the_soil_is_conserved() {
    // H/8 slot, G = 1: the wall shear is about G h = 1.
    let run = |tau_c: f64| {
        let mut sim = slot(8, 1.0, 0.5, tau_c, Ale::default()).unwrap();
        sim.run(SspRk3, &RunConfig::until(2.0, 10.0), &mut ())
            .expect("stable run");
        sim
    };
    let still = run(1.5);
    assert!(
        still.state.erosion.iter().all(|&d| d == 0.0),
        "{:?}",
        still.state.erosion
    );
    assert!(still.state.soil.iter().all(|&c| c == 0.0));
    assert_eq!(still.op.eroded_soil(&still.state), 0.0);
    let eroding = run(0.5);
    let s = &eroding.state;
    let depths = eroding.op.erosion_depths(s);
    let depth = depths.iter().sum::<f64>() / depths.len() as f64;
    // dh/dt = k_er (tau - tau_c) / rho_d = 0.5 (1 - 0.5) / 1.6 ~ 0.156 at the start: about
    // 0.3 over t = 2 (the opening widens the shear as it goes). Measured when the test was
    // written: 0.310, with the mean density 0.99974 and the soil balanced to 2e-16.
    assert!(depth > 0.25 && depth < 0.4, "mean depth {depth}");
    let (eroded, suspended) = (eroding.op.eroded_soil(s), s.soil.iter().sum::<f64>());
    assert!(
        (suspended - eroded).abs() < 1e-12 * eroded,
        "suspended {suspended}, eroded {eroded}"
    );
    // The fluid that filled the opened volume: the mean density stays 1.
    let volume = 2.0 * (1.0 + depth) * 8.0 * 0.25;
    let mean = s.total_mass() / volume;
    assert!((mean - 1.0).abs() < 1e-3, "mean density {mean}");
}

/// A boundary that holds ghost indices and cannot move them.
struct Stubborn;

impl Boundary<f64, 2> for Stubborn {
    fn impose(&mut self, _t: f64, _x: &[Vector<f64, 2>], _n: usize, _prim: &mut Primitives<f64, 2>) {}
}

#[test]
fn a_split_beside_ghosts_inserts_before_them_and_moves_their_indices() {
    use sph_boundaries::{OpenBoundaries, OpenKind, OpenZone};
    // An 8 x 8 slot between erodible walls at y = -1 and 1 with a column of inlet ghosts
    // at x < 0.
    let (ny, dx) = (8, 0.25);
    let mut x = cartesian(Vector([0.0, -1.0]), [8, ny], dx);
    let n_active = x.len();
    x.extend(cartesian(Vector([-dx, -1.0]), [1, ny], dx));
    let n = x.len();
    let mut walls = segment(Vector([-dx, -1.0]), Vector([2.0, -1.0]), dx, Vector([0.0, -1.0]));
    let bottom = walls.len();
    walls.extend(&segment(Vector([-dx, 1.0]), Vector([2.0, 1.0]), dx, Vector([0.0, 1.0])));
    let domain = Domain::open(Vector([-1.0, -3.0]), Vector([3.0, 3.0]));
    let u: Vec<Vector<f64, 2>> = x.iter().map(|p| Vector([1.0 - p[1] * p[1], 0.1])).collect();
    let mut s = State::from_primitive(x.clone(), vec![dx * dx; n], &vec![1.0; n], &u);
    let law: Arc<dyn ErosionLaw<f64>> = Arc::new(ExcessShear {
        coefficient: 0.1,
        critical_stress: 0.0,
    });
    let h = vec![1.5 * dx; n];
    let mut op = SphAle::builder(Tait::new(1.0, 10.0), domain, h.clone())
        .frame(Ale::default())
        .mu(1.0)
        .ghosts(n_active)
        .walls(walls.clone())
        .build()
        .with_erodible_walls(vec![
            ErodibleWalls::plane(1..bottom, 1.6, law.clone()),
            ErodibleWalls::plane(bottom + 1..walls.len(), 1.6, law),
        ])
        .unwrap();
    op.erosion_start(&mut s);
    let ghosts: Vec<usize> = (n_active..n).collect();
    let zone = OpenZone::new::<WendlandC4>(
        OpenKind::Pressure {
            pressure: 0.0,
            relaxation: 1.0,
        },
        Vector([0.0, 0.0]),
        Vector([-1.0, 0.0]),
        ghosts.clone(),
        &x,
        &h,
        n_active,
    )
    .unwrap();
    let mut bc = OpenBoundaries { zones: vec![zone] };
    // The first call takes the reference volumes and splits nothing; then particle 2 (next
    // to the lower wall) and particle 60 (next to the upper) have grown to twice their
    // volume, with their mass, momentum and some soil.
    assert_eq!(op.split_particles(&mut s, 1.6, &mut bc).unwrap(), 0);
    for i in [2, 60] {
        s.vol[i] *= 2.0;
        s.mass[i] *= 2.0;
        s.mom[i] = s.mom[i] * 2.0;
        s.soil[i] = 0.125;
    }
    let totals = |s: &State<f64, 2>, m: usize| {
        let sum = |v: &[f64]| v[..m].iter().sum::<f64>();
        let mom = s.mom[..m].iter().fold(Vector::<f64, 2>::zero(), |a, &b| a + b);
        (sum(&s.vol), sum(&s.mass), mom, sum(&s.soil))
    };
    let before = totals(&s, n_active);
    let ghost_states: Vec<_> = ghosts.iter().map(|&g| (s.x[g], s.mass[g], s.vol[g])).collect();
    // A boundary that cannot follow: an error, and nothing split.
    let mut stubborn = op.clone();
    let mut t = s.clone();
    let e = stubborn.split_particles(&mut t, 1.6, &mut Stubborn).unwrap_err();
    assert!(
        matches!(e, ErosionError::Boundary(_)) && e.to_string().contains("cannot follow"),
        "{e}"
    );
    assert_eq!((t.len(), stubborn.n_active), (n, n_active));
    // The open boundaries follow: two new particles at n_active, the ghosts after them.
    assert_eq!(op.split_particles(&mut s, 1.6, &mut bc).unwrap(), 2);
    assert_eq!((s.len(), op.len(), op.n_active), (n + 2, n + 2, n_active + 2));
    assert_eq!(bc.zones[0].ghosts, (n_active + 2..n + 2).collect::<Vec<_>>());
    for (k, &g) in bc.zones[0].ghosts.iter().enumerate() {
        assert_eq!((s.x[g], s.mass[g], s.vol[g]), ghost_states[k]);
    }
    // Exact halves: volume, mass, momentum and soil conserved (to the bit but for the order
    // of the sums), every half inside the walls.
    let after = totals(&s, n_active + 2);
    assert_eq!((after.0, after.1, after.3), (before.0, before.1, before.3));
    assert!((after.2 - before.2).norm() < 1e-14 * before.2.norm());
    assert!(s.x[..n_active + 2].iter().all(|p| p[1] > -1.0 && p[1] < 1.0));
    assert_eq!((s.vol[n_active], s.soil[n_active]), (dx * dx, 0.0625));
    // The operator evaluates on the new set, with its ghosts.
    let mut ds = State::zeros(0);
    op.rhs(0.0, &s, &mut bc, &mut ds);
    assert!(ds.mass.iter().chain(&ds.vol).all(|v| v.is_finite()));
    assert!(ds.mass[n_active + 2..].iter().all(|&v| v == 0.0));
}

#[test]
fn a_chain_turns_its_normals_with_the_wall_and_recedes_along_them() {
    // The periodic slot's lower wall as a chain, its depths a smooth bump: each element's
    // normal is perpendicular to the segment between its neighbours (across the periodic
    // seam at the ends), its area half that segment's length, and its depth grows at the
    // recession rate over the cosine between its normals.
    let sim = slot(8, 1.0, 0.5, 0.0, Ale::default()).unwrap();
    let law = sim.op.erodible_walls()[0].law.clone();
    let bottom = sim.op.erodible_walls()[0].elements.clone();
    let top = sim.op.erodible_walls()[1].elements.clone();
    let mut op = sim
        .op
        .clone()
        .with_erodible_walls(vec![
            ErodibleWalls::plane(bottom.clone(), 1.6, law.clone()).as_chain(),
            ErodibleWalls::plane(top.clone(), 1.6, law),
        ])
        .unwrap();
    let mut s = sim.state.clone();
    op.erosion_start(&mut s);
    let lx = 2.0;
    for k in bottom.clone() {
        let x = op.walls.x[k][0];
        s.erosion[k] = 0.1 * (1.0 - (2.0 * std::f64::consts::PI * x / lx).cos());
    }
    let mut ds = State::zeros(0);
    op.rhs(0.0, &s, &mut (), &mut ds);
    let (w, n) = (&op.walls, bottom.len());
    for k in bottom.clone() {
        let (prev, next) = ((k + n - 1) % n, (k + 1) % n);
        let t = op.domain.delta(&w.x[next], &w.x[prev]);
        assert!(w.normal[k].dot(&t).abs() < 1e-12, "element {k}");
        assert!((w.normal[k].norm() - 1.0).abs() < 1e-12 && w.normal[k][1] < 0.0);
        assert!((w.area[k] - 0.5 * t.norm()).abs() < 1e-12);
    }
    // The bump's flanks tilt the normals, symmetrically about its top (between elements 3
    // and 4, at x = 1).
    assert!(
        w.normal[bottom.start + 2][0].abs() > 0.1,
        "{:?}",
        w.normal[bottom.start + 2]
    );
    for k in 0..n {
        assert!((w.normal[k][0] + w.normal[n - 1 - k][0]).abs() < 1e-12, "element {k}");
    }
    let (_, rate) = op.erosion_rates();
    for (j, k) in bottom.clone().enumerate() {
        let cos = -w.normal[k][1];
        assert!(
            (ds.erosion[j] * cos - rate[j]).abs() < 1e-12 * rate[j].abs().max(1.0),
            "element {k}"
        );
    }
    // The upper wall, no chain, keeps its normals; a chain in 3D is refused.
    assert!(top.clone().all(|k| w.normal[k] == Vector([0.0, 1.0])));
    assert!(ErosionError::Chain(3).to_string().contains("2D wall"));
}
