//! IPOPT's `jac_c_constant`, `jac_d_constant` and `hessian_constant`: a problem whose
//! equality Jacobian, inequality Jacobian or every function's Hessian the user declares
//! constant, evaluated once and reused. The Hessian of the Lagrangian σ∇²f + Σ_j λ_j ∇²c_j
//! is linear in (σ, λ), so for quadratic functions one evaluation of ∇²f and of each ∇²c_j at
//! the first point gives it exactly at every later (σ, λ).

use crate::ad::{EvalResult, SparsityPattern};
use crate::nlp::{Nlp, ProblemInfo};
use std::sync::OnceLock;

/// ∇²f and each ∇²c_j (its non-zero entries: slot, value).
struct Hessians {
    objective: Vec<f64>,
    constraints: Vec<Vec<(usize, f64)>>,
}

/// `inner` with the parts declared constant evaluated once.
pub struct ConstantDerivatives<'a> {
    inner: &'a dyn Nlp,
    /// Whether each Jacobian entry belongs to a row declared constant.
    constant_entry: Vec<bool>,
    jacobian: OnceLock<Vec<f64>>,
    hessian_constant: bool,
    /// ∇²f and each ∇²c_j (non-zero entries only), at the first point asked.
    hessians: OnceLock<Hessians>,
}

impl<'a> ConstantDerivatives<'a> {
    /// `inner` with the Jacobian rows of the equality constraints (`jac_c`) and of the
    /// inequality constraints (`jac_d`) and, with `hessian`, the Hessians declared constant.
    pub fn new(inner: &'a dyn Nlp, jac_c: bool, jac_d: bool, hessian: bool) -> Self {
        let b = &inner.info().constraint_bounds;
        let constant_row: Vec<bool> = (0..inner.info().m())
            .map(|j| {
                if b.lower[j] == b.upper[j] {
                    jac_c
                } else {
                    jac_d
                }
            })
            .collect();
        let constant_entry = inner
            .jacobian_pattern()
            .rows()
            .iter()
            .map(|&r| constant_row[r])
            .collect();
        Self {
            inner,
            constant_entry,
            jacobian: OnceLock::new(),
            hessian_constant: hessian,
            hessians: OnceLock::new(),
        }
    }

    /// The Hessians of f and of every constraint at `x`.
    fn evaluate_hessians(&self, x: &[f64]) -> EvalResult<Hessians> {
        let nnz = self.inner.hessian_pattern().nnz();
        let m = self.inner.info().m();
        let mut lambda = vec![0.0; m];
        let mut hf = vec![0.0; nnz];
        self.inner.hessian(x, 1.0, &lambda, &mut hf)?;
        let mut rows = Vec::with_capacity(m);
        let mut h = vec![0.0; nnz];
        for j in 0..m {
            lambda[j] = 1.0;
            self.inner.hessian(x, 0.0, &lambda, &mut h)?;
            lambda[j] = 0.0;
            rows.push(
                h.iter()
                    .enumerate()
                    .filter(|e| *e.1 != 0.0)
                    .map(|(k, &v)| (k, v))
                    .collect(),
            );
        }
        Ok(Hessians {
            objective: hf,
            constraints: rows,
        })
    }
}

impl Nlp for ConstantDerivatives<'_> {
    fn info(&self) -> &ProblemInfo {
        self.inner.info()
    }

    fn objective(&self, x: &[f64]) -> EvalResult<f64> {
        self.inner.objective(x)
    }

    fn gradient(&self, x: &[f64], g: &mut [f64]) -> EvalResult<()> {
        self.inner.gradient(x, g)
    }

    fn constraints(&self, x: &[f64], c: &mut [f64]) -> EvalResult<()> {
        self.inner.constraints(x, c)
    }

    fn jacobian_pattern(&self) -> &SparsityPattern {
        self.inner.jacobian_pattern()
    }

    /// Only the entries of rows not declared constant are evaluated again (when every row is
    /// constant, the inner Jacobian is evaluated once in all).
    fn jacobian(&self, x: &[f64], values: &mut [f64]) -> EvalResult<()> {
        let Some(first) = self.jacobian.get() else {
            self.inner.jacobian(x, values)?;
            let _ = self.jacobian.set(values.to_vec());
            return Ok(());
        };
        if self.constant_entry.iter().all(|&c| c) {
            values.copy_from_slice(first);
            return Ok(());
        }
        self.inner.jacobian(x, values)?;
        for ((v, &c), &f) in values.iter_mut().zip(&self.constant_entry).zip(first) {
            if c {
                *v = f;
            }
        }
        Ok(())
    }

    fn hessian_pattern(&self) -> &SparsityPattern {
        self.inner.hessian_pattern()
    }

    fn hessian(&self, x: &[f64], sigma: f64, lambda: &[f64], values: &mut [f64]) -> EvalResult<()> {
        if !self.hessian_constant {
            return self.inner.hessian(x, sigma, lambda, values);
        }
        let h = match self.hessians.get() {
            Some(h) => h,
            None => {
                let h = self.evaluate_hessians(x)?;
                self.hessians.get_or_init(|| h)
            }
        };
        for (v, &f) in values.iter_mut().zip(&h.objective) {
            *v = sigma * f;
        }
        for (row, &l) in h.constraints.iter().zip(lambda) {
            if l != 0.0 {
                for &(k, h) in row {
                    values[k] += l * h;
                }
            }
        }
        Ok(())
    }
}
