//! The adaptive DOP853 integrator (Dormand-Prince 8(5,3), Hairer's controller).

use super::events::brent;
use super::predictive::Predictive;
use super::tableau::{A, B, BHH, C, D, E5, STAGES, STAGES_DENSE};
use super::{vern9, vern9_tableau};
use super::{
    DenseOutput, Event, Flow, IntegrationError, Method, Observer, OdeSystem, Options, StepView, Tol,
};

/// Counters of one integration call.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Stats {
    /// Accepted steps.
    pub accepted: usize,
    /// Rejected steps (error too large, or a non-finite trial state).
    pub rejected: usize,
    /// Right-hand-side evaluations.
    pub evaluations: usize,
    /// Magnitude of the last accepted step.
    pub last_step: f64,
}

impl Stats {
    /// Accepted plus rejected steps.
    pub fn steps(&self) -> usize {
        self.accepted + self.rejected
    }
}

/// Why an integration call returned successfully.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stop {
    /// The end point `t1` was reached.
    Reached,
    /// Terminal event `index` (into the events slice) was located.
    Event { index: usize },
    /// The observer asked to stop (after a step or at a non-terminal event).
    Observer,
}

/// Result of a successful integration call; the state is in the caller's `y`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outcome {
    /// Time reached (`t1`, the event time, or where the observer stopped).
    pub t: f64,
    /// Why it stopped.
    pub stop: Stop,
    /// Step statistics of this call.
    pub stats: Stats,
}

/// The adaptive integrator with its preallocated workspace: DOP853, or the
/// pair [`Options::method`] selects.
///
/// Buffers grow to the largest dimension seen and are then reused, so
/// repeated calls with the same dimension allocate nothing.
#[derive(Debug, Clone)]
pub struct Dop853 {
    /// Tolerances and step limits, read at the start of each call.
    pub options: Options,
    n: usize,
    /// Stage derivatives, `STAGES_DENSE` blocks of `n`.
    k: Vec<f64>,
    y_new: Vec<f64>,
    /// Compensation (Kahan/Moeller) of the accepted `y`: the low-order part
    /// of `y + h sum b_j k_j` that rounding to `y` lost, carried into the
    /// next step's update so that round-off does not accumulate over steps.
    comp: Vec<f64>,
    /// The same for `y_new` (becomes `comp` when the step is accepted).
    comp_new: Vec<f64>,
    /// Scratch of the error norm: the squares of the scaled 5th- and
    /// 3rd-order estimators.
    err5: Vec<f64>,
    err3: Vec<f64>,
    /// `sum b_j k_j` of the last trial step (the 3rd-order estimator is
    /// this minus `sum bhh_j k_j`, as in dop853.f).
    bsum: Vec<f64>,
    y_tmp: Vec<f64>,
    y_event: Vec<f64>,
    dense: DenseOutput,
    g_old: Vec<f64>,
    g_new: Vec<f64>,
    roots: Vec<f64>,
    /// The buffers of [`Method::Vern9`].
    vern9: vern9::Work<f64>,
}

/// `out = y + h * sum_j a_j k_j`, summing the increments before adding `y`
/// (smaller rounding error than accumulating onto `y`).
///
/// Each component's sum is formed in a register over the row, in the row's
/// order (`s = a_0 k_0; s += a_1 k_1; ...`), so the result is the one of a
/// pass over `out` per coefficient, bit for bit, for a single pass over
/// memory. The row length is a compile-time constant ([`fused`]) so that the
/// loop over the row is unrolled and the loop over components vectorized.
#[inline(always)]
fn combine(out: &mut [f64], y: &[f64], h: f64, row: &[(usize, f64)], k: &[f64], n: usize) {
    macro_rules! by_len {
        ($($m:literal)*) => {
            match row.len() {
                0 => out[..n].copy_from_slice(&y[..n]),
                $($m => fused::<$m>(
                    &mut out[..n],
                    &y[..n],
                    h,
                    weights(row),
                    blocks(k, columns(row), n, 0, n),
                ),)*
                _ => fused_any(&mut out[..n], &y[..n], h, row, k, n),
            }
        };
    }
    by_len!(1 2 3 4 5 6 7 8 9);
}

/// [`combine`] for a row of `M` coefficients `a` with stage blocks `ks`
/// (each as long as `out`).
#[inline(always)]
fn fused<const M: usize>(out: &mut [f64], y: &[f64], h: f64, a: [f64; M], ks: [&[f64]; M]) {
    let n = out.len();
    let y = &y[..n];
    let ks = blocks_of(ks, n);
    for i in 0..n {
        let mut s = a[0] * ks[0][i];
        for j in 1..M {
            s += a[j] * ks[j][i];
        }
        out[i] = y[i] + h * s;
    }
}

/// [`combine`] for a row longer than the lengths it dispatches on (none in
/// the DOP853 tableau): the same operations, the row read at run time.
fn fused_any(out: &mut [f64], y: &[f64], h: f64, row: &[(usize, f64)], k: &[f64], n: usize) {
    for (i, (o, yi)) in out.iter_mut().zip(y).enumerate() {
        let (j0, a0) = row[0];
        let mut s = a0 * k[j0 * n + i];
        for &(j, a) in &row[1..] {
            s += a * k[j * n + i];
        }
        *o = yi + h * s;
    }
}

// The helpers below build their arrays with plain loops: `array::map` and
// `array::from_fn` were left as calls (not inlined) in the step.

/// Components `lo..lo + m` of the stage blocks `cols` of `k` (blocks of `n`).
#[inline(always)]
fn blocks<const M: usize>(
    k: &[f64],
    cols: [usize; M],
    n: usize,
    lo: usize,
    m: usize,
) -> [&[f64]; M] {
    let mut out: [&[f64]; M] = [&[]; M];
    for j in 0..M {
        out[j] = &k[cols[j] * n + lo..][..m];
    }
    out
}

/// The first `m` entries of each slice (so that the compiler sees their
/// lengths).
#[inline(always)]
fn blocks_of<const M: usize>(ks: [&[f64]; M], m: usize) -> [&[f64]; M] {
    let mut out: [&[f64]; M] = [&[]; M];
    for j in 0..M {
        out[j] = &ks[j][..m];
    }
    out
}

/// The coefficients of a sparse row of `M` entries as an array (`const`
/// for the fixed weights, whose loops then have constant bounds).
#[inline(always)]
const fn weights<const M: usize>(row: &[(usize, f64)]) -> [f64; M] {
    assert!(row.len() == M);
    let mut w = [0.0; M];
    let mut j = 0;
    while j < M {
        w[j] = row[j].1;
        j += 1;
    }
    w
}

/// The stage indices of a sparse row of `M` entries as an array.
#[inline(always)]
const fn columns<const M: usize>(row: &[(usize, f64)]) -> [usize; M] {
    assert!(row.len() == M);
    let mut c = [0; M];
    let mut j = 0;
    while j < M {
        c[j] = row[j].0;
        j += 1;
    }
    c
}

const NB: usize = B.len();
const B_W: [f64; NB] = weights(B);
const B_J: [usize; NB] = columns(B);
const NE5: usize = E5.len();
const E5_W: [f64; NE5] = weights(E5);
const E5_J: [usize; NE5] = columns(E5);
const NBHH: usize = BHH.len();
const BHH_W: [f64; NBHH] = weights(BHH);
const BHH_J: [usize; NBHH] = columns(BHH);

/// The squares of the scaled 5th- and 3rd-order estimators of the error
/// norm into `q5`, `q3`, the scale of component `i` being `1 / (atol(i) +
/// rtol(i) max(|y_i|, |y_new_i|))`. All slices are of one block.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn scaled_squares(
    q5: &mut [f64],
    q3: &mut [f64],
    k5: [&[f64]; NE5],
    k3: [&[f64]; NBHH],
    bsum: &[f64],
    y: &[f64],
    y_new: &[f64],
    rtol: impl Fn(usize) -> f64,
    atol: impl Fn(usize) -> f64,
) {
    let m = q5.len();
    let (q3, bsum, y, y_new) = (&mut q3[..m], &bsum[..m], &y[..m], &y_new[..m]);
    let (k5, k3) = (blocks_of(k5, m), blocks_of(k3, m));
    for i in 0..m {
        let mut e5 = E5_W[0] * k5[0][i];
        for j in 1..NE5 {
            e5 += E5_W[j] * k5[j][i];
        }
        // E3 = B - BHH: the B sum of the trial step minus three stages.
        let mut e3 = bsum[i];
        for j in 0..NBHH {
            e3 -= BHH_W[j] * k3[j][i];
        }
        let sk = 1.0 / (atol(i) + rtol(i) * y[i].abs().max(y_new[i].abs()));
        q5[i] = (e5 * sk) * (e5 * sk);
        q3[i] = (e3 * sk) * (e3 * sk);
    }
}

/// The smallest dimension integrated by the AVX copy of the step. With 10
/// components (the peers bench) it was 2-4% slower than the baseline copy,
/// its vector loops being mostly remainder; with 110 it was 22% faster.
#[cfg(target_arch = "x86_64")]
const AVX_MIN_DIM: usize = 16;

#[inline]
fn all_finite(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}

impl Dop853 {
    /// An integrator with these options; buffers are sized on first use.
    pub fn new(options: Options) -> Self {
        Dop853 {
            options,
            n: 0,
            k: Vec::new(),
            y_new: Vec::new(),
            comp: Vec::new(),
            comp_new: Vec::new(),
            err5: Vec::new(),
            err3: Vec::new(),
            bsum: Vec::new(),
            y_tmp: Vec::new(),
            y_event: Vec::new(),
            dense: DenseOutput::new(),
            g_old: Vec::new(),
            g_new: Vec::new(),
            roots: Vec::new(),
            vern9: vern9::Work::default(),
        }
    }

    /// Sizes the workspace for dimension `n` and `m` events (no allocation
    /// once the buffers are large enough).
    pub fn reserve(&mut self, n: usize, m: usize) {
        self.n = n;
        self.k.resize(STAGES_DENSE * n, 0.0);
        self.y_new.resize(n, 0.0);
        self.comp.resize(n, 0.0);
        self.comp_new.resize(n, 0.0);
        self.err5.resize(n, 0.0);
        self.err3.resize(n, 0.0);
        self.bsum.resize(n, 0.0);
        self.y_tmp.resize(n, 0.0);
        self.y_event.resize(n, 0.0);
        self.dense.resize(n);
        self.g_old.resize(m, 0.0);
        self.g_new.resize(m, 0.0);
        self.roots.resize(m, f64::NAN);
    }

    /// The interpolant of the last accepted step (valid after a call that
    /// needed dense output: events were active or the observer wanted it).
    pub fn dense(&self) -> &DenseOutput {
        &self.dense
    }

    /// Integrates `y` from `t0` to `t1` without events or observer.
    pub fn integrate_to<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        t0: f64,
        t1: f64,
        y: &mut [f64],
    ) -> Result<Outcome, IntegrationError> {
        self.integrate(sys, t0, t1, y, &mut [], &mut ())
    }

    /// Integrates `y` (the state at `t0` on entry, at `Outcome::t` on
    /// return) towards `t1`, which may be below `t0`.
    ///
    /// Stops at `t1`, at the first terminal event, or when the observer says
    /// so. On error `y` holds the last accepted state (the time is in the
    /// error).
    pub fn integrate<S: OdeSystem + ?Sized, O: Observer + ?Sized>(
        &mut self,
        sys: &mut S,
        t0: f64,
        t1: f64,
        y: &mut [f64],
        events: &mut [Event<'_>],
        observer: &mut O,
    ) -> Result<Outcome, IntegrationError> {
        let n = y.len();
        let controlled = self.options.validate(n)?;
        if !t0.is_finite() || !t1.is_finite() || !all_finite(y) {
            return Err(IntegrationError::NonFiniteInput);
        }
        if self.options.method == Method::Vern9 {
            return self.integrate_vern9(sys, t0, t1, y, events, observer, controlled);
        }
        #[cfg(target_arch = "x86_64")]
        if n >= AVX_MIN_DIM && std::is_x86_feature_detected!("avx") {
            // SAFETY: the processor has AVX (checked just above).
            return unsafe { self.integrate_avx(sys, t0, t1, y, events, observer, controlled) };
        }
        self.integrate_body(sys, t0, t1, y, events, observer, controlled)
    }

    /// [`Dop853::integrate_body`] compiled with AVX enabled (the stage
    /// combinations and the error norm are inlined into it): four-wide
    /// vector operations where the baseline target has two-wide ones. Rust
    /// does not contract `a * b + c` into a fused multiply-add, so both
    /// copies round alike and give the same results bit for bit.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx")]
    #[allow(clippy::too_many_arguments)]
    unsafe fn integrate_avx<S: OdeSystem + ?Sized, O: Observer + ?Sized>(
        &mut self,
        sys: &mut S,
        t0: f64,
        t1: f64,
        y: &mut [f64],
        events: &mut [Event<'_>],
        observer: &mut O,
        controlled: usize,
    ) -> Result<Outcome, IntegrationError> {
        self.integrate_body(sys, t0, t1, y, events, observer, controlled)
    }

    /// [`Dop853::integrate`] after the checks of its arguments.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn integrate_body<S: OdeSystem + ?Sized, O: Observer + ?Sized>(
        &mut self,
        sys: &mut S,
        t0: f64,
        t1: f64,
        y: &mut [f64],
        events: &mut [Event<'_>],
        observer: &mut O,
        controlled: usize,
    ) -> Result<Outcome, IntegrationError> {
        let n = y.len();
        self.reserve(n, events.len());
        self.comp.fill(0.0);
        let mut stats = Stats::default();
        if t0 == t1 {
            return Ok(Outcome {
                t: t0,
                stop: Stop::Reached,
                stats,
            });
        }
        let dir = (t1 - t0).signum();
        let wants_dense = observer.wants_dense();

        sys.rhs(t0, y, &mut self.k[..n]);
        stats.evaluations += 1;
        if !all_finite(&self.k[..n]) {
            return Err(IntegrationError::NonFinite { t: t0 });
        }
        for (i, ev) in events.iter_mut().enumerate() {
            let g = ev.value(t0, y);
            if !g.is_finite() {
                return Err(IntegrationError::NonFiniteEvent { index: i, t: t0 });
            }
            self.g_old[i] = g;
        }

        let span = (t1 - t0).abs();
        let h_max = self.options.h_max.map_or(span, |h| h.min(span));
        let mut h = match self.options.h_init {
            Some(h0) => h0.min(h_max),
            None => {
                stats.evaluations += 1;
                self.initial_step(sys, t0, y, dir, h_max, controlled)
            }
        } * dir;

        // Hairer's controller; with his DOP853 default beta = 0 there is no
        // PI term and the factor depends on the current error only. With
        // beta > 0 (Options::beta) the previous accepted error damps it.
        let safety = self.options.safety;
        let beta = self.options.beta;
        let mut fac_old = 1e-4_f64;
        let (fac_min, fac_max) = (
            1.0 / self.options.grow_limit,
            1.0 / self.options.shrink_limit,
        );
        let mut reject = false;
        let mut predictive = Predictive::default();
        let floor = Predictive::floor_factor(8.0);
        let mut t = t0;
        loop {
            if stats.steps() >= self.options.max_steps {
                return Err(IntegrationError::MaxSteps {
                    t,
                    steps: stats.steps(),
                });
            }
            let h_floor = self.options.h_min.max(16.0 * f64::EPSILON * t.abs());
            if h.abs() < h_floor || h == 0.0 {
                // A step driven to zero by a right-hand side whose size
                // overflows the error norm says "overflow", not "too small".
                let size = self.k[..y.len()].iter().fold(0.0f64, |m, v| m.max(v.abs()));
                if size.is_nan() || size >= 1e150 {
                    return Err(IntegrationError::Overflow { t, size });
                }
                return Err(IntegrationError::StepTooSmall { t, h });
            }
            let last = (t + 1.01 * h - t1) * dir >= 0.0;
            if last {
                h = t1 - t;
            }

            self.stages(sys, t, h, y);
            stats.evaluations += STAGES - 1;
            let err = if all_finite(&self.y_new) {
                self.error_norm(h, y, controlled)
            } else {
                f64::NAN
            };
            if !err.is_finite() {
                // A trial state outside the right-hand side's domain: retreat.
                stats.rejected += 1;
                reject = true;
                h *= 0.25;
                if h.abs() < h_floor {
                    return Err(IntegrationError::NonFinite { t });
                }
                continue;
            }
            // err^(1/8) by three square roots (cheaper than powf).
            let fac11 = if beta == 0.0 {
                err.sqrt().sqrt().sqrt()
            } else {
                err.powf(0.125 - 0.2 * beta)
            };
            let fac = if beta == 0.0 {
                fac11 / safety
            } else {
                fac11 / fac_old.powf(beta) / safety
            }
            .clamp(fac_min, fac_max);
            let mut h_new = h / fac;
            if err > 1.0 {
                stats.rejected += 1;
                reject = true;
                h /= fac_max.min(fac11 / safety);
                continue;
            }

            let t_new = if last { t1 } else { t + h };
            sys.rhs(t_new, &self.y_new, &mut self.k[12 * n..13 * n]);
            stats.evaluations += 1;
            if !all_finite(&self.k[12 * n..13 * n]) {
                stats.rejected += 1;
                reject = true;
                h *= 0.25;
                if h.abs() < h_floor {
                    return Err(IntegrationError::NonFinite { t: t_new });
                }
                continue;
            }
            if self.options.predictive {
                h_new = h / predictive.divisor(h, fac, fac11, safety, fac_min, fac_max);
                predictive.accept(h, fac11, floor);
            }
            stats.accepted += 1;
            stats.last_step = h.abs();
            fac_old = err.max(1e-4);
            // The interpolant costs three evaluations: build it only for an
            // observer that wants it or a step in which an event function
            // changed sign.
            let mut dense_built = false;
            if wants_dense {
                self.build_dense(sys, t, h, y);
                stats.evaluations += 3;
                dense_built = true;
            }
            if !events.is_empty() && self.detect_crossings(events, t_new)? {
                if !dense_built {
                    self.build_dense(sys, t, h, y);
                    stats.evaluations += 3;
                    dense_built = true;
                }
                if let Some((stop, ts)) = self.locate_events(events, observer, t, t_new, dir) {
                    let view = StepView {
                        t_old: t,
                        t: ts,
                        y_old: y,
                        y: &self.y_event,
                        dense: Some(&self.dense),
                    };
                    observer.on_step(&view);
                    y.copy_from_slice(&self.y_event);
                    return Ok(Outcome { t: ts, stop, stats });
                }
            }

            let flow = {
                let dense = dense_built.then_some(&self.dense);
                let view = StepView {
                    t_old: t,
                    t: t_new,
                    y_old: y,
                    y: &self.y_new,
                    dense,
                };
                observer.on_step(&view)
            };
            y.copy_from_slice(&self.y_new);
            std::mem::swap(&mut self.comp, &mut self.comp_new);
            self.k.copy_within(12 * n..13 * n, 0);
            self.g_old.copy_from_slice(&self.g_new);
            t = t_new;
            if flow == Flow::Stop {
                return Ok(Outcome {
                    t,
                    stop: Stop::Observer,
                    stats,
                });
            }
            if last {
                return Ok(Outcome {
                    t,
                    stop: Stop::Reached,
                    stats,
                });
            }
            if h_new.abs() > h_max {
                h_new = dir * h_max;
            }
            if reject {
                h_new = dir * h_new.abs().min(h.abs());
            }
            reject = false;
            h = h_new;
        }
    }

    /// Integrates with `steps` equal steps and no error control (for
    /// convergence-order tests). The observer sees every step, with dense
    /// output if it asks for it (DOP853; with [`Method::Vern9`] it is not
    /// called, and asking for dense output is refused).
    pub fn fixed_steps<S: OdeSystem + ?Sized, O: Observer + ?Sized>(
        &mut self,
        sys: &mut S,
        t0: f64,
        t1: f64,
        steps: usize,
        y: &mut [f64],
        observer: &mut O,
    ) -> Result<Stats, IntegrationError> {
        let n = y.len();
        if steps == 0 {
            return Err(IntegrationError::InvalidOption);
        }
        if !t0.is_finite() || !t1.is_finite() || !all_finite(y) {
            return Err(IntegrationError::NonFiniteInput);
        }
        if self.options.method == Method::Vern9 {
            if observer.wants_dense() {
                return Err(IntegrationError::Unsupported {
                    what: "dense output with Vern9",
                });
            }
            let mut eval = |t: f64, y: &[f64], dy: &mut [f64]| sys.rhs(t, y, dy);
            vern9::fixed_steps(&mut self.vern9, &mut eval, t0, t1, steps, y);
            return Ok(Stats {
                accepted: steps,
                rejected: 0,
                evaluations: steps * vern9_tableau::STAGES,
                last_step: ((t1 - t0) / steps as f64).abs(),
            });
        }
        self.reserve(n, 0);
        self.comp.fill(0.0);
        let mut stats = Stats::default();
        let need_dense = observer.wants_dense();
        let h = (t1 - t0) / steps as f64;
        sys.rhs(t0, y, &mut self.k[..n]);
        stats.evaluations += 1;
        for step in 0..steps {
            let t = t0 + step as f64 * h;
            self.stages(sys, t, h, y);
            let t_new = if step + 1 == steps { t1 } else { t + h };
            sys.rhs(t_new, &self.y_new, &mut self.k[12 * n..13 * n]);
            stats.evaluations += STAGES;
            if !all_finite(&self.y_new) || !all_finite(&self.k[12 * n..13 * n]) {
                return Err(IntegrationError::NonFinite { t: t_new });
            }
            if need_dense {
                self.build_dense(sys, t, h, y);
                stats.evaluations += 3;
            }
            let dense = need_dense.then_some(&self.dense);
            let view = StepView {
                t_old: t,
                t: t_new,
                y_old: y,
                y: &self.y_new,
                dense,
            };
            let flow = observer.on_step(&view);
            y.copy_from_slice(&self.y_new);
            std::mem::swap(&mut self.comp, &mut self.comp_new);
            self.k.copy_within(12 * n..13 * n, 0);
            stats.accepted += 1;
            stats.last_step = h.abs();
            if flow == Flow::Stop {
                break;
            }
        }
        Ok(stats)
    }

    /// [`Method::Vern9`]: no events, no dense output; observers see each
    /// accepted step without an interpolant.
    #[allow(clippy::too_many_arguments)]
    fn integrate_vern9<S: OdeSystem + ?Sized, O: Observer + ?Sized>(
        &mut self,
        sys: &mut S,
        t0: f64,
        t1: f64,
        y: &mut [f64],
        events: &mut [Event<'_>],
        observer: &mut O,
        controlled: usize,
    ) -> Result<Outcome, IntegrationError> {
        if !events.is_empty() {
            return Err(IntegrationError::Unsupported {
                what: "events with Vern9 (no dense output)",
            });
        }
        if observer.wants_dense() {
            return Err(IntegrationError::Unsupported {
                what: "dense output with Vern9",
            });
        }
        let mut eval = vern9::Scalar(sys);
        let mut on_step = |t_old: f64, t: f64, y_old: &[f64], y_new: &[f64]| {
            observer.on_step(&StepView {
                t_old,
                t,
                y_old,
                y: y_new,
                dense: None,
            })
        };
        let [first, ..] = vern9::drive(
            &mut self.vern9,
            &self.options,
            controlled,
            &mut eval,
            t0,
            t1,
            y,
            1,
            &mut on_step,
        );
        first
    }

    /// Stages 1..=11 and the 8th-order solution `y_new`; stage 0 is `f(t, y)`.
    #[inline(always)]
    fn stages<S: OdeSystem + ?Sized>(&mut self, sys: &mut S, t: f64, h: f64, y: &[f64]) {
        let n = self.n;
        for s in 1..STAGES {
            let (done, rest) = self.k.split_at_mut(s * n);
            combine(&mut self.y_tmp, y, h, A[s], done, n);
            sys.rhs(t + C[s] * h, &self.y_tmp, &mut rest[..n]);
        }
        self.solution(h, y);
    }

    /// The 8th-order solution `y_new` of the stages in `k`.
    #[inline(always)]
    fn solution(&mut self, h: f64, y: &[f64]) {
        let n = self.n;
        // y_new = y + h sum b_j k_j, compensated: the increment carries the
        // rounding error of the previous update, and this update's own
        // rounding error is kept for the next. One pass, the sum in the
        // order of `B` (as in `combine`).
        let kb: [&[f64]; NB] = blocks(&self.k, B_J, n, 0, n);
        let (y_new, comp_new, bsum) = (
            &mut self.y_new[..n],
            &mut self.comp_new[..n],
            &mut self.bsum[..n],
        );
        let (y, comp) = (&y[..n], &self.comp[..n]);
        for i in 0..n {
            let mut s = B_W[0] * kb[0][i];
            for j in 1..NB {
                s += B_W[j] * kb[j][i];
            }
            bsum[i] = s;
            let inc = h * s + comp[i];
            let o = y[i] + inc;
            y_new[i] = o;
            comp_new[i] = inc - (o - y[i]);
        }
    }

    /// Hairer's error norm blending the 5th- and 3rd-order estimators (the
    /// larger of the two blocks' norms with [`Options::norm_split`]).
    #[inline(always)]
    fn error_norm(&mut self, h: f64, y: &[f64], controlled: usize) -> f64 {
        match self.options.norm_split {
            Some(k) if k > 0 && k < controlled => {
                self.block_norm(h, y, 0..k)
                    .max(self.block_norm(h, y, k..controlled))
            }
            _ => self.block_norm(h, y, 0..controlled),
        }
    }

    /// The norm over components `range`. The two estimators and their
    /// scaled squares are formed in one vectorizable pass into scratch; the
    /// sums are then taken in component order (a separate pass, since a
    /// vectorized sum would round differently).
    #[inline(always)]
    fn block_norm(&mut self, h: f64, y: &[f64], range: std::ops::Range<usize>) -> f64 {
        let controlled = range.len();
        if controlled == 0 {
            return 0.0;
        }
        let n = self.n;
        let (lo, hi) = (range.start, range.end);
        let k5: [&[f64]; NE5] = blocks(&self.k, E5_J, n, lo, hi - lo);
        let k3: [&[f64]; NBHH] = blocks(&self.k, BHH_J, n, lo, hi - lo);
        let (q5, q3) = (&mut self.err5[lo..hi], &mut self.err3[lo..hi]);
        let (bsum, y, y_new) = (&self.bsum[lo..hi], &y[lo..hi], &self.y_new[lo..hi]);
        match (&self.options.rtol, &self.options.atol) {
            (Tol::Scalar(r), Tol::Scalar(a)) => {
                scaled_squares(q5, q3, k5, k3, bsum, y, y_new, |_| *r, |_| *a)
            }
            (Tol::Scalar(r), Tol::Vector(a)) => {
                let a = &a[lo..hi];
                scaled_squares(q5, q3, k5, k3, bsum, y, y_new, |_| *r, |i| a[i])
            }
            (Tol::Vector(r), Tol::Scalar(a)) => {
                let r = &r[lo..hi];
                scaled_squares(q5, q3, k5, k3, bsum, y, y_new, |i| r[i], |_| *a)
            }
            (Tol::Vector(r), Tol::Vector(a)) => {
                let (r, a) = (&r[lo..hi], &a[lo..hi]);
                scaled_squares(q5, q3, k5, k3, bsum, y, y_new, |i| r[i], |i| a[i])
            }
        }
        let (mut err5, mut err3) = (0.0, 0.0);
        for (a, b) in q5.iter().zip(q3.iter()) {
            err5 += a;
            err3 += b;
        }
        let mut deno = err5 + 0.01 * err3;
        if deno <= 0.0 {
            deno = 1.0;
        }
        h.abs() * err5 * (1.0 / (controlled as f64 * deno)).sqrt()
    }

    #[allow(clippy::needless_range_loop)] // y, f0, f1 and the tolerances share the index
    /// Hairer's `HINIT`: a first step from the sizes of `f` and of its change
    /// over an explicit Euler trial step. Uses one evaluation.
    fn initial_step<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        t0: f64,
        y: &[f64],
        dir: f64,
        h_max: f64,
        controlled: usize,
    ) -> f64 {
        let n = self.n;
        let (rtol, atol) = (&self.options.rtol, &self.options.atol);
        let (mut dnf, mut dny) = (0.0, 0.0);
        for i in 0..controlled {
            let sk = atol.at(i) + rtol.at(i) * y[i].abs();
            dnf += (self.k[i] / sk).powi(2);
            dny += (y[i] / sk).powi(2);
        }
        let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
            1e-6
        } else {
            (dny / dnf).sqrt() * 0.01
        };
        h = h.min(h_max);
        for i in 0..n {
            self.y_tmp[i] = y[i] + dir * h * self.k[i];
        }
        let (f0, f1) = self.k.split_at_mut(n);
        sys.rhs(t0 + dir * h, &self.y_tmp, &mut f1[..n]);
        let mut der2 = 0.0;
        for i in 0..controlled {
            let sk = atol.at(i) + rtol.at(i) * y[i].abs();
            der2 += ((f1[i] - f0[i]) / sk).powi(2);
        }
        let der2 = der2.sqrt() / h;
        let der12 = der2.abs().max(dnf.sqrt());
        let h1 = if !der12.is_finite() {
            // The trial evaluation failed: start small and let the controller grow.
            1e-6 * h
        } else if der12 <= 1e-15 {
            (h * 1e-3).max(1e-6)
        } else {
            (0.01 / der12).powf(1.0 / 8.0)
        };
        (100.0 * h).min(h1).min(h_max)
    }

    /// The three extra stages and the interpolation coefficients of the step
    /// `[t, t + h]` (needs `k[12] = f(t + h, y_new)`).
    fn build_dense<S: OdeSystem + ?Sized>(&mut self, sys: &mut S, t: f64, h: f64, y: &[f64]) {
        let n = self.n;
        for s in 13..STAGES_DENSE {
            let (done, rest) = self.k.split_at_mut(s * n);
            combine(&mut self.y_tmp, y, h, A[s], done, n);
            sys.rhs(t + C[s] * h, &self.y_tmp, &mut rest[..n]);
        }
        let k = &self.k;
        let cont = &mut self.dense.cont;
        for i in 0..n {
            let ydiff = self.y_new[i] - y[i];
            let bspl = h * k[i] - ydiff;
            cont[i] = y[i];
            cont[n + i] = ydiff;
            cont[2 * n + i] = bspl;
            cont[3 * n + i] = ydiff - h * k[12 * n + i] - bspl;
        }
        for (r, drow) in D.iter().enumerate() {
            let block = &mut cont[(4 + r) * n..(5 + r) * n];
            block.fill(0.0);
            for (j, &d) in drow.iter().enumerate() {
                if d != 0.0 {
                    for (c, kj) in block.iter_mut().zip(&k[j * n..(j + 1) * n]) {
                        *c += d * kj;
                    }
                }
            }
            for c in block.iter_mut() {
                *c *= h;
            }
        }
        self.dense.t_old = t;
        self.dense.h = h;
    }

    /// Evaluates every event at the end of the step; marks (with `+inf` in
    /// `roots`) those whose sign changed in their direction.
    fn detect_crossings(
        &mut self,
        events: &mut [Event<'_>],
        t_new: f64,
    ) -> Result<bool, IntegrationError> {
        let mut any = false;
        for (i, ev) in events.iter_mut().enumerate() {
            let g = ev.value(t_new, &self.y_new);
            if !g.is_finite() {
                return Err(IntegrationError::NonFiniteEvent { index: i, t: t_new });
            }
            self.g_new[i] = g;
            let crossed = ev.direction.crosses(self.g_old[i], g);
            self.roots[i] = if crossed { f64::INFINITY } else { f64::NAN };
            any |= crossed;
        }
        Ok(any)
    }

    /// Locates the marked crossings on the interpolant and reports them in
    /// time order (ties in index order). Returns the stop reason and time if
    /// a terminal event (or the observer) ends the step, with the state there
    /// in `y_event`.
    fn locate_events<O: Observer + ?Sized>(
        &mut self,
        events: &mut [Event<'_>],
        observer: &mut O,
        t: f64,
        t_new: f64,
        dir: f64,
    ) -> Option<(Stop, f64)> {
        for (i, ev) in events.iter_mut().enumerate() {
            if self.roots[i] != f64::INFINITY {
                continue;
            }
            let dense = &self.dense;
            let buf = &mut self.y_event;
            self.roots[i] = brent(
                |s| {
                    dense.eval(s, buf);
                    ev.value(s, buf)
                },
                t,
                t_new,
                self.g_old[i],
                self.g_new[i],
            );
        }
        loop {
            let mut next: Option<usize> = None;
            for i in 0..events.len() {
                let r = self.roots[i];
                if r.is_nan() {
                    continue;
                }
                if next.is_none_or(|j| (r - self.roots[j]) * dir < 0.0) {
                    next = Some(i);
                }
            }
            let i = next?;
            let ts = self.roots[i];
            self.roots[i] = f64::NAN;
            if ts == t_new {
                self.y_event.copy_from_slice(&self.y_new);
            } else {
                self.dense.eval(ts, &mut self.y_event);
            }
            let flow = observer.on_event(i, ts, &self.y_event);
            if events[i].terminal {
                return Some((Stop::Event { index: i }, ts));
            }
            if flow == Flow::Stop {
                return Some((Stop::Observer, ts));
            }
        }
    }
}

impl Default for Dop853 {
    fn default() -> Self {
        Dop853::new(Options::default())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The multi-pass form the fused kernels replace: one pass over `out`
    /// per coefficient, then `y + h * sum`.
    fn combine_passes(out: &mut [f64], y: &[f64], h: f64, row: &[(usize, f64)], k: &[f64]) {
        let n = out.len();
        let (&(j0, a0), rest) = row.split_first().unwrap();
        for (o, kj) in out.iter_mut().zip(&k[j0 * n..(j0 + 1) * n]) {
            *o = a0 * kj;
        }
        for &(j, a) in rest {
            for (o, kj) in out.iter_mut().zip(&k[j * n..(j + 1) * n]) {
                *o += a * kj;
            }
        }
        for (o, yi) in out.iter_mut().zip(y) {
            *o = yi + h * *o;
        }
    }

    /// Splitmix64 mapped to values of widely varying magnitude and sign,
    /// so that the order of the additions shows in the last bits.
    fn random(state: &mut u64) -> f64 {
        *state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = *state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        let u = (z >> 11) as f64 / (1u64 << 53) as f64;
        let e = ((z & 0x3f) as i32) - 32;
        (2.0 * u - 1.0) * 2f64.powi(e / 4)
    }

    #[test]
    fn fused_combination_is_the_multi_pass_one_bit_for_bit() {
        let mut state = 7;
        let mut lengths = Vec::new();
        // Odd and even sizes, below and above the vector widths.
        for n in [1, 2, 3, 5, 8, 13, 64, 131] {
            let k: Vec<f64> = (0..STAGES_DENSE * n).map(|_| random(&mut state)).collect();
            let y: Vec<f64> = (0..n).map(|_| random(&mut state)).collect();
            let h = random(&mut state);
            for row in A
                .iter()
                .chain([B, E5, BHH].iter())
                .filter(|r| !r.is_empty())
            {
                lengths.push(row.len());
                let (mut fused, mut passes) = (vec![0.0; n], vec![0.0; n]);
                combine(&mut fused, &y, h, row, &k, n);
                combine_passes(&mut passes, &y, h, row, &k);
                let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                assert_eq!(
                    bits(&fused),
                    bits(&passes),
                    "row of {} at n = {n}",
                    row.len()
                );
                // The general loop (rows longer than the dispatched lengths).
                fused_any(&mut fused, &y, h, row, &k, n);
                assert_eq!(
                    bits(&fused),
                    bits(&passes),
                    "row of {} at n = {n}",
                    row.len()
                );
            }
        }
        lengths.sort_unstable();
        lengths.dedup();
        assert_eq!(lengths, (1..=9).collect::<Vec<_>>());
    }

    /// The solution update and the error norm against their multi-pass
    /// forms (as they were before the passes were fused).
    #[allow(clippy::needless_range_loop)] // the references read as the formulas, by index
    #[test]
    fn fused_update_and_norm_are_the_multi_pass_ones_bit_for_bit() {
        let mut state = 11;
        for n in [1, 3, 8, 13, 131] {
            let mut d = Dop853::new(Options::new(1e-9, 1e-11));
            d.reserve(n, 0);
            for v in d.k.iter_mut() {
                *v = random(&mut state);
            }
            let y: Vec<f64> = (0..n).map(|_| random(&mut state)).collect();
            let comp: Vec<f64> = (0..n).map(|_| 1e-17 * random(&mut state)).collect();
            d.comp.copy_from_slice(&comp);
            let h = random(&mut state);

            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            let (j0, b0) = B[0];
            let mut bsum: Vec<f64> = (0..n).map(|i| b0 * d.k[j0 * n + i]).collect();
            for &(j, b) in &B[1..] {
                for i in 0..n {
                    bsum[i] += b * d.k[j * n + i];
                }
            }
            let (mut y_new, mut comp_new) = (vec![0.0; n], vec![0.0; n]);
            for i in 0..n {
                let inc = h * bsum[i] + comp[i];
                y_new[i] = y[i] + inc;
                comp_new[i] = inc - (y_new[i] - y[i]);
            }
            d.solution(h, &y);
            assert_eq!(bits(&d.bsum), bits(&bsum));
            assert_eq!(bits(&d.y_new), bits(&y_new));
            assert_eq!(bits(&d.comp_new), bits(&comp_new));

            let rtols = [
                Tol::Scalar(1e-9),
                Tol::Vector((0..n).map(|i| 1e-9 * (1 + i) as f64).collect()),
            ];
            let atols = [
                Tol::Scalar(1e-11),
                Tol::Vector((0..n).map(|i| 1e-12 * (1 + i % 5) as f64).collect()),
            ];
            for (rtol, atol) in rtols
                .iter()
                .flat_map(|r| atols.iter().map(move |a| (r.clone(), a.clone())))
            {
                d.options.rtol = rtol;
                d.options.atol = atol;
                for range in [0..n, 0..n / 2, n / 3..n] {
                    let (lo, hi) = (range.start, range.end);
                    let e5_sum = |i: usize| {
                        let (j0, c0) = E5[0];
                        let mut e = c0 * d.k[j0 * n + i];
                        for &(j, c) in &E5[1..] {
                            e += c * d.k[j * n + i];
                        }
                        e
                    };
                    let e3_sum = |i: usize| {
                        let mut e = d.bsum[i];
                        for &(j, c) in BHH {
                            e -= c * d.k[j * n + i];
                        }
                        e
                    };
                    let (mut err5, mut err3) = (0.0, 0.0);
                    for i in lo..hi {
                        let m = y[i].abs().max(d.y_new[i].abs());
                        let sk = 1.0 / (d.options.atol.at(i) + d.options.rtol.at(i) * m);
                        let (e5, e3) = (e5_sum(i), e3_sum(i));
                        err5 += (e5 * sk) * (e5 * sk);
                        err3 += (e3 * sk) * (e3 * sk);
                    }
                    let expected = if hi == lo {
                        0.0
                    } else {
                        let mut deno = err5 + 0.01 * err3;
                        if deno <= 0.0 {
                            deno = 1.0;
                        }
                        h.abs() * err5 * (1.0 / ((hi - lo) as f64 * deno)).sqrt()
                    };
                    let got = d.block_norm(h, &y, range);
                    assert_eq!(got.to_bits(), expected.to_bits(), "n = {n}, {lo}..{hi}");
                }
            }
        }
    }

    /// The AVX copy of the step and the baseline copy give the same steps
    /// and the same state, bit for bit (on a processor without AVX there is
    /// only the baseline copy).
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn avx_copy_is_the_baseline_copy_bit_for_bit() {
        if !std::is_x86_feature_detected!("avx") {
            return;
        }
        // A ring of coupled nonlinear oscillators, 2 x 20 components.
        let m = 20;
        let mut sys = |t: f64, y: &[f64], dy: &mut [f64]| {
            for i in 0..m {
                let (x, v) = (y[i], y[m + i]);
                let next = y[(i + 1) % m];
                dy[i] = v;
                dy[m + i] =
                    -x - 0.3 * x * x * x + 0.2 * (next - x) + 0.05 * (t * (1 + i) as f64).sin();
            }
        };
        let y0: Vec<f64> = (0..2 * m)
            .map(|i| 0.1 * ((i * 7 % 11) as f64 - 5.0))
            .collect();
        let rtol = Tol::Vector((0..2 * m).map(|i| 1e-11 * (1 + i % 3) as f64).collect());
        for options in [
            Options::new(1e-12, 1e-12),
            Options::new(1e-10, 1e-12).with_tolerances(rtol, 1e-13),
            Options {
                norm_split: Some(m),
                ..Options::new(1e-11, 1e-11)
            },
        ] {
            let mut run = |avx: bool| {
                let mut d = Dop853::new(options.clone());
                let mut y = y0.clone();
                let controlled = d.options.validate(y.len()).unwrap();
                let out = if avx {
                    // SAFETY: the processor has AVX (checked above).
                    unsafe {
                        d.integrate_avx(&mut sys, 0.0, 7.0, &mut y, &mut [], &mut (), controlled)
                    }
                } else {
                    d.integrate_body(&mut sys, 0.0, 7.0, &mut y, &mut [], &mut (), controlled)
                };
                (
                    out.unwrap(),
                    y.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
                )
            };
            let (base, avx) = (run(false), run(true));
            assert!(base.0.stats.accepted > 50);
            assert_eq!(base, avx);
        }
    }
}
