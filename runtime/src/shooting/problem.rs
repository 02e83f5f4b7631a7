//! A multi-arc problem and one shot through it.

use super::crossing::{self, check_finite};
use super::flow_run as flow;
use super::record::{Adapter, ArcObserver};
use super::{propagate, Arc, ArcRun, Boundary, End, Junction, ShootingError, Trajectory};
use crate::integrate::Options;

/// The initial state as a function of the unknowns: writes `y0(z)` and, when
/// asked, `dy0/dz` (`dim x k`, row-major, pre-zeroed).
pub type InitialState<'a> = Box<dyn Fn(&[f64], &mut [f64], Option<&mut [f64]>) + Send + Sync + 'a>;

/// Arcs from a fixed initial time, joined by junctions.
pub struct Problem<'a> {
    pub t0: f64,
    pub initial: InitialState<'a>,
    pub arcs: Vec<Arc<'a>>,
    /// `junctions[i]` maps the end of arc `i` to the start of arc `i + 1`.
    pub junctions: Vec<Box<dyn Junction + Send + Sync + 'a>>,
    /// Number of unknowns `k` (length of `z`).
    pub n_unknowns: usize,
    /// Integrator tolerances. Only the state is error-controlled unless
    /// `control_sensitivities` is set.
    pub options: Options,
    /// Whether the sensitivities take part in the step-size control.
    pub control_sensitivities: bool,
    /// How many leading unknowns move the trajectory (`None`: all). The
    /// others (multipliers that enter only the conditions) get no
    /// sensitivity columns: theirs would be zero, and integrating them costs
    /// as much as any other column. Arc ends, parameter unknowns, junction
    /// `J_z` columns and `dy0/dz` then use only the leading ones.
    pub sensitivity_columns: Option<usize>,
}

impl<'a> Problem<'a> {
    /// One arc, no junctions.
    pub fn single(
        t0: f64,
        initial: InitialState<'a>,
        arc: Arc<'a>,
        n_unknowns: usize,
        options: Options,
    ) -> Self {
        Problem {
            t0,
            initial,
            arcs: vec![arc],
            junctions: Vec::new(),
            n_unknowns,
            options,
            control_sensitivities: false,
            sensitivity_columns: None,
        }
    }

    /// Integrates every arc for unknowns `z`; with `sensitivities`, also the total
    /// derivatives of every arc boundary (see the [module docs](super)).
    pub fn shoot(&self, z: &[f64], sensitivities: bool) -> Result<Trajectory, ShootingError> {
        self.shoot_observed(z, sensitivities, &mut ())
    }

    /// [`Problem::shoot`], with an observer per arc (for sampling the trajectory;
    /// it sees the state only).
    pub fn shoot_observed(
        &self,
        z: &[f64],
        sensitivities: bool,
        observer: &mut dyn ArcObserver,
    ) -> Result<Trajectory, ShootingError> {
        self.check(z)?;
        let k = if sensitivities { self.columns() } else { 0 };
        let n0 = self.arcs[0].model.dim();
        let mut y = vec![0.0; n0];
        let mut dy_total = vec![0.0; n0 * k];
        (self.initial)(z, &mut y, sensitivities.then_some(&mut dy_total[..]));
        let mut t = self.t0;
        let mut dt = vec![0.0; k];
        let mut runs = Vec::with_capacity(self.arcs.len());

        for (i, arc) in self.arcs.iter().enumerate() {
            let n = arc.model.dim();
            if y.len() != n {
                return Err(ShootingError::Setup(format!(
                    "arc {i} ({}) has dimension {n} but receives {} values",
                    arc.model.name(),
                    y.len()
                )));
            }
            let mut p = propagate::params_at(arc, z);
            let mut f_start = vec![0.0; n];
            propagate::rhs_at(arc, t, &y, &mut p, &mut f_start);
            check_finite(&f_start, i, "right-hand side at the arc start")?;
            // Fixed-time sensitivity at the start: S+ = Dy+ - F+ dt.
            let mut y_run = y.clone();
            let mut s_run = crossing::fixed_time(&dy_total, &f_start, &dt);
            let start = Boundary {
                t,
                y: y.clone(),
                f: f_start,
                dt: dt.clone(),
                dy: dy_total.clone(),
            };

            let (t1, event) = match arc.end {
                End::At(te) => (te, None),
                End::Unknown(j) => (z[j], None),
                End::Event {
                    surface,
                    direction,
                    t_max,
                } => (t_max, Some((surface, direction))),
            };
            if t1 < t && event.is_none() {
                return Err(ShootingError::NegativeDuration {
                    arc: i,
                    t_start: t,
                    t_end: t1,
                });
            }
            let (t_end, stats) = match arc.flow {
                Some(flow) => {
                    flow::run(flow, i, &p, t, t1, &mut y_run, &mut s_run, k, observer)?;
                    (t1, Default::default())
                }
                None => {
                    let mut adapter = Adapter {
                        arc: i,
                        n,
                        inner: &mut *observer,
                    };
                    let out = propagate::propagate(
                        arc,
                        i,
                        &p,
                        &self.options,
                        self.control_sensitivities,
                        t,
                        t1,
                        event,
                        &mut y_run,
                        &mut s_run,
                        k,
                        &mut adapter,
                    )?;
                    if event.is_some() && !out.event {
                        return Err(ShootingError::EventNotReached { arc: i, t_max: t1 });
                    }
                    (out.t, out.stats)
                }
            };
            let y_end = y_run;
            check_finite(&y_end, i, "state")?;
            check_finite(&s_run, i, "sensitivity")?;
            let mut f_end = vec![0.0; n];
            propagate::rhs_at(arc, t_end, &y_end, &mut p, &mut f_end);
            check_finite(&f_end, i, "right-hand side at the arc end")?;

            let dt_end = crossing::end_time(arc, i, t_end, &y_end, &p, &f_end, &s_run, k)?;
            let dy_end = crossing::total(&s_run, &f_end, &dt_end);
            runs.push(ArcRun {
                start,
                end: Boundary {
                    t: t_end,
                    y: y_end.clone(),
                    f: f_end,
                    dt: dt_end.clone(),
                    dy: dy_end.clone(),
                },
                steps: stats.accepted,
                evaluations: stats.evaluations,
            });

            match self.junctions.get(i).filter(|_| i + 1 < self.arcs.len()) {
                Some(junction) => {
                    (y, dy_total) = crossing::through_junction(
                        junction.as_ref(),
                        i,
                        t_end,
                        &y_end,
                        z,
                        &dt_end,
                        &dy_end,
                    )?;
                }
                None => {
                    y = y_end;
                    dy_total = dy_end;
                }
            }
            t = t_end;
            dt = dt_end;
        }
        Ok(Trajectory {
            arcs: runs,
            k,
            has_sensitivities: sensitivities,
        })
    }

    /// Number of sensitivity columns a shot with sensitivities integrates.
    pub fn columns(&self) -> usize {
        self.sensitivity_columns
            .map_or(self.n_unknowns, |c| c.min(self.n_unknowns))
    }

    fn check(&self, z: &[f64]) -> Result<(), ShootingError> {
        let setup = |m: String| Err(ShootingError::Setup(m));
        if self.arcs.is_empty() {
            return setup("no arcs".into());
        }
        if self.junctions.len() + 1 < self.arcs.len() {
            return setup(format!(
                "{} arcs need {} junctions, got {}",
                self.arcs.len(),
                self.arcs.len() - 1,
                self.junctions.len()
            ));
        }
        if z.len() != self.n_unknowns {
            return setup(format!(
                "{} unknowns expected, got {}",
                self.n_unknowns,
                z.len()
            ));
        }
        if z.iter().any(|v| !v.is_finite()) {
            return setup("non-finite unknown".into());
        }
        for (i, arc) in self.arcs.iter().enumerate() {
            if arc.params.len() != arc.model.n_params() {
                return setup(format!(
                    "arc {i} ({}) needs {} parameters, got {}",
                    arc.model.name(),
                    arc.model.n_params(),
                    arc.params.len()
                ));
            }
            if let Some(&(slot, j)) = arc
                .param_unknowns
                .iter()
                .find(|&&(slot, j)| slot >= arc.params.len() || j >= self.n_unknowns)
            {
                return setup(format!(
                    "arc {i}: parameter unknown (slot {slot}, unknown {j}) out of range"
                ));
            }
            if let Some(&(_, j)) = arc
                .param_unknowns
                .iter()
                .find(|&&(_, j)| j >= self.columns())
            {
                return setup(format!(
                    "arc {i}: parameter unknown {j} has no sensitivity column ({} columns)",
                    self.columns()
                ));
            }
            if arc.flow.is_some() {
                if matches!(arc.end, End::Event { .. }) {
                    return setup(format!(
                        "arc {i}: a closed-form flow ends at a time, not on an event"
                    ));
                }
                if !arc.param_unknowns.is_empty() || arc.inputs.is_some() {
                    return setup(format!(
                        "arc {i}: a closed-form flow takes constant parameters (no unknowns, no inputs)"
                    ));
                }
            }
            if let End::Unknown(j) = arc.end {
                if j >= self.columns() {
                    return setup(format!(
                        "arc {i} ends at unknown {j}, but there are {}",
                        self.n_unknowns
                    ));
                }
            }
        }
        Ok(())
    }
}
