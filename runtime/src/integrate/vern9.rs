//! The adaptive Vern9 integrator ([`Method::Vern9`](super::Method::Vern9)):
//! Verner's 9(8) pair with an elementary step-size controller, for one
//! trajectory (`T = f64`) or four in lanes (`T = F64x4`).
//!
//! Each lane keeps its own time, step, accept/reject decision and
//! statistics; a finished lane stays in the vector with a zero step (its
//! state does not move) until the last lane is done. The step-size logic
//! below is the same code for both widths and acts lane by lane, so a lane
//! of the four-wide integrator takes the steps the one-wide integrator takes
//! on that trajectory, given a right-hand side that is lane-for-lane the
//! scalar one.
//!
//! No dense output: Verner's interpolants need up to ten more stages per
//! step. Events and observers that want dense output are refused with
//! [`IntegrationError::Unsupported`].

use super::lane::Lane;
use super::predictive::Predictive;
pub(crate) use super::vern9_kernel::Eval;
use super::vern9_kernel::{error_norm, solution, stages};
use super::vern9_tableau::STAGES;
use super::{Flow, IntegrationError, Options, Outcome, Stats, Stop};

/// A one-wide system as the kernels call it, inlined into the step.
pub(crate) struct Scalar<'a, S: ?Sized>(pub &'a mut S);

impl<S: super::OdeSystem + ?Sized> Eval<f64> for Scalar<'_, S> {
    #[inline(always)]
    fn eval(&mut self, t: f64, y: &[f64], dy: &mut [f64]) {
        self.0.rhs(t, y, dy)
    }
}

/// The buffers of one integrator width.
#[derive(Debug, Clone, Default)]
pub(crate) struct Work<T> {
    k: Vec<T>,
    y_tmp: Vec<T>,
    y_new: Vec<T>,
    err: Vec<T>,
}

impl<T: Lane> Work<T> {
    fn reserve(&mut self, n: usize) {
        let zero = T::splat(0.0);
        self.k.resize(STAGES * n, zero);
        self.y_tmp.resize(n, zero);
        self.y_new.resize(n, zero);
        self.err.resize(n, zero);
    }
}

/// The results of one call, lane by lane.
pub(crate) type LaneResults = [Result<Outcome, IntegrationError>; 4];

fn lane_finite<T: Lane>(v: &[T], l: usize) -> bool {
    v.iter().all(|x| x.lane(l).is_finite())
}

/// Hairer's `HINIT` for a 9th-order method, lane by lane: a first step from
/// the sizes of `f` and of its change over an explicit Euler trial step.
/// Uses one evaluation (into `k[n..2n]`, overwritten by the first step).
#[allow(clippy::too_many_arguments)]
fn initial_step<T: Lane, F: Eval<T> + ?Sized>(
    work: &mut Work<T>,
    eval: &mut F,
    options: &Options,
    t0: f64,
    y: &[T],
    dir: f64,
    h_max: f64,
    controlled: usize,
) -> [f64; 4] {
    let n = y.len();
    let (rtol, atol) = (&options.rtol, &options.atol);
    let (f0, rest) = work.k.split_at_mut(n);
    let f1 = &mut rest[..n];
    let (mut dnf, mut dny) = (T::splat(0.0), T::splat(0.0));
    for i in 0..controlled {
        let sk = T::splat(atol.at(i)) + y[i].abs() * rtol.at(i);
        let (a, b) = (f0[i] / sk, y[i] / sk);
        dnf = dnf + a * a;
        dny = dny + b * b;
    }
    let mut h = T::splat(0.0);
    for l in 0..T::LANES {
        let (nf, ny) = (dnf.lane(l), dny.lane(l));
        let h0 = if nf <= 1e-10 || ny <= 1e-10 {
            1e-6
        } else {
            (ny / nf).sqrt() * 0.01
        };
        h.set_lane(l, h0.min(h_max));
    }
    let dh = h * dir;
    for ((o, yi), fi) in work.y_tmp.iter_mut().zip(y).zip(f0.iter()) {
        *o = *yi + dh * *fi;
    }
    eval.eval(T::splat(t0) + dh, &work.y_tmp, f1);
    let mut der2 = T::splat(0.0);
    for i in 0..controlled {
        let sk = T::splat(atol.at(i)) + y[i].abs() * rtol.at(i);
        let d = (f1[i] - f0[i]) / sk;
        der2 = der2 + d * d;
    }
    let mut out = [0.0; 4];
    for (l, o) in out.iter_mut().enumerate().take(T::LANES) {
        let h = h.lane(l);
        let d2 = der2.lane(l).sqrt() / h;
        let der12 = d2.abs().max(dnf.lane(l).sqrt());
        let h1 = if !der12.is_finite() {
            // The trial evaluation failed: start small and let the controller grow.
            1e-6 * h
        } else if der12 <= 1e-15 {
            (h * 1e-3).max(1e-6)
        } else {
            (0.01 / der12).powf(1.0 / 9.0)
        };
        *o = (100.0 * h).min(h1).min(h_max);
    }
    out
}

/// Integrates lanes `0..active` of `y` from `t0` to `t1` (options already
/// validated, `controlled` components in the norm). `on_step(t_old, t,
/// y_old, y_new)` sees every accepted step of a one-wide integration (it is
/// not called for lanes).
///
/// On x86-64 processors with AVX and FMA (every one since 2013) the step
/// runs in a copy of the code compiled for them (four-wide vector
/// operations where the baseline target has two-wide ones), chosen at run
/// time, whose stage sums, solution and error estimate are fused
/// multiply-adds: one rounding instead of two, and a shorter chain from one
/// stage's right-hand side to the next (Bryson-Ho at 1e-12: 7 % less time,
/// BENCHMARKS.md). Results therefore differ in the last bits from those of
/// the baseline copy, which other processors run; on one processor they
/// are the same on every run, and a lane of the four-wide integrator gives
/// the one-wide integrator's bits.
#[allow(clippy::too_many_arguments)]
pub(crate) fn drive<T: Lane, F, O>(
    work: &mut Work<T>,
    options: &Options,
    controlled: usize,
    eval: &mut F,
    t0: f64,
    t1: f64,
    y: &mut [T],
    active: usize,
    on_step: &mut O,
) -> LaneResults
where
    F: Eval<T> + ?Sized,
    O: FnMut(f64, f64, &[T], &[T]) -> Flow,
{
    #[cfg(target_arch = "x86_64")]
    if std::is_x86_feature_detected!("avx") && std::is_x86_feature_detected!("fma") {
        // SAFETY: the processor has AVX and FMA (checked just above).
        return unsafe { drive_avx(work, options, controlled, eval, t0, t1, y, active, on_step) };
    }
    drive_body::<T, F, O, false>(work, options, controlled, eval, t0, t1, y, active, on_step)
}

/// [`drive_body`] compiled with AVX and FMA enabled, its multiply-adds
/// fused (the kernels are inlined into it).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx,fma")]
#[allow(clippy::too_many_arguments)]
unsafe fn drive_avx<T: Lane, F, O>(
    work: &mut Work<T>,
    options: &Options,
    controlled: usize,
    eval: &mut F,
    t0: f64,
    t1: f64,
    y: &mut [T],
    active: usize,
    on_step: &mut O,
) -> LaneResults
where
    F: Eval<T> + ?Sized,
    O: FnMut(f64, f64, &[T], &[T]) -> Flow,
{
    drive_body::<T, F, O, true>(work, options, controlled, eval, t0, t1, y, active, on_step)
}

#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn drive_body<T: Lane, F, O, const FUSED: bool>(
    work: &mut Work<T>,
    options: &Options,
    controlled: usize,
    eval: &mut F,
    t0: f64,
    t1: f64,
    y: &mut [T],
    active: usize,
    on_step: &mut O,
) -> LaneResults
where
    F: Eval<T> + ?Sized,
    O: FnMut(f64, f64, &[T], &[T]) -> Flow,
{
    let n = y.len();
    let active = active.min(T::LANES);
    let reached = |t: f64, stats: Stats| {
        Ok(Outcome {
            t,
            stop: Stop::Reached,
            stats,
        })
    };
    let mut results: LaneResults = std::array::from_fn(|_| reached(t0, Stats::default()));
    let mut done = [true; 4];
    for (l, d) in done.iter_mut().enumerate().take(active) {
        if !t0.is_finite() || !t1.is_finite() || !y.iter().all(|v| v.lane(l).is_finite()) {
            results[l] = Err(IntegrationError::NonFiniteInput);
        } else {
            *d = t0 == t1;
        }
    }
    if done.iter().all(|&d| d) {
        return results;
    }
    work.reserve(n);
    let mut stats = [Stats::default(); 4];
    let dir = (t1 - t0).signum();

    eval.eval(T::splat(t0), y, &mut work.k[..n]);
    for l in 0..active {
        if !done[l] {
            stats[l].evaluations += 1;
            if !lane_finite(&work.k[..n], l) {
                results[l] = Err(IntegrationError::NonFinite { t: t0 });
                done[l] = true;
            }
        }
    }
    let span = (t1 - t0).abs();
    let h_max = options.h_max.map_or(span, |h| h.min(span));
    let h_abs = match options.h_init {
        Some(h0) => [h0.min(h_max); 4],
        None => {
            for (s, d) in stats.iter_mut().zip(done) {
                s.evaluations += usize::from(!d);
            }
            initial_step(work, eval, options, t0, y, dir, h_max, controlled)
        }
    };
    let mut h = h_abs.map(|v| v * dir);
    let mut t = [t0; 4];
    let mut reject = [false; 4];
    let mut last = [false; 4];
    let mut fac_old = [1e-4_f64; 4];
    let mut predictive = [Predictive::default(); 4];
    let (safety, beta) = (options.safety, options.beta);
    let (fac_min, fac_max) = (1.0 / options.grow_limit, 1.0 / options.shrink_limit);
    // Hairer's controller for an error estimate of order 8: the step is
    // scaled by err^-(1/9 - beta/5) * err_old^beta.
    let expo = 1.0 / 9.0 - 0.2 * beta;
    let floor = Predictive::floor_factor(9.0);
    // Stage 0 is f(t, y), evaluated after every accepted step (Vern9 has
    // no first-same-as-last stage) and kept over rejections.
    let mut need_k0 = false;
    loop {
        for l in 0..active {
            if done[l] {
                continue;
            }
            let s = &stats[l];
            let fail = if s.steps() >= options.max_steps {
                Some(IntegrationError::MaxSteps {
                    t: t[l],
                    steps: s.steps(),
                })
            } else {
                let h_floor = options.h_min.max(16.0 * f64::EPSILON * t[l].abs());
                if h[l].abs() < h_floor || h[l] == 0.0 {
                    let size = work.k[..n]
                        .iter()
                        .fold(0.0f64, |m, v| m.max(v.lane(l).abs()));
                    Some(if size.is_nan() || size >= 1e150 {
                        IntegrationError::Overflow { t: t[l], size }
                    } else {
                        IntegrationError::StepTooSmall { t: t[l], h: h[l] }
                    })
                } else {
                    None
                }
            };
            if let Some(e) = fail {
                results[l] = Err(e);
                done[l] = true;
                continue;
            }
            last[l] = (t[l] + 1.01 * h[l] - t1) * dir >= 0.0;
            if last[l] {
                h[l] = t1 - t[l];
            }
        }
        if done.iter().all(|&d| d) {
            return results;
        }
        let (mut tv, mut hv) = (T::splat(0.0), T::splat(0.0));
        for l in 0..T::LANES {
            tv.set_lane(l, t[l]);
            hv.set_lane(l, if done[l] { 0.0 } else { h[l] });
        }
        if need_k0 {
            eval.eval(tv, y, &mut work.k[..n]);
            for l in 0..active {
                if done[l] {
                    continue;
                }
                stats[l].evaluations += 1;
                if !lane_finite(&work.k[..n], l) {
                    results[l] = Err(IntegrationError::NonFinite { t: t[l] });
                    done[l] = true;
                }
            }
            need_k0 = false;
        }
        stages::<T, F, FUSED>(&mut work.k, &mut work.y_tmp, y, tv, hv, n, eval);
        solution::<T, FUSED>(&mut work.y_new, &mut work.err, y, hv, &work.k, n);
        let errv = error_norm(&work.err, y, &work.y_new, options, controlled);
        for l in 0..active {
            if done[l] {
                continue;
            }
            stats[l].evaluations += STAGES - 1;
            let err = errv.lane(l);
            if !err.is_finite() || !lane_finite(&work.y_new, l) {
                // A trial state outside the right-hand side's domain: retreat.
                stats[l].rejected += 1;
                reject[l] = true;
                h[l] *= 0.25;
                let h_floor = options.h_min.max(16.0 * f64::EPSILON * t[l].abs());
                if h[l].abs() < h_floor {
                    results[l] = Err(IntegrationError::NonFinite { t: t[l] });
                    done[l] = true;
                }
                continue;
            }
            // The factor needs a few digits only (it is clamped and scaled
            // by the safety factor); single precision's `powf` costs a
            // fraction of double's, which was 6 % of a propagation of the
            // 10-equation Bryson-Ho system. An error beyond single
            // precision's range gives 0 or infinity, which the clamp below
            // maps where the double-precision factor would go.
            let fac11 = f64::from((err as f32).powf(expo as f32));
            let fac = if beta == 0.0 {
                fac11 / safety
            } else {
                fac11 / fac_old[l].powf(beta) / safety
            }
            .clamp(fac_min, fac_max);
            let mut h_new = h[l] / fac;
            if err > 1.0 {
                stats[l].rejected += 1;
                reject[l] = true;
                h[l] /= fac_max.min(fac11 / safety);
                continue;
            }
            if options.predictive {
                h_new = h[l] / predictive[l].divisor(h[l], fac, fac11, safety, fac_min, fac_max);
                predictive[l].accept(h[l], fac11, floor);
            }
            stats[l].accepted += 1;
            stats[l].last_step = h[l].abs();
            fac_old[l] = err.max(1e-4);
            let t_new = if last[l] { t1 } else { t[l] + h[l] };
            let flow = if T::LANES == 1 {
                on_step(t[l], t_new, y, &work.y_new)
            } else {
                Flow::Continue
            };
            for (yi, ni) in y.iter_mut().zip(&work.y_new) {
                yi.set_lane(l, ni.lane(l));
            }
            t[l] = t_new;
            need_k0 = true;
            if flow == Flow::Stop || last[l] {
                results[l] = Ok(Outcome {
                    t: t_new,
                    stop: if flow == Flow::Stop {
                        Stop::Observer
                    } else {
                        Stop::Reached
                    },
                    stats: stats[l],
                });
                done[l] = true;
                continue;
            }
            if h_new.abs() > h_max {
                h_new = dir * h_max;
            }
            if reject[l] {
                h_new = dir * h_new.abs().min(h[l].abs());
            }
            reject[l] = false;
            h[l] = h_new;
        }
    }
}

/// `steps` equal steps without error control (for convergence-order tests).
pub(crate) fn fixed_steps<T: Lane, F: Eval<T> + ?Sized>(
    work: &mut Work<T>,
    eval: &mut F,
    t0: f64,
    t1: f64,
    steps: usize,
    y: &mut [T],
) {
    let n = y.len();
    work.reserve(n);
    let h = (t1 - t0) / steps as f64;
    for step in 0..steps {
        let t = T::splat(t0 + step as f64 * h);
        eval.eval(t, y, &mut work.k[..n]);
        stages::<T, F, false>(&mut work.k, &mut work.y_tmp, y, t, T::splat(h), n, eval);
        solution::<T, false>(&mut work.y_new, &mut work.err, y, T::splat(h), &work.k, n);
        y.copy_from_slice(&work.y_new);
    }
}
