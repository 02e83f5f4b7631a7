//! Closed forms of NASA TM X-67886 that the `space-tug` missions report.

/// Eq. (1): the payload fraction `m_pl/m0` of an ideal round trip (impulsive burns
/// at the circular orbit, no turn-around time): `(delta (R^2 - 1) - 1) / (R (delta (R
/// - 1) - 1))` with `delta = (1 - MF)/MF` the ratio of jettison to propellant mass and
/// `R = e^(dV/c)` the mass ratio of one impulse `dV` (out to C3, and the same back).
pub fn ideal_payload_fraction(mf: f64, dv: f64, c: f64) -> f64 {
    let delta = (1.0 - mf) / mf;
    let r = (dv / c).exp();
    (delta * (r * r - 1.0) - 1.0) / (r * (delta * (r - 1.0) - 1.0))
}

/// The impulse from the circular orbit of radius `r` to the vis-viva energy `c3`
/// (`v^2 - 2 gm/r`) at that radius.
pub fn escape_impulse(gm: f64, r: f64, c3: f64) -> f64 {
    (c3 + 2.0 * gm / r).sqrt() - (gm / r).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ideal_payload_balances_the_two_impulses() {
        // Out: m0 -> m0/R, drop m_pl; back: (m0/R - m_pl) -> jettison mass j.
        let (mf, dv, c) = (0.9, 3.6, 4.354);
        let f = ideal_payload_fraction(mf, dv, c);
        let r = (dv / c).exp();
        let j = (1.0 - mf) * (1.0 - f);
        assert!(((1.0 / r - f) / r - j).abs() < 1e-14, "{f}");
        assert!(f > 0.0 && f < 1.0);
    }
}
