//! Explicit Runge-Kutta integrators behind one [`Integrator`] trait, over any [`OdeSystem`].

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

/// One explicit time-stepping scheme.
pub trait Integrator<T: Real>: Copy + Default + Send + Sync {
    /// Short name for reports.
    const NAME: &'static str;
    /// Right-hand-side evaluations per step.
    const STAGES: usize;
    /// Formal order of accuracy.
    const ORDER: usize;
    /// Advances `y` from `t` to `t + dt`. `ws` is scratch storage the scheme fills on first use.
    fn step<S: OdeSystem<T>>(&self, sys: &mut S, t: T, dt: T, y: &mut S::State, ws: &mut Vec<S::State>);
}

fn scratch<St: Clone>(ws: &mut Vec<St>, y: &St, n: usize) {
    while ws.len() < n {
        ws.push(y.clone());
    }
}

/// Forward Euler (first order; for tests and stability studies only).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Euler;

impl<T: Real> Integrator<T> for Euler {
    const NAME: &'static str = "euler";
    const STAGES: usize = 1;
    const ORDER: usize = 1;
    fn step<S: OdeSystem<T>>(&self, sys: &mut S, t: T, dt: T, y: &mut S::State, ws: &mut Vec<S::State>) {
        scratch(ws, y, 1);
        sys.rhs(t, y, &mut ws[0]);
        sys.axpy(y, dt, &ws[0]);
    }
}

/// Heun's method (SSP-RK2): `y1 = y + dt f(y)`, `y+ = (y + y1 + dt f(y1)) / 2`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Heun;

impl<T: Real> Integrator<T> for Heun {
    const NAME: &'static str = "heun";
    const STAGES: usize = 2;
    const ORDER: usize = 2;
    fn step<S: OdeSystem<T>>(&self, sys: &mut S, t: T, dt: T, y: &mut S::State, ws: &mut Vec<S::State>) {
        scratch(ws, y, 2);
        let (k, rest) = ws.split_at_mut(1);
        let (k, y1) = (&mut k[0], &mut rest[0]);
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
    const NAME: &'static str = "ssp-rk3";
    const STAGES: usize = 3;
    const ORDER: usize = 3;
    fn step<S: OdeSystem<T>>(&self, sys: &mut S, t: T, dt: T, y: &mut S::State, ws: &mut Vec<S::State>) {
        scratch(ws, y, 2);
        let (k, rest) = ws.split_at_mut(1);
        let (k, u) = (&mut k[0], &mut rest[0]);
        // u1 = y + dt f(y)
        sys.rhs(t, y, k);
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
}

/// The classical fourth-order Runge-Kutta method.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Rk4;

impl<T: Real> Integrator<T> for Rk4 {
    const NAME: &'static str = "rk4";
    const STAGES: usize = 4;
    const ORDER: usize = 4;
    fn step<S: OdeSystem<T>>(&self, sys: &mut S, t: T, dt: T, y: &mut S::State, ws: &mut Vec<S::State>) {
        scratch(ws, y, 3);
        let half = T::lit(0.5);
        let (k, rest) = ws.split_at_mut(1);
        let (acc, tmp) = rest.split_at_mut(1);
        let (k, acc, tmp) = (&mut k[0], &mut acc[0], &mut tmp[0]);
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

    /// Integrates y' = -y + sin t (exact: y = (sin t - cos t)/2 + 1.5 e^-t) to t = 1 and returns
    /// the error at two step sizes; the observed order must match the formal one.
    fn observed_order<I: Integrator<f64>>() -> f64 {
        let exact = |t: f64| 0.5 * (t.sin() - t.cos()) + 1.5 * (-t).exp();
        let err = |n: usize| {
            let mut sys = FnSystem(|t: f64, y: &[f64], dy: &mut [f64]| dy[0] = -y[0] + t.sin());
            let mut y = vec![1.0];
            let mut ws = Vec::new();
            let dt = 1.0 / n as f64;
            for k in 0..n {
                I::default().step(&mut sys, k as f64 * dt, dt, &mut y, &mut ws);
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
            ("euler", observed_order::<Euler>(), 1.0),
            ("heun", observed_order::<Heun>(), 2.0),
            ("ssp-rk3", observed_order::<SspRk3>(), 3.0),
            ("rk4", observed_order::<Rk4>(), 4.0),
        ] {
            assert!(
                (order - formal).abs() < 0.15,
                "{name}: observed order {order}, formal {formal}"
            );
        }
    }
}
