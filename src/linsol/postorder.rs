//! The elimination tree of a symmetrically permuted matrix and its postorder: the same
//! ordering renumbered so that every subtree is contiguous and each column's parent follows
//! its last child.
//!
//! A postorder is an equivalent ordering (Liu 1990, "The role of elimination trees in sparse
//! factorization"): the factor has the same entries and the factorisation the same
//! operations. What changes is where they are: faer finds a supernode only as a run of
//! consecutive columns each the parent of the one before, so a permutation that is not
//! postordered splits the dense fronts of nested dissection into many narrow blocks. METIS's
//! `METIS_NodeND` numbers each separator after its two halves, but its orderings of the small
//! leaf subgraphs and of the separators need not follow the elimination tree; CHOLMOD
//! postorders METIS's permutation for the same reason. faer's own AMD is postordered already.

use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::sparse::SymbolicSparseColMatRef;
use faer::sparse::linalg::cholesky::simplicial;
use faer::sparse::linalg::qr;

use super::csc::LowerCsc;

/// No parent: a root of the elimination forest.
const NONE: usize = usize::MAX;

/// The permutation `(fwd, inv)` of `csc` (`fwd[p]` the original index at position p, `inv`
/// its inverse) renumbered in a postorder of its elimination tree, children in increasing
/// order.
pub(super) fn postordered(csc: &LowerCsc, fwd: &[usize]) -> (Vec<usize>, Vec<usize>) {
    let (_, post) = elimination_tree_and_postorder(csc, &inverse(fwd));
    let fwd: Vec<usize> = post.iter().map(|&p| fwd[p]).collect();
    let inv = inverse(&fwd);
    (fwd, inv)
}

/// The inverse of the permutation `perm`.
pub(super) fn inverse(perm: &[usize]) -> Vec<usize> {
    let mut inv = vec![0; perm.len()];
    for (p, &i) in perm.iter().enumerate() {
        inv[i] = p;
    }
    inv
}

/// The elimination tree of P A Pᵀ (`inv[i]` the position of original index i) as each
/// column's parent ([`NONE`] for a root), and its depth-first postorder (`post[q]` the
/// column numbered q, every column after its children, children and roots in increasing
/// order): faer's symbolic pre-factorisation of the permuted upper triangle, and faer's
/// postorder of the tree it returns.
fn elimination_tree_and_postorder(csc: &LowerCsc, inv: &[usize]) -> (Vec<usize>, Vec<usize>) {
    let n = csc.n;
    let above = upper_columns(csc, inv);
    let upper =
        SymbolicSparseColMatRef::new_unsorted_checked(n, n, &above.start, None, &above.rows);
    let (mut etree, mut counts) = (vec![0isize; n], vec![0usize; n]);
    let mut mem = MemBuffer::new(StackReq::any_of(&[
        simplicial::prefactorize_symbolic_cholesky_scratch::<usize>(n, above.rows.len()),
        qr::postorder_scratch::<usize>(n),
    ]));
    let tree = simplicial::prefactorize_symbolic_cholesky(
        &mut etree,
        &mut counts,
        upper,
        MemStack::new(&mut mem),
    );
    let mut post = vec![0usize; n];
    qr::postorder(&mut post, tree, MemStack::new(&mut mem));
    let parent = etree
        .iter()
        .map(|&p| usize::try_from(p).unwrap_or(NONE))
        .collect();
    (parent, post)
}

/// The strictly upper triangle of P A Pᵀ by columns: `rows[start[k]..start[k + 1]]` are
/// the rows i < k of column k.
struct UpperColumns {
    start: Vec<usize>,
    rows: Vec<usize>,
}

fn upper_columns(csc: &LowerCsc, inv: &[usize]) -> UpperColumns {
    let n = csc.n;
    let entries = || {
        (0..n).flat_map(move |j| {
            csc.row_idx[csc.col_ptr[j]..csc.col_ptr[j + 1]]
                .iter()
                .filter(move |&&i| i != j)
                .map(move |&i| {
                    let (a, b) = (inv[i], inv[j]);
                    (a.min(b), a.max(b))
                })
        })
    };
    let mut start = vec![0; n + 1];
    for (_, col) in entries() {
        start[col + 1] += 1;
    }
    for k in 0..n {
        start[k + 1] += start[k];
    }
    let mut next = start[..n].to_vec();
    let mut rows = vec![0; start[n]];
    for (row, col) in entries() {
        rows[next[col]] = row;
        next[col] += 1;
    }
    UpperColumns { start, rows }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linsol::SymmetricPattern;

    /// Two paths that meet at a hub, numbered alternately: the postorder numbers one path,
    /// then the other, then the hub, so that within each path every column's parent is the
    /// next column.
    #[test]
    fn a_postorder_numbers_children_before_parents_and_subtrees_contiguously() {
        // Two separate paths 0 – 2 – 4 and 1 – 3 – 5 joined at 6: the forest of the
        // identity order is 0 → 2 → 4 → 6 and 1 → 3 → 5 → 6.
        let edges = [(2, 0), (4, 2), (6, 4), (3, 1), (5, 3), (6, 5)];
        let (mut rows, mut cols): (Vec<usize>, Vec<usize>) = edges.iter().copied().unzip();
        rows.extend(0..7);
        cols.extend(0..7);
        let csc = LowerCsc::new(&SymmetricPattern::new(7, rows, cols));
        let identity: Vec<usize> = (0..7).collect();
        let (parent, _) = elimination_tree_and_postorder(&csc, &identity);
        assert_eq!(parent, vec![2, 3, 4, 5, 6, 6, NONE]);
        let (fwd, inv) = postordered(&csc, &identity);
        assert_eq!(fwd, vec![0, 2, 4, 1, 3, 5, 6]);
        for (p, &i) in fwd.iter().enumerate() {
            assert_eq!(inv[i], p);
        }
        // Renumbered, each column's parent is the next column within a path.
        let (parent, _) = elimination_tree_and_postorder(&csc, &inv);
        assert_eq!(parent, vec![1, 2, 6, 4, 5, 6, NONE]);
    }
}
