//! The field's summary statistics of a benchmark.
//!
//! - Shifted geometric mean (Mittelmann): exp(mean ln(tᵢ + s)) − s, which neither the
//!   smallest nor the largest values dominate.
//! - Performance profile (Dolan & Moré, Math. Program. 91, 2002): with r_{p,s} = t_{p,s} /
//!   min_s t_{p,s}, the fraction ρ_s(τ) of problems with r_{p,s} ≤ τ; a failure has
//!   r = ∞, so it never counts.
//! - Data profile (Moré & Wild, SIAM J. Optim. 20, 2009): the fraction d_s(κ) of problems
//!   solved within κ (n_p + 1) evaluations, κ in simplex gradients.

/// exp(mean ln(v + shift)) − shift (NaN for no values).
pub fn shifted_geometric_mean(values: &[f64], shift: f64) -> f64 {
    if values.is_empty() {
        return f64::NAN;
    }
    let mean = values.iter().map(|v| (v + shift).ln()).sum::<f64>() / values.len() as f64;
    mean.exp() - shift
}

/// The median of `values` (sorted in place; NaN for none).
pub fn median(values: &mut [f64]) -> f64 {
    if values.is_empty() {
        return f64::NAN;
    }
    values.sort_by(f64::total_cmp);
    let k = values.len();
    if k % 2 == 1 {
        values[k / 2]
    } else {
        0.5 * (values[k / 2 - 1] + values[k / 2])
    }
}

/// A profile's curve: for one variant, the step function's corners (x, fraction), starting at
/// the left end of the axis and non-decreasing.
#[derive(Debug, Clone, PartialEq)]
pub struct Curve {
    /// The corners.
    pub points: Vec<(f64, f64)>,
}

/// Performance profiles on a log₂ axis: `costs[p][s]` is the cost of variant s on problem p
/// (`None`: not solved). Returns one curve per variant over log₂ τ ∈ [0, `end`], where `end`
/// lies past the largest finite ratio so that failures show as the gap to 1 at the right.
pub fn performance_profiles(costs: &[Vec<Option<f64>>]) -> (Vec<Curve>, f64) {
    let ratios = per_variant(costs, |p, t| {
        let best = costs[p]
            .iter()
            .flatten()
            .fold(f64::INFINITY, |a, &b| a.min(b));
        (t / best).log2()
    });
    let largest = ratios.iter().flatten().fold(0.0f64, |a, &b| a.max(b));
    let end = (1.1 * largest).max(largest + 0.5);
    (curves(&ratios, costs.len(), end), end)
}

/// Data profiles: `evaluations[p][s]` to solve problem p with variant s (`None`: not solved),
/// `sizes[p]` = n_p. One curve per variant over κ ∈ [0, `end`] simplex gradients.
pub fn data_profiles(evaluations: &[Vec<Option<f64>>], sizes: &[usize]) -> (Vec<Curve>, f64) {
    let kappas = per_variant(evaluations, |p, e| e / (sizes[p] as f64 + 1.0));
    let largest = kappas.iter().flatten().fold(0.0f64, |a, &b| a.max(b));
    let end = 1.1 * largest.max(1.0);
    (curves(&kappas, evaluations.len(), end), end)
}

/// For each variant s, `measure(p, values[p][s])` over the problems it solved, sorted.
fn per_variant(values: &[Vec<Option<f64>>], measure: impl Fn(usize, f64) -> f64) -> Vec<Vec<f64>> {
    let variants = values.first().map_or(0, Vec::len);
    (0..variants)
        .map(|s| {
            let mut v: Vec<f64> = (0..values.len())
                .filter_map(|p| values[p][s].map(|t| measure(p, t)))
                .collect();
            v.sort_by(f64::total_cmp);
            v
        })
        .collect()
}

/// One step curve per variant from 0 to `end`, each problem of `problems` adding 1/`problems`.
fn curves(sorted: &[Vec<f64>], problems: usize, end: f64) -> Vec<Curve> {
    let total = problems.max(1) as f64;
    sorted
        .iter()
        .map(|x| step_curve(x, total, 0.0, end))
        .collect()
}

/// The step function of the sorted values `xs` (each adds 1/`total`) from `start` to `end`.
fn step_curve(xs: &[f64], total: f64, start: f64, end: f64) -> Curve {
    let mut points = vec![(start, 0.0)];
    let mut count = 0.0;
    for &x in xs {
        let (_, y) = *points.last().expect("starts with one point");
        points.push((x, y));
        count += 1.0;
        points.push((x, count / total));
    }
    let (_, y) = *points.last().expect("starts with one point");
    points.push((end, y));
    points.dedup();
    Curve { points }
}

/// ρ(τ) of a curve at x (the step function's value, right-continuous).
pub fn value_at(curve: &Curve, x: f64) -> f64 {
    curve
        .points
        .iter()
        .take_while(|(px, _)| *px <= x)
        .last()
        .map_or(0.0, |&(_, y)| y)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// 3 variants × 4 problems; variant C fails problem 4.
    ///
    /// | problem | A | B | C |
    /// |---|---|---|---|
    /// | 1 | 1 | 2 | 4 |
    /// | 2 | 10 | 5 | 5 |
    /// | 3 | 3 | 3 | 6 |
    /// | 4 | 8 | 2 | — |
    fn example() -> Vec<Vec<Option<f64>>> {
        vec![
            vec![Some(1.0), Some(2.0), Some(4.0)],
            vec![Some(10.0), Some(5.0), Some(5.0)],
            vec![Some(3.0), Some(3.0), Some(6.0)],
            vec![Some(8.0), Some(2.0), None],
        ]
    }

    #[test]
    fn performance_profiles_match_the_hand_computed_ratios() {
        // Ratios: A = 1, 2, 1, 4; B = 2, 1, 1, 1; C = 4, 1, 2, ∞.
        let (curves, end) = performance_profiles(&example());
        let at = |s: usize, tau: f64| value_at(&curves[s], tau.log2());
        assert_eq!(
            [at(0, 1.0), at(0, 2.0), at(0, 3.9), at(0, 4.0)],
            [0.5, 0.75, 0.75, 1.0]
        );
        assert_eq!([at(1, 1.0), at(1, 1.9), at(1, 2.0)], [0.75, 0.75, 1.0]);
        assert_eq!([at(2, 1.0), at(2, 2.0), at(2, 4.0)], [0.25, 0.5, 0.75]);
        // The failure keeps C below 1 to the axis's end, past log₂ 4 = 2.
        assert!(end > 2.0);
        assert_eq!(value_at(&curves[2], end), 0.75);
    }

    #[test]
    fn data_profiles_count_simplex_gradients() {
        // n = 1 for every problem: κ = evaluations / 2.
        let (curves, _) = data_profiles(&example(), &[1, 1, 1, 1]);
        // C: κ = 2, 2.5, 3 solved; problem 4 never.
        assert_eq!(value_at(&curves[2], 1.9), 0.0);
        assert_eq!(value_at(&curves[2], 2.5), 0.5);
        assert_eq!(value_at(&curves[2], 100.0), 0.75);
        // A: κ = 0.5, 1.5, 4, 5.
        assert_eq!(value_at(&curves[0], 4.0), 0.75);
    }

    #[test]
    fn shifted_geometric_mean_matches_the_hand_computed_value() {
        // (1 + 10)(10 + 10)(100 + 10) = 24200; its cube root minus 10.
        let sgm = shifted_geometric_mean(&[1.0, 10.0, 100.0], 10.0);
        assert!((sgm - (24200f64.cbrt() - 10.0)).abs() < 1e-12, "{sgm}");
        assert!((shifted_geometric_mean(&[5.0, 5.0], 10.0) - 5.0).abs() < 1e-12);
    }
}
