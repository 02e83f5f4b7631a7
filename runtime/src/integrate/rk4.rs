//! The classical fixed-step Runge-Kutta method of order 4, for tests.

use super::{IntegrationError, OdeSystem};

/// Classical RK4 with `steps` equal steps; the workspace is reused between calls.
#[derive(Debug, Clone, Default)]
pub struct Rk4 {
    k1: Vec<f64>,
    k2: Vec<f64>,
    k3: Vec<f64>,
    k4: Vec<f64>,
    tmp: Vec<f64>,
}

impl Rk4 {
    /// An empty workspace (sized on first use).
    pub fn new() -> Self {
        Rk4::default()
    }

    /// Advances `y` from `t0` to `t1` (either direction) in `steps` steps.
    pub fn integrate<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        t0: f64,
        t1: f64,
        steps: usize,
        y: &mut [f64],
    ) -> Result<(), IntegrationError> {
        if steps == 0 {
            return Err(IntegrationError::InvalidOption);
        }
        if !t0.is_finite() || !t1.is_finite() || y.iter().any(|v| !v.is_finite()) {
            return Err(IntegrationError::NonFiniteInput);
        }
        let n = y.len();
        for v in [
            &mut self.k1,
            &mut self.k2,
            &mut self.k3,
            &mut self.k4,
            &mut self.tmp,
        ] {
            v.resize(n, 0.0);
        }
        let h = (t1 - t0) / steps as f64;
        for step in 0..steps {
            let t = t0 + step as f64 * h;
            sys.rhs(t, y, &mut self.k1);
            stage(&mut self.tmp, y, 0.5 * h, &self.k1);
            sys.rhs(t + 0.5 * h, &self.tmp, &mut self.k2);
            stage(&mut self.tmp, y, 0.5 * h, &self.k2);
            sys.rhs(t + 0.5 * h, &self.tmp, &mut self.k3);
            stage(&mut self.tmp, y, h, &self.k3);
            sys.rhs(t + h, &self.tmp, &mut self.k4);
            for (i, yi) in y.iter_mut().enumerate() {
                *yi += h / 6.0 * (self.k1[i] + 2.0 * (self.k2[i] + self.k3[i]) + self.k4[i]);
            }
            if y.iter().any(|v| !v.is_finite()) {
                return Err(IntegrationError::NonFinite { t: t + h });
            }
        }
        Ok(())
    }
}

/// `out = y + h k`.
fn stage(out: &mut [f64], y: &[f64], h: f64, k: &[f64]) {
    for ((o, yi), ki) in out.iter_mut().zip(y).zip(k) {
        *o = yi + h * ki;
    }
}
