//! Single shooting with condensed derivatives: the pass over the grid differentiated element
//! by element and chained, instead of one dense second-order pass over all the variables.
//!
//! The pass is a composition of elementary maps e (the intervals
//! `s_{i+1} = φ_i(s_i, U_i, p)`, the path nodes, the boundary and the terminal cost, see
//! [`Element`]), each differentiated over its own few inputs `v_e`. With `w` the NLP's
//! variables and `V_e = ∂v_e/∂w`, whose rows are rows of the state sensitivities
//! `S_i = ∂s_i/∂w` or unit rows:
//!
//! * forward: `S_0 = [I 0]`, `S_{i+1} = (∂φ_i/∂v_i) V_i`;
//! * gradient and Jacobian rows by the chain rule, `∂e/∂w = (∂e/∂v_e) V_e`;
//! * the Lagrangian Hessian by the second-order chain rule: every map contributes its input
//!   Jacobian sandwiching its output Hessians weighted by the adjoints of its outputs,
//!   `∇²L = Σ_e V_eᵀ (Σ_r ā_{e,r} ∇²e_r) V_e`. The adjoints of the outputs of the
//!   constraint maps are the multipliers λ, of the cost terms σ; the adjoint of a state,
//!   `p_i = Σ_{e reads s_i} (∂e/∂s_i)ᵀ ā_e` (plus λ of its bound rows), runs backwards from
//!   node N, and the adjoint of interval i's end state is `p_{i+1}`.
//!
//! These are the exact derivatives of the same discrete function (the same integrations on
//! the same step sequences), at the cost of one element pass per element and O(N·n²)
//! arithmetic for n variables.

use std::sync::Mutex;

use rayon::prelude::*;

use crate::ad::drivers::{
    MAX_FUSED_VARS, jacobian_and_hessians_into, jacobian_into, weighted_hessian_into,
};
use crate::ad::sym_dual2::packed_index;
use crate::ad::{EvalResult, Scalar, SparsityPattern, VectorFn};
use crate::nlp::{Model, Nlp, ProblemInfo};

use super::erased::ErasedOcp;
use super::error::OcpError;
use super::model::OcpModel;
use super::problem::Ocp;
use super::single::{Element, Input, Pass};
use super::solution::Costates;

/// The single-shooting NLP of an [`OcpModel`] with condensed exact derivatives: dense
/// Jacobian and Hessian, each assembled from the elements' own derivatives.
///
/// ```
/// use stride::ad::Scalar;
/// use stride::nlp::Bounds;
/// use stride::ocp::{CondensedNlp, Horizon, Ocp, OcpModel, Transcription};
///
/// /// ẋ = u from x(0) = 0 to x(1) = 1 at least ∫u² (optimum 1, u ≡ 1).
/// struct Move;
/// impl Ocp for Move {
///     fn num_states(&self) -> usize { 1 }
///     fn num_controls(&self) -> usize { 1 }
///     fn horizon(&self) -> Horizon { Horizon::Fixed(1.0) }
///     fn dynamics<D: Scalar>(&self, _t: D, _x: &[D], u: &[D], _p: &[D], dx: &mut [D]) {
///         dx[0] = u[0];
///     }
///     fn running_cost<D: Scalar>(&self, _t: D, _x: &[D], u: &[D], _p: &[D]) -> D { u[0] * u[0] }
///     fn initial_state_bounds(&self) -> Bounds { Bounds::equal(1, 0.0) }
///     fn final_state_bounds(&self) -> Bounds { Bounds::equal(1, 1.0) }
/// }
///
/// let model = OcpModel::new(Move, Transcription::single_shooting(10)).unwrap();
/// let nlp = CondensedNlp::new(model).unwrap();
/// let (solution, _) = stride::algorithms::solve(&nlp, &Default::default()).unwrap();
/// assert!((solution.objective - 1.0).abs() < 1e-6);
/// ```
pub struct CondensedNlp {
    model: OcpModel,
    info: ProblemInfo,
    /// The elements of the pass and their inputs.
    elements: Vec<(Element, Vec<Input>)>,
    jacobian_pattern: SparsityPattern,
    hessian_pattern: SparsityPattern,
    /// The derivatives at the last point they were asked for.
    sweep: Mutex<Option<Sweep>>,
}

/// One element's derivatives over its inputs.
struct Derivatives {
    /// ∂e/∂v, row-major (outputs × inputs).
    jacobian: Vec<f64>,
    /// Every output's Hessian, the lower triangle row by row, when the element is small
    /// enough for one fused second-order pass ([`MAX_FUSED_VARS`]); larger elements take a
    /// weighted pass when the Hessian is asked for.
    hessians: Option<Vec<f64>>,
}

/// The derivatives of the pass at `x`.
struct Sweep {
    x: Vec<f64>,
    /// The node states s_0 … s_N.
    states: Vec<Vec<f64>>,
    /// Per element, in the order of [`CondensedNlp::elements`].
    derivatives: Vec<Derivatives>,
    /// `S_i = ∂s_i/∂w`, row-major n_x × n, for i = 0..=N.
    sensitivities: Vec<Vec<f64>>,
}

/// The adjoints of a pass for one σ and λ.
struct Adjoints {
    /// Per element, the adjoints of its outputs, ā_e.
    outputs: Vec<Vec<f64>>,
    /// Per node, the adjoint of its state, p_i.
    states: Vec<Vec<f64>>,
}

/// A row of some `V_e`: a row of a state sensitivity, or the unit row of a variable.
enum Row<'a> {
    Dense(&'a [f64]),
    Unit(usize),
}

impl Row<'_> {
    /// `y += scale · row`.
    fn add_to(&self, scale: f64, y: &mut [f64]) {
        match self {
            Row::Dense(s) => {
                for (yk, sk) in y.iter_mut().zip(*s) {
                    *yk += scale * sk;
                }
            }
            Row::Unit(j) => y[*j] += scale,
        }
    }

    /// `h += rowᵀ ⊗ m` for the full row-major n × n matrix `h`.
    fn add_outer(&self, m: &[f64], h: &mut [f64]) {
        let n = m.len();
        match self {
            Row::Dense(s) => {
                for (c, &v) in s.iter().enumerate().filter(|(_, v)| **v != 0.0) {
                    for (hk, mk) in h[c * n..(c + 1) * n].iter_mut().zip(m) {
                        *hk += v * mk;
                    }
                }
            }
            Row::Unit(c) => {
                for (hk, mk) in h[c * n..(c + 1) * n].iter_mut().zip(m) {
                    *hk += mk;
                }
            }
        }
    }
}

/// The row of `V_e` for `input`, given the sensitivities computed so far.
fn input_row<'a>(sensitivities: &'a [Vec<f64>], n: usize, input: Input) -> Row<'a> {
    match input {
        Input::State(i, r) => Row::Dense(&sensitivities[i][r * n..(r + 1) * n]),
        Input::Var(j) => Row::Unit(j),
    }
}

/// An element as a function of its inputs, for the AD drivers.
struct ElementFn<'a, P: Ocp> {
    pass: Pass<'a, P>,
    element: Element,
}

impl<P: Ocp> VectorFn for ElementFn<'_, P> {
    const MAX_INPUTS: usize = P::MAX_ELEMENT_VARS;
    fn len_out(&self) -> usize {
        self.pass.element_outputs(self.element)
    }
    fn eval<D: Scalar>(&self, v: &[D], out: &mut [D]) -> EvalResult<()> {
        self.pass.eval_element(self.element, v, out)
    }
}

impl CondensedNlp {
    /// The condensed NLP of a single-shooting `model`; other transcriptions have element
    /// structure and go through [`OcpNlp`](super::OcpNlp).
    pub fn new(model: OcpModel) -> Result<Self, OcpError> {
        let name = model.problem().name();
        if model.layout().node_states {
            return Err(OcpError::Transcription(
                name,
                format!(
                    "CondensedNlp takes single shooting, not {}; use OcpNlp::new",
                    model.transcription()
                ),
            ));
        }
        let info = ProblemInfo::of_model(&model).map_err(|e| OcpError::Problem {
            problem: name,
            message: e.to_string(),
        })?;
        let (n, m) = (info.n(), info.m());
        let pass = model.pass();
        let elements = pass
            .elements()
            .into_iter()
            .map(|e| (e, pass.element_inputs(e)))
            .collect();
        Ok(Self {
            model,
            info,
            elements,
            jacobian_pattern: SparsityPattern::dense(m, n),
            hessian_pattern: SparsityPattern::dense_lower(n),
            sweep: Mutex::default(),
        })
    }

    /// The transcribed problem.
    pub fn model(&self) -> &OcpModel {
        &self.model
    }

    fn function(&self, element: Element) -> ElementFn<'_, ErasedOcp> {
        ElementFn {
            pass: self.model.pass(),
            element,
        }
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
        let states = self.model.node_states(x)?;
        let derivatives = self
            .elements
            .par_iter()
            .map(|(e, inputs)| {
                let v = self.model.pass().gather(inputs, &states, x);
                let f = self.function(*e);
                let (ne, me) = (v.len(), f.len_out());
                let mut values = vec![0.0; me];
                let mut jacobian = vec![0.0; me * ne];
                let hessians = if ne <= MAX_FUSED_VARS {
                    let mut h = vec![0.0; me * ne * (ne + 1) / 2];
                    jacobian_and_hessians_into(&f, &v, &mut values, &mut jacobian, &mut h)?;
                    Some(h)
                } else {
                    jacobian_into(&f, &v, &mut values, &mut jacobian)?;
                    None
                };
                Ok(Derivatives { jacobian, hessians })
            })
            .collect::<EvalResult<Vec<_>>>()?;
        let sensitivities = self.sensitivities(&derivatives);
        Ok(Sweep {
            x: x.to_vec(),
            states,
            derivatives,
            sensitivities,
        })
    }

    /// `S_0 = [I 0]`, `S_{i+1} = (∂φ_i/∂v_i) V_i` (the intervals are the first elements).
    fn sensitivities(&self, derivatives: &[Derivatives]) -> Vec<Vec<f64>> {
        let l = self.model.layout();
        let (n, nx) = (self.info.n(), l.nx);
        let mut first = vec![0.0; nx * n];
        for (r, j) in l.state(0).enumerate() {
            first[r * n + j] = 1.0;
        }
        let mut all = vec![first];
        let intervals = self.elements.iter().zip(derivatives).take(l.intervals);
        for ((_, inputs), d) in intervals {
            let ne = inputs.len();
            let mut next = vec![0.0; nx * n];
            for (r, row) in next.chunks_exact_mut(n).enumerate() {
                for (a, &input) in inputs.iter().enumerate() {
                    let scale = d.jacobian[r * ne + a];
                    if scale != 0.0 {
                        input_row(&all, n, input).add_to(scale, row);
                    }
                }
            }
            all.push(next);
        }
        all
    }

    /// Adds `scale · (∂e_r/∂v) V_e`, output r of element k differentiated in w, to `y`.
    fn add_output_row(&self, sweep: &Sweep, k: usize, r: usize, scale: f64, y: &mut [f64]) {
        let n = self.info.n();
        let inputs = &self.elements[k].1;
        let ne = inputs.len();
        let jac = &sweep.derivatives[k].jacobian;
        for (a, &input) in inputs.iter().enumerate() {
            let w = scale * jac[r * ne + a];
            if w != 0.0 {
                input_row(&sweep.sensitivities, n, input).add_to(w, y);
            }
        }
    }

    /// The output adjoints ā_e of every element for σ f + λᵀ g, and the state adjoints
    /// p_0 … p_N.
    fn adjoints(&self, sweep: &Sweep, sigma: f64, lambda: &[f64]) -> Adjoints {
        let l = self.model.layout();
        let nx = l.nx;
        let mut state = vec![vec![0.0; nx]; l.intervals + 1];
        let add_state = |adjoint: &[f64], k: usize, state: &mut Vec<Vec<f64>>| {
            let inputs = &self.elements[k].1;
            let ne = inputs.len();
            let jac = &sweep.derivatives[k].jacobian;
            for (a, input) in inputs.iter().enumerate() {
                if let Input::State(i, r) = *input {
                    state[i][r] += (0..adjoint.len())
                        .map(|o| adjoint[o] * jac[o * ne + a])
                        .sum::<f64>();
                }
            }
        };
        let mut adjoints = vec![Vec::new(); self.elements.len()];
        for (k, (e, _)) in self.elements.iter().enumerate() {
            let direct = match e {
                Element::Interval(_) => continue,
                Element::Path(i) => lambda[l.path(*i)].to_vec(),
                Element::Boundary => lambda[l.boundary_rows()].to_vec(),
                Element::Terminal => vec![sigma],
            };
            add_state(&direct, k, &mut state);
            adjoints[k] = direct;
        }
        if !l.bounded_states.is_empty() {
            for (i, node) in state.iter_mut().enumerate().skip(1) {
                for (row, &j) in l.state_rows(i).zip(&l.bounded_states) {
                    node[j] += lambda[row];
                }
            }
        }
        for i in (0..l.intervals).rev() {
            let mut adjoint = state[i + 1].clone();
            adjoint.push(sigma);
            add_state(&adjoint, i, &mut state);
            adjoints[i] = adjoint;
        }
        Adjoints {
            outputs: adjoints,
            states: state,
        }
    }

    /// The costates at the NLP point `x` from the multipliers `lambda` (IPOPT's sign
    /// convention): λ(t_k) = p_k, k = 1 … N, the state adjoints of the Lagrangian f + λᵀg
    /// along the pass. They are the multipliers multiple shooting gives its continuity rows
    /// Φ_{k−1} − X_k at the same optimum (the stationarity of the multiple-shooting Lagrangian
    /// in X_k is the adjoint recursion), so the two transcriptions report the same λ(t).
    pub fn costates(&self, x: &[f64], lambda: &[f64]) -> EvalResult<Costates> {
        let states = self.with_sweep(x, |sweep| self.adjoints(sweep, 1.0, lambda).states)?;
        let times = self.model.node_times(x);
        Ok(Costates {
            times: times[1..].to_vec(),
            values: states[1..].to_vec(),
        })
    }

    /// The full row-major Hessian of σ f + λᵀ g.
    fn lagrangian_hessian(
        &self,
        sweep: &Sweep,
        sigma: f64,
        lambda: &[f64],
    ) -> EvalResult<Vec<f64>> {
        let n = self.info.n();
        let adjoints = self.adjoints(sweep, sigma, lambda).outputs;
        let weighted = self
            .elements
            .par_iter()
            .zip(&sweep.derivatives)
            .zip(&adjoints)
            .map(|(((e, inputs), d), adjoint)| {
                let ne = inputs.len();
                match &d.hessians {
                    Some(h) => {
                        let packed_len = ne * (ne + 1) / 2;
                        let mut w = vec![0.0; ne * ne];
                        for a in 0..ne {
                            for b in 0..ne {
                                w[a * ne + b] = adjoint
                                    .iter()
                                    .enumerate()
                                    .map(|(o, y)| y * h[o * packed_len + packed_index(a, b)])
                                    .sum();
                            }
                        }
                        Ok(w)
                    }
                    None => {
                        let v = self.model.pass().gather(inputs, &sweep.states, &sweep.x);
                        let (mut grad, mut w) = (vec![0.0; ne], vec![0.0; ne * ne]);
                        weighted_hessian_into(&self.function(*e), &v, adjoint, &mut grad, &mut w)?;
                        Ok(w)
                    }
                }
            })
            .collect::<EvalResult<Vec<_>>>()?;
        let mut h = vec![0.0; n * n];
        for ((_, inputs), w) in self.elements.iter().zip(&weighted) {
            let ne = inputs.len();
            let rows: Vec<Row> = inputs
                .iter()
                .map(|&input| input_row(&sweep.sensitivities, n, input))
                .collect();
            let mut m = vec![0.0; n];
            for (a, row_a) in rows.iter().enumerate() {
                m.fill(0.0);
                for (b, row_b) in rows.iter().enumerate() {
                    let wab = w[a * ne + b];
                    if wab != 0.0 {
                        row_b.add_to(wab, &mut m);
                    }
                }
                row_a.add_outer(&m, &mut h);
            }
        }
        Ok(h)
    }
}

impl Nlp for CondensedNlp {
    fn info(&self) -> &ProblemInfo {
        &self.info
    }

    fn objective(&self, x: &[f64]) -> EvalResult<f64> {
        self.model.objective(x)
    }

    fn gradient(&self, x: &[f64], g: &mut [f64]) -> EvalResult<()> {
        let nx = self.model.layout().nx;
        self.with_sweep(x, |sweep| {
            g.fill(0.0);
            for (k, (e, _)) in self.elements.iter().enumerate() {
                match e {
                    Element::Interval(_) => self.add_output_row(sweep, k, nx, 1.0, g),
                    Element::Terminal => self.add_output_row(sweep, k, 0, 1.0, g),
                    Element::Path(_) | Element::Boundary => {}
                }
            }
        })
    }

    fn constraints(&self, x: &[f64], c: &mut [f64]) -> EvalResult<()> {
        self.model.constraints(x, c)
    }

    fn jacobian_pattern(&self) -> &SparsityPattern {
        &self.jacobian_pattern
    }

    /// Dense, column by column: the path and boundary rows `(∂e/∂v_e) V_e`, the state-bound
    /// rows rows of `S_i`.
    fn jacobian(&self, x: &[f64], values: &mut [f64]) -> EvalResult<()> {
        let (n, m) = (self.info.n(), self.info.m());
        let l = self.model.layout();
        self.with_sweep(x, |sweep| {
            let mut rows = vec![0.0; m * n];
            for (k, (e, _)) in self.elements.iter().enumerate() {
                let range = match e {
                    Element::Path(i) => l.path(*i),
                    Element::Boundary => l.boundary_rows(),
                    Element::Interval(_) | Element::Terminal => continue,
                };
                for (r, row) in range.enumerate() {
                    self.add_output_row(sweep, k, r, 1.0, &mut rows[row * n..(row + 1) * n]);
                }
            }
            if !l.bounded_states.is_empty() {
                for i in 1..=l.intervals {
                    for (row, &j) in l.state_rows(i).zip(&l.bounded_states) {
                        rows[row * n..(row + 1) * n]
                            .copy_from_slice(&sweep.sensitivities[i][j * n..(j + 1) * n]);
                    }
                }
            }
            for col in 0..n {
                for row in 0..m {
                    values[col * m + row] = rows[row * n + col];
                }
            }
        })
    }

    fn hessian_pattern(&self) -> &SparsityPattern {
        &self.hessian_pattern
    }

    fn hessian(&self, x: &[f64], sigma: f64, lambda: &[f64], values: &mut [f64]) -> EvalResult<()> {
        let n = self.info.n();
        let h = self.with_sweep(x, |sweep| self.lagrangian_hessian(sweep, sigma, lambda))??;
        let lower = (0..n).flat_map(|c| (c..n).map(move |r| (r, c)));
        for (v, (r, c)) in values.iter_mut().zip(lower) {
            *v = h[r * n + c];
        }
        Ok(())
    }
}
