//! The primal-dual iterate and the barrier quantities computed from it.

use super::problem::Problem;

/// Primal w = (x, s), constraint multipliers y, bound multipliers z_L, z_U (zero where the
/// bound is infinite).
#[derive(Debug, Clone)]
pub(crate) struct Iterate {
    pub w: Vec<f64>,
    pub y: Vec<f64>,
    pub zl: Vec<f64>,
    pub zu: Vec<f64>,
}

/// Model values at an iterate.
#[derive(Debug, Clone)]
pub(crate) struct Evaluated {
    pub f: f64,
    pub grad: Vec<f64>,
    pub h: Vec<f64>,
    pub jac: Vec<f64>,
}

/// θ(w) = ‖h(w)‖₁, the infeasibility measure of the filter.
pub(crate) fn theta(h: &[f64]) -> f64 {
    h.iter().map(|v| v.abs()).sum()
}

impl Problem<'_> {
    /// Barrier objective φ_μ(w) = f − μ Σ ln(w − w_L) − μ Σ ln(w_U − w), plus IPOPT's damping
    /// κ_d μ (w − w_L) for variables bounded on one side only. +∞ outside the bounds.
    pub fn barrier_objective(&self, w: &[f64], f: f64, mu: f64, kappa_d: f64) -> f64 {
        let mut phi = f;
        for &i in &self.has_lower {
            let d = w[i] - self.lower[i];
            if d <= 0.0 {
                return f64::INFINITY;
            }
            phi -= mu * d.ln();
            if !self.upper[i].is_finite() {
                phi += kappa_d * mu * d;
            }
        }
        for &i in &self.has_upper {
            let d = self.upper[i] - w[i];
            if d <= 0.0 {
                return f64::INFINITY;
            }
            phi -= mu * d.ln();
            if !self.lower[i].is_finite() {
                phi += kappa_d * mu * d;
            }
        }
        phi
    }

    /// ∇φ_μ(w) into `out`, from ∇f.
    pub fn barrier_gradient(
        &self,
        w: &[f64],
        grad: &[f64],
        mu: f64,
        kappa_d: f64,
        out: &mut [f64],
    ) {
        out.copy_from_slice(grad);
        for &i in &self.has_lower {
            out[i] -= mu / (w[i] - self.lower[i]);
            if !self.upper[i].is_finite() {
                out[i] += kappa_d * mu;
            }
        }
        for &i in &self.has_upper {
            out[i] += mu / (self.upper[i] - w[i]);
            if !self.lower[i].is_finite() {
                out[i] -= kappa_d * mu;
            }
        }
    }

    /// Σ = Z_L/(w − w_L) + Z_U/(w_U − w), the barrier Hessian diagonal.
    pub fn sigma(&self, it: &Iterate, out: &mut [f64]) {
        out.fill(0.0);
        for &i in &self.has_lower {
            out[i] += it.zl[i] / (it.w[i] - self.lower[i]);
        }
        for &i in &self.has_upper {
            out[i] += it.zu[i] / (self.upper[i] - it.w[i]);
        }
    }

    /// Largest α ∈ (0, 1] with w + αΔw keeping the fraction τ of the distance to the bounds
    /// (eq. (15)).
    pub fn max_primal_step(&self, w: &[f64], dw: &[f64], tau: f64) -> f64 {
        let mut alpha: f64 = 1.0;
        for &i in &self.has_lower {
            if dw[i] < 0.0 {
                alpha = alpha.min(-tau * (w[i] - self.lower[i]) / dw[i]);
            }
        }
        for &i in &self.has_upper {
            if dw[i] > 0.0 {
                alpha = alpha.min(tau * (self.upper[i] - w[i]) / dw[i]);
            }
        }
        alpha
    }

    /// Largest α ∈ (0, 1] with z + αΔz ≥ (1 − τ) z for both bound multipliers.
    pub fn max_dual_step(&self, it: &Iterate, dzl: &[f64], dzu: &[f64], tau: f64) -> f64 {
        let mut alpha: f64 = 1.0;
        for (idx, z, dz) in [
            (&self.has_lower, &it.zl, dzl),
            (&self.has_upper, &it.zu, dzu),
        ] {
            for &i in idx {
                if dz[i] < 0.0 {
                    alpha = alpha.min(-tau * z[i] / dz[i]);
                }
            }
        }
        alpha
    }

    /// The bound-multiplier steps Δz_L, Δz_U from Δw (eq. (16)).
    pub fn bound_multiplier_steps(
        &self,
        it: &Iterate,
        dw: &[f64],
        mu: f64,
        dzl: &mut [f64],
        dzu: &mut [f64],
    ) {
        dzl.fill(0.0);
        dzu.fill(0.0);
        for &i in &self.has_lower {
            let d = it.w[i] - self.lower[i];
            dzl[i] = mu / d - it.zl[i] - it.zl[i] / d * dw[i];
        }
        for &i in &self.has_upper {
            let d = self.upper[i] - it.w[i];
            dzu[i] = mu / d - it.zu[i] + it.zu[i] / d * dw[i];
        }
    }

    /// The safeguard z ∈ [μ/(κ_Σ d), κ_Σ μ/d] (eq. (16) of Sec. 3.2).
    pub fn safeguard_bound_multipliers(&self, it: &mut Iterate, mu: f64, kappa_sigma: f64) {
        for &i in &self.has_lower {
            let d = it.w[i] - self.lower[i];
            it.zl[i] = it.zl[i]
                .min(kappa_sigma * mu / d)
                .max(mu / (kappa_sigma * d));
        }
        for &i in &self.has_upper {
            let d = self.upper[i] - it.w[i];
            it.zu[i] = it.zu[i]
                .min(kappa_sigma * mu / d)
                .max(mu / (kappa_sigma * d));
        }
    }
}
