//! How the interior-point solver fails and recovers: the restoration phase, local
//! infeasibility, divergence, evaluation errors in the line search, the callback and warm
//! starts.

use stride::ad::{EvalResult, Scalar};
use stride::algorithms::{solve, solve_controlled};
use stride::ipm::{
    Flow, LinearSolver, PhaseKind, Settings, Snapshot, SolveControl, Status, WarmStart,
};
use stride::models::Hs071;
use stride::models::hs::Hs065;
use stride::nlp::{Block, Bounds, DerivativeMode, Model, ModelNlp, Structure};

fn quiet() -> Settings {
    Settings {
        print_level: 0,
        ..Settings::default()
    }
}

/// Without the filter reset heuristic (`max_filter_resets=0`): from hs065's infeasible start
/// the filter then blocks the regular phase and the restoration phase runs, which the tests
/// of that phase need; with the heuristic (IPOPT's default) the regular phase reaches the
/// optimum by itself (28 iterations against 27).
fn without_filter_resets() -> Settings {
    Settings {
        max_filter_resets: 0,
        ..quiet()
    }
}

fn run<M: Model>(model: M) -> (stride::ipm::Solution, stride::ipm::SolveReport) {
    solve(&ModelNlp::exact(model).unwrap(), &quiet()).unwrap()
}

/// x² + 1 = 0: no real solution; the violation is smallest at x = 0.
struct SquarePlusOne;

impl Model for SquarePlusOne {
    fn num_variables(&self) -> usize {
        1
    }
    fn num_constraints(&self) -> usize {
        1
    }
    fn constraint_bounds(&self) -> Bounds {
        Bounds::equal(1, 0.0)
    }
    fn start(&self) -> Vec<f64> {
        vec![3.0]
    }
    fn objective<D: Scalar>(&self, x: &[D]) -> EvalResult<D> {
        Ok(x[0] * x[0])
    }
    fn constraints<D: Scalar>(&self, x: &[D], g: &mut [D]) -> EvalResult<()> {
        g[0] = x[0] * x[0] + 1.0;
        Ok(())
    }
}

#[test]
fn square_plus_one_is_locally_infeasible() {
    let (sol, report) = run(SquarePlusOne);
    assert_eq!(report.status, Status::LocalInfeasibility);
    assert!(report.restoration_iterations > 0);
    // IPOPT 3.14 (casadi 3.6.7, defaults) needs 14 iterations.
    assert!(report.iterations <= 30, "{} iterations", report.iterations);
    // The point returned minimises the violation |x² + 1| (up to the proximity term).
    assert!(sol.x[0].abs() < 1e-3, "x = {}", sol.x[0]);
    assert!((report.errors.constraint_violation - 1.0).abs() < 1e-6);
}

/// x₁ + x₂ ≥ 3 and x₁ + x₂ ≤ 1 (inequalities), or = 3 and = 1 (equalities).
struct Contradictory {
    equalities: bool,
}

impl Model for Contradictory {
    fn num_variables(&self) -> usize {
        2
    }
    fn num_constraints(&self) -> usize {
        2
    }
    fn constraint_bounds(&self) -> Bounds {
        if self.equalities {
            Bounds {
                lower: vec![3.0, 1.0],
                upper: vec![3.0, 1.0],
            }
        } else {
            Bounds {
                lower: vec![3.0, f64::NEG_INFINITY],
                upper: vec![f64::INFINITY, 1.0],
            }
        }
    }
    fn start(&self) -> Vec<f64> {
        vec![0.5, -0.5]
    }
    fn objective<D: Scalar>(&self, x: &[D]) -> EvalResult<D> {
        Ok(x[0] * x[0] + x[1] * x[1])
    }
    fn constraints<D: Scalar>(&self, x: &[D], g: &mut [D]) -> EvalResult<()> {
        g[0] = x[0] + x[1];
        g[1] = x[0] + x[1];
        Ok(())
    }
}

#[test]
fn contradictory_linear_constraints_are_locally_infeasible() {
    for equalities in [false, true] {
        let (sol, report) = run(Contradictory { equalities });
        assert_eq!(report.status, Status::LocalInfeasibility, "{equalities}");
        // IPOPT 3.14 needs 10 (inequalities) and 5 (equalities) iterations.
        assert!(report.iterations <= 40, "{} iterations", report.iterations);
        // Every point with 1 ≤ x₁ + x₂ ≤ 3 has the least total violation, 2.
        let sum = sol.x[0] + sol.x[1];
        assert!((1.0 - 1e-6..=3.0 + 1e-6).contains(&sum), "x₁ + x₂ = {sum}");
    }
}

/// Two disjoint discs: x² + y² ≤ 1 and (x − 3)² + y² ≤ 1.
struct DisjointDiscs;

impl Model for DisjointDiscs {
    fn num_variables(&self) -> usize {
        2
    }
    fn num_constraints(&self) -> usize {
        2
    }
    fn constraint_bounds(&self) -> Bounds {
        Bounds::uniform(2, f64::NEG_INFINITY, 1.0)
    }
    fn start(&self) -> Vec<f64> {
        vec![0.3, 2.0]
    }
    fn objective<D: Scalar>(&self, x: &[D]) -> EvalResult<D> {
        Ok(x[0] + x[1])
    }
    fn constraints<D: Scalar>(&self, x: &[D], g: &mut [D]) -> EvalResult<()> {
        g[0] = x[0] * x[0] + x[1] * x[1];
        g[1] = (x[0] - 3.0) * (x[0] - 3.0) + x[1] * x[1];
        Ok(())
    }
}

#[test]
fn disjoint_discs_are_locally_infeasible() {
    let (sol, report) = run(DisjointDiscs);
    assert_eq!(report.status, Status::LocalInfeasibility);
    // IPOPT 3.14 needs 60 iterations (and ends at (1.5, 0)); stride needs 105 (36 with
    // adaptive μ): four times a restoration phase returns once θ fell by 10% and the regular
    // phase climbs back before the fifth converges.
    assert!(report.iterations <= 120, "{} iterations", report.iterations);
    // The ℓ1 violation (x² + y² − 1)₊ + ((x − 3)² + y² − 1)₊ is least at (3/2, 0), where
    // it is 2.5. The restoration's proximity term (weight √μ ≤ 0.32 against ρ = 1000) moves
    // the minimiser by O(1e-4).
    assert!(
        (sol.x[0] - 1.5).abs() < 1e-2 && sol.x[1].abs() < 1e-2,
        "x = {:?}",
        sol.x
    );
    assert!((report.errors.constraint_violation - 1.25).abs() < 1e-2);
}

/// Wächter & Biegler (2000), "Failure of global convergence for a class of interior point
/// methods": min x₁ s.t. x₁² − x₂ − 1 = 0, x₁ − x₃ − 1/2 = 0, x₂, x₃ ≥ 0, from (−2, 1, 1).
/// The optimum is x = (1, 0, 1/2), but the ℓ1 violation |x₁² − x₂ − 1| + |x₁ − x₃ − 1/2| has a
/// local minimiser at (−1, 0, 0) (value 3/2), and from this start IPOPT 3.14 (casadi 3.6.7,
/// defaults) ends there after 16 iterations with Infeasible_Problem_Detected.
struct WaechterBiegler;

impl Model for WaechterBiegler {
    fn num_variables(&self) -> usize {
        3
    }
    fn num_constraints(&self) -> usize {
        2
    }
    fn variable_bounds(&self) -> Bounds {
        Bounds {
            lower: vec![f64::NEG_INFINITY, 0.0, 0.0],
            upper: vec![f64::INFINITY; 3],
        }
    }
    fn constraint_bounds(&self) -> Bounds {
        Bounds::equal(2, 0.0)
    }
    fn start(&self) -> Vec<f64> {
        vec![-2.0, 1.0, 1.0]
    }
    fn objective<D: Scalar>(&self, x: &[D]) -> EvalResult<D> {
        Ok(x[0])
    }
    fn constraints<D: Scalar>(&self, x: &[D], g: &mut [D]) -> EvalResult<()> {
        g[0] = x[0] * x[0] - x[1] - 1.0;
        g[1] = x[0] - x[2] - 0.5;
        Ok(())
    }
}

#[test]
fn waechter_biegler_example_ends_where_ipopt_does() {
    let (sol, report) = run(WaechterBiegler);
    assert_eq!(report.status, Status::LocalInfeasibility);
    assert!(report.restoration_iterations > 0, "no restoration");
    assert!(report.iterations <= 32, "{} iterations", report.iterations);
    for (x, want) in sol.x.iter().zip([-1.0, 0.0, 0.0]) {
        assert!((x - want).abs() < 1e-6, "x = {:?}", sol.x);
    }
    assert!((report.errors.constraint_violation - 1.5).abs() < 1e-6);
}

#[test]
fn hs065_from_its_infeasible_start_is_solved_through_restoration() {
    let (sol, report) = solve(&ModelNlp::exact(Hs065).unwrap(), &without_filter_resets()).unwrap();
    assert_eq!(report.status, Status::Optimal);
    assert!(report.restoration_iterations > 0, "no restoration");
    // f* = 0.9535288567 (Hock & Schittkowski 1981, problem 65).
    assert!(
        (sol.objective - 0.953_528_856_7).abs() < 1e-8,
        "f = {}",
        sol.objective
    );
}

/// min −x²: unbounded below.
struct Unbounded;

impl Model for Unbounded {
    fn num_variables(&self) -> usize {
        1
    }
    fn start(&self) -> Vec<f64> {
        vec![1.0]
    }
    fn objective<D: Scalar>(&self, x: &[D]) -> EvalResult<D> {
        Ok(-x[0] * x[0])
    }
}

#[test]
fn unbounded_problem_ends_as_diverging() {
    let (sol, report) = run(Unbounded);
    assert_eq!(report.status, Status::Diverging);
    // Either criterion: |x| > diverging_iterates_tol or f < −diverging_objective_tol.
    assert!(sol.x[0].abs() > 1e20 || sol.objective < -1e15, "{sol:?}");
    // IPOPT 3.14 stops as diverging after 67 iterations (at |x| > 1e20).
    assert!(report.iterations <= 100, "{} iterations", report.iterations);
}

/// Infeasible equality systems whose least-infeasible point has a vanishing constraint
/// Jacobian, each started so that the regular phase reaches that point: there the Newton
/// step leaves x unchanged (∇f + Jᵀy = 0 and J = 0) and only moves y.
/// 0: min x² s.t. x² + 1 = 0 from x = 0 (least violation 1 at x = 0);
/// 1: min x² + y² s.t. xy + 1 = 0, x − y = 0 from (0, 0) (least violation 1 at the origin);
/// 2: min Σ (xᵢ − 1)² s.t. (xᵢ − xᵢ₊₁)² + 0.1 = 0, i < 3, from xᵢ = 1 (least violation 0.1
///    wherever all xᵢ are equal).
struct VanishingJacobian(usize);

impl VanishingJacobian {
    /// The least constraint violation (max-norm), attained at the start point.
    fn least_violation(&self) -> f64 {
        [1.0, 1.0, 0.1][self.0]
    }
}

impl Model for VanishingJacobian {
    fn num_variables(&self) -> usize {
        [1, 2, 4][self.0]
    }
    fn num_constraints(&self) -> usize {
        [1, 2, 3][self.0]
    }
    fn constraint_bounds(&self) -> Bounds {
        Bounds::equal(self.num_constraints(), 0.0)
    }
    fn start(&self) -> Vec<f64> {
        match self.0 {
            2 => vec![1.0; 4],
            _ => vec![0.0; self.num_variables()],
        }
    }
    fn objective<D: Scalar>(&self, x: &[D]) -> EvalResult<D> {
        Ok(match self.0 {
            2 => x.iter().map(|&v| (v - 1.0) * (v - 1.0)).sum(),
            _ => x.iter().map(|&v| v * v).sum(),
        })
    }
    fn constraints<D: Scalar>(&self, x: &[D], g: &mut [D]) -> EvalResult<()> {
        match self.0 {
            0 => g[0] = x[0] * x[0] + 1.0,
            1 => {
                g[0] = x[0] * x[1] + 1.0;
                g[1] = x[0] - x[1];
            }
            _ => {
                for (i, gi) in g.iter_mut().enumerate() {
                    let d = x[i] - x[i + 1];
                    *gi = d * d + 0.1;
                }
            }
        }
        Ok(())
    }
}

#[test]
fn a_vanishing_jacobian_at_the_least_infeasible_point_is_local_infeasibility() {
    for instance in 0..3 {
        let model = VanishingJacobian(instance);
        let least = model.least_violation();
        let (_, report) = run(model);
        assert_eq!(
            report.status,
            Status::LocalInfeasibility,
            "instance {instance}"
        );
        assert!(report.restoration_iterations > 0, "instance {instance}");
        assert!(
            report.iterations <= 50,
            "instance {instance}: {} iterations",
            report.iterations
        );
        let violation = report.errors.constraint_violation;
        assert!(
            (violation - least).abs() < 1e-6,
            "instance {instance}: violation {violation}"
        );
    }
}

/// A membrane on the unit square, discretised on an (n + 2)² grid with the boundary nodes as
/// variables: min ½ Σ |∇v|² − h² Σ sin(2πx) v over v ≥ 0, with the rows v = 0 that fix the
/// boundary nodes at their own bound, from the start v = max(sin 2πx, 0), which violates the
/// rows on two sides. The load pushes half the membrane onto its obstacle v = 0.
struct PinnedMembrane {
    n: usize,
}

impl PinnedMembrane {
    fn side(&self) -> usize {
        self.n + 2
    }
    fn index(&self, i: usize, j: usize) -> usize {
        i * self.side() + j
    }
    fn boundary(&self) -> Vec<usize> {
        let k = self.side();
        (0..k * k)
            .filter(|&p| {
                let (i, j) = (p / k, p % k);
                i == 0 || j == 0 || i == k - 1 || j == k - 1
            })
            .collect()
    }
    fn load(&self, i: usize) -> f64 {
        (2.0 * std::f64::consts::PI * i as f64 / (self.n + 1) as f64).sin()
    }
}

impl Model for PinnedMembrane {
    const MAX_ELEMENT_VARS: usize = 3;
    fn num_variables(&self) -> usize {
        self.side() * self.side()
    }
    fn num_constraints(&self) -> usize {
        self.boundary().len()
    }
    fn variable_bounds(&self) -> Bounds {
        Bounds::uniform(self.num_variables(), 0.0, f64::INFINITY)
    }
    fn start(&self) -> Vec<f64> {
        (0..self.num_variables())
            .map(|p| self.load(p / self.side()).max(0.0))
            .collect()
    }
    fn objective<D: Scalar>(&self, v: &[D]) -> EvalResult<D> {
        let mut f = D::from(0.0);
        for (k, vars) in self.terms().into_iter().enumerate() {
            let local: Vec<D> = vars.iter().map(|&p| v[p]).collect();
            f += self.objective_term(k, &local)?;
        }
        Ok(f)
    }
    fn constraints<D: Scalar>(&self, v: &[D], g: &mut [D]) -> EvalResult<()> {
        for (row, p) in self.boundary().into_iter().enumerate() {
            g[row] = v[p];
        }
        Ok(())
    }
    fn structure(&self) -> Option<Structure> {
        let blocks = self.boundary().into_iter().enumerate();
        Some(Structure {
            objective_terms: self.terms(),
            constraint_blocks: blocks
                .map(|(row, p)| Block {
                    vars: vec![p],
                    rows: row..row + 1,
                    objective: false,
                })
                .collect(),
        })
    }
    /// Node (i, j)'s load term, and its two differences to (i + 1, j) and (i, j + 1) where
    /// those exist.
    fn objective_term<D: Scalar>(&self, k: usize, v: &[D]) -> EvalResult<D> {
        let h = 1.0 / (self.n + 1) as f64;
        let mut f = -v[0] * (h * h * self.load(k / self.side()));
        if v.len() == 3 {
            let (dx, dy) = (v[1] - v[0], v[2] - v[0]);
            f += (dx * dx + dy * dy) * 0.5;
        }
        Ok(f)
    }
    fn constraint_block<D: Scalar>(&self, _: usize, v: &[D], g: &mut [D]) -> EvalResult<()> {
        g[0] = v[0];
        Ok(())
    }
}

impl PinnedMembrane {
    /// The variables of each node's objective term.
    fn terms(&self) -> Vec<Vec<usize>> {
        let k = self.side();
        (0..k * k)
            .map(|p| {
                let (i, j) = (p / k, p % k);
                if i + 1 < k && j + 1 < k {
                    vec![p, self.index(i + 1, j), self.index(i, j + 1)]
                } else {
                    vec![p]
                }
            })
            .collect()
    }
}

/// A variable that an equality row fixes at its bound (the class of the COPS journal bearing,
/// whose boundary nodes are rows v = 0 with v ≥ 0). The faer backend factorises the
/// regularised matrix (δ_c > 0) at every iteration, and there the step's linear model keeps
/// δ_c Δy of the size of h: taken for an inconsistent linearisation, that sent the membrane to
/// a restoration phase that failed (n = 20 before the step was refined against the matrix
/// without δ_c; n = 30 until δ_c is also shrunk where refinement cannot remove it). IPOPT 3.14
/// (casadi 3.6.7, MUMPS) ends at f = −0.0026215797 (n = 20, 19 iterations) and −0.0026195194
/// (n = 30, 18); a convex QP's optimal value is known to about its duality gap at tol = 1e-8,
/// complementarity × n ≈ 10⁻⁶ here. The multifrontal factor (δ_c = 0) at n = 20 too; at
/// n = 30 it stops at f = −0.00093, inside the duality gap that its unscaled complementarity
/// (5e-6) allows, after μ fell from 10^-1.7 to 10^-8.6 in one iteration.
#[test]
fn a_membrane_pinned_at_its_obstacle_by_equality_rows_is_solved() {
    let cases = [
        (LinearSolver::Faer, 20, -0.0026215797),
        (LinearSolver::Faer, 30, -0.0026195194),
        (LinearSolver::Multifrontal, 20, -0.0026215797),
    ];
    for (solver, n, f_ipopt) in cases {
        let settings = Settings {
            linear_solver: solver,
            ..quiet()
        };
        let nlp = ModelNlp::exact(PinnedMembrane { n }).unwrap();
        let (solution, report) = solve(&nlp, &settings).unwrap();
        assert_eq!(report.status, Status::Optimal, "{solver:?}, n = {n}");
        assert!(
            (solution.objective - f_ipopt).abs() < 1e-6,
            "{solver:?}, n = {n}: f = {}",
            solution.objective
        );
        assert!(
            report.iterations <= 30,
            "{solver:?}, n = {n}: {}",
            report.iterations
        );
    }
}

/// Unbounded objectives over feasible sets cut out by linear constraints:
/// 0: min −x₁ − x₂ s.t. x₁ − x₂ = 0, x₂ + x₃ = 1 (no curvature at all);
/// 1: min ln(1 + x₁²) − x₂ s.t. x₂ − 2x₃ = 1, x₁ + x₃ ≤ 5;
/// 2: min −Σxᵢ + 0.1 (x₁ − x₂)² s.t. x₁ + x₂ − x₃ − x₄ = 0, x ≥ 0;
/// 3: min −x₁x₂ s.t. x₁ − x₂ = 0, x ≥ 0 (concave along the feasible ray).
struct UnboundedOverLinear(usize);

impl Model for UnboundedOverLinear {
    fn num_variables(&self) -> usize {
        [3, 3, 4, 2][self.0]
    }
    fn num_constraints(&self) -> usize {
        [2, 2, 1, 1][self.0]
    }
    fn variable_bounds(&self) -> Bounds {
        let n = self.num_variables();
        let lower = if self.0 >= 2 { 0.0 } else { f64::NEG_INFINITY };
        Bounds {
            lower: vec![lower; n],
            upper: vec![f64::INFINITY; n],
        }
    }
    fn constraint_bounds(&self) -> Bounds {
        match self.0 {
            0 => Bounds {
                lower: vec![0.0, 1.0],
                upper: vec![0.0, 1.0],
            },
            1 => Bounds {
                lower: vec![1.0, f64::NEG_INFINITY],
                upper: vec![1.0, 5.0],
            },
            _ => Bounds::equal(1, 0.0),
        }
    }
    fn start(&self) -> Vec<f64> {
        vec![[0.0, 1.0, 0.5, 1.0][self.0]; self.num_variables()]
    }
    fn objective<D: Scalar>(&self, x: &[D]) -> EvalResult<D> {
        Ok(match self.0 {
            0 => -x[0] - x[1],
            1 => (x[0] * x[0] + 1.0).ln() - x[1],
            2 => {
                let d = x[0] - x[1];
                d * d * 0.1 - x.iter().copied().sum::<D>()
            }
            _ => -x[0] * x[1],
        })
    }
    fn constraints<D: Scalar>(&self, x: &[D], g: &mut [D]) -> EvalResult<()> {
        match self.0 {
            0 => {
                g[0] = x[0] - x[1];
                g[1] = x[1] + x[2];
            }
            1 => {
                g[0] = x[1] - x[2] * 2.0;
                g[1] = x[0] + x[2];
            }
            2 => g[0] = x[0] + x[1] - x[2] - x[3],
            _ => g[0] = x[0] - x[1],
        }
        Ok(())
    }
}

#[test]
fn unbounded_problems_with_linear_constraints_end_as_diverging() {
    for instance in 0..4 {
        let (sol, report) = run(UnboundedOverLinear(instance));
        assert_eq!(report.status, Status::Diverging, "instance {instance}");
        assert!(
            report.iterations <= 50,
            "instance {instance}: {} iterations",
            report.iterations
        );
        // Stopped at a feasible point with f below −diverging_objective_tol, not at a wild one.
        assert!(sol.objective < -1e15, "instance {instance}: {sol:?}");
        assert!(
            report.errors.constraint_violation <= 1e-4,
            "instance {instance}: {:?}",
            report.errors
        );
    }
}

/// f(x) = x ln x − x (min at x = 1, f = −1), or f(x) = x − 2√x (min at x = 1, f = −1); the
/// first Newton step from x = 5 (resp. 4) lands at a negative x, where f is NaN.
struct OutsideDomain {
    root: bool,
}

impl Model for OutsideDomain {
    fn num_variables(&self) -> usize {
        1
    }
    fn start(&self) -> Vec<f64> {
        vec![if self.root { 4.0 } else { 5.0 }]
    }
    fn objective<D: Scalar>(&self, x: &[D]) -> EvalResult<D> {
        Ok(if self.root {
            x[0] - x[0].sqrt() * 2.0
        } else {
            x[0] * x[0].ln() - x[0]
        })
    }
}

#[test]
fn nan_outside_the_domain_cuts_the_step_back() {
    for root in [false, true] {
        let (sol, report) = run(OutsideDomain { root });
        assert_eq!(report.status, Status::Optimal, "root = {root}");
        assert!((sol.x[0] - 1.0).abs() < 1e-6, "x = {}", sol.x[0]);
        assert!((sol.objective + 1.0).abs() < 1e-12);
        // The full first step was rejected (NaN), the halved one taken.
        assert!(report.history[1].line_search_trials >= 2, "root = {root}");
    }
}

#[test]
fn nan_at_the_start_point_is_a_clear_error() {
    struct LogAtNegative;
    impl Model for LogAtNegative {
        fn num_variables(&self) -> usize {
            1
        }
        fn start(&self) -> Vec<f64> {
            vec![-1.0]
        }
        fn objective<D: Scalar>(&self, x: &[D]) -> EvalResult<D> {
            Ok(x[0].ln())
        }
    }
    let Err(e) = ModelNlp::exact(LogAtNegative) else {
        panic!("a NaN objective at the start point was accepted");
    };
    let e = e.to_string();
    assert!(
        e.contains("start point") && e.contains("objective is NaN"),
        "{e}"
    );
}

#[test]
fn the_callback_sees_every_iterate_and_can_stop() {
    let nlp = ModelNlp::exact(Hs071).unwrap();
    let mut seen = Vec::new();
    let mut callback = |s: &Snapshot<'_>| {
        seen.push((s.iteration, s.phase, s.x.to_vec(), s.mu));
        if s.iteration == 3 {
            Flow::Stop
        } else {
            Flow::Continue
        }
    };
    let control = SolveControl {
        callback: Some(&mut callback),
        ..SolveControl::default()
    };
    let (sol, report) = solve_controlled(&nlp, &quiet(), control).unwrap();
    assert_eq!(report.status, Status::UserStop);
    assert_eq!(report.iterations, 3);
    assert_eq!(seen.len(), 4);
    assert!(seen.iter().all(|s| s.1 == PhaseKind::Regular));
    assert_eq!(seen.iter().map(|s| s.0).collect::<Vec<_>>(), [0, 1, 2, 3]);
    // The solution is the iterate the callback saw last.
    assert_eq!(seen[3].2, sol.x);
}

#[test]
fn the_callback_runs_in_the_restoration_phase_with_original_variables() {
    let nlp = ModelNlp::exact(Hs065).unwrap();
    let mut phases = Vec::new();
    let mut callback = |s: &Snapshot<'_>| {
        assert_eq!(s.x.len(), 3);
        assert_eq!(s.lambda.len(), 1);
        phases.push(s.phase);
        Flow::Continue
    };
    let control = SolveControl {
        callback: Some(&mut callback),
        ..SolveControl::default()
    };
    let (_, report) = solve_controlled(&nlp, &without_filter_resets(), control).unwrap();
    assert_eq!(report.status, Status::Optimal);
    let resto = phases
        .iter()
        .filter(|p| **p == PhaseKind::Restoration)
        .count();
    assert!(resto > 0);
    assert_eq!(phases.len(), report.history.len());
}

#[test]
fn warm_start_from_a_perturbed_optimum_takes_fewer_iterations() {
    let nlp = ModelNlp::exact(Hs071).unwrap();
    let (cold, cold_report) = solve(&nlp, &quiet()).unwrap();
    assert_eq!(cold_report.status, Status::Optimal);
    let mut warm = WarmStart::from_solution(&cold);
    for (i, x) in warm.x.iter_mut().enumerate() {
        *x *= 1.0 + 1e-3 * if i % 2 == 0 { 1.0 } else { -1.0 };
    }
    let control = SolveControl {
        warm_start: Some(&warm),
        ..SolveControl::default()
    };
    let (sol, report) = solve_controlled(&nlp, &quiet(), control).unwrap();
    assert_eq!(report.status, Status::Optimal);
    assert!((sol.objective - cold.objective).abs() < 1e-8);
    assert!(
        report.iterations < cold_report.iterations,
        "warm {} vs cold {}",
        report.iterations,
        cold_report.iterations
    );
}

#[test]
fn warm_start_of_the_wrong_length_is_rejected() {
    let nlp = ModelNlp::exact(Hs071).unwrap();
    let warm = WarmStart {
        x: vec![1.0; 3],
        ..WarmStart::default()
    };
    let control = SolveControl {
        warm_start: Some(&warm),
        ..SolveControl::default()
    };
    let e = solve_controlled(&nlp, &quiet(), control).unwrap_err();
    assert!(
        e.to_string()
            .contains("warm start: x has length 3, expected 4"),
        "{e}"
    );
}

#[test]
fn limited_memory_bfgs_works_with_finite_difference_derivatives() {
    let nlp = ModelNlp::new(Hs071, DerivativeMode::central()).unwrap();
    let mut settings = quiet();
    settings
        .set("hessian_approximation", "limited-memory")
        .unwrap();
    let (sol, report) = solve(&nlp, &settings).unwrap();
    assert_eq!(report.status, Status::Optimal);
    // f* = 17.0140173 (Hock & Schittkowski 1981, problem 71); central differences of step
    // 6e-6 leave gradient errors of ~1e-10, far below the tolerance here.
    assert!(
        (sol.objective - 17.014_017_3).abs() < 1e-6,
        "f = {}",
        sol.objective
    );
    assert_eq!(
        report.evaluations.hessian, 0,
        "the model's Hessian was evaluated"
    );
}

#[test]
fn adaptive_barrier_update_goes_through_restoration_too() {
    let mut settings = quiet();
    settings.set("mu_strategy", "adaptive").unwrap();
    let (sol, report) = solve(&ModelNlp::exact(Hs065).unwrap(), &settings).unwrap();
    assert_eq!(report.status, Status::Optimal);
    assert!(
        (sol.objective - 0.953_528_856_7).abs() < 1e-8,
        "f = {}",
        sol.objective
    );
    let (_, report) = solve(&ModelNlp::exact(SquarePlusOne).unwrap(), &settings).unwrap();
    assert_eq!(report.status, Status::LocalInfeasibility);
}

/// min (x₁ − 2)² + (x₂ − 3)² with x₁ fixed at 0.3 (lower = upper) and x₂ ≤ 1: the optimum
/// (0.3, 1) has x₂ at its bound.
struct FixedAndActive;

impl Model for FixedAndActive {
    fn num_variables(&self) -> usize {
        2
    }
    fn variable_bounds(&self) -> Bounds {
        Bounds {
            lower: vec![0.3, 0.0],
            upper: vec![0.3, 1.0],
        }
    }
    fn start(&self) -> Vec<f64> {
        vec![0.3, 0.5]
    }
    fn objective<D: Scalar>(&self, x: &[D]) -> EvalResult<D> {
        Ok((x[0] - 2.0) * (x[0] - 2.0) + (x[1] - 3.0) * (x[1] - 3.0))
    }
}

#[test]
fn fixed_variables_come_back_exactly_and_honor_original_bounds_projects() {
    use stride::nlp::Nlp;
    use stride::solve::{AlgorithmKind, FixedVariableTreatment, YesNo};
    let nlp = ModelNlp::exact(FixedAndActive).unwrap();
    let treatments = [
        FixedVariableTreatment::MakeParameter,
        FixedVariableTreatment::RelaxBounds,
    ];
    for (algorithm, treatment) in [AlgorithmKind::Ipm, AlgorithmKind::Sqp]
        .into_iter()
        .flat_map(|a| treatments.map(|t| (a, t)))
    {
        for honor in [YesNo::No, YesNo::Yes] {
            let settings = Settings {
                algorithm,
                honor_original_bounds: honor,
                fixed_variable_treatment: treatment,
                ..quiet()
            };
            let (sol, report) = solve(&nlp, &settings).unwrap();
            assert!(
                report.status.is_success(),
                "{algorithm:?}: {:?}",
                report.status
            );
            assert_eq!(
                sol.x[0], 0.3,
                "{algorithm:?} {treatment:?} {honor:?}: the fixed variable moved"
            );
            assert!(
                (sol.x[1] - 1.0).abs() < 1e-7,
                "{algorithm:?}: x = {:?}",
                sol.x
            );
            if honor == YesNo::Yes {
                assert!(sol.x[1] <= 1.0, "{algorithm:?}: x₂ = {} > 1", sol.x[1]);
            }
            // The reported objective is the one of the returned point, not of the iterate
            // whose fixed variable sat inside its relaxed bounds.
            assert_eq!(
                sol.objective,
                nlp.objective(&sol.x).unwrap(),
                "{algorithm:?} {honor:?}"
            );
        }
    }
}

/// min x₁² + x₂² + x₃ s.t. x₁ + x₂ + x₃ = 1 with x₃ fixed at 0.5: x* = (0.25, 0.25, 0.5),
/// λ* = −0.5 from 2x₁ + λ = 0, and the fixed variable's bound multiplier from its
/// stationarity component, z_L − z_U = ∂f/∂x₃ + λ = 0.5.
struct FixedInConstraint;

impl Model for FixedInConstraint {
    fn num_variables(&self) -> usize {
        3
    }
    fn num_constraints(&self) -> usize {
        1
    }
    fn variable_bounds(&self) -> Bounds {
        Bounds {
            lower: vec![-10.0, f64::NEG_INFINITY, 0.5],
            upper: vec![10.0, f64::INFINITY, 0.5],
        }
    }
    fn constraint_bounds(&self) -> Bounds {
        Bounds::equal(1, 1.0)
    }
    fn start(&self) -> Vec<f64> {
        vec![2.0, -1.0, 0.0]
    }
    fn objective<D: Scalar>(&self, x: &[D]) -> EvalResult<D> {
        Ok(x[0] * x[0] + x[1] * x[1] + x[2])
    }
    fn constraints<D: Scalar>(&self, x: &[D], g: &mut [D]) -> EvalResult<()> {
        g[0] = x[0] + x[1] + x[2];
        Ok(())
    }
}

#[test]
fn make_parameter_removes_fixed_variables_and_recovers_their_multipliers() {
    use stride::algorithms::solve_controlled;
    use stride::solve::{
        AlgorithmKind, FixedVariableTreatment as T, Flow, Snapshot, SolveControl, WarmStart,
    };
    let nlp = ModelNlp::exact(FixedInConstraint).unwrap();
    for algorithm in [AlgorithmKind::Ipm, AlgorithmKind::Sqp] {
        for treatment in [T::MakeParameter, T::MakeParameterNodual, T::RelaxBounds] {
            let settings = Settings {
                algorithm,
                fixed_variable_treatment: treatment,
                ..quiet()
            };
            let case = format!("{algorithm:?} {treatment:?}");
            let mut iterates = Vec::new();
            let mut callback = |s: &Snapshot<'_>| {
                iterates.push((s.x.to_vec(), s.z_lower.len(), s.z_upper.len()));
                Flow::Continue
            };
            let control = SolveControl {
                callback: Some(&mut callback),
                ..SolveControl::default()
            };
            let (sol, report) = solve_controlled(&nlp, &settings, control).unwrap();
            assert_eq!(report.status, Status::Optimal, "{case}");
            for (x, want) in sol.x.iter().zip([0.25, 0.25, 0.5]) {
                assert!((x - want).abs() < 1e-8, "{case}: x = {:?}", sol.x);
            }
            assert!(
                (sol.lambda[0] + 0.5).abs() < 1e-8,
                "{case}: λ = {:?}",
                sol.lambda
            );
            let z = sol.z_lower[2] - sol.z_upper[2];
            let want = if treatment == T::MakeParameterNodual {
                0.0
            } else {
                0.5
            };
            assert!((z - want).abs() < 1e-6, "{case}: z_L − z_U = {z}");
            // The callback sees the model's three variables; a removed variable never moves.
            assert!(
                iterates
                    .iter()
                    .all(|(x, zl, zu)| x.len() == 3 && *zl == 3 && *zu == 3)
            );
            if treatment != T::RelaxBounds {
                assert!(iterates.iter().all(|(x, _, _)| x[2] == 0.5), "{case}");
            }
            // A warm start from the solution, given in the model's variables.
            let warm = WarmStart::from_solution(&sol);
            let control = SolveControl {
                warm_start: Some(&warm),
                ..SolveControl::default()
            };
            let (again, report) = solve_controlled(&nlp, &settings, control).unwrap();
            assert_eq!(report.status, Status::Optimal, "{case} warm");
            assert!(
                report.iterations <= 3,
                "{case} warm: {} iterations",
                report.iterations
            );
            assert!(
                (again.x[0] - 0.25).abs() < 1e-8,
                "{case} warm: {:?}",
                again.x
            );
        }
    }
}

/// min Σ (xᵢ − 1)² + xᵢ⁴/10 over x₀ … x₁₉ with free, linear "derivative" variables
/// vᵢ = xᵢ₊₁ − xᵢ (the shape of a collocation model's state derivatives): the Hessian is zero
/// on the v block and nothing bounds v, so the KKT matrix has zero diagonal entries that a
/// factorisation without pivoting meets as exact zero pivots when it eliminates a vᵢ before
/// its constraint. The KKT matrix is nonsingular with the right inertia at every iterate.
struct LinearDerivatives;

impl Model for LinearDerivatives {
    fn num_variables(&self) -> usize {
        39
    }
    fn num_constraints(&self) -> usize {
        19
    }
    fn constraint_bounds(&self) -> Bounds {
        Bounds::equal(19, 0.0)
    }
    fn start(&self) -> Vec<f64> {
        (0..39)
            .map(|i| if i < 20 { -0.5 + 0.1 * i as f64 } else { 0.0 })
            .collect()
    }
    fn objective<D: Scalar>(&self, x: &[D]) -> EvalResult<D> {
        let mut f = D::from(0.0);
        for &xi in &x[..20] {
            f += (xi - 1.0) * (xi - 1.0) + xi.powi(4) * 0.1;
        }
        Ok(f)
    }
    fn constraints<D: Scalar>(&self, x: &[D], g: &mut [D]) -> EvalResult<()> {
        for i in 0..19 {
            g[i] = x[20 + i] - (x[i + 1] - x[i]);
        }
        Ok(())
    }
}

#[test]
fn zero_pivots_of_linear_free_variables_need_no_inertia_correction() {
    use stride::solve::LinearSolver;
    // The convex objective makes the reduced Hessian positive definite everywhere: the dense
    // LBLᵀ (with pivoting) never perturbs, and neither may the sparse factor without pivoting.
    let nlp = ModelNlp::exact(LinearDerivatives).unwrap();
    let solvers = [
        LinearSolver::Dense,
        LinearSolver::Faer,
        LinearSolver::Multifrontal,
    ];
    for linear_solver in solvers {
        let settings = Settings {
            linear_solver,
            ..quiet()
        };
        let (sol, report) = solve(&nlp, &settings).unwrap();
        assert_eq!(report.status, Status::Optimal, "{linear_solver:?}");
        assert_eq!(
            report.linear_algebra.inertia_corrections, 0,
            "{linear_solver:?}: {} iterations",
            report.iterations
        );
        // The optimum: every xᵢ solves 2(x − 1) + 0.4x³ = 0 (the constraints only define v).
        let x_star = 0.868_830_020_341_474_9;
        for (i, xi) in sol.x[..20].iter().enumerate() {
            assert!((xi - x_star).abs() < 1e-7, "{linear_solver:?}: x{i} = {xi}");
        }
    }
}

/// HS055's six linear equalities have rank 5. At its sixth iterate the pivoting multifrontal
/// factor meets the dependent row as a rounding-sized positive pivot, not a zero one: the
/// inertia shows one negative eigenvalue too few and no δ_w corrects it. The solver must then
/// retry with δ_c > 0 (it stopped with a failed step computation before).
#[test]
fn a_dependent_row_seen_as_a_nonzero_pivot_is_regularised_with_delta_c() {
    use stride::models::hs::Hs055;
    use stride::solve::LinearSolver;
    let nlp = ModelNlp::exact(Hs055).unwrap();
    for linear_solver in [LinearSolver::Faer, LinearSolver::Multifrontal] {
        let settings = Settings {
            linear_solver,
            ..quiet()
        };
        let (sol, report) = solve(&nlp, &settings).unwrap();
        assert_eq!(report.status, Status::Optimal, "{linear_solver:?}");
        // Both KKT points are vertices with x₁x₄ = 0: x = (0, 4/3, 5/3, 1, 2/3, 1/3) with
        // f = 19/3 (HS's optimum) and x = (1, 5/3, 1/3, 0, 1/3, 5/3) with f = 20/3.
        let f = sol.objective;
        assert!(
            (f - 19.0 / 3.0).abs() < 1e-7 || (f - 20.0 / 3.0).abs() < 1e-7,
            "{linear_solver:?}: f = {f}"
        );
        assert!(
            report.iterations <= 15,
            "{linear_solver:?}: {}",
            report.iterations
        );
    }
}

/// min ‖x − c‖² subject to A x = b whose last row is 0.3 row₀ + 0.7 row₁ in floating point
/// (dependent up to rounding): the solution is the projection of c on the affine set of the
/// independent rows, x = c − A_rᵀ (A_r A_rᵀ)⁻¹ (A_r c − b_r), for every linear solver.
#[test]
fn nearly_dependent_equalities_solve_to_the_projection_with_every_linear_solver() {
    use nalgebra::{DMatrix, DVector};
    use stride::solve::LinearSolver;
    struct Projection {
        a: DMatrix<f64>,
        b: DVector<f64>,
        c: DVector<f64>,
    }
    impl Model for Projection {
        fn num_variables(&self) -> usize {
            self.c.len()
        }
        fn num_constraints(&self) -> usize {
            self.b.len()
        }
        fn variable_bounds(&self) -> Bounds {
            Bounds::free(self.c.len())
        }
        fn constraint_bounds(&self) -> Bounds {
            Bounds {
                lower: self.b.as_slice().to_vec(),
                upper: self.b.as_slice().to_vec(),
            }
        }
        fn start(&self) -> Vec<f64> {
            vec![0.0; self.c.len()]
        }
        fn objective<D: Scalar>(&self, x: &[D]) -> EvalResult<D> {
            Ok(x.iter()
                .zip(self.c.iter())
                .fold(D::zero(), |f, (xi, ci)| f + (*xi - *ci).powi(2)))
        }
        fn constraints<D: Scalar>(&self, x: &[D], g: &mut [D]) -> EvalResult<()> {
            for (i, gi) in g.iter_mut().enumerate() {
                *gi = x
                    .iter()
                    .enumerate()
                    .fold(D::zero(), |s, (j, xj)| s + *xj * self.a[(i, j)]);
            }
            Ok(())
        }
    }
    let n = 8;
    let a_r = DMatrix::from_fn(3, n, |i, j| ((i * 5 + j * 3) % 7) as f64 / 3.0 - 0.9);
    let mut a = a_r.clone().insert_row(3, 0.0);
    for j in 0..n {
        a[(3, j)] = 0.3 * a[(0, j)] + 0.7 * a[(1, j)];
    }
    let x_feasible = DVector::from_fn(n, |j, _| 0.5 + 0.1 * j as f64);
    let b = &a * &x_feasible;
    let c = DVector::from_fn(n, |j, _| (j as f64).sin());
    let b_r = &a_r * &x_feasible;
    let y = (&a_r * a_r.transpose())
        .lu()
        .solve(&(&a_r * &c - &b_r))
        .unwrap();
    let x_star = &c - a_r.transpose() * y;
    let nlp = ModelNlp::exact(Projection { a, b, c }).unwrap();
    for linear_solver in [
        LinearSolver::Dense,
        LinearSolver::Faer,
        LinearSolver::Multifrontal,
    ] {
        let settings = Settings {
            linear_solver,
            ..quiet()
        };
        let (sol, report) = solve(&nlp, &settings).unwrap();
        assert_eq!(report.status, Status::Optimal, "{linear_solver:?}");
        for (i, (xi, xs)) in sol.x.iter().zip(x_star.iter()).enumerate() {
            assert!(
                (xi - xs).abs() < 1e-7,
                "{linear_solver:?}: x{i} = {xi}, not {xs}"
            );
        }
    }
}

/// min x + y s.t. x² + y² = 1 (`circle`), or min (x − 1)² + y² s.t. x y = 1, from the origin,
/// where the Jacobian vanishes and the linearised constraint is inconsistent.
struct SingularStart {
    circle: bool,
}

impl Model for SingularStart {
    fn num_variables(&self) -> usize {
        2
    }
    fn num_constraints(&self) -> usize {
        1
    }
    fn constraint_bounds(&self) -> Bounds {
        Bounds::equal(1, 1.0)
    }
    fn start(&self) -> Vec<f64> {
        vec![0.0, 0.0]
    }
    fn objective<D: Scalar>(&self, x: &[D]) -> EvalResult<D> {
        Ok(if self.circle {
            x[0] + x[1]
        } else {
            (x[0] - 1.0) * (x[0] - 1.0) + x[1] * x[1]
        })
    }
    fn constraints<D: Scalar>(&self, x: &[D], g: &mut [D]) -> EvalResult<()> {
        g[0] = if self.circle {
            x[0] * x[0] + x[1] * x[1]
        } else {
            x[0] * x[1]
        };
        Ok(())
    }
}

#[test]
fn a_start_where_the_jacobian_vanishes_is_left_by_the_regular_step() {
    // The origin is a stationary point of the infeasibility: a restoration phase entered
    // there could only end as local infeasibility. The regular step leaves it (the objective
    // drives it), and both problems solve: the circle to −√2 at (−1/√2, −1/√2), the
    // hyperbola to IPOPT 3.11.9's f = 0.66949962818293551 (20 iterations there).
    for (circle, f_star) in [
        (true, -std::f64::consts::SQRT_2),
        (false, 0.669_499_628_182_935_5),
    ] {
        for linear_solver in ["faer", "multifrontal"] {
            let settings = Settings {
                linear_solver: linear_solver.parse().unwrap(),
                ..quiet()
            };
            let nlp = ModelNlp::exact(SingularStart { circle }).unwrap();
            let (sol, report) = solve(&nlp, &settings).unwrap();
            assert_eq!(
                report.status,
                Status::Optimal,
                "circle {circle}, {linear_solver}"
            );
            assert!(
                (sol.objective - f_star).abs() < 1e-8,
                "circle {circle}, {linear_solver}: f = {}",
                sol.objective
            );
        }
    }
}

/// Parameter estimation by collocation (the COPS gas-oil model on 20 intervals, a tenth of
/// the published size) from a start far from the ODE's trajectory: the first full Newton
/// steps raise the residuals of the collocation rows by an order of magnitude, a first
/// second-order correction lowers them again but not below the current θ, and a second one
/// is acceptable. The corrections go on while each lowers the θ of the point it corrects (as
/// IPOPT does); stopping after the first left the method to backtrack along the step. (The
/// filter reset heuristic rescues the one-correction path too, 18 iterations, so it is off
/// here: the test is of the corrections.)
#[test]
fn second_order_corrections_continue_while_they_lower_the_trials_infeasibility() {
    use stride::models::cops::estimation::Gasoil;
    let solve_with = |max_soc| {
        let nlp = ModelNlp::exact(Gasoil::new(20)).unwrap();
        let settings = Settings {
            max_soc,
            ..without_filter_resets()
        };
        let (sol, report) = solve(&nlp, &settings).unwrap();
        assert_eq!(report.status, Status::Optimal, "max_soc = {max_soc}");
        (sol.objective, report.iterations)
    };
    let (f, iterations) = solve_with(4);
    let (f_one, iterations_one) = solve_with(1);
    assert!((f - f_one).abs() <= 1e-9 * f.abs(), "{f} against {f_one}");
    assert!(iterations <= 25, "{iterations} iterations");
    assert!(
        2 * iterations < iterations_one,
        "{iterations} iterations, {iterations_one} with one correction"
    );
}
