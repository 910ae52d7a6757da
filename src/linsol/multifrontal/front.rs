//! Partial LDLᵀ of one dense frontal matrix with threshold 1×1 / 2×2 pivoting.
//!
//! A front is a dense symmetric f×f matrix (lower triangle, column-major) whose first `nfs`
//! rows and columns are fully summed: they may be eliminated here. Pivots are chosen among them
//! by the threshold test of Duff & Reid (*ACM TOMS* 9, 1983; the rule of MA27/MA57): a diagonal
//! entry is a 1×1 pivot when |a_jj| ≥ u·max_{i≠j}|a_ij|, otherwise the 2×2 block with the
//! largest fully-summed off-diagonal entry of column j is one when ‖|D⁻¹|‖ applied to the two
//! columns' largest other entries stays below 1/u. Columns that pass neither test are left
//! (delayed) for the parent front, where more of the matrix is summed. A root front has nothing
//! to delay to: it then takes any non-singular pivot (u = 0), and what is still left as 1×1
//! pivots, a near-zero one counting as a zero eigenvalue.

use faer::linalg::matmul::triangular::{self, BlockStructure};
use faer::{Accum, MatMut, MatRef, Par};

/// Below this many multiply-adds (t²·w) the trailing update is a plain loop: faer's matmul
/// costs more to set up than such a small product.
const SMALL_UPDATE: usize = 1 << 15;

/// Buffers of [`Front::update_trailing`], reused from front to front.
#[derive(Default)]
pub(super) struct TrailingScratch {
    l: Vec<f64>,
    ld: Vec<f64>,
}

/// One pivot block of D.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Pivot {
    /// A 1×1 pivot d.
    One(f64),
    /// A 2×2 pivot [[a, b], [b, c]] occupying two consecutive positions.
    Two(f64, f64, f64),
}

/// A dense front during its partial factorisation.
pub(super) struct Front<'a> {
    /// Dimension f.
    pub size: usize,
    /// Fully-summed leading rows/columns.
    pub nfs: usize,
    /// The f×f matrix, column-major; only the lower triangle is used. On return the first
    /// `npiv` columns hold L below the diagonal (unit diagonal implied; the (k+1, k) entry of a
    /// 2×2 pivot at k still holds the block's off-diagonal and is not part of L), and the
    /// trailing block the Schur complement.
    pub a: &'a mut [f64],
    /// Global index of each front position, permuted with the pivots.
    pub idx: &'a mut [usize],
}

impl Front<'_> {
    fn at(&self, i: usize, j: usize) -> f64 {
        let (r, c) = if i >= j { (i, j) } else { (j, i) };
        self.a[r + c * self.size]
    }

    /// Largest |a_ij| over the rows i ≥ `from` of column j, skipping rows `skip`: the part
    /// left of the diagonal is row j of the earlier columns, the rest column j below it.
    fn column_max(&self, j: usize, from: usize, skip: [usize; 2]) -> f64 {
        let f = self.size;
        let left = (from..j)
            .filter(|c| !skip.contains(c))
            .fold(0.0f64, |m, c| m.max(self.a[j + c * f].abs()));
        let below = &self.a[j + 1 + j * f..(j + 1) * f];
        let skipped = |i: usize| skip.contains(&(j + 1 + i));
        if skip.iter().all(|&s| s <= j) {
            below.iter().fold(left, |m, v| m.max(v.abs()))
        } else {
            below
                .iter()
                .enumerate()
                .filter(|(i, _)| !skipped(*i))
                .fold(left, |m, (_, v)| m.max(v.abs()))
        }
    }

    /// The fully-summed position r ≠ j (from `from` on) with the largest |a_rj|.
    fn partner(&self, j: usize, from: usize) -> Option<usize> {
        let f = self.size;
        let mut best: Option<(usize, f64)> = None;
        for r in (from..self.nfs).filter(|&r| r != j) {
            let v = if r < j {
                self.a[j + r * f]
            } else {
                self.a[r + j * f]
            }
            .abs();
            if best.is_none_or(|(_, m)| v > m) {
                best = Some((r, v));
            }
        }
        best.map(|(r, _)| r)
    }

    /// Exchanges positions p < q symmetrically (rows and columns), lower storage.
    fn swap(&mut self, p: usize, q: usize) {
        if p == q {
            return;
        }
        let (p, q) = (p.min(q), p.max(q));
        let f = self.size;
        for c in 0..p {
            self.a.swap(p + c * f, q + c * f);
        }
        self.a.swap(p + p * f, q + q * f);
        for i in p + 1..q {
            self.a.swap(i + p * f, q + i * f);
        }
        for i in q + 1..f {
            self.a.swap(i + p * f, i + q * f);
        }
        self.idx.swap(p, q);
    }

    /// The pivot the threshold test accepts for column j (at position ≥ k), with the partner
    /// position of a 2×2 pivot.
    fn choose(&self, k: usize, j: usize, u: f64, zero_tol: f64) -> Option<(Pivot, usize)> {
        let ajj = self.at(j, j);
        let gamma = self.column_max(j, k, [j, j]);
        if gamma == 0.0 && ajj.abs() <= zero_tol {
            return None;
        }
        if ajj.abs() > zero_tol && ajj.abs() >= u * gamma {
            return Some((Pivot::One(ajj), j));
        }
        let r = self.partner(j, k)?;
        let (b, c) = (self.at(r, j), self.at(r, r));
        let det = ajj * c - b * b;
        let scale = (ajj * c).abs() + b * b;
        if b == 0.0 || det.abs() <= 4.0 * f64::EPSILON * scale {
            return None;
        }
        let gj = self.column_max(j, k, [j, r]);
        let gr = self.column_max(r, k, [j, r]);
        let bound = det.abs() / u;
        let accept = c.abs() * gj + b.abs() * gr <= bound && b.abs() * gj + ajj.abs() * gr <= bound;
        accept.then_some((Pivot::Two(ajj, b, c), r))
    }

    /// Eliminates the pivot at position k (1×1) or k, k+1 (2×2): updates the remaining
    /// fully-summed columns and turns the pivot columns into L. The trailing columns beyond
    /// `nfs` are updated later, all pivots at once ([`Self::update_trailing`]).
    fn eliminate(&mut self, k: usize, pivot: Pivot) {
        let f = self.size;
        let width = if matches!(pivot, Pivot::One(_)) { 1 } else { 2 };
        let first = k + width;
        let inverse = |x1: f64, x2: f64| match pivot {
            Pivot::One(d) => (x1 / d, 0.0),
            Pivot::Two(a, b, c) => {
                let det = a * c - b * b;
                ((c * x1 - b * x2) / det, (a * x2 - b * x1) / det)
            }
        };
        for j in first..self.nfs {
            let x2 = if width == 2 {
                self.a[j + (k + 1) * f]
            } else {
                0.0
            };
            let (l1, l2) = inverse(self.a[j + k * f], x2);
            for i in j..f {
                let c2 = if width == 2 {
                    self.a[i + (k + 1) * f]
                } else {
                    0.0
                };
                self.a[i + j * f] -= self.a[i + k * f] * l1 + c2 * l2;
            }
        }
        for i in first..f {
            let x2 = if width == 2 {
                self.a[i + (k + 1) * f]
            } else {
                0.0
            };
            let (l1, l2) = inverse(self.a[i + k * f], x2);
            self.a[i + k * f] = l1;
            if width == 2 {
                self.a[i + (k + 1) * f] = l2;
            }
        }
    }

    /// Partially factorises the front: appends the pivots in order to `pivots` (their
    /// positions are 0, 1, … in the permuted front). With `root` every fully-summed column is eliminated;
    /// otherwise columns that fail the threshold test stay at positions npiv..nfs.
    pub fn factor(&mut self, u: f64, zero_tol: f64, root: bool, pivots: &mut Vec<Pivot>) {
        let mut k = self.pivot_while_acceptable(0, u, zero_tol, pivots);
        if root {
            // Nothing to delay to: any non-singular pivot, then what is left is zero.
            k = self.pivot_while_acceptable(k, 0.0, zero_tol, pivots);
            while k < self.nfs {
                let d = self.at(k, k);
                if d.abs() > zero_tol {
                    self.eliminate(k, Pivot::One(d));
                } else {
                    self.zero_pivot(k);
                }
                pivots.push(Pivot::One(d));
                k += 1;
            }
        }
    }

    /// Takes pivots from position k on while some remaining fully-summed column passes the
    /// threshold test with `u`; returns the next free position.
    fn pivot_while_acceptable(
        &mut self,
        mut k: usize,
        u: f64,
        zero_tol: f64,
        pivots: &mut Vec<Pivot>,
    ) -> usize {
        while let Some((j, pivot, r)) =
            (k..self.nfs).find_map(|j| self.choose(k, j, u, zero_tol).map(|(p, r)| (j, p, r)))
        {
            self.swap(k, j);
            if matches!(pivot, Pivot::Two(..)) {
                self.swap(k + 1, if r == k { j } else { r });
            }
            self.eliminate(k, pivot);
            k += if matches!(pivot, Pivot::One(_)) { 1 } else { 2 };
            pivots.push(pivot);
        }
        k
    }

    /// Subtracts L₂₁ D L₂₁ᵀ of all `pivots` from the trailing block (rows and columns from
    /// `nfs` on, lower triangle): the contribution block the parent front adds in.
    pub fn update_trailing(&mut self, pivots: &[Pivot], scratch: &mut TrailingScratch) {
        let (f, nfs, w) = (self.size, self.nfs, pivot_width(pivots));
        let t = f - nfs;
        if t == 0 || w == 0 {
            return;
        }
        let (l, ld) = (&mut scratch.l, &mut scratch.ld);
        l.clear();
        for k in 0..w {
            l.extend_from_slice(&self.a[nfs + k * f..f + k * f]);
        }
        ld.clone_from(l);
        let mut k = 0;
        for pivot in pivots {
            if let Pivot::One(d) = *pivot {
                ld[k * t..(k + 1) * t].iter_mut().for_each(|x| *x *= d);
                k += 1;
            } else if let Pivot::Two(a, b, c) = *pivot {
                for i in 0..t {
                    let (x1, x2) = (l[i + k * t], l[i + (k + 1) * t]);
                    ld[i + k * t] = a * x1 + b * x2;
                    ld[i + (k + 1) * t] = b * x1 + c * x2;
                }
                k += 2;
            }
        }
        let trailing = &mut self.a[nfs + nfs * f..];
        if t * t * w < SMALL_UPDATE {
            for kk in 0..w {
                let (lk, ldk) = (&l[kk * t..(kk + 1) * t], &ld[kk * t..(kk + 1) * t]);
                for jj in 0..t {
                    let column = &mut trailing[jj + jj * f..t + jj * f];
                    let s = ldk[jj];
                    for (cij, lik) in column.iter_mut().zip(&lk[jj..]) {
                        *cij -= lik * s;
                    }
                }
            }
            return;
        }
        let lhs = MatRef::from_column_major_slice(ld, t, w);
        let rhs = MatRef::from_column_major_slice(l, t, w).transpose();
        let dst = MatMut::from_column_major_slice_with_stride_mut(trailing, t, t, f);
        triangular::matmul(
            dst,
            BlockStructure::TriangularLower,
            Accum::Add,
            lhs,
            BlockStructure::Rectangular,
            rhs,
            BlockStructure::Rectangular,
            -1.0,
            Par::Seq,
        );
    }

    /// A (near-)zero pivot at k: its column is dropped from L (the solve treats the pivot's
    /// inverse as 0, the pseudo-inverse of a zero eigenvalue).
    fn zero_pivot(&mut self, k: usize) {
        for i in k + 1..self.size {
            self.a[i + k * self.size] = 0.0;
        }
    }
}

/// How many positions the pivots occupy.
pub(super) fn pivot_width(pivots: &[Pivot]) -> usize {
    pivots
        .iter()
        .map(|p| if matches!(p, Pivot::One(_)) { 1 } else { 2 })
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Dense lower storage of a full symmetric matrix given row by row.
    fn lower(rows: &[&[f64]]) -> Vec<f64> {
        let n = rows.len();
        let mut a = vec![0.0; n * n];
        for j in 0..n {
            for i in j..n {
                a[i + j * n] = rows[i][j];
            }
        }
        a
    }

    #[test]
    fn a_zero_diagonal_takes_a_two_by_two_pivot() {
        // [[0, 1], [1, 0]] has no acceptable 1×1 pivot; eigenvalues ±1.
        let mut a = lower(&[&[0.0, 1.0], &[1.0, 0.0]]);
        let mut idx = vec![0, 1];
        let mut front = Front {
            size: 2,
            nfs: 2,
            a: &mut a,
            idx: &mut idx,
        };
        let mut pivots = Vec::new();
        front.factor(1e-8, 1e-13, true, &mut pivots);
        assert_eq!(pivots, vec![Pivot::Two(0.0, 1.0, 0.0)]);
    }

    #[test]
    fn a_column_failing_the_test_is_delayed_unless_at_the_root() {
        // Column 0 is tiny against its non-fully-summed entry: not pivotable in this front.
        let rows: [&[f64]; 2] = [&[1e-12, 1.0], &[1.0, 3.0]];
        for root in [false, true] {
            let mut a = lower(&rows);
            let mut idx = vec![0, 1];
            let mut front = Front {
                size: 2,
                nfs: 1,
                a: &mut a,
                idx: &mut idx,
            };
            let mut pivots = Vec::new();
            front.factor(1e-8, 1e-13, root, &mut pivots);
            assert_eq!(pivots.len(), usize::from(root));
        }
    }
}
