//! Single shooting's condensed derivatives (interval by interval, chained) against the dense
//! second-order AD of the same model over all its variables: an independent computation of the
//! same exact derivatives, so they must agree to rounding.

use stride::ad::Scalar;
use stride::gait::{CostKind, GaitProblem, Leg, LegKind, Transcription};
use stride::nlp::{Bounds, ModelNlp, Nlp};
use stride::ocp::{CondensedNlp, Horizon, Ocp, OcpModel};

/// The step with the dual widths up to 16 compiled, so the dense reference can differentiate
/// the whole single-shooting pass of N ≤ 11 intervals (the step itself declares elements of
/// at most 8 variables).
struct Wide(GaitProblem);

impl Ocp for Wide {
    const MAX_ELEMENT_VARS: usize = 16;
    fn name(&self) -> String {
        self.0.name()
    }
    fn num_states(&self) -> usize {
        self.0.num_states()
    }
    fn num_controls(&self) -> usize {
        self.0.num_controls()
    }
    fn horizon(&self) -> Horizon {
        self.0.horizon()
    }
    fn dynamics<D: Scalar>(&self, t: D, x: &[D], u: &[D], p: &[D], dx: &mut [D]) {
        self.0.dynamics(t, x, u, p, dx)
    }
    fn running_cost<D: Scalar>(&self, t: D, x: &[D], u: &[D], p: &[D]) -> D {
        self.0.running_cost(t, x, u, p)
    }
    fn num_path_constraints(&self) -> usize {
        self.0.num_path_constraints()
    }
    fn path_constraints<D: Scalar>(&self, t: D, x: &[D], u: &[D], p: &[D], c: &mut [D]) {
        self.0.path_constraints(t, x, u, p, c)
    }
    fn path_bounds(&self) -> Bounds {
        self.0.path_bounds()
    }
    fn num_boundary_constraints(&self) -> usize {
        self.0.num_boundary_constraints()
    }
    fn boundary_constraints<D: Scalar>(&self, x0: &[D], xf: &[D], p: &[D], b: &mut [D]) {
        self.0.boundary_constraints(x0, xf, p, b)
    }
    fn state_bounds(&self) -> Bounds {
        self.0.state_bounds()
    }
    fn control_bounds(&self) -> Bounds {
        self.0.control_bounds()
    }
}

/// A point away from the start (forces varied along the step, state shifted), inside the
/// bounds; `phase` makes another one.
fn point(nodes: usize, phase: f64) -> Vec<f64> {
    let mut x = vec![-0.24, 0.965 - 0.01 * phase, 0.74, 0.02];
    x.extend((0..=nodes).map(|i| 0.9 + 0.4 * ((i as f64) * 1.3 + phase).sin()));
    x
}

/// Largest |a − b| / max(1, |b|).
fn max_rel_gap(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs() / y.abs().max(1.0))
        .fold(0.0, f64::max)
}

/// The value of a dense pattern's entry (row, col), whatever the order of the entries.
fn dense(pattern: &stride::ad::SparsityPattern, values: &[f64], n: usize) -> Vec<f64> {
    let mut full = vec![0.0; pattern.nrows() * n];
    for ((r, c), v) in pattern.entries().zip(values) {
        full[r * n + c] = *v;
    }
    full
}

fn compare(kind: LegKind, cost: CostKind, nodes: usize) {
    let mut problem = GaitProblem::paper(Leg::new(kind, 2.0).unwrap(), cost);
    problem.nodes = nodes;
    let transcription = problem.transcription(Transcription::Single);
    let wide = || OcpModel::new(Wide(problem.clone()), transcription).unwrap();
    let reference = ModelNlp::exact(wide()).unwrap();
    let condensed = CondensedNlp::new(wide()).unwrap();
    let lengths = wide().layout().path(0).start..wide().layout().path(nodes).end;
    // The second point checks that nothing of the first is reused.
    for phase in [1.0, 2.0] {
        let x = point(nodes, phase);
        compare_at(&reference, &condensed, &x, lengths.clone(), kind, cost);
    }
}

fn compare_at(
    reference: &impl Nlp,
    condensed: &impl Nlp,
    x: &[f64],
    lengths: std::ops::Range<usize>,
    kind: LegKind,
    cost: CostKind,
) {
    let (n, m) = (reference.info().n(), reference.info().m());
    // Over-extended legs (ℓ > 1) sit inside the ε_acos = 1e-4 smoothing, whose third
    // derivatives (~1e8) amplify rounding: there the two evaluation orders differ by up to
    // ~1e-5 relative in the Hessian. The gaits the solver visits keep ℓ ≤ L_max = 1.
    let mut g = vec![0.0; m];
    reference.constraints(x, &mut g).unwrap();
    let legs = &g[lengths];
    assert!(legs.iter().all(|&l| l < 1.0), "leg lengths {legs:?}");
    assert_eq!((condensed.info().n(), condensed.info().m()), (n, m));

    let (mut gr, mut gc) = (vec![0.0; n], vec![0.0; n]);
    reference.gradient(x, &mut gr).unwrap();
    condensed.gradient(x, &mut gc).unwrap();
    assert_eq!(
        reference.objective(x).unwrap(),
        condensed.objective(x).unwrap()
    );

    let mut jr = vec![0.0; reference.jacobian_pattern().nnz()];
    let mut jc = vec![0.0; condensed.jacobian_pattern().nnz()];
    reference.jacobian(x, &mut jr).unwrap();
    condensed.jacobian(x, &mut jc).unwrap();
    let jr = dense(reference.jacobian_pattern(), &jr, n);
    let jc = dense(condensed.jacobian_pattern(), &jc, n);

    let sigma = 0.7;
    let lambda: Vec<f64> = (0..m).map(|j| ((j as f64) * 0.9).cos()).collect();
    let mut hr = vec![0.0; reference.hessian_pattern().nnz()];
    let mut hc = vec![0.0; condensed.hessian_pattern().nnz()];
    reference.hessian(x, sigma, &lambda, &mut hr).unwrap();
    condensed.hessian(x, sigma, &lambda, &mut hc).unwrap();
    let hr = dense(reference.hessian_pattern(), &hr, n);
    let hc = dense(condensed.hessian_pattern(), &hc, n);

    let gaps = [
        max_rel_gap(&gc, &gr),
        max_rel_gap(&jc, &jr),
        max_rel_gap(&hc, &hr),
    ];
    let scale = hr.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    println!(
        "{kind:?} {cost}: gaps gradient {:.1e}, Jacobian {:.1e}, Hessian {:.1e} (|H|max {scale:.1e})",
        gaps[0], gaps[1], gaps[2]
    );
    for (what, gap) in ["gradient", "Jacobian", "Hessian"].iter().zip(gaps) {
        assert!(gap <= 1e-9, "{kind:?} {cost}: {what} differs by {gap:.2e}");
    }
}

#[test]
fn condensed_derivatives_equal_dense_ad_for_every_cost() {
    for cost in CostKind::ALL {
        compare(LegKind::Serial, cost, 6);
    }
}

#[test]
fn condensed_derivatives_equal_dense_ad_for_the_five_bar_legs() {
    for kind in [LegKind::Parallel, LegKind::Symmetric] {
        compare(kind, CostKind::Mcot, 5);
    }
}
