//! The proximity term ζ/2 Σ D_i² (x_i − x_R,i)², D_i = min(1, 1/|x_R,i|), of the feasibility
//! restoration problems of both methods (Wächter & Biegler 2006, eq. (30): the interior-point
//! method's over its slack form, the SQP method's over the NLP), and the model's Hessian
//! pattern with the term's diagonal merged in.

use crate::ad::SparsityPattern;
use std::cell::RefCell;

/// ζ/2 Σ D_i² (x_i − x_R,i)² around the reference x_R.
pub(crate) struct Proximity {
    pub reference: Vec<f64>,
    /// ζ D_i² for each x_i.
    pub weights: Vec<f64>,
}

impl Proximity {
    /// The term around `reference` with weight ζ = `zeta`.
    pub fn new(reference: &[f64], zeta: f64) -> Self {
        Self {
            reference: reference.to_vec(),
            weights: reference
                .iter()
                .map(|x| zeta * (1.0 / x.abs()).min(1.0).powi(2))
                .collect(),
        }
    }

    /// The number of variables x the term measures.
    pub fn len(&self) -> usize {
        self.reference.len()
    }

    /// Its value at x (the first [`Proximity::len`] entries of `x`).
    pub fn value(&self, x: &[f64]) -> f64 {
        let squares = self.weights.iter().zip(x).zip(&self.reference);
        0.5 * squares.map(|((w, x), r)| w * (x - r).powi(2)).sum::<f64>()
    }

    /// Its gradient at x, written to the first [`Proximity::len`] entries of `g`.
    pub fn gradient(&self, x: &[f64], g: &mut [f64]) {
        for (i, gi) in g.iter_mut().take(self.len()).enumerate() {
            *gi = self.weights[i] * (x[i] - self.reference[i]);
        }
    }
}

/// The restoration problem's lower Hessian pattern: the model's, with the diagonal of the
/// proximity term merged in (sorted, no duplicates), and where each part's values go.
pub(crate) struct MergedHessian {
    pub pattern: SparsityPattern,
    /// For each entry of the model's Hessian, its slot.
    pub model_slots: Vec<usize>,
    /// For each w_i, the slot of (i, i).
    pub diagonal_slots: Vec<usize>,
    /// The model's Hessian values at the last evaluation.
    model_values: RefCell<Vec<f64>>,
}

impl MergedHessian {
    /// The model's pattern `model` (of x, sorted by column then row) with (i, i) for every
    /// i < nw, as a `dim` × `dim` pattern.
    pub fn new(model: &SparsityPattern, nw: usize, dim: usize) -> Self {
        let nnz = model.nnz();
        let (mut rows, mut cols) = (Vec::with_capacity(nnz + nw), Vec::with_capacity(nnz + nw));
        let (mut model_slots, mut diagonal_slots) = (vec![0; nnz], vec![0; nw]);
        let mut k = 0;
        for (c, diagonal) in diagonal_slots.iter_mut().enumerate() {
            let in_column = |k: usize| k < nnz && model.cols()[k] == c;
            if !(in_column(k) && model.rows()[k] == c) {
                *diagonal = rows.len();
                rows.push(c);
                cols.push(c);
            }
            while in_column(k) {
                if model.rows()[k] == c {
                    *diagonal = rows.len();
                }
                model_slots[k] = rows.len();
                rows.push(model.rows()[k]);
                cols.push(c);
                k += 1;
            }
        }
        Self {
            pattern: SparsityPattern::new(dim, dim, rows, cols)
                .expect("the model's sorted columns with their diagonals merged in"),
            model_slots,
            diagonal_slots,
            model_values: RefCell::new(vec![0.0; nnz]),
        }
    }

    /// The merged values: the model's, which `model` evaluates (with σ = 0) into the slice it
    /// is given, and σ times the proximity weights on the diagonal.
    pub fn evaluate<E>(
        &self,
        sigma: f64,
        weights: &[f64],
        values: &mut [f64],
        model: impl FnOnce(&mut [f64]) -> Result<(), E>,
    ) -> Result<(), E> {
        let mut model_values = self.model_values.borrow_mut();
        model(&mut model_values)?;
        values.fill(0.0);
        for (&slot, &value) in self.model_slots.iter().zip(model_values.iter()) {
            values[slot] = value;
        }
        for (&slot, w) in self.diagonal_slots.iter().zip(weights) {
            values[slot] += sigma * w;
        }
        Ok(())
    }
}
