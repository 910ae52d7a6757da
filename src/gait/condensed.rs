//! Single shooting with condensed derivatives: the paper's NLP, differentiated interval by
//! interval and chained, instead of one dense second-order pass over all N + 5 variables.
//!
//! The grid pass is a composition `s_{i+1} = φ_i(s_i, F_i, F_{i+1})` of the interval maps of
//! [`Biped::interval`](super::Biped::interval), with the cost a sum of interval costs `c_i`.
//! Each interval is differentiated to second order over its own six inputs `v_i = (s_i, F_i,
//! F_{i+1})` (one [`SymDual2`](crate::ad::SymDual2) pass, as an element of multiple shooting).
//! With `A_i = ∂φ_i/∂s_i`, `B_i = ∂φ_i/∂(F_i, F_{i+1})` and `w` the NLP's variables:
//!
//! * forward sensitivities `S_0 = [I 0]`, `S_{i+1} = A_i S_i + B_i E_i` (`E_i` selects
//!   `F_i, F_{i+1}`), so `V_i = ∂v_i/∂w` stacks `S_i` over `E_i`;
//! * the gradient and Jacobian rows by the chain rule through `S_i`;
//! * the Lagrangian Hessian by the second-order chain rule: every elementary map contributes
//!   its input Jacobian sandwiching its output Hessians weighted by the adjoints of its
//!   outputs, `∇²L = Σ_i V_iᵀ (Σ_r p_{i+1,r} ∇²φ_{i,r} + σ ∇²c_i) V_i + Σ_i λ_ℓ,i S_iᵀ ∇²ℓ S_i`,
//!   where the adjoints of the states run backwards, `p_N = λ_per + λ_ℓ,N ∇ℓ(s_N)`,
//!   `p_i = A_iᵀ p_{i+1} + σ ∇_s c_i + λ_ℓ,i ∇ℓ(s_i)` for i = N − 1, …, 1 (`p_0` is not
//!   needed: s_0 is a variable, not the output of a map).
//!
//! These are the exact derivatives of the same discrete function (the same interval
//! integrations at the same states), at the cost of N element passes and O(N n²) arithmetic.

use super::single_shooting::SingleShooting;
use crate::ad::drivers::jacobian_and_hessians_into;
use crate::ad::{EvalError, EvalResult, Scalar, SparsityPattern, VectorFn};
use crate::nlp::{Model, ModelError, Nlp, ProblemInfo};
use rayon::prelude::*;
use std::sync::Mutex;

/// Inputs of an interval map: (X, Y, Ẋ, Ẏ) at its start and the forces at its two ends.
const INPUTS: usize = 6;
/// Outputs: (X, Y, Ẋ, Ẏ) at its end and its cost (1/D) ∫.
const OUTPUTS: usize = 5;
/// Packed lower triangle of one output's Hessian.
const PACKED: usize = INPUTS * (INPUTS + 1) / 2;

/// The single-shooting NLP of a [`SingleShooting`] model with condensed exact derivatives.
pub struct CondensedSingleShooting {
    model: SingleShooting,
    info: ProblemInfo,
    jacobian_pattern: SparsityPattern,
    hessian_pattern: SparsityPattern,
    /// The last grid pass (values only), shared by the objective and the constraints.
    pass: Mutex<Option<Pass>>,
    /// The derivatives at the last point they were asked for.
    sweep: Mutex<Option<Sweep>>,
}

/// States at the grid points and the cost, at `x`.
struct Pass {
    x: Vec<f64>,
    states: Vec<[f64; 4]>,
    cost: f64,
}

/// One interval's derivatives over its inputs.
struct IntervalDerivatives {
    /// ∂(φ, c)/∂v, row-major 5 × 6.
    jacobian: [f64; OUTPUTS * INPUTS],
    /// The lower triangle of each output's Hessian, packed row by row.
    hessians: [f64; OUTPUTS * PACKED],
}

/// The derivatives of a grid pass at `x`.
struct Sweep {
    x: Vec<f64>,
    states: Vec<[f64; 4]>,
    intervals: Vec<IntervalDerivatives>,
    /// `S_i = ∂s_i/∂w`, row-major 4 × n, for i = 0..=N.
    sensitivities: Vec<Vec<f64>>,
}

/// The interval map of the model's problem as a function of its six inputs.
struct IntervalMap<'a>(&'a SingleShooting);

impl VectorFn for IntervalMap<'_> {
    const MAX_INPUTS: usize = INPUTS;
    fn len_out(&self) -> usize {
        OUTPUTS
    }
    fn eval<D: Scalar>(&self, v: &[D], out: &mut [D]) -> EvalResult<()> {
        self.0.problem.interval_element(v, out)
    }
}

impl CondensedSingleShooting {
    /// The NLP of `model` (its bounds, start and names validated).
    pub fn new(model: SingleShooting) -> Result<Self, ModelError> {
        let info = ProblemInfo::of_model(&model)?;
        let (n, m) = (info.n(), info.m());
        let jacobian_pattern = SparsityPattern::dense(m, n);
        let hessian_pattern = SparsityPattern::dense_lower(n);
        Ok(Self {
            model,
            info,
            jacobian_pattern,
            hessian_pattern,
            pass: Mutex::default(),
            sweep: Mutex::default(),
        })
    }

    /// The model.
    pub fn model(&self) -> &SingleShooting {
        &self.model
    }

    fn nodes(&self) -> usize {
        self.model.problem.nodes
    }

    /// `body(pass)` for the grid pass at `x`, integrated unless it is the last one.
    fn with_pass<R>(&self, x: &[f64], body: impl FnOnce(&Pass) -> R) -> EvalResult<R> {
        let mut kept = self.pass.lock().unwrap_or_else(|e| e.into_inner());
        if kept.as_ref().is_none_or(|p| p.x != x) {
            let (states, cost) = self.model.simulate(x)?;
            *kept = Some(Pass {
                x: x.to_vec(),
                states,
                cost,
            });
        }
        Ok(body(kept.as_ref().expect("pass just stored")))
    }

    /// `body(sweep)` for the derivatives at `x`, computed unless they are the last ones.
    fn with_sweep<R>(&self, x: &[f64], body: impl FnOnce(&Sweep) -> R) -> EvalResult<R> {
        let mut kept = self.sweep.lock().unwrap_or_else(|e| e.into_inner());
        if kept.as_ref().is_none_or(|s| s.x != x) {
            *kept = Some(self.compute_sweep(x)?);
        }
        Ok(body(kept.as_ref().expect("sweep just stored")))
    }

    fn compute_sweep(&self, x: &[f64]) -> EvalResult<Sweep> {
        let states = self.with_pass(x, |p| p.states.clone())?;
        let force = &x[4..];
        let map = IntervalMap(&self.model);
        let intervals = (0..self.nodes())
            .into_par_iter()
            .map(|i| {
                let s = states[i];
                let v = [s[0], s[1], s[2], s[3], force[i], force[i + 1]];
                let mut values = [0.0; OUTPUTS];
                let mut d = IntervalDerivatives {
                    jacobian: [0.0; OUTPUTS * INPUTS],
                    hessians: [0.0; OUTPUTS * PACKED],
                };
                jacobian_and_hessians_into(&map, &v, &mut values, &mut d.jacobian, &mut d.hessians)
                    .map_err(|e| EvalError::new(format!("interval {i}: {e}")))?;
                Ok(d)
            })
            .collect::<EvalResult<Vec<_>>>()?;
        let sensitivities = self.sensitivities(&intervals);
        Ok(Sweep {
            x: x.to_vec(),
            states,
            intervals,
            sensitivities,
        })
    }

    /// `S_0 = [I 0]`, `S_{i+1} = A_i S_i + B_i E_i`.
    fn sensitivities(&self, intervals: &[IntervalDerivatives]) -> Vec<Vec<f64>> {
        let n = self.info.n();
        let mut first = vec![0.0; 4 * n];
        for r in 0..4 {
            first[r * n + r] = 1.0;
        }
        let mut all = vec![first];
        for (i, d) in intervals.iter().enumerate() {
            let prev = &all[i];
            let mut next = vec![0.0; 4 * n];
            for r in 0..4 {
                let row = &mut next[r * n..(r + 1) * n];
                for k in 0..4 {
                    let a = d.jacobian[r * INPUTS + k];
                    for (y, s) in row.iter_mut().zip(&prev[k * n..(k + 1) * n]) {
                        *y += a * s;
                    }
                }
                row[4 + i] += d.jacobian[r * INPUTS + 4];
                row[5 + i] += d.jacobian[r * INPUTS + 5];
            }
            all.push(next);
        }
        all
    }
}

/// `∇ℓ` of the leg length ℓ = √(X² + Y²) over the state (X, Y, Ẋ, Ẏ), and ℓ.
fn length_gradient(s: &[f64; 4]) -> ([f64; 4], f64) {
    let length = (s[0] * s[0] + s[1] * s[1]).sqrt();
    ([s[0] / length, s[1] / length, 0.0, 0.0], length)
}

/// Row `a` of `V_i = ∂v_i/∂w` times `y`: `S_i` rows for the state inputs, unit rows for the
/// forces.
fn add_input_row(n: usize, i: usize, s: &[f64], a: usize, scale: f64, y: &mut [f64]) {
    match a {
        0..4 => {
            for (yk, sk) in y.iter_mut().zip(&s[a * n..(a + 1) * n]) {
                *yk += scale * sk;
            }
        }
        _ => y[i + a] += scale,
    }
}

/// Entry (a, b) of a packed lower triangle.
fn packed(h: &[f64], a: usize, b: usize) -> f64 {
    let (a, b) = if a >= b { (a, b) } else { (b, a) };
    h[a * (a + 1) / 2 + b]
}

impl Sweep {
    /// Adds `V_iᵀ W V_i` to the full row-major Hessian `h` (n × n).
    fn add_sandwich(&self, i: usize, w: &[[f64; INPUTS]; INPUTS], h: &mut [f64]) {
        let n = self.x.len();
        let s = &self.sensitivities[i];
        // M = W V_i, row by row.
        let mut m = vec![0.0; INPUTS * n];
        for (w_row, m_row) in w.iter().zip(m.chunks_exact_mut(n)) {
            for (b, &wab) in w_row.iter().enumerate() {
                if wab != 0.0 {
                    add_input_row(n, i, s, b, wab, m_row);
                }
            }
        }
        // h += V_iᵀ M = Σ_a (row a of V_i)ᵀ ⊗ (row a of M).
        for a in 0..INPUTS {
            let row_m = &m[a * n..(a + 1) * n];
            match a {
                0..4 => {
                    for (c, &v) in s[a * n..(a + 1) * n].iter().enumerate() {
                        if v != 0.0 {
                            for (hk, mk) in h[c * n..(c + 1) * n].iter_mut().zip(row_m) {
                                *hk += v * mk;
                            }
                        }
                    }
                }
                _ => {
                    let c = i + a;
                    for (hk, mk) in h[c * n..(c + 1) * n].iter_mut().zip(row_m) {
                        *hk += mk;
                    }
                }
            }
        }
    }

    /// Adds `λ S_iᵀ ∇²ℓ S_i`, ∇²ℓ = (I − u uᵀ)/ℓ over (X, Y) with u = (X, Y)/ℓ.
    fn add_length_hessian(&self, i: usize, lambda: f64, h: &mut [f64]) {
        let n = self.x.len();
        let (grad, length) = length_gradient(&self.states[i]);
        let s = &self.sensitivities[i];
        let w = [
            [
                (1.0 - grad[0] * grad[0]) / length,
                -grad[0] * grad[1] / length,
            ],
            [
                -grad[0] * grad[1] / length,
                (1.0 - grad[1] * grad[1]) / length,
            ],
        ];
        for a in 0..2 {
            for b in 0..2 {
                let scale = lambda * w[a][b];
                for (c, &v) in s[a * n..(a + 1) * n].iter().enumerate() {
                    if v != 0.0 {
                        for (hk, sk) in h[c * n..(c + 1) * n].iter_mut().zip(&s[b * n..(b + 1) * n])
                        {
                            *hk += scale * v * sk;
                        }
                    }
                }
            }
        }
    }

    /// The full Hessian of σ f + λᵀ g (row-major n × n).
    fn lagrangian_hessian(&self, sigma: f64, lambda: &[f64]) -> Vec<f64> {
        let n = self.x.len();
        let nodes = self.intervals.len();
        let (periodic, lengths) = lambda.split_at(4);
        let mut h = vec![0.0; n * n];
        let mut adjoint = [0.0; 4];
        let (grad_end, _) = length_gradient(&self.states[nodes]);
        for r in 0..4 {
            adjoint[r] = periodic[r] + lengths[nodes] * grad_end[r];
        }
        self.add_length_hessian(nodes, lengths[nodes], &mut h);
        for i in (0..nodes).rev() {
            let d = &self.intervals[i];
            let weight = |r: usize| if r < 4 { adjoint[r] } else { sigma };
            let mut w = [[0.0; INPUTS]; INPUTS];
            for (a, row) in w.iter_mut().enumerate() {
                for (b, wab) in row.iter_mut().enumerate() {
                    *wab = (0..OUTPUTS)
                        .map(|r| weight(r) * packed(&d.hessians[r * PACKED..], a, b))
                        .sum();
                }
            }
            self.add_sandwich(i, &w, &mut h);
            self.add_length_hessian(i, lengths[i], &mut h);
            let (grad, _) = length_gradient(&self.states[i]);
            let mut next = [0.0; 4];
            for (k, nk) in next.iter_mut().enumerate() {
                *nk = (0..4)
                    .map(|r| d.jacobian[r * INPUTS + k] * adjoint[r])
                    .sum::<f64>()
                    + sigma * d.jacobian[4 * INPUTS + k]
                    + lengths[i] * grad[k];
            }
            adjoint = next;
        }
        h
    }
}

impl Nlp for CondensedSingleShooting {
    fn info(&self) -> &ProblemInfo {
        &self.info
    }

    fn objective(&self, x: &[f64]) -> EvalResult<f64> {
        self.with_pass(x, |p| p.cost)
    }

    fn gradient(&self, x: &[f64], g: &mut [f64]) -> EvalResult<()> {
        let n = self.info.n();
        self.with_sweep(x, |sweep| {
            g.fill(0.0);
            for (i, d) in sweep.intervals.iter().enumerate() {
                for a in 0..INPUTS {
                    let scale = d.jacobian[4 * INPUTS + a];
                    add_input_row(n, i, &sweep.sensitivities[i], a, scale, g);
                }
            }
        })
    }

    fn constraints(&self, x: &[f64], c: &mut [f64]) -> EvalResult<()> {
        self.with_pass(x, |_| ())?;
        self.model.constraints(x, c)
    }

    fn jacobian_pattern(&self) -> &SparsityPattern {
        &self.jacobian_pattern
    }

    /// Dense, column by column: periodicity `S_N − S_0`, then `∇ℓ(s_i)ᵀ S_i`.
    fn jacobian(&self, x: &[f64], values: &mut [f64]) -> EvalResult<()> {
        let (n, m) = (self.info.n(), self.info.m());
        self.with_sweep(x, |sweep| {
            let nodes = sweep.intervals.len();
            let (first, last) = (&sweep.sensitivities[0], &sweep.sensitivities[nodes]);
            let grads: Vec<[f64; 4]> = sweep.states.iter().map(|s| length_gradient(s).0).collect();
            for col in 0..n {
                let column = &mut values[col * m..(col + 1) * m];
                for r in 0..4 {
                    column[r] = last[r * n + col] - first[r * n + col];
                }
                for (i, (s, grad)) in sweep.sensitivities.iter().zip(&grads).enumerate() {
                    column[4 + i] = grad[0] * s[col] + grad[1] * s[n + col];
                }
            }
        })
    }

    fn hessian_pattern(&self) -> &SparsityPattern {
        &self.hessian_pattern
    }

    fn hessian(&self, x: &[f64], sigma: f64, lambda: &[f64], values: &mut [f64]) -> EvalResult<()> {
        let n = self.info.n();
        let h = self.with_sweep(x, |sweep| sweep.lagrangian_hessian(sigma, lambda))?;
        let lower = (0..n).flat_map(|c| (c..n).map(move |r| (r, c)));
        for (v, (r, c)) in values.iter_mut().zip(lower) {
            *v = h[r * n + c];
        }
        Ok(())
    }
}
