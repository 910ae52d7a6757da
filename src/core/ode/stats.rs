//! Work counters of an integration, counted as Hairer's `dop853.f` counts them.

use std::fmt;
use std::ops::AddAssign;

/// Statistics of one integration.
///
/// For DOP853 the counts follow `dop853.f` (IWORK(17..20)): `nfev` is one evaluation at t0, one
/// in the initial-step heuristic (HINIT, only when it runs), 11 per attempted step, one more (the
/// FSAL evaluation) per accepted step and 3 more per accepted step with dense output; `nstep`
/// counts every attempted step; `nreject` counts rejected steps **after the first accepted
/// step** only (Hairer's rule `IF (NACCPT.GE.1) NREJCT=NREJCT+1`), so
/// `nstep >= naccept + nreject`. For RK4, `nfev = 4 nstep` and nothing is rejected.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Stats {
    /// Number of right-hand-side evaluations.
    pub nfev: usize,
    /// Number of attempted steps.
    pub nstep: usize,
    /// Number of accepted steps.
    pub naccept: usize,
    /// Number of rejected steps (Hairer's counting rule, see above).
    pub nreject: usize,
}

impl AddAssign for Stats {
    fn add_assign(&mut self, o: Stats) {
        self.nfev += o.nfev;
        self.nstep += o.nstep;
        self.naccept += o.naccept;
        self.nreject += o.nreject;
    }
}

impl fmt::Display for Stats {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "nfev = {}, nstep = {}, naccept = {}, nreject = {}",
            self.nfev, self.nstep, self.naccept, self.nreject
        )
    }
}
