//! The computational noise of a function, estimated from its values at equally spaced points
//! on a line (the difference-table method of Moré & Wild, "Estimating computational noise",
//! SIAM J. Sci. Comput. 33(3), 2011).
//!
//! If f(t) = s(t) + ε(t) with s smooth and ε noise of standard deviation σ, the k-th forward
//! differences Δᵏf of m + 1 values spaced closely enough cancel s and leave Δᵏε, whose mean
//! square is σ² (2k)!/(k!)². So σ_k = √(γ_k · mean (Δᵏf)²), γ_k = (k!)²/(2k)!, estimates σ
//! for every k large enough to remove s. An order is accepted when σ_k, σ_{k+1} and σ_{k+2}
//! agree within a factor 4 and Δᵏf changes sign (a smooth part's trend would not).
//!
//! This is the ε_f of a finite-difference step analysis: forward differences of a function
//! with noise ε_f have a rounding error of about 2ε_f/h (central ε_f/h) at step h.

/// σ_k for k = 1, …, m − 1 (`None` for fewer than 4 values).
pub fn noise_by_order(values: &[f64]) -> Option<Vec<f64>> {
    if values.len() < 4 {
        return None;
    }
    let mut diff = values.to_vec();
    let mut sigma = Vec::new();
    let mut gamma = 1.0;
    for k in 1..values.len() {
        diff = diff.windows(2).map(|w| w[1] - w[0]).collect();
        gamma *= k as f64 / (2.0 * (2 * k - 1) as f64);
        let mean_square = diff.iter().map(|d| d * d).sum::<f64>() / diff.len() as f64;
        sigma.push((gamma * mean_square).sqrt());
    }
    Some(sigma)
}

/// The noise level ε_f of `values` (equally spaced samples on a line), or `None` when no
/// order passes the acceptance test (the spacing is too wide for the smooth part to cancel,
/// or too few values). A function without noise at this spacing gives `Some(0.0)` only when
/// its differences vanish.
pub fn noise_level(values: &[f64]) -> Option<f64> {
    let sigma = noise_by_order(values)?;
    let mut diff = values.to_vec();
    for k in 0..sigma.len().saturating_sub(2) {
        diff = diff.windows(2).map(|w| w[1] - w[0]).collect();
        let window = &sigma[k..k + 3];
        let (lo, hi) = window
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(a, b), &s| (a.min(s), b.max(s)));
        if hi == 0.0 {
            return Some(0.0);
        }
        let changes_sign = diff.iter().any(|&d| d > 0.0) && diff.iter().any(|&d| d < 0.0);
        if hi <= 4.0 * lo && changes_sign {
            return Some(sigma[k]);
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Uniform noise in [−a, a] from a seeded generator: σ = a/√3.
    fn uniform(seed: &mut u64, a: f64) -> f64 {
        *seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        let u = (*seed >> 11) as f64 / (1u64 << 53) as f64;
        a * (2.0 * u - 1.0)
    }

    #[test]
    fn the_noise_of_a_smooth_function_plus_known_noise_is_recovered() {
        let mut seed = 7;
        for a in [1e-6, 1e-10] {
            let values: Vec<f64> = (0..=8)
                .map(|i| (1.0 + 1e-3 * i as f64).exp() + uniform(&mut seed, a))
                .collect();
            let sigma = noise_level(&values).unwrap();
            let expected = a / 3f64.sqrt();
            assert!(
                sigma > expected / 3.0 && sigma < 3.0 * expected,
                "noise {a}: estimated {sigma:e}, expected {expected:e}"
            );
        }
    }

    #[test]
    fn a_polynomial_of_low_degree_has_no_noise_and_a_wide_spacing_is_refused() {
        let quadratic: Vec<f64> = (0..=8).map(|i| 2.0 + 0.5 * (i * i) as f64).collect();
        assert_eq!(noise_level(&quadratic), Some(0.0));
        let wide: Vec<f64> = (0..=8).map(|i| (3.0 * i as f64).exp()).collect();
        assert_eq!(noise_level(&wide), None);
    }
}
