//! The brachistochrone as a discretised optimal-control problem (trapezoidal collocation).

use crate::ad::{EvalResult, Scalar};
use crate::nlp::{Block, Bounds, Model, Structure};

/// Gravitational acceleration used by [`Brachistochrone`].
pub const GRAVITY: f64 = 9.81;

/// Slide a bead from rest at (0, 0) to (`x_end`, `y_end`) (y pointing down) in minimum time T
/// under gravity g: ẋ = v sin θ, ẏ = v cos θ, v̇ = g cos θ, with the path angle θ as the control.
///
/// Transcription: N intervals of length h = T/N, node values (x_i, y_i, v_i, θ_i) for
/// i = 0…N stored interleaved, then T; the trapezoidal rule gives 3N defect constraints
/// z_{i+1} − z_i − h/2 (f_i + f_{i+1}) = 0, and five linear rows fix x_0, y_0, v_0, x_N, y_N.
/// n = 4N + 5, m = 3N + 5. The continuous optimum is the cycloid x = a(φ − sin φ),
/// y = a(1 − cos φ) with T* = φ_f √(a/g) ([`Brachistochrone::exact_time`]); the trapezoidal
/// solution approaches it at O(h²).
///
/// Start: the straight chord at the speed of free sliding along it.
#[derive(Debug, Clone)]
pub struct Brachistochrone {
    /// Number of intervals N (≥ 1).
    pub intervals: usize,
    /// Horizontal end point (> 0).
    pub x_end: f64,
    /// Vertical drop of the end point (> 0, downwards).
    pub y_end: f64,
}

impl Brachistochrone {
    /// The classic instance: end point (1, 0.65).
    pub fn new(intervals: usize) -> Self {
        Self {
            intervals,
            x_end: 1.0,
            y_end: 0.65,
        }
    }

    /// Index of the time variable T.
    fn time_index(&self) -> usize {
        4 * (self.intervals + 1)
    }

    /// Defect rows of one interval from its local variables
    /// `[x_i, y_i, v_i, θ_i, x_{i+1}, y_{i+1}, v_{i+1}, θ_{i+1}, T]` (eq. of the trapezoidal rule).
    fn defects<D: Scalar>(&self, z: &[D], g: &mut [D]) {
        let h = z[8] * (0.5 / self.intervals as f64);
        let (s0, c0) = (z[3].sin(), z[3].cos());
        let (s1, c1) = (z[7].sin(), z[7].cos());
        g[0] = z[4] - z[0] - h * (z[2] * s0 + z[6] * s1);
        g[1] = z[5] - z[1] - h * (z[2] * c0 + z[6] * c1);
        g[2] = z[6] - z[2] - h * (c0 + c1) * GRAVITY;
    }

    /// The five boundary rows: (variable, value).
    fn boundary(&self) -> [(usize, f64); 5] {
        let last = 4 * self.intervals;
        [
            (0, 0.0),
            (1, 0.0),
            (2, 0.0),
            (last, self.x_end),
            (last + 1, self.y_end),
        ]
    }

    /// The continuous minimum time T* = φ_f √(a/g), with φ_f solving
    /// (φ − sin φ)/(1 − cos φ) = x_end/y_end on (0, 2π) (bisection to machine precision).
    pub fn exact_time(&self) -> f64 {
        let ratio = self.x_end / self.y_end;
        let shape = |phi: f64| (phi - phi.sin()) / (1.0 - phi.cos()) - ratio;
        let (mut lo, mut hi) = (1e-9, 2.0 * std::f64::consts::PI - 1e-9);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if shape(mid) > 0.0 {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        let phi = 0.5 * (lo + hi);
        let a = self.y_end / (1.0 - phi.cos());
        phi * (a / GRAVITY).sqrt()
    }
}

impl Model for Brachistochrone {
    /// An interval block reads two nodes of 4 states and the final time.
    const MAX_ELEMENT_VARS: usize = 9;
    fn name(&self) -> String {
        format!("brachistochrone-{}", self.intervals)
    }
    fn num_variables(&self) -> usize {
        4 * self.intervals + 5
    }
    fn num_constraints(&self) -> usize {
        3 * self.intervals + 5
    }
    fn variable_bounds(&self) -> Bounds {
        let mut b = Bounds::free(self.num_variables());
        for i in 0..=self.intervals {
            b.lower[4 * i + 3] = -0.5 * std::f64::consts::PI;
            b.upper[4 * i + 3] = std::f64::consts::PI;
        }
        b.lower[self.time_index()] = 1e-3;
        b
    }
    fn constraint_bounds(&self) -> Bounds {
        let mut b = Bounds::equal(self.num_constraints(), 0.0);
        for (k, (_, value)) in self.boundary().into_iter().enumerate() {
            b.lower[3 * self.intervals + k] = value;
            b.upper[3 * self.intervals + k] = value;
        }
        b
    }
    fn start(&self) -> Vec<f64> {
        let n = self.intervals as f64;
        let angle = self.x_end.atan2(self.y_end);
        let chord = self.x_end.hypot(self.y_end);
        let mut x = Vec::with_capacity(self.num_variables());
        for i in 0..=self.intervals {
            let s = i as f64 / n;
            let y = s * self.y_end;
            x.extend([s * self.x_end, y, (2.0 * GRAVITY * y).sqrt(), angle]);
        }
        x.push((2.0 * chord * chord / (GRAVITY * self.y_end)).sqrt());
        x
    }
    fn objective<D: Scalar>(&self, x: &[D]) -> EvalResult<D> {
        Ok(x[self.time_index()])
    }
    fn constraints<D: Scalar>(&self, x: &[D], g: &mut [D]) -> EvalResult<()> {
        let t = x[self.time_index()];
        for i in 0..self.intervals {
            let mut z = [t; 9];
            z[..8].copy_from_slice(&x[4 * i..4 * i + 8]);
            self.defects(&z, &mut g[3 * i..3 * i + 3]);
        }
        for (k, (var, _)) in self.boundary().into_iter().enumerate() {
            g[3 * self.intervals + k] = x[var];
        }
        Ok(())
    }
    fn structure(&self) -> Option<Structure> {
        let t = self.time_index();
        let intervals = (0..self.intervals).map(|i| Block {
            vars: (4 * i..4 * i + 8).chain([t]).collect(),
            rows: 3 * i..3 * i + 3,
            objective: false,
        });
        let boundary = self
            .boundary()
            .into_iter()
            .enumerate()
            .map(|(k, (var, _))| {
                let row = 3 * self.intervals + k;
                Block {
                    vars: vec![var],
                    rows: row..row + 1,
                    objective: false,
                }
            });
        Some(Structure {
            objective_terms: vec![vec![t]],
            constraint_blocks: intervals.chain(boundary).collect(),
        })
    }
    fn objective_term<D: Scalar>(&self, _k: usize, x: &[D]) -> EvalResult<D> {
        Ok(x[0])
    }
    fn constraint_block<D: Scalar>(&self, k: usize, x: &[D], g: &mut [D]) -> EvalResult<()> {
        if k < self.intervals {
            self.defects(x, g);
        } else {
            g[0] = x[0];
        }
        Ok(())
    }
}
