//! Fill-reducing orderings of the sparse factorisations and the symbolic analysis under them:
//! faer's approximate minimum degree (AMD), METIS's nested dissection (built from METIS's
//! vendored sources by `metis-sys`, no system library), or a choice between them by the
//! structure of the matrix ([`Ordering::Auto`]).
//!
//! On 2-D and 3-D grids nested dissection has asymptotically less fill than minimum degree
//! (George 1973: O(n log n) entries and O(n^1.5) work on a 2-D grid), which is why MUMPS orders
//! with METIS when it is linked; on small or irregular matrices AMD is cheaper to compute and
//! often as good or better.

use faer::Side;
use faer::perm::PermRef;
use faer::sparse::SymbolicSparseColMatRef;
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::linalg::cholesky::{
    CholeskySymbolicParams, SymbolicCholesky, SymbolicCholeskyRaw, SymmetricOrdering,
    factorize_symbolic_cholesky,
};

use super::LinsolError;
use super::csc::LowerCsc;
use super::postorder::postordered;

/// The fill-reducing ordering of a sparse factorisation (the option `linear_solver_order`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Ordering {
    /// AMD, unless the matrix has at least [`AUTO_MIN_ORDER`] unknowns and AMD's factor at
    /// least [`AUTO_MIN_DENSITY`] entries per column (the fill of a 3-D grid, not of a 2-D
    /// one): then METIS too, and the ordering whose factorisation takes fewer operations.
    #[default]
    Auto,
    /// Approximate minimum degree (faer's).
    Amd,
    /// Nested dissection (METIS's `METIS_NodeND`, default options: its fixed seed makes the
    /// ordering, and so every factorisation, deterministic).
    Metis,
}

/// The size from which [`Ordering::Auto`] considers METIS: below it a factorisation costs
/// little whatever the ordering.
pub const AUTO_MIN_ORDER: usize = 10_000;

/// The entries per column of AMD's factor from which [`Ordering::Auto`] computes METIS's
/// ordering too. On 2-D grid KKT matrices AMD's factor holds 18–58 per column (n = 10⁴–10⁶)
/// and METIS's 20–30% fewer entries factorised no faster with faer, while its ordering cost
/// about 6.5 times AMD's whole analysis; on 3-D grids AMD's holds 170–470 and METIS's factor
/// was 1.1–2.7 times faster, its ordering paid for within one or two factorisations
/// (benches/README.md, "Orderings and a parallel factor").
pub const AUTO_MIN_DENSITY: usize = 150;

/// The symbolic factorisation of the lower-triangle structure `csc` under `ordering`, with
/// faer choosing the supernodal or simplicial layout by `threshold`.
pub(super) fn analyze(
    csc: &LowerCsc,
    ordering: Ordering,
    threshold: SupernodalThreshold,
) -> Result<SymbolicCholesky<usize>, LinsolError> {
    match ordering {
        Ordering::Amd => symbolic(csc, SymmetricOrdering::Amd, threshold),
        Ordering::Metis => match nested_dissection(csc, threshold)? {
            Some(metis) => Ok(metis),
            None => symbolic(csc, SymmetricOrdering::Amd, threshold),
        },
        Ordering::Auto => {
            let amd = symbolic(csc, SymmetricOrdering::Amd, threshold)?;
            if csc.n < AUTO_MIN_ORDER || amd.len_val() < AUTO_MIN_DENSITY * csc.n {
                return Ok(amd);
            }
            let Some(metis) = nested_dissection(csc, threshold)? else {
                return Ok(amd);
            };
            Ok(if operations(&metis) < operations(&amd) {
                metis
            } else {
                amd
            })
        }
    }
}

/// The multiply-adds of a numeric factorisation on `symbolic`: Σ (column count)² over the
/// columns, each supernode's columns counted with the rows below them.
pub(super) fn operations(symbolic: &SymbolicCholesky<usize>) -> f64 {
    let square = |c: usize| (c as f64) * (c as f64);
    match symbolic.raw() {
        SymbolicCholeskyRaw::Simplicial(s) => {
            s.col_ptr().windows(2).map(|w| square(w[1] - w[0])).sum()
        }
        SymbolicCholeskyRaw::Supernodal(s) => (0..s.n_supernodes())
            .map(|k| {
                let width = s.supernode_end()[k] - s.supernode_begin()[k];
                let below = s.supernode(k).pattern().len();
                (1..=width).map(|i| square(i + below)).sum::<f64>()
            })
            .sum(),
    }
}

fn symbolic(
    csc: &LowerCsc,
    ordering: SymmetricOrdering<'_, usize>,
    threshold: SupernodalThreshold,
) -> Result<SymbolicCholesky<usize>, LinsolError> {
    let structure =
        SymbolicSparseColMatRef::new_checked(csc.n, csc.n, &csc.col_ptr, None, &csc.row_idx);
    let params = CholeskySymbolicParams {
        supernodal_flop_ratio_threshold: threshold,
        ..Default::default()
    };
    factorize_symbolic_cholesky(structure, Side::Lower, ordering, params)
        .map_err(|e| LinsolError::Analysis(format!("{e:?}")))
}

/// The symbolic factorisation under METIS's nested dissection, postordered
/// ([`postordered`]: the same fill, its supernodes contiguous); `None` for a matrix without
/// off-diagonal entries, where there is nothing to order.
fn nested_dissection(
    csc: &LowerCsc,
    threshold: SupernodalThreshold,
) -> Result<Option<SymbolicCholesky<usize>>, LinsolError> {
    let Some(metis) = metis_node_nd(csc)? else {
        return Ok(None);
    };
    let (fwd, inv) = postordered(csc, &metis);
    let perm = PermRef::new_checked(&fwd, &inv, csc.n);
    symbolic(csc, SymmetricOrdering::Custom(perm), threshold).map(Some)
}

/// Serialises the calls into METIS: its random-number generator (GKlib's Mersenne twister) is
/// one global state, seeded at the start of each call, so two orderings computed at once on
/// two threads would draw from each other's sequence and the orderings, and with them the
/// factorisations, would depend on timing (seen in the test suite's parallel threads).
static METIS: std::sync::Mutex<()> = std::sync::Mutex::new(());

/// METIS's nested-dissection permutation of the graph of `csc` (an edge per off-diagonal
/// entry): `fwd[p]` is the original index at permuted position p (METIS's `perm`). `None`
/// for a matrix without off-diagonal entries.
fn metis_node_nd(csc: &LowerCsc) -> Result<Option<Vec<usize>>, LinsolError> {
    let n = csc.n;
    let (xadj, adjncy) = adjacency(csc)?;
    if adjncy.is_empty() {
        return Ok(None);
    }
    let mut nvtxs = index(n, "unknowns")?;
    let mut options = [0; metis_sys::METIS_NOPTIONS as usize];
    let mut perm = vec![0; n];
    let mut iperm = vec![0; n];
    let (mut xadj, mut adjncy) = (xadj, adjncy);
    // A poisoned lock only means another ordering panicked; METIS reseeds on every call.
    let _serial = METIS.lock().unwrap_or_else(|e| e.into_inner());
    // SAFETY: the arrays have the lengths METIS_NodeND reads and writes (xadj n + 1, adjncy
    // xadj[n], perm and iperm n, options METIS_NOPTIONS), no vertex weights (null), and METIS
    // keeps no pointer to them after it returns.
    let status = unsafe {
        metis_sys::METIS_SetDefaultOptions(options.as_mut_ptr());
        options[metis_sys::moptions_et_METIS_OPTION_NUMBERING as usize] = 0;
        metis_sys::METIS_NodeND(
            &mut nvtxs,
            xadj.as_mut_ptr(),
            adjncy.as_mut_ptr(),
            std::ptr::null_mut(),
            options.as_mut_ptr(),
            perm.as_mut_ptr(),
            iperm.as_mut_ptr(),
        )
    };
    if status != metis_sys::rstatus_et_METIS_OK {
        return Err(LinsolError::Analysis(format!(
            "METIS_NodeND failed with status {status}"
        )));
    }
    Ok(Some(perm.into_iter().map(|i| i as usize).collect()))
}

/// The symmetric adjacency structure of `csc` in METIS's compressed form (both directions of
/// each off-diagonal entry, no self loops).
fn adjacency(
    csc: &LowerCsc,
) -> Result<(Vec<metis_sys::idx_t>, Vec<metis_sys::idx_t>), LinsolError> {
    let n = csc.n;
    let below = |j: usize| {
        csc.row_idx[csc.col_ptr[j]..csc.col_ptr[j + 1]]
            .iter()
            .copied()
            .filter(move |&i| i != j)
    };
    let mut degree = vec![0usize; n];
    for j in 0..n {
        for i in below(j) {
            degree[i] += 1;
            degree[j] += 1;
        }
    }
    let mut start = vec![0usize; n + 1];
    for j in 0..n {
        start[j + 1] = start[j] + degree[j];
    }
    let mut next = start[..n].to_vec();
    let mut adjncy = vec![0; start[n]];
    for j in 0..n {
        for i in below(j) {
            adjncy[next[i]] = index(j, "indices")?;
            next[i] += 1;
            adjncy[next[j]] = index(i, "indices")?;
            next[j] += 1;
        }
    }
    let xadj = start
        .into_iter()
        .map(|s| index(s, "adjacency entries"))
        .collect::<Result<_, _>>()?;
    Ok((xadj, adjncy))
}

/// `value` as METIS's 32-bit index, or an error naming what overflowed.
fn index(value: usize, what: &str) -> Result<metis_sys::idx_t, LinsolError> {
    metis_sys::idx_t::try_from(value).map_err(|_| {
        LinsolError::Analysis(format!(
            "METIS: {value} {what} exceed its 32-bit indices; use linear_solver_order=amd"
        ))
    })
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;
    use crate::linsol::SymmetricPattern;

    /// The Laplacian of a grid with `sides` points along each axis (5-point in 2-D, 7-point
    /// in 3-D), lower triangle.
    pub(in crate::linsol) fn grid(sides: &[usize]) -> LowerCsc {
        let n: usize = sides.iter().product();
        let (mut rows, mut cols) = (vec![], vec![]);
        let mut stride = 1;
        let strides: Vec<usize> = sides
            .iter()
            .map(|&s| {
                let here = stride;
                stride *= s;
                here
            })
            .collect();
        for k in 0..n {
            rows.push(k);
            cols.push(k);
            for (&side, &step) in sides.iter().zip(&strides) {
                if (k / step) % side + 1 < side {
                    rows.push(k + step);
                    cols.push(k);
                }
            }
        }
        LowerCsc::new(&SymmetricPattern::new(n, rows, cols))
    }

    /// On a 2-D grid (150 × 150) METIS's factor is smaller than AMD's, as George's bound
    /// predicts; the automatic choice keeps AMD there, whose factor is too sparse for the
    /// difference to pay for METIS's ordering.
    #[test]
    fn nested_dissection_has_less_fill_than_amd_on_a_2d_grid_yet_auto_keeps_amd() {
        let csc = grid(&[150, 150]);
        let amd = analyze(&csc, Ordering::Amd, SupernodalThreshold::AUTO).unwrap();
        let metis = analyze(&csc, Ordering::Metis, SupernodalThreshold::AUTO).unwrap();
        assert!(
            metis.len_val() < amd.len_val(),
            "METIS {} against AMD {}",
            metis.len_val(),
            amd.len_val()
        );
        assert!(amd.len_val() < AUTO_MIN_DENSITY * csc.n);
        let auto = analyze(&csc, Ordering::Auto, SupernodalThreshold::AUTO).unwrap();
        assert_eq!(auto.len_val(), amd.len_val());
    }

    /// On a 3-D grid (30³) AMD's factor is dense enough for the automatic choice to try
    /// METIS, whose factorisation takes fewer operations, and keep it.
    #[test]
    fn auto_takes_metis_on_a_3d_grid() {
        let csc = grid(&[30, 30, 30]);
        let amd = analyze(&csc, Ordering::Amd, SupernodalThreshold::AUTO).unwrap();
        let metis = analyze(&csc, Ordering::Metis, SupernodalThreshold::AUTO).unwrap();
        assert!(amd.len_val() >= AUTO_MIN_DENSITY * csc.n);
        assert!(
            operations(&metis) < 0.8 * operations(&amd),
            "METIS {:e} against AMD {:e}",
            operations(&metis),
            operations(&amd)
        );
        let auto = analyze(&csc, Ordering::Auto, SupernodalThreshold::AUTO).unwrap();
        assert_eq!(auto.len_val(), metis.len_val());
    }

    /// METIS's permutation as it comes and postordered: the same entries of L (a postorder
    /// is an equivalent ordering), in fewer supernodes.
    #[test]
    fn postordering_metis_keeps_its_fill_in_fewer_supernodes() {
        let supernodes = |s: &SymbolicCholesky<usize>| match s.raw() {
            SymbolicCholeskyRaw::Supernodal(s) => s.n_supernodes(),
            SymbolicCholeskyRaw::Simplicial(_) => panic!("a grid KKT is supernodal"),
        };
        for sides in [&[60, 60][..], &[16, 16, 16]] {
            let csc = grid(sides);
            let metis = metis_node_nd(&csc).unwrap().unwrap();
            let raw_inverse = super::super::postorder::inverse(&metis);
            let perm = || PermRef::new_checked(&metis, &raw_inverse, csc.n);
            let layout = |threshold| {
                let raw = symbolic(&csc, SymmetricOrdering::Custom(perm()), threshold).unwrap();
                let post = nested_dissection(&csc, threshold).unwrap().unwrap();
                (raw, post)
            };
            let (raw, post) = layout(SupernodalThreshold::FORCE_SIMPLICIAL);
            assert_eq!(post.len_val(), raw.len_val(), "{sides:?}: the entries of L");
            let (raw, post) = layout(SupernodalThreshold::FORCE_SUPERNODAL);
            assert!(
                supernodes(&post) < supernodes(&raw),
                "{sides:?}: {} supernodes postordered, {} as METIS numbers them",
                supernodes(&post),
                supernodes(&raw)
            );
        }
    }

    /// A diagonal matrix has no graph to dissect: METIS is not called and AMD's (trivial)
    /// analysis stands.
    #[test]
    fn a_diagonal_matrix_needs_no_dissection() {
        let csc = LowerCsc::new(&SymmetricPattern::new(3, vec![0, 1, 2], vec![0, 1, 2]));
        assert!(metis_node_nd(&csc).unwrap().is_none());
        assert_eq!(
            analyze(&csc, Ordering::Metis, SupernodalThreshold::AUTO)
                .unwrap()
                .nrows(),
            3
        );
    }
}
