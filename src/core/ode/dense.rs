//! Dense output of order 7 for DOP853 (Hairer, Nørsett & Wanner, *Solving ODEs I*, Sec. II.6
//! and II.10; `CONTD8` in `dop853.f`).

use crate::ad::Scalar;

/// The interpolating polynomial of one accepted DOP853 step from `t_old` to `t_old + h`.
///
/// With θ = (t − t_old)/h it is
/// `y(θ) = r0 + θ(r1 + (1−θ)(r2 + θ(r3 + (1−θ)(r4 + θ(r5 + (1−θ)(r6 + θ r7))))))`, where
/// `r0 = y0`, `r1 = y1 − y0`, `r2 = h k1 − r1`, `r3 = r1 − h k13 − r2` and
/// `r4..r7 = h Σ_j d_{4..7, j} k_j` over the stages 1, 6–16 (the three extra stages 14–16 are
/// evaluated on accepted steps only). It is continuous across steps (θ = 0 and θ = 1 reproduce
/// the step's end points) and a polynomial in the dual stages, so its tangents are exact
/// derivatives of what is computed.
#[derive(Debug, Clone)]
pub struct DenseOutput<D> {
    pub(crate) r: [Vec<D>; 8],
    pub(crate) t_old: D,
    pub(crate) h: D,
    pub(crate) valid: bool,
}

impl<D: Scalar> DenseOutput<D> {
    pub(crate) fn new() -> Self {
        DenseOutput {
            r: Default::default(),
            t_old: D::zero(),
            h: D::zero(),
            valid: false,
        }
    }

    pub(crate) fn resize(&mut self, n: usize) {
        for r in &mut self.r {
            r.clear();
            r.resize(n, D::zero());
        }
        self.valid = false;
    }

    /// Start time of the step this interpolant covers.
    pub fn t_old(&self) -> D {
        self.t_old
    }

    /// Length (signed) of the step this interpolant covers.
    pub fn h(&self) -> D {
        self.h
    }

    /// Whether an accepted step with dense output has been recorded.
    pub fn is_valid(&self) -> bool {
        self.valid
    }

    /// Evaluate the interpolant at time `t` into `out` (meant for `t` within the step;
    /// outside it this extrapolates).
    pub fn eval(&self, t: D, out: &mut [D]) {
        let s = (t - self.t_old) / self.h;
        let s1 = D::one() - s;
        let n = out.len();
        let r: [&[D]; 8] = std::array::from_fn(|j| &self.r[j][..n]);
        for (i, o) in out.iter_mut().enumerate() {
            let conf = r[4][i] + s * (r[5][i] + s1 * (r[6][i] + s * r[7][i]));
            *o = r[0][i] + s * (r[1][i] + s1 * (r[2][i] + s * (r[3][i] + s1 * conf)));
        }
    }
}
