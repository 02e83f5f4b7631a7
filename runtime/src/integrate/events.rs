//! Scalar event functions `g(t, y)` located on the dense output.

/// Which sign changes of `g` count as an event.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Direction {
    /// `g` goes from negative to non-negative.
    Rising,
    /// `g` goes from positive to non-positive.
    Falling,
    /// Either.
    Either,
}

impl Direction {
    /// Whether going from `g_old` to `g_new` is a crossing in this direction.
    /// A step that starts exactly on `g = 0` is not a crossing: an integration
    /// started (or restarted) on an event surface leaves it without
    /// re-triggering.
    #[inline]
    pub fn crosses(self, g_old: f64, g_new: f64) -> bool {
        let rising = g_old < 0.0 && g_new >= 0.0;
        let falling = g_old > 0.0 && g_new <= 0.0;
        match self {
            Direction::Rising => rising,
            Direction::Falling => falling,
            Direction::Either => rising || falling,
        }
    }
}

/// An event `g(t, y) = 0`.
///
/// `g` sees the full integrated vector; under a
/// [`Propagator`](crate::variational::Propagator) its first `dim` entries are
/// the model's `y` (followed by the sensitivity columns). A terminal event
/// stops the integration at the located time with the state there; a
/// non-terminal one is reported to the observer and integration goes on.
/// The boxed event function.
type EventFn<'a> = dyn FnMut(f64, &[f64]) -> f64 + 'a;

pub struct Event<'a> {
    g: Box<EventFn<'a>>,
    /// Which crossings count.
    pub direction: Direction,
    /// Whether the integration stops at the event.
    pub terminal: bool,
}

impl<'a> Event<'a> {
    /// A terminal event in either direction.
    pub fn new(g: impl FnMut(f64, &[f64]) -> f64 + 'a) -> Self {
        Event {
            g: Box::new(g),
            direction: Direction::Either,
            terminal: true,
        }
    }

    /// Sets the direction.
    pub fn direction(mut self, direction: Direction) -> Self {
        self.direction = direction;
        self
    }

    /// Only negative-to-positive crossings.
    pub fn rising(self) -> Self {
        self.direction(Direction::Rising)
    }

    /// Only positive-to-negative crossings.
    pub fn falling(self) -> Self {
        self.direction(Direction::Falling)
    }

    /// Sets whether the event stops the integration.
    pub fn terminal(mut self, terminal: bool) -> Self {
        self.terminal = terminal;
        self
    }

    /// Evaluates `g`.
    #[inline]
    pub fn value(&mut self, t: f64, y: &[f64]) -> f64 {
        (self.g)(t, y)
    }
}

impl std::fmt::Debug for Event<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Event")
            .field("direction", &self.direction)
            .field("terminal", &self.terminal)
            .finish_non_exhaustive()
    }
}

/// Brent's method (Brent 1973, `zeroin`) for a root of `f` between `a` and
/// `b`, where `fa` and `fb` have opposite signs (or one is zero). Converges
/// until the bracket is a few ulps of `t` wide, so the located time is as
/// accurate as the interpolant allows; never more than 200 iterations.
pub(crate) fn brent<F: FnMut(f64) -> f64>(mut f: F, a: f64, b: f64, fa: f64, fb: f64) -> f64 {
    let (mut a, mut b, mut fa, mut fb) = (a, b, fa, fb);
    if fa == 0.0 {
        return a;
    }
    if fb == 0.0 {
        return b;
    }
    let mut c = a;
    let mut fc = fa;
    let mut d = b - a;
    let mut e = d;
    for _ in 0..200 {
        if (fb > 0.0) == (fc > 0.0) {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol = 2.0 * f64::EPSILON * b.abs();
        let m = 0.5 * (c - b);
        if m.abs() <= tol || fb == 0.0 {
            return b;
        }
        if e.abs() < tol || fa.abs() <= fb.abs() {
            d = m;
            e = m;
        } else {
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * m * s;
                q = 1.0 - s;
            } else {
                let qq = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * m * qq * (qq - r) - (b - a) * (r - 1.0));
                q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * m * q - (tol * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol { d } else { tol.copysign(m) };
        fb = f(b);
    }
    b
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn brent_finds_cubic_root_to_machine_precision() {
        let f = |x: f64| (x - 1.234_567_890_123) * (x * x + 1.0);
        let r = brent(f, 0.0, 3.0, f(0.0), f(3.0));
        assert!((r - 1.234_567_890_123).abs() < 4e-16 * 2.0, "{r}");
    }

    #[test]
    fn brent_works_on_reversed_bracket() {
        let f = |x: f64| x.cos();
        let r = brent(f, 2.0, 1.0, f(2.0), f(1.0));
        assert!((r - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
    }

    #[test]
    fn directions() {
        assert!(Direction::Rising.crosses(-1.0, 0.0));
        assert!(!Direction::Rising.crosses(1.0, -1.0));
        assert!(Direction::Falling.crosses(1.0, -1.0));
        assert!(!Direction::Either.crosses(0.0, 1.0));
        assert!(Direction::Either.crosses(1.0, -1.0));
    }
}
