//! Gustafsson's predictive step-size bound (Hairer & Wanner, *Solving
//! Ordinary Differential Equations II*, section IV.8, (8.25); the `PRED`
//! option of RADAU5), shared by both integrators.
//!
//! The standard controller scales the step by `(1 / err_n)^(1/q)` (`q` the
//! order of the error estimate plus one), which assumes that the local
//! error constant stays what it was on the step just taken. Where it grows
//! from step to step (a fast turn of the thrust direction, say) the
//! controller proposes a step that is rejected, shrinks it, has the
//! shrunken step accepted, proposes the same size again (no growth is
//! allowed right after a rejection) and is rejected again: on the Bryson-Ho
//! transfer at rtol 1e-12 Vern9 rejected 9 steps of 43 that way. The
//! predictive rule extrapolates the change of the error constant from the
//! last two accepted steps,
//!
//! `h_{n+1} = safety * h_n * (h_n / h_{n-1}) * (err_{n-1} / err_n^2)^(1/q)`,
//!
//! and, as in RADAU5, the smaller of the standard and the predicted step is
//! taken, so the rule only ever shortens a step: it removes the cascade of
//! rejections and costs nothing where the error constant is steady or
//! falling.

/// The last accepted step and its error factor, `err^(1/q)` with `err`
/// floored at `1e-2` (RADAU5's floor, so that a nearly exact step does not
/// predict a huge growth of the error constant).
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Predictive {
    /// `|h|` of the last accepted step (`0`: none yet).
    h_acc: f64,
    fac_acc: f64,
}

impl Predictive {
    /// The error factor of the floor `err = 1e-2`, `1e-2^(1/q)`, that
    /// [`Predictive::accept`] uses for smaller errors.
    pub(crate) fn floor_factor(q: f64) -> f64 {
        1e-2_f64.powf(1.0 / q)
    }

    /// The step-size divisor after an accepted step of size `h` with error
    /// factor `fac11 = err^(1/q)`: the larger (the shorter step) of the
    /// standard controller's `fac` and the prediction, clamped to
    /// `[fac_min, fac_max]` like `fac`.
    #[inline]
    pub(crate) fn divisor(
        &self,
        h: f64,
        fac: f64,
        fac11: f64,
        safety: f64,
        fac_min: f64,
        fac_max: f64,
    ) -> f64 {
        if self.h_acc == 0.0 {
            return fac;
        }
        let predicted = (self.h_acc / h.abs()) * fac11 * fac11 / self.fac_acc / safety;
        fac.max(predicted.clamp(fac_min, fac_max))
    }

    /// Records an accepted step; `floor` is [`Predictive::floor_factor`].
    #[inline]
    pub(crate) fn accept(&mut self, h: f64, fac11: f64, floor: f64) {
        self.h_acc = h.abs();
        self.fac_acc = fac11.max(floor);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_prediction_only_ever_shortens_the_step() {
        let (safety, fac_min, fac_max) = (0.9, 1.0 / 6.0, 1.0 / 0.333);
        let mut p = Predictive::default();
        // No accepted step yet: the standard factor.
        assert_eq!(p.divisor(0.1, 0.8, 0.72, safety, fac_min, fac_max), 0.8);
        let q = 9.0;
        let floor = Predictive::floor_factor(q);
        // An error constant that grew: err 0.27 after 0.99 on a step 0.68
        // times as long. The prediction is the shorter step.
        let err_old: f64 = 0.99;
        p.accept(0.17, err_old.powf(1.0 / q), floor);
        let err: f64 = 0.27;
        let fac11 = err.powf(1.0 / q);
        let fac = fac11 / safety;
        let d = p.divisor(0.116, fac, fac11, safety, fac_min, fac_max);
        let expected = (0.17 / 0.116) * (err * err / err_old).powf(1.0 / q) / safety;
        assert!((d - expected).abs() < 1e-12 * expected, "{d} {expected}");
        assert!(d > fac);
        // A falling error constant: the standard factor stands.
        p.accept(0.1, 0.5f64.powf(1.0 / q), floor);
        let fac11 = 0.05f64.powf(1.0 / q);
        let fac = fac11 / safety;
        assert_eq!(p.divisor(0.1, fac, fac11, safety, fac_min, fac_max), fac);
    }

    #[test]
    fn the_floor_keeps_a_nearly_exact_step_from_predicting_growth() {
        let q = 8.0;
        let floor = Predictive::floor_factor(q);
        let mut p = Predictive::default();
        p.accept(1.0, 1e-12f64.powf(1.0 / q), floor);
        assert_eq!(p.fac_acc, floor);
        assert!((floor - 1e-2f64.powf(0.125)).abs() < 1e-15);
    }
}
