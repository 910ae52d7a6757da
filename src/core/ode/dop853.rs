//! DOP853: the explicit Runge–Kutta pair of Dormand & Prince of order 8(5,3) with Hairer's step
//! controller (Hairer, Nørsett & Wanner, *Solving ODEs I*, Sec. II.10; `dop853.f`), generic over
//! the dual scalar.
//!
//! Derivatives: the error norm, the accept/reject decision and the new step size are computed
//! from real parts only, so the step sequence is that of the `f64` run and the tangents are the
//! exact derivatives of the discrete Runge–Kutta map on that frozen step sequence — the same
//! numbers as DOP853 applied to the variational equations on the same steps ("internal
//! differentiation"). All steps are plain `f64` except the step that lands on an end time,
//! which is `t_end − t` in the dual type so a differentiated end time keeps its tangent; stage
//! times are `t + c_i h`.

use std::ops::{Add, Mul};

use super::dense::DenseOutput;
use super::error::OdeError;
use super::hinit::initial_step;
use super::options::Options;
use super::stats::Stats;
use super::tableau::*;
use super::{Integrator, check_times};
use crate::ad::Scalar;

/// Unit roundoff used in the step-too-small test (`dop853.f` default WORK(1) = 2.3e-16).
const UROUND: f64 = 2.3e-16;

/// A reusable DOP853 workspace: options plus stage buffers for one state dimension.
///
/// Buffers are (re)allocated only when the state dimension changes; an integration performs
/// no allocation per step, so one `Dop853` can be reused across the many solves of an
/// optimiser.
///
/// ```
/// use stride::ode::{Dop853, Options};
/// let mut ode = Dop853::<f64>::new(Options::with_tol(1e-10, 1e-10));
/// let mut y = [1.0, 0.0];
/// // harmonic oscillator y'' = -y from 0 to 2π returns to its start
/// let st = ode
///     .integrate(|_t, y, dy| { dy[0] = y[1]; dy[1] = -y[0]; }, 0.0, 2.0 * std::f64::consts::PI, &mut y)
///     .unwrap();
/// assert!((y[0] - 1.0).abs() < 1e-8 && y[1].abs() < 1e-8);
/// assert!(st.naccept > 0);
/// ```
#[derive(Debug, Clone)]
pub struct Dop853<D> {
    options: Options,
    n: usize,
    y: Vec<D>,
    y1: Vec<D>,
    ys: Vec<D>,
    inc: Vec<D>,
    k: Vec<Vec<D>>,
    dense: DenseOutput<D>,
    h_last: f64,
}

/// What an observer of [`Dop853::integrate_observed`] sees after each accepted step.
#[derive(Debug, Clone, Copy)]
pub struct AcceptedStep<'a, D> {
    /// Start time of the step.
    pub t_old: D,
    /// End time of the step (the new current time).
    pub t: D,
    /// The state at `t`.
    pub y: &'a [D],
    /// The step's 7th-order interpolant, when `options.dense` is set.
    pub dense: Option<&'a DenseOutput<D>>,
}

/// Controller state carried from step to step (and across output segments).
struct Ctrl {
    h: f64,
    facold: f64,
    reject: bool,
    posneg: f64,
    h_max: f64,
    stats: Stats,
}

/// The end time of a segment: a dual whose derivatives the last step must carry, or a plain
/// number lifted into `D` (the last step's length is then an `f64`).
#[derive(Clone, Copy)]
enum SegmentEnd<D> {
    Dual(D),
    Real(D),
}

impl<D: Copy> SegmentEnd<D> {
    fn time(self) -> D {
        match self {
            SegmentEnd::Dual(t) | SegmentEnd::Real(t) => t,
        }
    }
}

/// `out = y + h (Σ_j a_j k_j)`, summed left to right as `dop853.f` does.
#[inline(always)]
fn combo<D, H: Copy, const M: usize>(out: &mut [D], y: &[D], h: H, a: &[f64; M], ks: [&[D]; M])
where
    D: Scalar + Mul<H, Output = D>,
{
    let n = out.len();
    let y = &y[..n];
    for s in &ks {
        assert_eq!(s.len(), n);
    }
    for i in 0..n {
        let mut acc = ks[0][i] * a[0];
        for j in 1..M {
            acc += ks[j][i] * a[j];
        }
        out[i] = y[i] + acc * h;
    }
}

/// Compile-time check that a literal stage list equals the tableau's.
const fn same<const M: usize>(a: [usize; M], b: [usize; M]) -> bool {
    let mut i = 0;
    while i < M {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

/// The stage slices `[&k[j][..n], ...]` for a literal list of stages, checked at compile time
/// against the tableau's list (written out so no closure-based array map runs per step).
macro_rules! ks {
    ($k:expr, $n:expr, $list:expr, [$($j:literal),+]) => {{
        const _: () = assert!(same($list, [$($j),+]));
        [$(&$k[$j][..$n]),+]
    }};
}

/// `out = Σ_j a_j k_j`.
#[inline(always)]
fn lincomb<D: Scalar, const M: usize>(out: &mut [D], a: &[f64; M], ks: [&[D]; M]) {
    let n = out.len();
    for s in &ks {
        assert_eq!(s.len(), n);
    }
    for i in 0..n {
        let mut acc = ks[0][i] * a[0];
        for j in 1..M {
            acc += ks[j][i] * a[j];
        }
        out[i] = acc;
    }
}

/// The right-hand side and the step observer as the stepping code takes them: behind a
/// pointer, so the step loop (DOP853's thirteen stages inlined twice, for `f64` and dual step
/// lengths) is compiled once per scalar type rather than once per caller's closure.
type Rhs<'a, D> = dyn FnMut(D, &[D], &mut [D]) + 'a;
type OnAccept<'a, D> = dyn FnMut(&AcceptedStep<'_, D>) + 'a;

impl<D: Scalar> Dop853<D> {
    /// A workspace with the given options (validated at each integration).
    pub fn new(options: Options) -> Self {
        Dop853 {
            options,
            n: 0,
            y: Vec::new(),
            y1: Vec::new(),
            ys: Vec::new(),
            inc: Vec::new(),
            k: (0..16).map(|_| Vec::new()).collect(),
            dense: DenseOutput::new(),
            h_last: 0.0,
        }
    }

    /// The options in use.
    pub fn options(&self) -> &Options {
        &self.options
    }

    /// Mutable access to the options (e.g. to change the tolerances between solves).
    pub fn options_mut(&mut self) -> &mut Options {
        &mut self.options
    }

    /// The step size predicted for the next step at the end of the last integration
    /// (Hairer returns it in H), as `f64`.
    pub fn h_last(&self) -> f64 {
        self.h_last
    }

    /// The interpolant of the last accepted step (valid only with `options.dense`).
    pub fn dense_output(&self) -> &DenseOutput<D> {
        &self.dense
    }

    fn ensure(&mut self, n: usize) {
        if self.n == n {
            return;
        }
        for v in [&mut self.y, &mut self.y1, &mut self.ys, &mut self.inc]
            .into_iter()
            .chain(self.k.iter_mut())
        {
            v.clear();
            v.resize(n, D::zero());
        }
        self.dense.resize(n);
        self.n = n;
    }

    /// First evaluation and the initial step (`f0` in `k[0]`).
    fn start(&mut self, rhs: &mut Rhs<'_, D>, t0: D, t_final: D) -> Result<Ctrl, OdeError> {
        let o = self.options;
        let span = t_final.re() - t0.re();
        let posneg = if span >= 0.0 { 1.0 } else { -1.0 };
        let h_max = o.h_max.unwrap_or(span.abs()).abs();
        let mut stats = Stats::default();
        if self.y.iter().any(|v| !v.re().is_finite()) {
            return Err(OdeError::NonFinite { t: t0.re(), h: 0.0 });
        }
        rhs(t0, &self.y, &mut self.k[0]);
        stats.nfev += 1;
        if self.k[0].iter().any(|v| !v.re().is_finite()) {
            return Err(OdeError::NonFinite { t: t0.re(), h: 0.0 });
        }
        let h = match o.h_init {
            Some(h) => h.min(h_max) * posneg,
            None => {
                let (k0, rest) = self.k.split_at_mut(1);
                let (k1, rest) = rest.split_at_mut(1);
                let h = initial_step(
                    rhs,
                    t0,
                    &self.y,
                    &k0[0],
                    posneg,
                    h_max,
                    o.rtol,
                    o.atol,
                    8,
                    &mut k1[0],
                    &mut rest[0],
                )?;
                stats.nfev += 1;
                h
            }
        };
        Ok(Ctrl {
            h,
            facold: 1e-4,
            reject: false,
            posneg,
            h_max,
            stats,
        })
    }

    /// Stages 2–12, the 8th-order solution in `y1` and Hairer's error estimate (real parts).
    #[inline(always)]
    fn attempt<H>(&mut self, rhs: &mut Rhs<'_, D>, t: D, h: H, h_re: f64) -> Result<f64, OdeError>
    where
        H: Copy + Mul<f64, Output = H>,
        D: Add<H, Output = D> + Mul<H, Output = D>,
    {
        let n = self.n;
        let y = &self.y[..n];
        let ys = &mut self.ys[..n];
        let k = &mut self.k;
        macro_rules! stage {
            ($s:expr, $a:expr, $list:expr, $js:tt) => {{
                combo(ys, y, h, &$a, ks!(k, n, $list, $js));
                rhs(t + h * C[$s], ys, &mut k[$s]);
            }};
        }
        stage!(1, A2, A2_K, [0]);
        stage!(2, A3, A3_K, [0, 1]);
        stage!(3, A4, A4_K, [0, 2]);
        stage!(4, A5, A5_K, [0, 2, 3]);
        stage!(5, A6, A6_K, [0, 3, 4]);
        stage!(6, A7, A7_K, [0, 3, 4, 5]);
        stage!(7, A8, A8_K, [0, 3, 4, 5, 6]);
        stage!(8, A9, A9_K, [0, 3, 4, 5, 6, 7]);
        stage!(9, A10, A10_K, [0, 3, 4, 5, 6, 7, 8]);
        stage!(10, A11, A11_K, [0, 3, 4, 5, 6, 7, 8, 9]);
        stage!(11, A12, A12_K, [0, 3, 4, 5, 6, 7, 8, 9, 10]);
        let inc = &mut self.inc[..n];
        lincomb(inc, &B, ks!(k, n, B_K, [0, 5, 6, 7, 8, 9, 10, 11]));
        let y1 = &mut self.y1[..n];
        for i in 0..n {
            y1[i] = y[i] + inc[i] * h;
        }
        // Combined 5th/3rd-order error estimate (dop853.f), from real parts only.
        let (atol, rtol) = (self.options.atol, self.options.rtol);
        let kr: [&[D]; 8] = ks!(k, n, B_K, [0, 5, 6, 7, 8, 9, 10, 11]);
        let mut err = 0.0;
        let mut err2 = 0.0;
        let mut finite = true;
        for i in 0..n {
            let (y0r, y1r) = (y[i].re(), y1[i].re());
            finite &= y1r.is_finite();
            let sk = atol + rtol * y0r.abs().max(y1r.abs());
            let e3 = inc[i].re()
                - BHH[0] * kr[0][i].re()
                - BHH[1] * kr[4][i].re()
                - BHH[2] * kr[7][i].re();
            err2 += (e3 / sk) * (e3 / sk);
            let mut e5 = ER[0] * kr[0][i].re();
            for j in 1..8 {
                e5 += ER[j] * kr[j][i].re();
            }
            err += (e5 / sk) * (e5 / sk);
        }
        let mut deno = err + 0.01 * err2;
        if deno <= 0.0 {
            deno = 1.0;
        }
        let err = h_re.abs() * err * (1.0 / (n as f64 * deno)).sqrt();
        if !finite || !err.is_finite() {
            return Err(OdeError::NonFinite { t: t.re(), h: h_re });
        }
        Ok(err)
    }

    /// Stages 14–16 and the dense-output coefficients of the accepted step (before the swap).
    fn prepare_dense<H>(&mut self, rhs: &mut Rhs<'_, D>, t: D, h: H, h_d: D)
    where
        H: Copy + Mul<f64, Output = H>,
        D: Add<H, Output = D> + Mul<H, Output = D>,
    {
        let n = self.n;
        let y = &self.y[..n];
        let ys = &mut self.ys[..n];
        let k = &mut self.k;
        macro_rules! stage {
            ($s:expr, $a:expr, $list:expr, $js:tt) => {{
                combo(ys, y, h, &$a, ks!(k, n, $list, $js));
                rhs(t + h * C[$s], ys, &mut k[$s]);
            }};
        }
        stage!(13, A14, A14_K, [0, 6, 7, 8, 9, 10, 11, 12]);
        stage!(14, A15, A15_K, [0, 5, 6, 7, 10, 11, 12, 13]);
        stage!(15, A16, A16_K, [0, 5, 6, 7, 8, 12, 13, 14]);
        let y1 = &self.y1[..n];
        let [r0, r1, r2, r3, r4, r5, r6, r7] = &mut self.dense.r;
        for i in 0..n {
            let d = y1[i] - y[i];
            let bspl = k[0][i] * h - d;
            r0[i] = y[i];
            r1[i] = d;
            r2[i] = bspl;
            r3[i] = d - k[12][i] * h - bspl;
        }
        for (r, dd) in [(r4, &D4), (r5, &D5), (r6, &D6), (r7, &D7)] {
            lincomb(
                &mut r[..n],
                dd,
                ks!(k, n, D_K, [0, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15]),
            );
            for v in r[..n].iter_mut() {
                *v = *v * h;
            }
        }
        self.dense.t_old = t;
        self.dense.h = h_d;
        self.dense.valid = true;
    }

    /// Step from `*t` to `t_end` (Hairer's main loop, `DP86CO`), calling `on_accept` after
    /// every accepted step.
    fn segment(
        &mut self,
        rhs: &mut Rhs<'_, D>,
        c: &mut Ctrl,
        t: &mut D,
        end: SegmentEnd<D>,
        on_accept: &mut OnAccept<'_, D>,
    ) -> Result<(), OdeError> {
        let o = self.options;
        let (facc1, facc2) = (1.0 / o.fac1, 1.0 / o.fac2);
        let expo1 = 0.125 - o.beta * 0.2;
        let t_end = end.time();
        let te = t_end.re();
        loop {
            if c.stats.nstep >= o.max_steps {
                return Err(OdeError::MaxSteps {
                    max_steps: o.max_steps,
                    t: t.re(),
                    h: c.h,
                });
            }
            if c.h == 0.0 || 0.1 * c.h.abs() <= t.re().abs() * UROUND {
                return Err(OdeError::StepTooSmall { t: t.re(), h: c.h });
            }
            let last = (t.re() + 1.01 * c.h - te) * c.posneg > 0.0;
            let (h, h_d) = match end {
                SegmentEnd::Dual(_) if last => {
                    let h_d = t_end - *t;
                    (h_d.re(), Some(h_d))
                }
                SegmentEnd::Real(_) if last => (te - t.re(), None),
                _ => (c.h, None),
            };
            c.stats.nstep += 1;
            let err = match h_d {
                Some(hd) => self.attempt(rhs, *t, hd, h),
                None => self.attempt(rhs, *t, h, h),
            }?;
            c.stats.nfev += 11;
            // err^(1/8) as three square roots when β = 0 (pow costs ~10% of a cheap RHS's
            // solve); within an ulp or two of powf, and Hairer's step counts are unchanged.
            let fac11 = if o.beta == 0.0 {
                err.sqrt().sqrt().sqrt()
            } else {
                err.powf(expo1)
            };
            // β = 0 (default): FACOLD**0 = 1 exactly, skip the pow
            let fac = if o.beta == 0.0 {
                fac11
            } else {
                fac11 / c.facold.powf(o.beta)
            };
            let fac = facc2.max(facc1.min(fac / o.safety));
            let mut hnew = h / fac;
            if err <= 1.0 {
                c.facold = err.max(1e-4);
                c.stats.naccept += 1;
                let t_new = if last { t_end } else { *t + h };
                rhs(t_new, &self.y1, &mut self.k[12]);
                c.stats.nfev += 1;
                if self.k[12].iter().any(|v| !v.re().is_finite()) {
                    return Err(OdeError::NonFinite { t: t_new.re(), h });
                }
                if o.dense {
                    match h_d {
                        Some(hd) => self.prepare_dense(rhs, *t, hd, hd),
                        None => self.prepare_dense(rhs, *t, h, D::from(h)),
                    }
                    c.stats.nfev += 3;
                }
                std::mem::swap(&mut self.y, &mut self.y1);
                self.k.swap(0, 12);
                let t_old = std::mem::replace(t, t_new);
                on_accept(&AcceptedStep {
                    t_old,
                    t: t_new,
                    y: &self.y,
                    dense: if o.dense { Some(&self.dense) } else { None },
                });
                if last {
                    c.h = hnew;
                    c.reject = false;
                    return Ok(());
                }
                if hnew.abs() > c.h_max {
                    hnew = c.posneg * c.h_max;
                }
                if c.reject {
                    hnew = c.posneg * hnew.abs().min(h.abs());
                }
                c.reject = false;
            } else {
                hnew = h / facc1.min(fac11 / o.safety);
                c.reject = true;
                if c.stats.naccept >= 1 {
                    c.stats.nreject += 1;
                }
            }
            c.h = hnew;
        }
    }

    fn load(&mut self, y: &[D]) -> Result<(), OdeError> {
        self.options.validate()?;
        if y.is_empty() {
            return Err(OdeError::EmptyState);
        }
        self.ensure(y.len());
        self.y.copy_from_slice(y);
        self.dense.valid = false;
        Ok(())
    }

    /// Integrate `y' = rhs(t, y)` from `t0` to `t1` (either direction), overwriting `y` with
    /// y(t1). See [`Integrator::integrate`].
    pub fn integrate<F>(&mut self, rhs: F, t0: D, t1: D, y: &mut [D]) -> Result<Stats, OdeError>
    where
        F: FnMut(D, &[D], &mut [D]),
    {
        self.integrate_observed(rhs, t0, t1, y, |_| {})
    }

    /// [`Dop853::integrate`] over a span given as plain numbers, the usual case: the end time
    /// carries no derivatives, so every step length is an `f64`, the last one included.
    /// [`Dop853::integrate`] must take the last step as `t1 − t` in `D`, which costs a full
    /// dual product per stage and component when `D` is a wide dual. The result is the same.
    pub fn integrate_span<F>(
        &mut self,
        mut rhs: F,
        t0: f64,
        t1: f64,
        y: &mut [D],
    ) -> Result<Stats, OdeError>
    where
        F: FnMut(D, &[D], &mut [D]),
    {
        let end = SegmentEnd::Real(D::from(t1));
        self.integrate_to_end(&mut rhs, D::from(t0), end, y, &mut |_| {})
    }

    /// [`Dop853::integrate`] with an observer called after every accepted step (Hairer's
    /// SOLOUT): its times, new state and, with `options.dense`, its interpolant. Use it to
    /// record trajectories or the step sequence.
    pub fn integrate_observed<F, O>(
        &mut self,
        mut rhs: F,
        t0: D,
        t1: D,
        y: &mut [D],
        mut observer: O,
    ) -> Result<Stats, OdeError>
    where
        F: FnMut(D, &[D], &mut [D]),
        O: FnMut(&AcceptedStep<'_, D>),
    {
        self.integrate_to_end(&mut rhs, t0, SegmentEnd::Dual(t1), y, &mut observer)
    }

    fn integrate_to_end(
        &mut self,
        rhs: &mut Rhs<'_, D>,
        t0: D,
        end: SegmentEnd<D>,
        y: &mut [D],
        observer: &mut OnAccept<'_, D>,
    ) -> Result<Stats, OdeError> {
        self.load(y)?;
        let t1 = end.time();
        if t1.re() == t0.re() {
            return Ok(Stats::default());
        }
        let mut c = self.start(rhs, t0, t1)?;
        let mut t = t0;
        let r = self.segment(rhs, &mut c, &mut t, end, observer);
        self.h_last = c.h;
        r?;
        y.copy_from_slice(&self.y);
        Ok(c.stats)
    }

    /// Integrate from `t0` through the output times `times` without restarting, calling
    /// `out(i, times[i], y(times[i]))` for each, and leave y(times.last()) in `y`.
    ///
    /// With `options.dense == false` (default) the integrator steps exactly onto every output
    /// time (the last step of each segment is stretched/shortened as Hairer does for XEND) and
    /// carries the step size, controller state and FSAL stage over to the next segment — right
    /// for right-hand sides with kinks at the output times (piecewise-linear controls). With
    /// `options.dense == true` it takes the steps of a single solve to `times.last()` and
    /// evaluates the 7th-order interpolant at the output times in between.
    pub fn integrate_to_times<F, O>(
        &mut self,
        mut rhs: F,
        t0: D,
        times: &[D],
        y: &mut [D],
        mut out: O,
    ) -> Result<Stats, OdeError>
    where
        F: FnMut(D, &[D], &mut [D]),
        O: FnMut(usize, D, &[D]),
    {
        self.load(y)?;
        check_times(t0, times)?;
        let Some(&t_last) = times.last() else {
            return Ok(Stats::default());
        };
        let posneg = if t_last.re() >= t0.re() { 1.0 } else { -1.0 };
        // leading output times equal to t0
        let mut next = 0;
        while next < times.len() && times[next].re() == t0.re() {
            out(next, times[next], &self.y);
            next += 1;
        }
        if next == times.len() {
            return Ok(Stats::default());
        }
        let mut c = self.start(&mut rhs, t0, t_last)?;
        let mut t = t0;
        let r = if self.options.dense {
            let mut tmp = vec![D::zero(); self.n];
            self.segment(
                &mut rhs,
                &mut c,
                &mut t,
                SegmentEnd::Dual(t_last),
                &mut |st| {
                    while next < times.len() && (times[next].re() - st.t.re()) * posneg <= 0.0 {
                        if times[next].re() == st.t.re() {
                            out(next, times[next], st.y);
                        } else if let Some(dense) = st.dense {
                            dense.eval(times[next], &mut tmp);
                            out(next, times[next], &tmp);
                        }
                        next += 1;
                    }
                },
            )
        } else {
            let mut res = Ok(());
            while next < times.len() {
                let te = times[next];
                if te.re() != t.re() {
                    res = self.segment(&mut rhs, &mut c, &mut t, SegmentEnd::Dual(te), &mut |_| {});
                    if res.is_err() {
                        break;
                    }
                }
                out(next, te, &self.y);
                next += 1;
            }
            res
        };
        self.h_last = c.h;
        r?;
        y.copy_from_slice(&self.y);
        Ok(c.stats)
    }
}

impl<D: Scalar> Integrator<D> for Dop853<D> {
    fn integrate<F>(&mut self, rhs: F, t0: D, t1: D, y: &mut [D]) -> Result<Stats, OdeError>
    where
        F: FnMut(D, &[D], &mut [D]),
    {
        Dop853::integrate(self, rhs, t0, t1, y)
    }

    fn integrate_to_times<F, O>(
        &mut self,
        rhs: F,
        t0: D,
        times: &[D],
        y: &mut [D],
        out: O,
    ) -> Result<Stats, OdeError>
    where
        F: FnMut(D, &[D], &mut [D]),
        O: FnMut(usize, D, &[D]),
    {
        Dop853::integrate_to_times(self, rhs, t0, times, y, out)
    }
}
