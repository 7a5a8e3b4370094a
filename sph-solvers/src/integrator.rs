//! Explicit integrators behind one [`Integrator`] trait, over any [`OdeSystem`]: Runge-Kutta
//! schemes, and the third-order Adams-Bashforth scheme, which needs one evaluation per step and
//! keeps its history in the [`Workspace`]. [`Scheme`](crate::Scheme) picks one of them at run
//! time.

use sph_kernel::Real;

/// A system `dy/dt = f(t, y)` with the linear algebra the integrators need.
pub trait OdeSystem<T: Real> {
    /// The state vector.
    type State: Clone;
    /// Evaluates `dy = f(t, y)`.
    fn rhs(&mut self, t: T, y: &Self::State, dy: &mut Self::State);
    /// `y += a x`.
    fn axpy(&self, y: &mut Self::State, a: T, x: &Self::State);
    /// `y = a y + b x`.
    fn lincomb(&self, y: &mut Self::State, a: T, b: T, x: &Self::State);
}

/// Scratch states of a scheme and, for a multistep scheme, its history: the derivatives and
/// step sizes of the last steps, valid while the steps follow each other in time.
///
/// A multistep scheme restarts (with Runge-Kutta steps) on an empty history, or when a step does
/// not begin where the last one ended (beyond a millionth of the step: rounding is tolerated).
/// Call [`Workspace::reset`] after changing the state by hand between steps: the history cannot
/// see that.
#[derive(Clone, Debug)]
pub struct Workspace<T, St> {
    states: Vec<St>,
    /// Past step sizes, the latest first.
    steps: [T; 2],
    /// How many past steps the history holds.
    depth: usize,
    /// Where the last step ended.
    t_last: T,
}

impl<T: Real, St> Default for Workspace<T, St> {
    fn default() -> Self {
        Workspace {
            states: Vec::new(),
            steps: [T::zero(); 2],
            depth: 0,
            t_last: T::zero(),
        }
    }
}

impl<T: Real, St: Clone> Workspace<T, St> {
    /// An empty workspace (the schemes fill it on first use).
    pub fn new() -> Self {
        Self::default()
    }

    /// Forgets the history: the next multistep step restarts.
    pub fn reset(&mut self) {
        self.depth = 0;
    }

    /// How many past steps the history holds (0 after a Runge-Kutta step or a reset).
    pub fn depth(&self) -> usize {
        self.depth
    }

    /// Everything the workspace holds: its states (scratch and history), the past step sizes
    /// (the latest first), the history's depth and where the last step ended. With
    /// [`Workspace::from_parts`], what a checkpoint stores so that a multistep scheme goes on
    /// after a resume exactly as it would have.
    pub fn parts(&self) -> (&[St], [T; 2], usize, T) {
        (&self.states, self.steps, self.depth, self.t_last)
    }

    /// Every state the workspace holds, to write (a distributed run brings them up to date).
    pub(crate) fn states_mut(&mut self) -> &mut [St] {
        &mut self.states
    }

    /// A workspace from what [`Workspace::parts`] returned.
    pub fn from_parts(states: Vec<St>, steps: [T; 2], depth: usize, t_last: T) -> Self {
        Workspace {
            states,
            steps,
            depth,
            t_last,
        }
    }

    /// At least `n` scratch states shaped like `y`.
    fn scratch(&mut self, y: &St, n: usize) -> &mut [St] {
        while self.states.len() < n {
            self.states.push(y.clone());
        }
        &mut self.states[..n]
    }
}

/// One explicit time-stepping scheme.
pub trait Integrator<T: Real>: Copy + Default + Send + Sync {
    /// Short name for reports.
    fn name(&self) -> &'static str;
    /// Right-hand-side evaluations per step (after the start, for a multistep scheme).
    fn stages(&self) -> usize;
    /// Formal order of accuracy.
    fn order(&self) -> usize;
    /// The fraction of the operator's viscous step limit at which the scheme is stable: 1 for
    /// schemes whose stability region reaches `-2` on the negative real axis or further (the
    /// limit of `SphAle::stable_dt` was set for those), less for the others.
    fn viscous_dt_scale(&self) -> f64 {
        1.0
    }
    /// The smallest acoustic CFL number at which the scheme was measured stable with the
    /// toolkit's models, over the periodic lattice and the Poiseuille channel of the book's
    /// Stability chapter (`sph stability`, `sph stress`); `None` where it was not measured. A
    /// run that blows up above it says so ([`crate::BlowUp::cfl`]).
    fn measured_stable_cfl(&self) -> Option<f64> {
        None
    }
    /// Advances `y` from `t` to `t + dt`. `ws` holds the scheme's scratch states and history.
    fn step<S: OdeSystem<T>>(&self, sys: &mut S, t: T, dt: T, y: &mut S::State, ws: &mut Workspace<T, S::State>);
}

/// Forward Euler (first order; for tests and stability studies only).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Euler;

impl<T: Real> Integrator<T> for Euler {
    /// 0.120 on the lattice with van Leer, 0.121 unlimited (book: Stability).
    fn measured_stable_cfl(&self) -> Option<f64> {
        Some(0.12)
    }
    fn name(&self) -> &'static str {
        "euler"
    }
    fn stages(&self) -> usize {
        1
    }
    fn order(&self) -> usize {
        1
    }
    fn step<S: OdeSystem<T>>(&self, sys: &mut S, t: T, dt: T, y: &mut S::State, ws: &mut Workspace<T, S::State>) {
        ws.reset();
        let k = &mut ws.scratch(y, 1)[0];
        sys.rhs(t, y, k);
        sys.axpy(y, dt, k);
    }
}

/// Heun's method (SSP-RK2): `y1 = y + dt f(y)`, `y+ = (y + y1 + dt f(y1)) / 2`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Heun;

impl<T: Real> Integrator<T> for Heun {
    /// 0.709 on the lattice, unlimited (book: Stability).
    fn measured_stable_cfl(&self) -> Option<f64> {
        Some(0.70)
    }
    fn name(&self) -> &'static str {
        "heun"
    }
    fn stages(&self) -> usize {
        2
    }
    fn order(&self) -> usize {
        2
    }
    fn step<S: OdeSystem<T>>(&self, sys: &mut S, t: T, dt: T, y: &mut S::State, ws: &mut Workspace<T, S::State>) {
        ws.reset();
        let [k, y1] = ws.scratch(y, 2) else { unreachable!() };
        sys.rhs(t, y, k);
        y1.clone_from(y);
        sys.axpy(y1, dt, k);
        sys.rhs(t + dt, y1, k);
        sys.axpy(y1, dt, k);
        let half = T::lit(0.5);
        sys.lincomb(y, half, half, y1);
    }
}

/// Strong-stability-preserving RK3 of Shu & Osher (1988).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SspRk3;

impl<T: Real> Integrator<T> for SspRk3 {
    /// 0.891 on the lattice, unlimited (book: Stability).
    fn measured_stable_cfl(&self) -> Option<f64> {
        Some(0.89)
    }
    fn name(&self) -> &'static str {
        "ssp-rk3"
    }
    fn stages(&self) -> usize {
        3
    }
    fn order(&self) -> usize {
        3
    }
    fn step<S: OdeSystem<T>>(&self, sys: &mut S, t: T, dt: T, y: &mut S::State, ws: &mut Workspace<T, S::State>) {
        ws.reset();
        let [k, u] = ws.scratch(y, 2) else { unreachable!() };
        sys.rhs(t, y, k);
        ssp_rk3_from(sys, t, dt, y, k, u);
    }
}

/// The rest of an SSP-RK3 step once `k = f(t, y)` is known (`k` and `u` are then scratch).
fn ssp_rk3_from<T: Real, S: OdeSystem<T>>(
    sys: &mut S,
    t: T,
    dt: T,
    y: &mut S::State,
    k: &mut S::State,
    u: &mut S::State,
) {
    // u1 = y + dt f(y)
    u.clone_from(y);
    sys.axpy(u, dt, k);
    // u2 = 3/4 y + 1/4 (u1 + dt f(u1))
    sys.rhs(t + dt, u, k);
    sys.axpy(u, dt, k);
    sys.lincomb(u, T::lit(0.25), T::lit(0.75), y);
    // y+ = 1/3 y + 2/3 (u2 + dt f(u2))
    sys.rhs(t + T::lit(0.5) * dt, u, k);
    sys.axpy(u, dt, k);
    sys.lincomb(y, T::lit(1.0 / 3.0), T::lit(2.0 / 3.0), u);
}

/// The classical fourth-order Runge-Kutta method.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Rk4;

impl<T: Real> Integrator<T> for Rk4 {
    /// 0.984 on the lattice, unlimited (book: Stability).
    fn measured_stable_cfl(&self) -> Option<f64> {
        Some(0.98)
    }
    fn name(&self) -> &'static str {
        "rk4"
    }
    fn stages(&self) -> usize {
        4
    }
    fn order(&self) -> usize {
        4
    }
    fn step<S: OdeSystem<T>>(&self, sys: &mut S, t: T, dt: T, y: &mut S::State, ws: &mut Workspace<T, S::State>) {
        ws.reset();
        let half = T::lit(0.5);
        let [k, acc, tmp] = ws.scratch(y, 3) else {
            unreachable!()
        };
        // k1
        sys.rhs(t, y, k);
        acc.clone_from(y);
        sys.axpy(acc, dt / T::lit(6.0), k);
        tmp.clone_from(y);
        sys.axpy(tmp, half * dt, k);
        // k2
        sys.rhs(t + half * dt, tmp, k);
        sys.axpy(acc, dt / T::lit(3.0), k);
        tmp.clone_from(y);
        sys.axpy(tmp, half * dt, k);
        // k3
        sys.rhs(t + half * dt, tmp, k);
        sys.axpy(acc, dt / T::lit(3.0), k);
        tmp.clone_from(y);
        sys.axpy(tmp, dt, k);
        // k4
        sys.rhs(t + dt, tmp, k);
        sys.axpy(acc, dt / T::lit(6.0), k);
        y.clone_from(acc);
    }
}

/// The third-order Adams-Bashforth scheme with variable steps: one evaluation per step.
///
/// `y+ = y + b0 f(t, y) + b1 f_-1 + b2 f_-2` integrates the quadratic through the last three
/// derivatives over the step, with the weights of the actual step sizes. It starts with two
/// SSP-RK3 steps, whose first stages become its history, and restarts so whenever the history is
/// empty or broken (see [`Workspace`]).
///
/// Its stability region reaches `0.72 i` on the imaginary axis and `-6/11` on the real one,
/// against `1.73 i` and `-2.51` for SSP-RK3, so its stable step is smaller; per evaluation it
/// goes further on waves (0.72 against 0.58) and less far on diffusion. It is not strong-stability
/// preserving.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Ab3;

impl Ab3 {
    /// The weights `(b0, b1, b2)` (in time units) for the step `h` after steps `h1` and `h2`.
    pub fn weights<T: Real>(h: T, h1: T, h2: T) -> (T, T, T) {
        let (two, three) = (T::lit(2.0), T::lit(3.0));
        let h2_ = h * h / two;
        let h3 = h * h * h / three;
        let b0 = (h3 + (two * h1 + h2) * h2_ + h1 * (h1 + h2) * h) / (h1 * (h1 + h2));
        let b1 = -(h3 + (h1 + h2) * h2_) / (h1 * h2);
        let b2 = (h3 + h1 * h2_) / (h2 * (h1 + h2));
        (b0, b1, b2)
    }
}

impl<T: Real> Integrator<T> for Ab3 {
    /// 0.194 on the lattice, unlimited (book: Stability).
    fn measured_stable_cfl(&self) -> Option<f64> {
        Some(0.19)
    }
    fn name(&self) -> &'static str {
        "ab3"
    }
    fn stages(&self) -> usize {
        1
    }
    fn order(&self) -> usize {
        3
    }
    /// The real-axis reach `6/11` against `2`.
    fn viscous_dt_scale(&self) -> f64 {
        3.0 / 11.0
    }
    fn step<S: OdeSystem<T>>(&self, sys: &mut S, t: T, dt: T, y: &mut S::State, ws: &mut Workspace<T, S::State>) {
        // A step that does not start where the last one ended (beyond rounding) restarts.
        if ws.depth > 0 && (t - ws.t_last).abs() > T::lit(1e-6) * dt {
            ws.depth = 0;
        }
        let depth = ws.depth;
        let [h1, h2] = ws.steps;
        // Slots 0-2 hold f(t, y), f_-1 and f_-2; 3 and 4 are the start's scratch.
        let slots = ws.scratch(y, 5);
        let (hist, rest) = slots.split_at_mut(3);
        sys.rhs(t, y, &mut hist[0]);
        if depth < 2 {
            let [k, u] = rest else { unreachable!() };
            k.clone_from(&hist[0]);
            ssp_rk3_from(sys, t, dt, y, k, u);
        } else {
            let (b0, b1, b2) = Ab3::weights(dt, h1, h2);
            sys.axpy(y, b0, &hist[0]);
            sys.axpy(y, b1, &hist[1]);
            sys.axpy(y, b2, &hist[2]);
        }
        // f(t, y) becomes f_-1, f_-1 becomes f_-2, and f_-2's storage is reused.
        hist.rotate_right(1);
        ws.steps = [dt, h1];
        ws.depth = (depth + 1).min(2);
        ws.t_last = t + dt;
    }
}

/// Scalar or vector ODEs over `Vec<T>` (for tests of the integrators themselves).
pub struct FnSystem<F>(pub F);

impl<T: Real, F: FnMut(T, &[T], &mut [T])> OdeSystem<T> for FnSystem<F> {
    type State = Vec<T>;
    fn rhs(&mut self, t: T, y: &Vec<T>, dy: &mut Vec<T>) {
        dy.resize(y.len(), T::zero());
        (self.0)(t, y, dy)
    }
    fn axpy(&self, y: &mut Vec<T>, a: T, x: &Vec<T>) {
        for (yi, xi) in y.iter_mut().zip(x) {
            *yi += a * *xi;
        }
    }
    fn lincomb(&self, y: &mut Vec<T>, a: T, b: T, x: &Vec<T>) {
        for (yi, xi) in y.iter_mut().zip(x) {
            *yi = a * *yi + b * *xi;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Scheme;

    /// Integrates y' = -y + sin t (exact: y = (sin t - cos t)/2 + 1.5 e^-t) to t = 1 and returns
    /// the error at two step sizes; the observed order must match the formal one.
    fn observed_order<I: Integrator<f64>>(integrator: I) -> f64 {
        let exact = |t: f64| 0.5 * (t.sin() - t.cos()) + 1.5 * (-t).exp();
        let err = |n: usize| {
            let mut sys = FnSystem(|t: f64, y: &[f64], dy: &mut [f64]| dy[0] = -y[0] + t.sin());
            let mut y = vec![1.0];
            let mut ws = Workspace::new();
            let dt = 1.0 / n as f64;
            for k in 0..n {
                integrator.step(&mut sys, k as f64 * dt, dt, &mut y, &mut ws);
            }
            (y[0] - exact(1.0)).abs()
        };
        (err(20) / err(40)).log2()
    }

    #[test]
    fn integrators_reach_their_formal_order() {
        // Observed orders from halving dt on a smooth forced ODE; 0.15 of slack covers the
        // pre-asymptotic part at these step sizes.
        for (name, order, formal) in [
            ("euler", observed_order(Euler), 1.0),
            ("heun", observed_order(Heun), 2.0),
            ("ssp-rk3", observed_order(SspRk3), 3.0),
            ("rk4", observed_order(Rk4), 4.0),
            ("ab3", observed_order(Ab3), 3.0),
        ] {
            assert!(
                (order - formal).abs() < 0.15,
                "{name}: observed order {order}, formal {formal}"
            );
        }
        // The same through the runtime choice, whose formal order is the named scheme's.
        for scheme in Scheme::ALL {
            let order = observed_order(scheme);
            let formal = Integrator::<f64>::order(&scheme) as f64;
            assert!(
                (order - formal).abs() < 0.15,
                "{scheme}: observed order {order}, formal {formal}"
            );
        }
    }

    #[test]
    fn ab3_integrates_a_quadratic_exactly_over_uneven_steps() {
        // y' = 1 + t + t^2: the RK3 start (Simpson's rule here) and the variable-step weights are
        // both exact for a quadratic in t, whatever the steps.
        let mut sys = FnSystem(|t: f64, _y: &[f64], dy: &mut [f64]| dy[0] = 1.0 + t + t * t);
        let (mut y, mut ws, mut t) = (vec![0.0], Workspace::new(), 0.0);
        for k in 0..12 {
            let dt = 0.05 + 0.03 * ((k * 7 % 5) as f64);
            Ab3.step(&mut sys, t, dt, &mut y, &mut ws);
            t += dt;
        }
        assert_eq!(ws.depth(), 2);
        let exact = t + t * t / 2.0 + t * t * t / 3.0;
        assert!((y[0] - exact).abs() < 1e-13 * exact, "{} against {exact}", y[0]);
    }

    #[test]
    fn ab3_restarts_when_the_history_breaks() {
        let calls = core::cell::Cell::new(0);
        let mut sys = FnSystem(|_t: f64, y: &[f64], dy: &mut [f64]| {
            calls.set(calls.get() + 1);
            dy[0] = -y[0];
        });
        let (mut y, mut ws) = (vec![1.0], Workspace::new());
        // Two RK3 starting steps (3 evaluations each), then one evaluation per step.
        for k in 0..5 {
            Ab3.step(&mut sys, 0.1 * k as f64, 0.1, &mut y, &mut ws);
        }
        assert_eq!(ws.depth(), 2);
        // A step that does not begin where the last ended starts over with RK3.
        Ab3.step(&mut sys, 7.0, 0.1, &mut y, &mut ws);
        assert_eq!(ws.depth(), 1);
        // So does a Runge-Kutta step on the same workspace, or a reset.
        SspRk3.step(&mut sys, 7.1, 0.1, &mut y, &mut ws);
        assert_eq!(ws.depth(), 0);
        Ab3.step(&mut sys, 7.2, 0.1, &mut y, &mut ws);
        ws.reset();
        assert_eq!(ws.depth(), 0);
        assert_eq!(calls.get(), 2 * 3 + 3 + 3 + 3 + 3);
    }
}
