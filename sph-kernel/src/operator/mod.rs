//! The SPH-ALE semi-discrete operator (the paper's equation 1, Vila 1999):
//!
//! ```text
//! d(w_i)/dt       = w_i sum_j w_j (v0_j - v0_i) . A_ij
//! d(w_i rho_i)/dt = -w_i sum_j w_j 2 rho_E (v_E - v0_ij) . A_ij
//! d(w_i rho_i v_i)/dt = -w_i sum_j w_j 2 [rho_E v_E (v_E - v0_ij) + p_E I] . A_ij
//!                       + w_i sum_j w_j V_ij  + w_i sum_k V_ik  + w_i rho_i g
//! ```
//! with `A_ij = grad_i W_ij` for fluid neighbours (corrected by the renormalisation matrices
//! `(B_i + B_j)/2` when enabled) and `A_ik = s_k W_ik n_k` for wall elements, corrected once
//! per neighbour build so that `sum_j w_j A_ij + sum_k A_ik = 0` exactly (zero-order
//! consistency next to walls). `(rho_E, v_E, p_E)` solves the Riemann problem between the
//! MUSCL-reconstructed states at the pair midpoint.

use crate::{
    Bodies, Domain, Eos, FaceGradient, Isa, Kernel, Limiter, LowDissipation, Matrix, Primitives, Real, RiemannSolver,
    Tait, VanLeer, Vector, Viscosity, Walls, WendlandC4,
};
use alloc::vec::Vec;

// One file per part: the frames and the plug-in traits (`hooks`), the neighbour build and its
// geometric closure, one evaluation (`rhs`) with its gradient pass, pair fluxes and wall terms,
// the transport velocity of a shifting frame, the moving frames' Verlet list, the stable time
// step, and the run-time choice of instruction set (`dispatch`).
mod build;
mod builder;
mod closure;
mod dispatch;
mod erosion;
mod fluxes;
mod frame;
mod free;
mod gradients;
mod halo;
mod hooks;
mod motion;
mod refine;
mod rhs;
mod shares;
mod sharing;
mod shifting;
mod timestep;
mod verlet;
mod walls;

pub use build::{Incidence, Pairs, WallPairs};
pub use builder::SphAleBuilder;
pub use closure::ClosureStats;
pub use fluxes::PairFlux;
pub use frame::{Ale, AreaClosure, Carried, Eulerian, Frame, Lagrangian, OpenBand, Shifting, WallBand, WallSweep};
pub use halo::Halo;
pub use hooks::{words, words_mut, Boundary, Executor, Plain, Serial, Stage, StageTimer};
use motion::Carrier;
pub use motion::{Driver, Motion, MovingWalls, Oscillation, Pose, Translation};
pub use sharing::SharingStats;
pub use timestep::BODY_RELAXATION;
pub use verlet::{VerletList, DEFAULT_SKIN};
pub use walls::WallLoad;

/// Physical and numerical settings of the operator that are not model types.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Config<T, const D: usize> {
    /// Dynamic viscosity `mu` (Pa s), ignored by [`crate::Inviscid`].
    pub mu: T,
    /// Body acceleration `g` (m/s^2).
    pub gravity: Vector<T, D>,
    /// Renormalise kernel gradients with `(B_i + B_j)/2` (first-order consistent fluxes).
    pub kernel_correction: bool,
    /// Correct wall weights so that a uniform state gives a zero right-hand side next to walls.
    pub wall_consistency: bool,
    /// Close the fluid areas away from walls (`sum_j w_j A_ij = 0` wherever the particle
    /// arrangement is not symmetric, e.g. where the spacing changes) with an antisymmetric
    /// correction, keeping exact conservation. Costs nothing on uniform lattices, where there
    /// is nothing to close.
    pub closure: bool,
    /// Measure the particle-wall distance of the two-point wall shear to the tangent plane of
    /// the nearest element of the same wall (normals within 45 degrees) instead of each
    /// element's own plane. The same on flat walls; on a curved wall an element's own plane
    /// lies off the surface by about `s^2 / (2 R)` at a distance `s` along it, which misjudges
    /// the shear across the support (a pipe's body-forced profile: 1.75 % off at 12 particles
    /// across, 0.75 % with this). Off by default, which keeps the established results of the
    /// curved bodies (the cylinder cases) bit for bit.
    pub nearest_wall_plane: bool,
    /// Take the velocity across the pair axis at the interface as the mean of the two
    /// reconstructed states instead of the upwind one (the contact's upwinding). The upwind
    /// choice damps the shear across each pair by `|u_E|` times the jump the reconstruction
    /// leaves; where the limiter clips (an extremum of the velocity, a channel's centreline)
    /// that jump is first order and the damping acts as a viscosity of order `U dx`, which
    /// blunts a laminar profile at Re 100 (a pipe's shape error at 8 particles across: 4.8 %
    /// upwind, 0.55 % central). No dissipation is then left on shear waves but the physical
    /// viscosity's: for resolved viscous flows (the sphere's body-fitted shells at D/12 and
    /// Re 100 go unstable with it). Off by default, which keeps the established results bit for
    /// bit.
    pub central_tangential: bool,
    /// With [`Config::wall_consistency`], share each particle's corrected wall areas among its
    /// elements so that a uniform pressure also puts on every element the force of its own area
    /// vector `s_k n_k` (the smallest change that keeps each particle's sum; a conjugate-gradient
    /// solve over the elements at each build). Without it the body's pressure force under a
    /// varying pressure is not the surface integral of the wall pressures: on a sphere at 12
    /// particles across, an element's unit-pressure force misses `s_k n_k` by up to 60 %, and
    /// a linear pressure's force on a circle at D/20 misses its buoyancy by 1.2 % (4e-7 with
    /// this). The drag of the sphere and of the Re 40 cylinder moves by less than 0.1 % with
    /// it. Off by default, which keeps the established results bit for bit.
    pub wall_sharing: bool,
    /// Let a wall pair's acoustic response (the half-Riemann problem's pressure beyond the
    /// pressure at rest, `p_E - p_0`) act along the element's normal on the part of the
    /// corrected area `A_ik . n_k` that points out of the fluid, and not at all where it points
    /// into it. The consistency correction gives some wall pairs areas that point into the
    /// fluid (the second and third rows beside a flat wall on a square lattice at `h = 1.5 dx`;
    /// more on the disordered sets of the ALE frame); there the response to a particle moving towards the wall pulls
    /// it further in, and the wall does work on the fluid. With this the response is
    /// dissipative for every pair (`v_i . dF <= 0`). The pressure at rest acts on the whole
    /// area as before, so a uniform state stays uniform. Off by default, which keeps the
    /// established results bit for bit.
    pub dissipative_walls: bool,
}

impl<T: Real, const D: usize> Default for Config<T, D> {
    fn default() -> Self {
        Config {
            mu: T::zero(),
            gravity: Vector::zero(),
            kernel_correction: true,
            wall_consistency: true,
            closure: true,
            nearest_wall_plane: false,
            central_tangential: false,
            wall_sharing: false,
            dissipative_walls: false,
        }
    }
}

/// The SPH-ALE right-hand side for one choice of kernel `K`, equation of state `E`, Riemann
/// solver `R`, limiter `L`, viscosity `V` and frame `F`, in `D` dimensions over `T`. The
/// defaults of the type parameters are the recommended models, those of [`SphAle::builder`].
#[derive(Clone, Debug)]
pub struct SphAle<
    T: Real,
    const D: usize,
    K = WendlandC4,
    E = Tait<T>,
    R = LowDissipation,
    L = VanLeer,
    V = FaceGradient,
    F = Eulerian,
> {
    /// Kernel.
    pub kernel: K,
    /// Equation of state.
    pub eos: E,
    /// Riemann solver.
    pub riemann: R,
    /// Slope limiter.
    pub limiter: L,
    /// Viscous model.
    pub viscosity: V,
    /// Frame.
    pub frame: F,
    /// Settings.
    pub config: Config<T, D>,
    /// The box and its periodic axes.
    pub domain: Domain<T, D>,
    /// Smoothing length of each particle.
    pub h: Vec<T>,
    /// Particles `0..n_active` evolve; the rest are ghosts whose state a [`Boundary`] imposes.
    pub n_active: usize,
    /// Wall boundary elements.
    pub walls: Walls<T, D>,
    /// Sets of wall elements that move as rigid bodies, placed at each evaluation's time
    /// ([`SphAle::with_moving_walls`]).
    pub moving_walls: Vec<MovingWalls<T, D>>,
    /// The free rigid bodies, whose coordinates are the state's [`State::body`](crate::State)
    /// ([`SphAle::with_free_bodies`]).
    pub bodies: Option<Bodies<T, D>>,
    /// Which free body owns each wall element (`u32::MAX`: none).
    wall_body: Vec<u32>,
    /// The erodible walls ([`SphAle::with_erodible_walls`]).
    erosion: Option<erosion::Erosion<T, D>>,
    /// Each particle's reference volume for [`SphAle::split_particles`] (empty until its first
    /// call).
    reference_volume: Vec<T>,
    /// The carried frame's motion ([`SphAle::with_carrier`]).
    carrier: Option<Carrier<T, D>>,
    /// The carrier's velocity `V` at the last evaluation (zero without one).
    carrier_velocity: Vector<T, D>,
    /// Scratch of the carried frame's boundary call: the window's positions and the active
    /// particles' velocities.
    window: (Vec<Vector<T, D>>, Vec<Vector<T, D>>),
    /// Fluid pair geometry.
    pub pairs: Pairs<T, D>,
    /// Particle-wall geometry.
    pub wall_pairs: WallPairs<T, D>,
    /// Gradient renormalisation matrices `B_i`.
    pub b: Vec<Matrix<T, D>>,
    /// Primitive variables of the last evaluation.
    pub prim: Primitives<T, D>,
    /// Pair incidence per particle.
    pub incidence: Incidence,
    /// What the geometric closure of the last build did.
    pub closure_stats: ClosureStats,
    /// What the wall sharing of the last build did ([`Config::wall_sharing`]).
    pub sharing_stats: SharingStats,
    /// The closure's solution `l` of the last build (one vector per particle), from which a
    /// tracked closure ([`AreaClosure::Tracked`]) starts the next.
    closure_l: Vec<Vector<T, D>>,
    /// The moving frames' neighbour list: its skin and how often it was searched (unused in
    /// the Eulerian frame, which searches once, in [`SphAle::build`]).
    pub verlet: VerletList<T, D>,
    isa: Isa,
    built: bool,
    pair_flux: Vec<PairFlux<T, D>>,
    /// The first pair of each process's share when a distributed executor left `pair_flux`
    /// holding only this process's share (empty when it holds every pair's flux).
    pair_flux_shares: Vec<usize>,
    /// Whether a distributed executor keeps only this process's particles and its halo current.
    halo: halo::HaloState,
    deriv: Vec<PairFlux<T, D>>,
    grad_buf: Vec<gradients::Gradients<T, D>>,
    /// Per incidence item of particle `i` and pair `q` with other particle `o`: the signed,
    /// volume-weighted kernel gradient `+-w_o grad W_q` of the gradient pass.
    grad_w: Vec<Vector<T, D>>,
    /// Transport velocities `v0` of the last evaluation (filled only in a shifting frame).
    transport: Vec<Vector<T, D>>,
    /// The ghosts' cell list and positions for the open band of a shifting frame (built at the
    /// first evaluation that needs it).
    ghost_cells: Option<(crate::CellList<T, D>, Vec<Vector<T, D>>)>,
    /// The open band's weight of each active particle at the last evaluation (empty without
    /// ghosts), for the volume balance.
    open_weights: Vec<T>,
    /// The volume exchange's speed scale `kappa U` of the last evaluation (shifting frames).
    exchange_scale: T,
    /// Each particle's volume over `h^D`, `a_i`, of the last evaluation (shifting frames).
    scaled_volume: Vec<T>,
}

impl<T, const D: usize, K, E, R, L, V, F> SphAle<T, D, K, E, R, L, V, F>
where
    T: Real,
    K: Kernel,
    E: Eos<T>,
    R: RiemannSolver<T>,
    L: Limiter,
    V: Viscosity<T, D>,
    F: Frame,
{
    /// Assembles the operator from every model and setting at once. `h` gives each particle's
    /// smoothing length; all particles are active until [`SphAle::with_ghosts`] says otherwise.
    /// [`SphAle::builder`] does the same with the recommended models as defaults and a setter
    /// per part.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        kernel: K,
        eos: E,
        riemann: R,
        limiter: L,
        viscosity: V,
        frame: F,
        config: Config<T, D>,
        domain: Domain<T, D>,
        h: Vec<T>,
    ) -> Self {
        let n = h.len();
        SphAle {
            kernel,
            eos,
            riemann,
            limiter,
            viscosity,
            frame,
            config,
            domain,
            h,
            n_active: n,
            walls: Walls::none(),
            moving_walls: Vec::new(),
            bodies: None,
            wall_body: Vec::new(),
            erosion: None,
            reference_volume: Vec::new(),
            carrier: None,
            carrier_velocity: Vector::zero(),
            window: (Vec::new(), Vec::new()),
            pairs: Pairs::default(),
            wall_pairs: WallPairs::default(),
            b: Vec::new(),
            prim: Primitives::with_len(n),
            incidence: Incidence::default(),
            closure_stats: ClosureStats::default(),
            sharing_stats: SharingStats::default(),
            closure_l: Vec::new(),
            verlet: VerletList::default(),
            isa: Isa::detect(),
            built: false,
            pair_flux: Vec::new(),
            pair_flux_shares: Vec::new(),
            halo: halo::HaloState::Unknown,
            deriv: Vec::new(),
            grad_buf: Vec::new(),
            grad_w: Vec::new(),
            transport: Vec::new(),
            ghost_cells: None,
            open_weights: Vec::new(),
            exchange_scale: T::zero(),
            scaled_volume: Vec::new(),
        }
    }

    /// Marks particles `n_active..` as ghosts (their state is imposed by a [`Boundary`]).
    pub fn with_ghosts(mut self, n_active: usize) -> Self {
        assert!(n_active <= self.h.len(), "n_active exceeds the particle count");
        self.n_active = n_active;
        self
    }

    /// Runs the hot loops' copy compiled for `isa` where this CPU supports it, else the
    /// baseline copy ([`SphAle::new`] picks [`Isa::detect`]). The results do not depend on it.
    pub fn with_isa(mut self, isa: Isa) -> Self {
        self.isa = if isa.supported() { isa } else { Isa::Baseline };
        self
    }

    /// The instruction set the hot loops run with.
    pub fn isa(&self) -> Isa {
        self.isa
    }

    /// Sets the Verlet skin of a moving frame's neighbour list, in kernel support radii
    /// (default [`DEFAULT_SKIN`]; 0 searches at every evaluation). The results do not depend
    /// on it: only how often the list is searched does.
    pub fn with_skin(mut self, skin: f64) -> Self {
        self.verlet.skin = skin;
        self.verlet.invalidate();
        self
    }

    /// Adds wall boundary elements (with a carrier, where they are at `t = 0`).
    pub fn with_walls(mut self, walls: Walls<T, D>) -> Self {
        self.walls = walls;
        self.built = false;
        if let Some(c) = self.carrier.as_mut() {
            c.restart_walls(&self.walls);
            self.carry(T::zero());
        }
        self
    }

    /// Whether the gradient pass runs: the limiter reconstructs or the viscous model reads
    /// velocity gradients. A constant for models that are one type each.
    #[inline]
    pub fn needs_gradients(&self) -> bool {
        self.limiter.active() || self.viscosity.needs_gradient()
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.h.len()
    }

    /// True when there are no particles.
    pub fn is_empty(&self) -> bool {
        self.h.is_empty()
    }

    /// Number of fluid pairs in the current neighbour build.
    pub fn pair_count(&self) -> usize {
        self.pairs.i.len()
    }

    /// Whether the pair geometry has been built (by [`SphAle::build`] or the first
    /// evaluation) and not invalidated since.
    pub fn is_built(&self) -> bool {
        self.built
    }

    /// The mass flux of pair `q` at the last evaluation: what its first particle
    /// ([`Pairs::i`]) loses to its second per unit time (`None` before the first evaluation,
    /// or for `q` beyond the pairs). Under a distributed executor, after
    /// [`SphAle::complete_pair_fluxes`]: it panics before.
    pub fn pair_mass_flux(&self, q: usize) -> Option<T> {
        self.assert_pair_fluxes_complete();
        self.pair_flux.get(q).map(|f| f.mass)
    }

    /// The mass per unit time that the pair fluxes of the last evaluation carry across the
    /// plane `x[axis] = at`, in the direction of increasing `x[axis]`: the sum over the pairs
    /// whose particles lie on either side of it (by their minimum-image separation) of the
    /// flux from the lower side to the upper. Mass is exchanged between particles only
    /// through pairs and the walls carry none, so in a steady flow through a duct this is the
    /// same at every section and equals what enters: the mass flow rate of the discrete
    /// equations. For a given velocity field it is a quadrature like any other (a pipe's
    /// parabola carried exactly at the particles of a ring lattice gives 2.6 % more than its
    /// flow rate at 12 particles across, 0.7 % at 24). Zero before the first evaluation.
    /// Under a distributed executor, after [`SphAle::complete_pair_fluxes`]: it panics before.
    pub fn mass_flux_through(&self, x: &[Vector<T, D>], axis: usize, at: T) -> T {
        self.assert_pair_fluxes_complete();
        let p = &self.pairs;
        let mut total = T::zero();
        for (q, f) in self.pair_flux.iter().enumerate().take(p.i.len()) {
            let xi = x[p.i[q] as usize][axis];
            let xj = xi - p.xij[q][axis];
            if xi < at && xj >= at {
                total += f.mass;
            } else if xj < at && xi >= at {
                total -= f.mass;
            }
        }
        total
    }
}
