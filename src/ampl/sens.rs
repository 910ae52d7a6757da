//! sIPOPT's AMPL convention (Pirnay, López-Negrete & Biegler, *Math. Prog. Comp.* 4, 2012;
//! the `ipopt_sens` executable), which Pyomo's sensitivity toolbox
//! (`sensitivity_calculation(method='sipopt')`) and AMPL scripts speak: with `run_sens=yes`,
//! after the solve, the first-order estimate of the solution at perturbed parameter values.
//!
//! In the `.nl` file a parameter is a variable held by an equality row x_j = p₀: the row
//! carries the integer suffix `sens_init_constr` = k and the variable `sens_state_0` = k
//! (k = 1, 2, …), and `sens_state_value_s` gives the variable's perturbed value p_s of step s
//! (s = 1, …, `n_sens_steps`; `sens_state_s` = k names the variable in that step). For each
//! step stride returns x* + Σ_k (dx*/db_k)(p_s,k − p₀,k), with the rows' values b_k the
//! parameters of [`crate::solve::sensitivity`], as real suffixes: `sens_sol_state_s` on the
//! variables (the primal estimate) and on the constraints (the duals, in the `.sol` file's
//! signs), `sens_sol_state_s_z_L` and `sens_sol_state_s_z_U` on the variables (the bound
//! multipliers, as `ipopt_zL_out` and `ipopt_zU_out`).

use super::reader::{NlFile, SuffixTarget};
use super::sol::SolSuffix;
use crate::nlp::Nlp;
use crate::solve::Solution;
use crate::solve::sensitivity::{Parameter, Sensitivity, first_order, sensitivity};
use std::collections::BTreeMap;

/// The integer values of the suffix `name` on `target`, as index → value.
fn integer_suffix(nl: &NlFile, name: &str, target: SuffixTarget) -> BTreeMap<usize, i64> {
    let mut values = BTreeMap::new();
    for suffix in nl
        .suffixes
        .iter()
        .filter(|s| s.name == name && s.target == target)
    {
        for &(i, v) in &suffix.values {
            values.insert(i, v as i64);
        }
    }
    values
}

/// The real values of the variable suffix `name`, as index → value.
fn real_suffix(nl: &NlFile, name: &str) -> BTreeMap<usize, f64> {
    nl.suffixes
        .iter()
        .filter(|s| s.name == name && s.target == SuffixTarget::Variable)
        .flat_map(|s| s.values.iter().copied())
        .collect()
}

/// The parameters the `.nl` declares: for each number k, its row (`sens_init_constr`).
fn parameter_rows(nl: &NlFile) -> Result<BTreeMap<i64, usize>, String> {
    let mut rows = BTreeMap::new();
    for (row, k) in integer_suffix(nl, "sens_init_constr", SuffixTarget::Constraint) {
        if k <= 0 {
            continue;
        }
        if let Some(other) = rows.insert(k, row) {
            return Err(format!(
                "sens_init_constr = {k} is on two constraints, {other} and {row}"
            ));
        }
    }
    if rows.is_empty() {
        return Err(
            "run_sens=yes, but no constraint has a positive sens_init_constr: \
                    declare the rows x_p = p0 that hold the parameters"
                .into(),
        );
    }
    Ok(rows)
}

/// The parameter steps Δp of step `step`: for each parameter number k (in order), the
/// perturbed value of its variable (`sens_state_value_<step>`, the variable named by
/// `sens_state_<step>`, or `sens_state_0`) minus its value at the solution.
fn step_changes(nl: &NlFile, numbers: &[i64], x: &[f64], step: usize) -> Result<Vec<f64>, String> {
    let mut state = integer_suffix(nl, &format!("sens_state_{step}"), SuffixTarget::Variable);
    if state.is_empty() {
        state = integer_suffix(nl, "sens_state_0", SuffixTarget::Variable);
    }
    let values = real_suffix(nl, &format!("sens_state_value_{step}"));
    numbers
        .iter()
        .map(|&k| {
            let variable = state
                .iter()
                .find(|&(_, &v)| v == k)
                .map(|(&j, _)| j)
                .ok_or_else(|| {
                    format!("no variable has sens_state_{step} = {k} (parameter {k})")
                })?;
            let value = values.get(&variable).ok_or_else(|| {
                format!("sens_state_value_{step} is not given for parameter {k}'s variable")
            })?;
            Ok(value - x[variable])
        })
        .collect()
}

/// The `sens_sol_state_<s>` suffixes of steps 1..=`steps` for the solution `solution` of
/// `nlp` (the problem read from `nl`; `sign` its objective's sign, −1 for a maximisation).
/// An error says why no estimate was computed (a missing suffix, or the sensitivity's own
/// reason: a weakly active bound, dependent rows, ...).
pub fn sens_suffixes(
    nl: &NlFile,
    nlp: &dyn Nlp,
    solution: &Solution,
    steps: usize,
    sign: f64,
) -> Result<Vec<SolSuffix>, String> {
    let rows = parameter_rows(nl)?;
    let numbers: Vec<i64> = rows.keys().copied().collect();
    let parameters: Vec<Parameter> = rows.values().map(|&i| Parameter::RowValue(i)).collect();
    let derivatives = sensitivity(nlp, solution, &parameters).map_err(|e| e.to_string())?;
    let mut suffixes = Vec::new();
    for step in 1..=steps {
        let changes = step_changes(nl, &numbers, &solution.x, step)?;
        suffixes.extend(step_suffixes(&derivatives, solution, &changes, step, sign));
    }
    Ok(suffixes)
}

/// One step's suffixes, in the `.sol` file's signs (those of `ipopt_zL_out`, `ipopt_zU_out`
/// and the duals).
fn step_suffixes(
    d: &Sensitivity,
    solution: &Solution,
    changes: &[f64],
    step: usize,
    sign: f64,
) -> [SolSuffix; 4] {
    let indexed = |v: Vec<f64>, s: f64| -> Vec<(usize, f64)> {
        v.into_iter().enumerate().map(|(i, x)| (i, s * x)).collect()
    };
    let name = format!("sens_sol_state_{step}");
    [
        SolSuffix {
            name: name.clone(),
            target: 0,
            values: indexed(first_order(&solution.x, &d.x, changes), 1.0),
        },
        SolSuffix {
            name: name.clone(),
            target: 1,
            values: indexed(first_order(&solution.lambda, &d.lambda, changes), -sign),
        },
        SolSuffix {
            name: format!("{name}_z_L"),
            target: 0,
            values: indexed(first_order(&solution.z_lower, &d.z_lower, changes), sign),
        },
        SolSuffix {
            name: format!("{name}_z_U"),
            target: 0,
            values: indexed(first_order(&solution.z_upper, &d.z_upper, changes), -sign),
        },
    ]
}
