//! The 7th-order continuous extension of one DOP853 step.

/// Interpolating polynomial over one accepted step `[t_old, t_old + h]`
/// (Hairer's `CONTD8`): with `s = (t - t_old) / h`,
///
/// `y(t) = c0 + s (c1 + (1-s) (c2 + s (c3 + (1-s) (c4 + s (c5 + (1-s) (c6 + s c7))))))`.
///
/// Its error is `O(h^8)` uniformly on the step, one order below the solution
/// itself, so event times and sampled output inherit the integration accuracy.
#[derive(Debug, Clone)]
pub struct DenseOutput {
    pub(crate) t_old: f64,
    pub(crate) h: f64,
    pub(crate) n: usize,
    /// `8 * n` coefficients, block `k` holds `c_k` for every component.
    pub(crate) cont: Vec<f64>,
}

impl DenseOutput {
    pub(crate) fn new() -> Self {
        DenseOutput {
            t_old: 0.0,
            h: 0.0,
            n: 0,
            cont: Vec::new(),
        }
    }

    pub(crate) fn resize(&mut self, n: usize) {
        self.n = n;
        self.cont.resize(8 * n, 0.0);
    }

    /// Start of the step.
    pub fn t_old(&self) -> f64 {
        self.t_old
    }

    /// End of the step.
    pub fn t_new(&self) -> f64 {
        self.t_old + self.h
    }

    /// Number of components.
    pub fn len(&self) -> usize {
        self.n
    }

    /// True when there are no components.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// Component `i` at `t` (meant for `t` inside the step; outside it the
    /// polynomial is extrapolated).
    #[inline]
    pub fn component(&self, i: usize, t: f64) -> f64 {
        let s = (t - self.t_old) / self.h;
        let s1 = 1.0 - s;
        let n = self.n;
        let c = &self.cont;
        let conpar = c[4 * n + i] + s * (c[5 * n + i] + s1 * (c[6 * n + i] + s * c[7 * n + i]));
        c[i] + s * (c[n + i] + s1 * (c[2 * n + i] + s * (c[3 * n + i] + s1 * conpar)))
    }

    /// Every component at `t`, written into `out` (`out.len() == self.len()`).
    pub fn eval(&self, t: f64, out: &mut [f64]) {
        debug_assert_eq!(out.len(), self.n);
        for (i, o) in out.iter_mut().enumerate() {
            *o = self.component(i, t);
        }
    }
}
