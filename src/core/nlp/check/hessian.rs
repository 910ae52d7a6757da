//! The second-order part of the derivative checker: the Hessians of f and of each g_k against
//! central differences of the NLP's own first derivatives, in O(nnz) memory.
//!
//! Exact side: the NLP gives only Lagrangian Hessians ∇²(σf + Σλ_k g_k). Constraints that share
//! no variable are evaluated together (λ = 1 on a group of a greedy colouring of the
//! constraints' intersection graph): an entry (r, c) of such a sum belongs to the one member
//! that depends on both x_r and x_c. A group whose sum has a non-zero no member can own (a
//! second derivative in variables the constraint does not depend on, a defect) is evaluated
//! member by member instead. A chain or grid model needs a handful of groups, not m Hessians.
//!
//! FD side: for each variable c, the central difference (the central scheme's best step,
//! 6e-6·max(1, |x_c|), whatever the first-order check uses) of the Jacobian values and the gradient along e_c gives
//! ∂²g_k/∂x_r∂x_c for every Jacobian entry (k, r) and ∂²f/∂x_r∂x_c for every r, compared on the
//! lower triangle r ≥ c.

use super::{CheckFailure, EntryCheck, EntryKind, Progress, entry};
use crate::ad::fd::{self, Scheme};
use crate::ad::{EvalResult, SparsityPattern};
use crate::nlp::Nlp;

/// A difference of size at most this outside the Hessian pattern, and where the exact Hessian
/// has no entry, is taken as zero (well above the FD rounding floor ε‖∇‖/h ≈ 4e-11‖∇‖).
const ZERO_FD: f64 = 1e-6;

/// The exact non-zero Hessian entries, (function, row, column, value), lower triangle,
/// function m being the objective; each (function, row, column) once.
type Owned = Vec<(usize, usize, usize, f64)>;

/// The second-order entries (objective and every constraint) and the variables whose
/// differences failed.
pub(super) fn compare_second(
    nlp: &dyn Nlp,
    x: &[f64],
    tol: f64,
    progress: &mut Progress,
) -> EvalResult<(Vec<EntryCheck>, Vec<CheckFailure>)> {
    let info = nlp.info();
    let (n, m) = (info.n(), info.m());
    let jac = nlp.jacobian_pattern();
    let (owned, mut entries) = exact_hessians(nlp, x, tol)?;
    let hess = nlp.hessian_pattern();
    let nnz = jac.nnz();
    let first = |x: &[f64], out: &mut [f64]| {
        nlp.jacobian(x, &mut out[..nnz])?;
        nlp.gradient(x, &mut out[nnz..])
    };
    let b = &info.variable_bounds;
    let step = (Scheme::Central.default_step(), Scheme::Central);
    let by_column = by_column(owned, n);
    let mut compare = |k: usize, (r, c): (usize, usize), ad: f64, fd: f64| {
        let in_pattern = hess.find(r, c).is_some();
        let (kind, name) = second_name(info, k, (r, c));
        entries.push(entry(kind, name, (r, c), ad, fd, in_pattern, tol));
    };
    let failed = fd::columns_within(first, nnz + n, x, step, (&b.lower, &b.upper), |c, d| {
        let fd_of = |k: usize, r: usize| match k == m {
            true => d[nnz + r],
            false => jac.find(k, r).map_or(0.0, |p| d[p]),
        };
        for &(k, r, ad) in &by_column[c] {
            compare(k, (r, c), ad, fd_of(k, r));
        }
        // differences the exact Hessians have no entry for: Jacobian entries are sorted by
        // variable, those with r ≥ c are a suffix
        let from = jac.cols().partition_point(|&col| col < c);
        let jacobian = (from..nnz).map(|p| (jac.rows()[p], jac.cols()[p], d[p]));
        let objective = (c..n).map(|r| (m, r, d[nnz + r]));
        let key = |&(k, r, _): &(usize, usize, f64)| (k, r);
        for (k, r, fd) in jacobian.chain(objective) {
            if fd.abs() > ZERO_FD && by_column[c].binary_search_by_key(&(k, r), key).is_err() {
                compare(k, (r, c), 0.0, fd);
            }
        }
        progress.column("second derivatives");
    })?;
    let failures = failed
        .into_iter()
        .map(|f| {
            let name = info.variable_names[f.variable].clone();
            CheckFailure {
                variable: f.variable,
                affected: vec![format!("the Hessian column of {name}")],
                name,
                at: f.at,
                message: f.message,
            }
        })
        .collect();
    Ok((entries, failures))
}

/// The owned entries of each column c: (function, row, value), sorted by (function, row).
fn by_column(owned: Owned, n: usize) -> Vec<Vec<(usize, usize, f64)>> {
    let mut columns = vec![Vec::new(); n];
    for (k, r, c, v) in owned {
        columns[c].push((k, r, v));
    }
    for column in &mut columns {
        column.sort_by_key(|&(k, r, _)| (k, r));
    }
    columns
}

/// The readable name of entry (r, c) of the Hessian of function k (m: the objective).
fn second_name(
    info: &crate::nlp::ProblemInfo,
    k: usize,
    (r, c): (usize, usize),
) -> (EntryKind, String) {
    let (vr, vc) = (&info.variable_names[r], &info.variable_names[c]);
    if k == info.m() {
        (EntryKind::ObjectiveHessian, format!("hess_f[{vr}, {vc}]"))
    } else {
        let kind = EntryKind::ConstraintHessian { constraint: k };
        (
            kind,
            format!("hess_{}[{vr}, {vc}]", info.constraint_names[k]),
        )
    }
}

/// Every function's non-zero exact Hessian entries, and as finished entries those that no
/// function depending on both variables can own (their true value is 0: the constraint does
/// not depend on one of the two variables).
fn exact_hessians(nlp: &dyn Nlp, x: &[f64], tol: f64) -> EvalResult<(Owned, Vec<EntryCheck>)> {
    let info = nlp.info();
    let (n, m) = (info.n(), info.m());
    let hess = nlp.hessian_pattern();
    let vars = variables_of(nlp.jacobian_pattern(), m);
    let mut values = vec![0.0; hess.nnz()];
    let mut owned = Owned::new();
    nlp.hessian(x, 1.0, &vec![0.0; m], &mut values)?;
    for ((r, c), &v) in hess.entries().zip(&values) {
        if v != 0.0 {
            owned.push((m, r, c, v));
        }
    }
    let mut stray = Vec::new();
    let mut owner = vec![usize::MAX; n];
    let mut lambda = vec![0.0; m];
    for group in disjoint_groups(&vars, n) {
        set(&mut lambda, &group, 1.0);
        nlp.hessian(x, 0.0, &lambda, &mut values)?;
        set(&mut lambda, &group, 0.0);
        for &k in &group {
            set(&mut owner, &vars[k], k);
        }
        let owner_of =
            |r: usize, c: usize| Some(owner[r]).filter(|&k| k != usize::MAX && owner[c] == k);
        let all_owned = hess
            .entries()
            .zip(&values)
            .all(|((r, c), &v)| v == 0.0 || owner_of(r, c).is_some());
        if all_owned {
            for ((r, c), &v) in hess.entries().zip(&values) {
                if let Some(k) = owner_of(r, c).filter(|_| v != 0.0) {
                    owned.push((k, r, c, v));
                }
            }
        } else {
            for &k in &group {
                lambda[k] = 1.0;
                nlp.hessian(x, 0.0, &lambda, &mut values)?;
                lambda[k] = 0.0;
                for ((r, c), &v) in hess.entries().zip(&values).filter(|(_, v)| **v != 0.0) {
                    if owner[r] == k && owner[c] == k {
                        owned.push((k, r, c, v));
                    } else {
                        let (kind, name) = second_name(info, k, (r, c));
                        stray.push(entry(kind, name, (r, c), v, 0.0, true, tol));
                    }
                }
            }
        }
        for &k in &group {
            set(&mut owner, &vars[k], usize::MAX);
        }
    }
    Ok((owned, stray))
}

fn set<T: Copy>(values: &mut [T], at: &[usize], value: T) {
    for &i in at {
        values[i] = value;
    }
}

/// The variables each constraint depends on, from the Jacobian pattern.
fn variables_of(jac: &SparsityPattern, m: usize) -> Vec<Vec<usize>> {
    let mut vars = vec![Vec::new(); m];
    for (k, c) in jac.entries() {
        vars[k].push(c);
    }
    vars
}

/// Groups of constraints no two of which share a variable: greedy colouring in constraint
/// order, each constraint taking the smallest colour none of its neighbours (constraints
/// sharing a variable with it) has taken.
fn disjoint_groups(vars: &[Vec<usize>], n: usize) -> Vec<Vec<usize>> {
    let mut constraints_of = vec![Vec::new(); n];
    for (k, vs) in vars.iter().enumerate() {
        for &v in vs {
            constraints_of[v].push(k);
        }
    }
    let mut colour = vec![usize::MAX; vars.len()];
    // taken_by[c] == k: colour c is taken by a neighbour of constraint k
    let mut taken_by: Vec<usize> = Vec::new();
    let mut groups: Vec<Vec<usize>> = Vec::new();
    for (k, vs) in vars.iter().enumerate() {
        for &v in vs {
            for &other in &constraints_of[v] {
                if colour[other] != usize::MAX {
                    taken_by[colour[other]] = k;
                }
            }
        }
        let free = taken_by
            .iter()
            .position(|&t| t != k)
            .unwrap_or(taken_by.len());
        if free == taken_by.len() {
            taken_by.push(usize::MAX);
            groups.push(Vec::new());
        }
        colour[k] = free;
        groups[free].push(k);
    }
    groups
}

#[cfg(test)]
mod tests {
    use super::disjoint_groups;

    #[test]
    fn groups_share_no_variable_and_a_chain_needs_two() {
        // constraints k on variables (k, k + 1): a chain, two colours
        let chain: Vec<Vec<usize>> = (0..9).map(|k| vec![k, k + 1]).collect();
        let groups = disjoint_groups(&chain, 10);
        assert_eq!(groups, vec![vec![0, 2, 4, 6, 8], vec![1, 3, 5, 7]]);
        // one variable in every constraint: every constraint alone
        let star: Vec<Vec<usize>> = (0..4).map(|k| vec![0, k + 1]).collect();
        assert_eq!(disjoint_groups(&star, 5).len(), 4);
    }
}
