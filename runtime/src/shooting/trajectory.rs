//! What a shot returns: every arc's boundaries with their total derivatives.

/// The state at one end of an arc and how it moves with the unknowns.
#[derive(Debug, Clone, PartialEq)]
pub struct Boundary {
    pub t: f64,
    pub y: Vec<f64>,
    /// The arc's right-hand side at this point (`F-` at an end, `F+` at a start).
    pub f: Vec<f64>,
    /// `dt/dz` (`k` entries; empty without sensitivities).
    pub dt: Vec<f64>,
    /// Total derivative `Dy = S + F dt/dz` of the state at the moving boundary,
    /// `dim x k` row-major (empty without sensitivities).
    pub dy: Vec<f64>,
}

/// One integrated arc.
#[derive(Debug, Clone, PartialEq)]
pub struct ArcRun {
    pub start: Boundary,
    pub end: Boundary,
    /// Accepted integration steps.
    pub steps: usize,
    /// Right-hand-side evaluations of the (augmented) system.
    pub evaluations: usize,
}

/// A whole shot.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    pub arcs: Vec<ArcRun>,
    /// Number of unknowns.
    pub k: usize,
    /// Whether [`Boundary::dt`] and [`Boundary::dy`] are filled.
    pub has_sensitivities: bool,
}

impl Trajectory {
    pub fn boundary(&self, at: super::Point) -> Option<&Boundary> {
        match at {
            super::Point::Start(i) => self.arcs.get(i).map(|a| &a.start),
            super::Point::End(i) => self.arcs.get(i).map(|a| &a.end),
        }
    }

    /// The final boundary (end of the last arc).
    pub fn last(&self) -> &Boundary {
        &self.arcs[self.arcs.len() - 1].end
    }

    pub fn steps(&self) -> usize {
        self.arcs.iter().map(|a| a.steps).sum()
    }
}
