//! The classical fixed-step Runge–Kutta method of order 4 (Hairer, Nørsett & Wanner,
//! *Solving ODEs I*, Table II.1.2, "la méthode de Runge–Kutta"), as a benchmark variant of
//! [`crate::ode::Dop853`] with the same interface.

use super::error::OdeError;
use super::stats::Stats;
use super::{Integrator, check_times};
use crate::ad::Scalar;

/// Fixed-step RK4 with `steps` equal steps per integration interval (per output segment in
/// [`Integrator::integrate_to_times`]).
///
/// The step is `h = (t1 − t0)/steps` in the dual type, so differentiated end points keep their
/// tangents. Buffers are allocated once per state dimension.
#[derive(Debug, Clone)]
pub struct Rk4<D> {
    /// Number of steps per interval (≥ 1).
    pub steps: usize,
    n: usize,
    k: [Vec<D>; 4],
    ys: Vec<D>,
}

impl<D: Scalar> Rk4<D> {
    /// An RK4 integrator taking `steps` steps per interval.
    pub fn new(steps: usize) -> Self {
        Rk4 {
            steps,
            n: 0,
            k: Default::default(),
            ys: Vec::new(),
        }
    }

    fn ensure(&mut self, n: usize) {
        if self.n != n {
            for v in self.k.iter_mut().chain(std::iter::once(&mut self.ys)) {
                v.clear();
                v.resize(n, D::zero());
            }
            self.n = n;
        }
    }

    fn check(&self, y: &[D]) -> Result<(), OdeError> {
        if self.steps == 0 {
            return Err(OdeError::InvalidOption {
                name: "steps",
                value: 0.0,
                reason: "must be >= 1",
            });
        }
        if y.is_empty() {
            return Err(OdeError::EmptyState);
        }
        Ok(())
    }

    /// `steps` RK4 steps from t0 to t1 on `y` in place.
    fn run<F: FnMut(D, &[D], &mut [D])>(
        &mut self,
        rhs: &mut F,
        t0: D,
        t1: D,
        y: &mut [D],
        stats: &mut Stats,
    ) -> Result<(), OdeError> {
        let n = y.len();
        let h = (t1 - t0) / self.steps as f64;
        let h2 = h * 0.5;
        let h6 = h * (1.0 / 6.0);
        let [k1, k2, k3, k4] = &mut self.k;
        let ys = &mut self.ys[..n];
        for s in 0..self.steps {
            let t = t0 + h * s as f64;
            rhs(t, y, k1);
            for i in 0..n {
                ys[i] = y[i] + k1[i] * h2;
            }
            rhs(t + h2, ys, k2);
            for i in 0..n {
                ys[i] = y[i] + k2[i] * h2;
            }
            rhs(t + h2, ys, k3);
            for i in 0..n {
                ys[i] = y[i] + k3[i] * h;
            }
            rhs(t + h, ys, k4);
            let mut finite = true;
            for i in 0..n {
                y[i] += (k1[i] + (k2[i] + k3[i]) * 2.0 + k4[i]) * h6;
                finite &= y[i].re().is_finite();
            }
            stats.nfev += 4;
            stats.nstep += 1;
            stats.naccept += 1;
            if !finite {
                return Err(OdeError::NonFinite {
                    t: t.re(),
                    h: h.re(),
                });
            }
        }
        Ok(())
    }
}

impl<D: Scalar> Integrator<D> for Rk4<D> {
    fn integrate<F>(&mut self, mut rhs: F, t0: D, t1: D, y: &mut [D]) -> Result<Stats, OdeError>
    where
        F: FnMut(D, &[D], &mut [D]),
    {
        self.check(y)?;
        self.ensure(y.len());
        let mut stats = Stats::default();
        self.run(&mut rhs, t0, t1, y, &mut stats)?;
        Ok(stats)
    }

    fn integrate_to_times<F, O>(
        &mut self,
        mut rhs: F,
        t0: D,
        times: &[D],
        y: &mut [D],
        mut out: O,
    ) -> Result<Stats, OdeError>
    where
        F: FnMut(D, &[D], &mut [D]),
        O: FnMut(usize, D, &[D]),
    {
        self.check(y)?;
        check_times(t0, times)?;
        self.ensure(y.len());
        let mut stats = Stats::default();
        let mut t = t0;
        for (i, &te) in times.iter().enumerate() {
            if te.re() != t.re() {
                self.run(&mut rhs, t, te, y, &mut stats)?;
            }
            out(i, te, y);
            t = te;
        }
        Ok(stats)
    }
}
