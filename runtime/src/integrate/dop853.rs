//! The adaptive DOP853 integrator (Dormand-Prince 8(5,3), Hairer's controller).

use super::events::brent;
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
    /// Scratch of the error norm: the 5th- and 3rd-order estimators.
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
#[inline]
fn combine(out: &mut [f64], y: &[f64], h: f64, row: &[(usize, f64)], k: &[f64], n: usize) {
    let out = &mut out[..n];
    let Some((&(j0, a0), rest)) = row.split_first() else {
        out.copy_from_slice(&y[..n]);
        return;
    };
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
    fn stages<S: OdeSystem + ?Sized>(&mut self, sys: &mut S, t: f64, h: f64, y: &[f64]) {
        let n = self.n;
        for s in 1..STAGES {
            let (done, rest) = self.k.split_at_mut(s * n);
            combine(&mut self.y_tmp, y, h, A[s], done, n);
            sys.rhs(t + C[s] * h, &self.y_tmp, &mut rest[..n]);
        }
        // y_new = y + h sum b_j k_j, compensated: the increment carries the
        // rounding error of the previous update, and this update's own
        // rounding error is kept for the next.
        let (&(j0, b0), rest) = B.split_first().expect("nonempty weights");
        for (o, kj) in self.y_new.iter_mut().zip(&self.k[j0 * n..(j0 + 1) * n]) {
            *o = b0 * kj;
        }
        for &(j, b) in rest {
            for (o, kj) in self.y_new.iter_mut().zip(&self.k[j * n..(j + 1) * n]) {
                *o += b * kj;
            }
        }
        for (((o, c), (yi, ci)), bs) in self
            .y_new
            .iter_mut()
            .zip(self.comp_new.iter_mut())
            .zip(y.iter().zip(&self.comp))
            .zip(self.bsum.iter_mut())
        {
            *bs = *o;
            let inc = h * *o + ci;
            *o = yi + inc;
            *c = inc - (*o - yi);
        }
    }

    /// Hairer's error norm blending the 5th- and 3rd-order estimators (the
    /// larger of the two blocks' norms with [`Options::norm_split`]).
    fn error_norm(&mut self, h: f64, y: &[f64], controlled: usize) -> f64 {
        match self.options.norm_split {
            Some(k) if k > 0 && k < controlled => {
                self.block_norm(h, y, 0..k)
                    .max(self.block_norm(h, y, k..controlled))
            }
            _ => self.block_norm(h, y, 0..controlled),
        }
    }

    /// The norm over components `range`. The two estimators are formed a
    /// stage block at a time (contiguous, vectorizable) into scratch.
    fn block_norm(&mut self, h: f64, y: &[f64], range: std::ops::Range<usize>) -> f64 {
        let controlled = range.len();
        if controlled == 0 {
            return 0.0;
        }
        let n = self.n;
        let (lo, hi) = (range.start, range.end);
        let (e5, e3) = (&mut self.err5[lo..hi], &mut self.err3[lo..hi]);
        let (&(j0, c0), rest) = E5.split_first().expect("nonempty estimator");
        for (o, kj) in e5.iter_mut().zip(&self.k[j0 * n + lo..j0 * n + hi]) {
            *o = c0 * kj;
        }
        for &(j, c) in rest {
            for (o, kj) in e5.iter_mut().zip(&self.k[j * n + lo..j * n + hi]) {
                *o += c * kj;
            }
        }
        // E3 = B - BHH: the B sum of the trial step minus three stages.
        e3.copy_from_slice(&self.bsum[lo..hi]);
        for &(j, c) in BHH {
            for (o, kj) in e3.iter_mut().zip(&self.k[j * n + lo..j * n + hi]) {
                *o -= c * kj;
            }
        }
        let (y, y_new) = (&y[lo..hi], &self.y_new[lo..hi]);
        let (mut err5, mut err3) = (0.0, 0.0);
        match (&self.options.rtol, &self.options.atol) {
            (Tol::Scalar(rtol), Tol::Scalar(atol)) => {
                for (((a, b), e5), e3) in y.iter().zip(y_new).zip(e5.iter()).zip(e3.iter()) {
                    let sk = 1.0 / (atol + rtol * a.abs().max(b.abs()));
                    err5 += (e5 * sk) * (e5 * sk);
                    err3 += (e3 * sk) * (e3 * sk);
                }
            }
            (rtol, atol) => {
                for (i, (((a, b), e5), e3)) in y
                    .iter()
                    .zip(y_new)
                    .zip(e5.iter())
                    .zip(e3.iter())
                    .enumerate()
                {
                    let sk = 1.0 / (atol.at(lo + i) + rtol.at(lo + i) * a.abs().max(b.abs()));
                    err5 += (e5 * sk) * (e5 * sk);
                    err3 += (e3 * sk) * (e3 * sk);
                }
            }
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
