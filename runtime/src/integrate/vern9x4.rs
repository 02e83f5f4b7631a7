//! Four trajectories per call: Vern9 over [`F64x4`] lanes.

use super::vern9::{self, LaneResults};
use super::{Flow, IntegrationError, OdeSystemX4, Options, Outcome};
use crate::lanes::F64x4;

/// The four-wide system as the kernels call it, inlined into the step.
struct Lanes<'a, S: ?Sized>(&'a mut S);

impl<S: OdeSystemX4 + ?Sized> vern9::Eval<F64x4> for Lanes<'_, S> {
    #[inline(always)]
    fn eval(&mut self, t: F64x4, y: &[F64x4], dy: &mut [F64x4]) {
        self.0.rhs(t, y, dy)
    }
}

/// Vern9 ([`Method::Vern9`](super::Method::Vern9)) on four trajectories at
/// once, one per lane of [`F64x4`]: every stage is one call of the
/// four-wide right-hand side, and the stage combinations act on the four
/// lanes together. Each lane has its own step size, accept/reject decision
/// and statistics (a lane that rejects keeps its state and retries with a
/// smaller step while the others advance); a lane that has finished keeps
/// its state while the others go on, so a call costs the steps of its
/// slowest lane.
///
/// Given a four-wide right-hand side that computes, lane by lane, what the
/// scalar one does (the generated [`Model::rhs_x4`](crate::Model::rhs_x4)
/// does), lane `l` ends exactly where
/// [`Dop853`](super::Dop853) with `Method::Vern9` and the same options
/// takes that trajectory. The method in `options` is ignored. Buffers grow
/// to the largest dimension seen; a call then allocates nothing.
#[derive(Debug, Clone)]
pub struct Vern9x4 {
    /// Tolerances and step limits, read at the start of each call.
    pub options: Options,
    work: vern9::Work<F64x4>,
}

impl Vern9x4 {
    /// An integrator with these options (validated by each call).
    pub fn new(options: Options) -> Self {
        Vern9x4 {
            options,
            work: vern9::Work::default(),
        }
    }

    /// Integrates lanes `0..active` of `y` (`active` at most 4; the other
    /// lanes are left as they are) from `t0` to `t1`; lane `l` of the
    /// result is that trajectory's outcome, with its state in lane `l` of
    /// `y` (the last accepted state on error). The results of lanes
    /// `active..4` are meaningless.
    pub fn integrate<S: OdeSystemX4 + ?Sized>(
        &mut self,
        sys: &mut S,
        t0: f64,
        t1: f64,
        y: &mut [F64x4],
        active: usize,
    ) -> [Result<Outcome, IntegrationError>; 4] {
        let controlled = match self.options.validate(y.len()) {
            Ok(c) => c,
            Err(e) => return std::array::from_fn(|_| Err(e.clone())),
        };
        let results: LaneResults = vern9::drive(
            &mut self.work,
            &self.options,
            controlled,
            &mut Lanes(sys),
            t0,
            t1,
            y,
            active,
            &mut |_, _, _: &[F64x4], _: &[F64x4]| Flow::Continue,
        );
        results
    }
}
