//! A chain of nonlinear oscillators integrated with RK4: the AD-through-an-integrator example.

use crate::ad::{EvalResult, Scalar};
use crate::nlp::Model;

/// n coupled nonlinear units, `y_i' = −0.5 y_i + sin(y_{i−1}) − 0.1 y_i³ + 0.2 y_{i+1}`
/// (missing neighbours are 0), integrated by classical RK4 over t ∈ [0, 1] in `steps` steps
/// from y(0) = x; the objective is `Σ_i (y_i(1) − 0.5)²`. Unconstrained; start x_i = 0.1 i.
#[derive(Debug, Clone)]
pub struct OdeChain {
    /// Number of units = number of variables.
    pub n: usize,
    /// RK4 steps over [0, 1].
    pub steps: usize,
}

impl OdeChain {
    fn rhs<D: Scalar>(y: &[D], dy: &mut [D]) {
        let n = y.len();
        for i in 0..n {
            let left = if i > 0 { y[i - 1].sin() } else { D::from(0.0) };
            let right = if i + 1 < n {
                y[i + 1] * 0.2
            } else {
                D::from(0.0)
            };
            dy[i] = y[i] * -0.5 + left - y[i].powi(3) * 0.1 + right;
        }
    }

    /// The state y(1) from y(0) = x by `steps` RK4 steps.
    pub fn final_state<D: Scalar>(&self, x: &[D]) -> Vec<D> {
        let n = x.len();
        let h = 1.0 / self.steps as f64;
        let mut y = x.to_vec();
        let zero = vec![D::from(0.0); n];
        let (mut k1, mut k2, mut k3, mut k4) = (zero.clone(), zero.clone(), zero.clone(), zero);
        let mut tmp = y.clone();
        for _ in 0..self.steps {
            Self::rhs(&y, &mut k1);
            axpy(&mut tmp, &y, &k1, h * 0.5);
            Self::rhs(&tmp, &mut k2);
            axpy(&mut tmp, &y, &k2, h * 0.5);
            Self::rhs(&tmp, &mut k3);
            axpy(&mut tmp, &y, &k3, h);
            Self::rhs(&tmp, &mut k4);
            for i in 0..n {
                y[i] += (k1[i] + (k2[i] + k3[i]) * 2.0 + k4[i]) * (h / 6.0);
            }
        }
        y
    }
}

/// `out = y + a·k`.
fn axpy<D: Scalar>(out: &mut [D], y: &[D], k: &[D], a: f64) {
    for ((o, &yi), &ki) in out.iter_mut().zip(y).zip(k) {
        *o = yi + ki * a;
    }
}

impl Model for OdeChain {
    fn name(&self) -> String {
        format!("ode-chain-{}", self.n)
    }
    fn num_variables(&self) -> usize {
        self.n
    }
    fn start(&self) -> Vec<f64> {
        (0..self.n).map(|i| 0.1 * i as f64).collect()
    }
    fn objective<D: Scalar>(&self, x: &[D]) -> EvalResult<D> {
        let y = self.final_state(x);
        Ok(y.iter()
            .fold(D::from(0.0), |acc, &yi| acc + (yi - 0.5) * (yi - 0.5)))
    }
}
