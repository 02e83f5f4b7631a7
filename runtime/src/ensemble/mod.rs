//! Many independent problems at once: trajectories of one model from many
//! initial conditions, or many Newton solves from many guesses, spread over
//! threads.
//!
//! The compiled model is shared by reference between the workers (models are
//! `Send + Sync` and stateless); each worker owns one workspace (a
//! [`Propagator`], a solver, ...) made once per thread, never once per
//! problem, so an ensemble costs the propagations and nothing else: no copy or
//! serialization of the model per trajectory.
//!
//! Work is handed out in chunks of [`Ensemble::chunk`] items through a shared
//! queue, so uneven problems (some trajectories taking more steps) balance
//! across threads. Results do not depend on the number of threads or on the
//! chunk size: every item is computed by the same code from its own input.
//!
//! # Usage
//!
//! [`Ensemble::propagate`] and [`Ensemble::propagate_stm`] cover the plain
//! cases (`n` initial states in one row-major slice, updated in place);
//! [`Ensemble::map`] runs any per-item closure with a per-thread workspace,
//! which is how a sweep or a multi-start solve is written:
//!
//! ```
//! use costate_runtime::ensemble::Ensemble;
//!
//! // Square 1000 numbers on two threads, each thread with its own scratch.
//! let mut items: Vec<f64> = (0..1000).map(f64::from).collect();
//! Ensemble::new(2).map(&mut items, || 0usize, |count, _i, x| {
//!     *count += 1; // per-thread workspace
//!     *x *= *x;
//! });
//! assert_eq!(items[999], 999.0 * 999.0);
//! ```
//!
//! A sweep over a parameter, or a multi-start solve, is the same pattern:
//! `items` holds one input and one output slot per problem (a parameter
//! value and its result, a guess and its outcome), `make_workspace` builds
//! what one thread reuses (a [`Propagator`] with the model's parameters, a
//! shooting system), and `work` sets the item's input on the workspace and
//! writes its result into the item. Nothing in the workspace is shared, so
//! the closure needs no locking; the model itself is borrowed by all threads.

use std::sync::Mutex;

use crate::integrate::{IntegrationError, Method, Options, Outcome, Vern9x4};
use crate::lanes::F64x4;
use crate::variational::{Propagator, SensitivityControl};
use crate::Model;

/// How an ensemble is spread over threads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Ensemble {
    /// Worker threads (1: run on the calling thread, no thread is spawned).
    pub threads: usize,
    /// Items handed to a worker at a time.
    pub chunk: usize,
}

impl Default for Ensemble {
    /// As many threads as [`std::thread::available_parallelism`] reports.
    fn default() -> Self {
        Ensemble::new(std::thread::available_parallelism().map_or(1, |n| n.get()))
    }
}

impl Ensemble {
    /// `threads` workers (at least one), chunks of 8 items.
    pub fn new(threads: usize) -> Self {
        Ensemble {
            threads: threads.max(1),
            chunk: 8,
        }
    }

    /// Sets the number of items handed to a worker at a time (at least one).
    pub fn with_chunk(mut self, chunk: usize) -> Self {
        self.chunk = chunk.max(1);
        self
    }

    /// Calls `work(workspace, index, item)` once for every item, on up to
    /// `threads` threads; each thread makes its workspace once with
    /// `make_workspace`. `index` is the item's position in `items`.
    pub fn map<T, W, F, G>(&self, items: &mut [T], make_workspace: G, work: F)
    where
        T: Send,
        G: Fn() -> W + Sync,
        F: Fn(&mut W, usize, &mut T) + Sync,
    {
        self.map_chunks(items, 1, make_workspace, |w, i, item| {
            work(w, i, &mut item[0])
        });
    }

    /// Like [`Ensemble::map`] over the consecutive groups of `width` scalars
    /// of a flat slice (`items.len()` a multiple of `width`): item `i` is
    /// `items[i * width..(i + 1) * width]`.
    pub fn map_chunks<T, W, F, G>(&self, items: &mut [T], width: usize, make_workspace: G, work: F)
    where
        T: Send,
        G: Fn() -> W + Sync,
        F: Fn(&mut W, usize, &mut [T]) + Sync,
    {
        assert!(
            width > 0 && items.len().is_multiple_of(width),
            "Ensemble::map_chunks: length {} is not a multiple of {width}",
            items.len()
        );
        let n = items.len() / width;
        let threads = self.threads.min(n.div_ceil(self.chunk)).max(1);
        let block = self.chunk * width;
        if threads == 1 {
            let mut ws = make_workspace();
            for (i, item) in items.chunks_exact_mut(width).enumerate() {
                work(&mut ws, i, item);
            }
            return;
        }
        let queue = Mutex::new(items.chunks_mut(block).enumerate());
        std::thread::scope(|scope| {
            for _ in 0..threads {
                scope.spawn(|| {
                    let mut ws = make_workspace();
                    loop {
                        // Hold the lock only to take the next chunk.
                        let next = queue.lock().map(|mut q| q.next());
                        let Ok(Some((c, block))) = next else {
                            break;
                        };
                        for (k, item) in block.chunks_exact_mut(width).enumerate() {
                            work(&mut ws, c * self.chunk + k, item);
                        }
                    }
                });
            }
        });
    }

    /// Propagates `n` states of `model` from `t0` to `t1`: `states` holds
    /// them one after the other (`n * dim`, updated in place), `outcomes`
    /// (`n` long) receives each propagation's result. One [`Propagator`]
    /// per thread, with these parameters and options; with
    /// [`Method::Vern9`] one four-lane [`Vern9x4`] per thread instead,
    /// integrating four trajectories per call (each lane takes the steps
    /// the one-wide Vern9 takes on that trajectory, so the results agree
    /// with sequential propagation to rounding).
    #[allow(clippy::too_many_arguments)]
    pub fn propagate<M: Model + ?Sized>(
        &self,
        model: &M,
        params: &[f64],
        options: &Options,
        t0: f64,
        t1: f64,
        states: &mut [f64],
        outcomes: &mut [Result<Outcome, IntegrationError>],
    ) -> Result<(), IntegrationError> {
        let dim = model.dim();
        check_len(states.len(), dim, outcomes.len())?;
        Propagator::new(model, params, options.clone())?;
        if options.method == Method::Vern9 {
            self.propagate_lanes(model, params, options, t0, t1, states, outcomes);
            return Ok(());
        }
        let mut items: Vec<(&mut [f64], &mut Result<Outcome, IntegrationError>)> = states
            .chunks_exact_mut(dim)
            .zip(outcomes.iter_mut())
            .collect();
        self.map(
            &mut items,
            || Propagator::new(model, params, options.clone()).expect("checked above"),
            |prop, _, (y, out)| **out = prop.propagate(t0, t1, y, &mut [], &mut ()),
        );
        Ok(())
    }

    /// [`Ensemble::propagate`] with [`Method::Vern9`]: the threads take
    /// groups of four trajectories, each group integrated by one
    /// [`Vern9x4`] call over the model's [`Model::rhs_x4`] (the last group
    /// padded with copies of its first trajectory, whose results are
    /// dropped). Arguments checked by the caller.
    #[allow(clippy::too_many_arguments)]
    fn propagate_lanes<M: Model + ?Sized>(
        &self,
        model: &M,
        params: &[f64],
        options: &Options,
        t0: f64,
        t1: f64,
        states: &mut [f64],
        outcomes: &mut [Result<Outcome, IntegrationError>],
    ) {
        let dim = model.dim();
        let mut groups: Vec<(&mut [f64], &mut [Outcomes])> = states
            .chunks_mut(4 * dim)
            .zip(outcomes.chunks_mut(4))
            .collect();
        self.map(
            &mut groups,
            || (Vern9x4::new(options.clone()), vec![F64x4::default(); dim]),
            |(integrator, y), _, (states, outs)| {
                let active = outs.len();
                for (i, yi) in y.iter_mut().enumerate() {
                    for l in 0..4 {
                        let src = if l < active { l } else { 0 };
                        yi.0[l] = states[src * dim + i];
                    }
                }
                let mut sys = ModelX4 { model, params };
                let results = integrator.integrate(&mut sys, t0, t1, y, active);
                for (l, (out, res)) in outs.iter_mut().zip(results).enumerate() {
                    for (i, yi) in y.iter().enumerate() {
                        states[l * dim + i] = yi.0[l];
                    }
                    *out = res;
                }
            },
        );
    }

    /// Propagates `n` states with their state transition matrices: like
    /// [`Ensemble::propagate`], with `stms` (`n * dim * dim`) receiving
    /// trajectory `i`'s `dim x dim` matrix (column-major) at
    /// `stms[i * dim * dim..]`. `control` is the propagators' sensitivity
    /// control.
    #[allow(clippy::too_many_arguments)]
    pub fn propagate_stm<M: Model + ?Sized>(
        &self,
        model: &M,
        params: &[f64],
        options: &Options,
        control: SensitivityControl,
        t0: f64,
        t1: f64,
        states: &mut [f64],
        stms: &mut [f64],
        outcomes: &mut [Result<Outcome, IntegrationError>],
    ) -> Result<(), IntegrationError> {
        let dim = model.dim();
        check_len(states.len(), dim, outcomes.len())?;
        check_len(stms.len(), dim * dim, outcomes.len())?;
        Propagator::new(model, params, options.clone())?;
        let mut items: Vec<_> = states
            .chunks_exact_mut(dim)
            .zip(stms.chunks_exact_mut(dim * dim))
            .zip(outcomes.iter_mut())
            .collect();
        self.map(
            &mut items,
            || {
                Propagator::new(model, params, options.clone())
                    .expect("checked above")
                    .with_sensitivity_control(control)
            },
            |prop, _, ((y, phi), out)| **out = prop.propagate_stm(t0, t1, y, phi, &mut []),
        );
        Ok(())
    }
}

type Outcomes = Result<Outcome, IntegrationError>;

/// A model's four-wide right-hand side with its parameters, called inline
/// by the integrator (a closure's call is left to the optimizer).
struct ModelX4<'a, M: ?Sized> {
    model: &'a M,
    params: &'a [f64],
}

impl<M: Model + ?Sized> crate::integrate::OdeSystemX4 for ModelX4<'_, M> {
    #[inline(always)]
    fn rhs(&mut self, t: F64x4, y: &[F64x4], dy: &mut [F64x4]) {
        self.model.rhs_x4(t, y, self.params, dy)
    }
}

fn check_len(len: usize, width: usize, n: usize) -> Result<(), IntegrationError> {
    if len == width * n {
        Ok(())
    } else {
        Err(IntegrationError::DimensionMismatch {
            expected: width * n,
            got: len,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_item_is_visited_once_with_its_index_whatever_the_threads() {
        for (threads, chunk) in [(1, 8), (2, 1), (3, 7), (8, 100)] {
            let mut items = vec![(usize::MAX, 0u32); 1001];
            Ensemble::new(threads).with_chunk(chunk).map(
                &mut items,
                || (),
                |_, i, item| {
                    item.0 = i;
                    item.1 += 1;
                },
            );
            for (i, item) in items.iter().enumerate() {
                assert_eq!(*item, (i, 1), "threads {threads}, chunk {chunk}");
            }
        }
    }

    #[test]
    fn map_chunks_hands_out_groups_of_the_given_width() {
        let mut flat: Vec<usize> = vec![0; 3 * 50];
        Ensemble::new(2).with_chunk(4).map_chunks(
            &mut flat,
            3,
            || (),
            |_, i, item| {
                assert_eq!(item.len(), 3);
                item.copy_from_slice(&[i, i + 1, i + 2]);
            },
        );
        for (i, g) in flat.chunks(3).enumerate() {
            assert_eq!(g, [i, i + 1, i + 2]);
        }
    }

    #[test]
    fn a_workspace_is_made_once_per_thread_not_per_item() {
        let made = std::sync::atomic::AtomicUsize::new(0);
        let mut items = vec![0u8; 500];
        Ensemble::new(2).map(
            &mut items,
            || made.fetch_add(1, std::sync::atomic::Ordering::Relaxed),
            |_, _, _| {},
        );
        assert!(made.into_inner() <= 2);
    }
}
