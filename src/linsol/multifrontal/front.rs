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

use faer::linalg::matmul::matmul;
use faer::linalg::matmul::triangular::{self, BlockStructure};
use faer::{Accum, MatMut, MatRef, Par};

use super::MultifrontalOptions;

/// Below this many multiply-adds a column update is a plain loop: faer's matmul costs more to
/// set up than such a small product.
const SMALL_UPDATE: usize = 1 << 15;

/// Buffers of [`Front::update_columns`], reused from front to front.
#[derive(Default)]
pub(super) struct UpdateScratch {
    l: Vec<f64>,
    ld: Vec<f64>,
}

/// The block of fully-summed columns being pivoted: positions `start..end`, its pivots
/// appended to the pivot list from `first_pivot` on.
struct Block {
    start: usize,
    first_pivot: usize,
    end: usize,
}

/// One pivot block of D.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Pivot {
    /// A 1×1 pivot d.
    One(f64),
    /// A 2×2 pivot [[a, b], [b, c]] occupying two consecutive positions.
    Two(f64, f64, f64),
}

impl Pivot {
    /// How many positions the pivot occupies.
    pub fn width(self) -> usize {
        match self {
            Self::One(_) => 1,
            Self::Two(..) => 2,
        }
    }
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

    /// The position r ≠ j in `from..end` with the largest |a_rj|.
    fn partner(&self, j: usize, from: usize, end: usize) -> Option<usize> {
        let f = self.size;
        let mut best: Option<(usize, f64)> = None;
        for r in (from..end).filter(|&r| r != j) {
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
    /// position of a 2×2 pivot. The partner is the fully-summed position with the largest
    /// |a_rj|; one beyond the block is first brought into it ([`Self::extend_block`]).
    fn choose(
        &mut self,
        k: usize,
        j: usize,
        block: &mut Block,
        pivots: &[Pivot],
        u: f64,
        zero_tol: f64,
    ) -> Option<(Pivot, usize)> {
        let ajj = self.at(j, j);
        let gamma = self.column_max(j, k, [j, j]);
        if gamma == 0.0 && ajj.abs() <= zero_tol {
            return None;
        }
        if ajj.abs() > zero_tol && ajj.abs() >= u * gamma {
            return Some((Pivot::One(ajj), j));
        }
        let mut r = self.partner(j, k, self.nfs)?;
        if r >= block.end {
            self.extend_block(r, block, &pivots[block.first_pivot..]);
            r = block.end - 1;
        }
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

    /// Brings position q ≥ `block.end` into the block: swaps it to the block's end and
    /// applies the block's pivots so far (`block_pivots`, from `block.start`) to its column,
    /// as the eliminations applied them to the block's own columns.
    fn extend_block(&mut self, q: usize, block: &mut Block, block_pivots: &[Pivot]) {
        let (f, e) = (self.size, block.end);
        self.swap(e, q);
        let mut p = block.start;
        for pivot in block_pivots {
            match *pivot {
                Pivot::One(d) => {
                    let y = d * self.a[e + p * f];
                    for i in e..f {
                        self.a[i + e * f] -= self.a[i + p * f] * y;
                    }
                }
                Pivot::Two(a, b, c) => {
                    let (l1, l2) = (self.a[e + p * f], self.a[e + (p + 1) * f]);
                    let (y1, y2) = (a * l1 + b * l2, b * l1 + c * l2);
                    for i in e..f {
                        self.a[i + e * f] -= self.a[i + p * f] * y1 + self.a[i + (p + 1) * f] * y2;
                    }
                }
            }
            p += pivot.width();
        }
        block.end += 1;
    }

    /// Eliminates the pivot at position k (1×1) or k, k+1 (2×2): updates the block's other
    /// fully-summed columns (up to `end`) and turns the pivot columns into L. The columns from
    /// `end` on are updated later, by [`Self::update_columns`].
    fn eliminate(&mut self, k: usize, pivot: Pivot, end: usize) {
        let f = self.size;
        let two = pivot.width() == 2;
        let first = k + pivot.width();
        let inverse = |x1: f64, x2: f64| match pivot {
            Pivot::One(d) => (x1 / d, 0.0),
            Pivot::Two(a, b, c) => {
                let det = a * c - b * b;
                ((c * x1 - b * x2) / det, (a * x2 - b * x1) / det)
            }
        };
        let second = |a: &[f64], i: usize| if two { a[i + (k + 1) * f] } else { 0.0 };
        for j in first..end {
            let (l1, l2) = inverse(self.a[j + k * f], second(self.a, j));
            for i in j..f {
                let c2 = second(self.a, i);
                self.a[i + j * f] -= self.a[i + k * f] * l1 + c2 * l2;
            }
        }
        for i in first..f {
            let (l1, l2) = inverse(self.a[i + k * f], second(self.a, i));
            self.a[i + k * f] = l1;
            if two {
                self.a[i + (k + 1) * f] = l2;
            }
        }
    }

    /// Partially factorises the front: appends the pivots in order to `pivots` (their
    /// positions are 0, 1, … in the permuted front) and subtracts their L D Lᵀ from the
    /// trailing block (rows and columns from `nfs` on): the contribution block the parent
    /// front adds in. With `root` every fully-summed column is eliminated; otherwise columns
    /// that fail the threshold test stay at positions npiv..nfs.
    pub fn factor(
        &mut self,
        options: &MultifrontalOptions,
        root: bool,
        pivots: &mut Vec<Pivot>,
        scratch: &mut UpdateScratch,
    ) {
        let first = pivots.len();
        let zero_tol = options.zero_pivot_tol;
        let mut k = self.pivot_in_blocks(0, options.pivot_tol, options, pivots, scratch);
        if root {
            // Nothing to delay to: any non-singular pivot, then what is left is zero.
            k = self.pivot_in_blocks(k, 0.0, options, pivots, scratch);
            while k < self.nfs {
                let d = self.at(k, k);
                if d.abs() > zero_tol {
                    self.eliminate(k, Pivot::One(d), self.nfs);
                } else {
                    self.zero_pivot(k);
                }
                pivots.push(Pivot::One(d));
                k += 1;
            }
        }
        self.update_columns(0, &pivots[first..], self.nfs, self.size, scratch);
    }

    /// Takes pivots from position k on, block by block: inside a block of fully-summed
    /// columns pivots are searched and eliminated column by column, then the block's pivots
    /// update the fully-summed columns after it in one product. A block holds the columns its
    /// predecessor could not pivot and `block_size` fresh ones (and grows by the 2×2 partners
    /// brought in). Returns the next free position.
    fn pivot_in_blocks(
        &mut self,
        mut k: usize,
        u: f64,
        options: &MultifrontalOptions,
        pivots: &mut Vec<Pivot>,
        scratch: &mut UpdateScratch,
    ) -> usize {
        let block_size = options.block_size.max(1);
        let mut end = k;
        while end < self.nfs {
            let mut block = Block {
                start: k,
                first_pivot: pivots.len(),
                end: (end + block_size).min(self.nfs),
            };
            k = self.pivot_while_acceptable(k, &mut block, u, options.zero_pivot_tol, pivots);
            end = block.end;
            let block_pivots = &pivots[block.first_pivot..];
            self.update_columns(block.start, block_pivots, end, self.nfs, scratch);
        }
        k
    }

    /// Takes pivots from position k on while some column of the block passes the threshold
    /// test with `u`; returns the next free position.
    fn pivot_while_acceptable(
        &mut self,
        mut k: usize,
        block: &mut Block,
        u: f64,
        zero_tol: f64,
        pivots: &mut Vec<Pivot>,
    ) -> usize {
        let mut j = k;
        while j < block.end {
            let Some((pivot, r)) = self.choose(k, j, block, pivots, u, zero_tol) else {
                j += 1;
                continue;
            };
            self.swap(k, j);
            if pivot.width() == 2 {
                self.swap(k + 1, if r == k { j } else { r });
            }
            self.eliminate(k, pivot, block.end);
            k += pivot.width();
            pivots.push(pivot);
            j = k;
        }
        k
    }

    /// Subtracts L D Lᵀ of the `pivots` (at positions from `p0` on) from the columns
    /// `c0..c1`, rows from `c0` on (a lower trapezoid).
    fn update_columns(
        &mut self,
        p0: usize,
        pivots: &[Pivot],
        c0: usize,
        c1: usize,
        scratch: &mut UpdateScratch,
    ) {
        let (f, w) = (self.size, pivot_width(pivots));
        let (t, s) = (f - c0, c1 - c0);
        if s == 0 || w == 0 {
            return;
        }
        let (l, ld) = (&mut scratch.l, &mut scratch.ld);
        l.clear();
        for k in p0..p0 + w {
            l.extend_from_slice(&self.a[c0 + k * f..(k + 1) * f]);
        }
        ld.clone_from(l);
        let mut k = 0;
        for pivot in pivots {
            if let Pivot::One(d) = *pivot {
                ld[k * t..(k + 1) * t].iter_mut().for_each(|x| *x *= d);
            } else if let Pivot::Two(a, b, c) = *pivot {
                for i in 0..t {
                    let (x1, x2) = (l[i + k * t], l[i + (k + 1) * t]);
                    ld[i + k * t] = a * x1 + b * x2;
                    ld[i + (k + 1) * t] = b * x1 + c * x2;
                }
            }
            k += pivot.width();
        }
        let block = &mut self.a[c0 + c0 * f..];
        if t * s * w < SMALL_UPDATE {
            for kk in 0..w {
                let (lk, ldk) = (&l[kk * t..(kk + 1) * t], &ld[kk * t..(kk + 1) * t]);
                for jj in 0..s {
                    let column = &mut block[jj + jj * f..t + jj * f];
                    let x = ldk[jj];
                    for (cij, lik) in column.iter_mut().zip(&lk[jj..]) {
                        *cij -= lik * x;
                    }
                }
            }
            return;
        }
        let lhs = MatRef::from_column_major_slice(ld, t, w);
        let rhs = MatRef::from_column_major_slice(l, t, w)
            .subrows(0, s)
            .transpose();
        let dst = MatMut::from_column_major_slice_with_stride_mut(block, t, s, f);
        let (top, bottom) = dst.split_at_row_mut(s);
        triangular::matmul(
            top,
            BlockStructure::TriangularLower,
            Accum::Add,
            lhs.subrows(0, s),
            BlockStructure::Rectangular,
            rhs,
            BlockStructure::Rectangular,
            -1.0,
            Par::Seq,
        );
        matmul(
            bottom,
            Accum::Add,
            lhs.subrows(s, t - s),
            rhs,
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
    pivots.iter().map(|p| p.width()).sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Factorises the front `a` (full symmetric, column-major) with `nfs` columns fully
    /// summed, in blocks of `block_size`: the pivots, the front after factorisation and its
    /// position → index map.
    fn factorised(
        mut a: Vec<f64>,
        nfs: usize,
        root: bool,
        pivot_tol: f64,
        block_size: usize,
    ) -> (Vec<Pivot>, Vec<f64>, Vec<usize>) {
        let n = (a.len() as f64).sqrt() as usize;
        let mut idx: Vec<usize> = (0..n).collect();
        let mut front = Front {
            size: n,
            nfs,
            a: &mut a,
            idx: &mut idx,
        };
        let mut pivots = Vec::new();
        let options = MultifrontalOptions {
            pivot_tol,
            block_size,
            ..Default::default()
        };
        front.factor(&options, root, &mut pivots, &mut UpdateScratch::default());
        (pivots, a, idx)
    }

    /// The pivots of a front given row by row.
    fn pivots_of(rows: &[&[f64]], nfs: usize, root: bool) -> Vec<Pivot> {
        let n = rows.len();
        let a = (0..n * n).map(|p| rows[p % n][p / n]).collect();
        factorised(a, nfs, root, 1e-8, 32).0
    }

    #[test]
    fn blocked_elimination_leaves_the_schur_complement_of_the_pivoted_block() {
        // A KKT-like front over several pivot blocks: an indefinite part with a zero diagonal
        // every third column (2×2 pivots), coupled to 30 rows that are not fully summed.
        let (n, nfs) = (100, 70);
        let mut seed = 7u64;
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let mut a = vec![0.0; n * n];
        for j in 0..n {
            for i in j..n {
                let v = if i == j && j % 3 == 0 { 0.0 } else { next() };
                a[i + j * n] = v;
                a[j + i * n] = v;
            }
        }
        let dense = nalgebra::DMatrix::from_column_slice(n, n, &a);
        for block_size in [1, 7, 32, n] {
            let (pivots, f, idx) = factorised(a.clone(), nfs, false, 1e-8, block_size);
            assert_eq!(pivot_width(&pivots), nfs, "u = 1e-8 pivots every column");
            assert!(pivots.iter().any(|p| p.width() == 2));
            assert_schur_complement(&dense, &pivots, &f, &idx);
            // A threshold that delays columns: the delayed ones are part of the Schur
            // complement, updated by every pivot.
            let (pivots, f, idx) = factorised(a.clone(), nfs, false, 0.3, block_size);
            assert!(pivot_width(&pivots) < nfs, "u = 0.3 delays columns");
            assert_schur_complement(&dense, &pivots, &f, &idx);
        }
    }

    /// The front's block after the `pivots` is the Schur complement of the pivoted rows and
    /// columns of `dense`, in the front's order `idx`.
    fn assert_schur_complement(
        dense: &nalgebra::DMatrix<f64>,
        pivots: &[Pivot],
        f: &[f64],
        idx: &[usize],
    ) {
        let n = idx.len();
        let w = pivot_width(pivots);
        let (pivoted, rest) = idx.split_at(w);
        let a11 = dense.select_rows(pivoted).select_columns(pivoted);
        let a21 = dense.select_rows(rest).select_columns(pivoted);
        let a22 = dense.select_rows(rest).select_columns(rest);
        let schur = a22 - &a21 * a11.lu().solve(&a21.transpose()).unwrap();
        for jj in 0..n - w {
            for ii in jj..n - w {
                let (got, want) = (f[(w + ii) + (w + jj) * n], schur[(ii, jj)]);
                assert!(
                    (got - want).abs() <= 1e-10 * (1.0 + want.abs()),
                    "({ii}, {jj}): {got} vs {want}"
                );
            }
        }
    }

    #[test]
    fn a_zero_diagonal_takes_a_two_by_two_pivot() {
        // [[0, 1], [1, 0]] has no acceptable 1×1 pivot; eigenvalues ±1.
        let pivots = pivots_of(&[&[0.0, 1.0], &[1.0, 0.0]], 2, true);
        assert_eq!(pivots, vec![Pivot::Two(0.0, 1.0, 0.0)]);
    }

    #[test]
    fn a_column_failing_the_test_is_delayed_unless_at_the_root() {
        // Column 0 is tiny against its non-fully-summed entry: not pivotable in this front.
        let rows: [&[f64]; 2] = [&[1e-12, 1.0], &[1.0, 3.0]];
        for root in [false, true] {
            assert_eq!(pivots_of(&rows, 1, root).len(), usize::from(root));
        }
    }
}
