//! A mission with its settings applied: everything resolved to slots and
//! compiled, ready to become a shooting system ([`Plan::system`]).

use std::sync::Arc;

use costate_runtime::integrate::{Direction, Options};
use costate_runtime::newton::Unknown;
use costate_runtime::shooting::{
    self, Condition, End, Flow, Junction, PartialsMode, Point, Problem, Select, ShootingSystem,
    Surface,
};
use costate_runtime::Model;

use crate::point::{ArcParams, ExprEvent, ExprJunction, HamiltonianTerm, PointFn};
use crate::tape::Tape;

/// How an arc ends, resolved.
pub enum EndPlan {
    At(f64),
    Unknown(usize),
    /// On the first zero of a compiled expression of the arc's variables.
    Event {
        surface: Box<ExprEvent>,
        direction: Direction,
        t_max: f64,
    },
}

pub enum JunctionPlan {
    Select(Select),
    Expr(Box<ExprJunction>),
}

pub struct ArcPlan {
    pub name: String,
    pub model: &'static dyn Model,
    pub params: ArcParams,
    pub end: EndPlan,
    /// How this arc starts from the previous one (`None` for the first).
    pub junction: Option<JunctionPlan>,
    /// A closed-form flow instead of the integration.
    pub flow: Option<&'static dyn Flow>,
}

/// What a condition computes.
pub enum CondKind {
    /// A compiled function of the point.
    Expr(PointFn),
    /// `H + f` at a free final time (`f` compiled).
    Hamiltonian(HamiltonianTerm, PointFn),
    /// A declared function of the arc's model, with its generated gradient.
    ModelFunction {
        model: &'static dyn Model,
        k: usize,
        params: ArcParams,
    },
    /// `sum_i lambda_i(t0) dx0_i/dz_j`: the matching condition of a free
    /// initial value (`tape` over `[settings, z]`: the column `dx0/dz_j`,
    /// then its derivatives with respect to every `z`).
    InitialMatching {
        tape: Tape,
        settings: Vec<f64>,
        n_states: usize,
        k: usize,
    },
}

pub struct CondPlan {
    pub name: String,
    pub scale: f64,
    pub at: Point,
    pub kind: Arc<CondKind>,
    /// The derived equation, for audits.
    pub text: String,
}

/// One reported figure.
pub struct FigurePlan {
    pub name: String,
    pub at: Point,
    pub f: PointFn,
    pub unit: String,
    /// The message when the figure must be positive at the solution.
    pub require: Option<String>,
}

/// The objective `Phi` at the end of the last arc, signed so that larger is
/// better (`sign` is -1 for `minimize`).
pub struct ObjectivePlan {
    pub sign: f64,
    pub f: PointFn,
}

/// The initial state `y0(z)`: outputs `y0` then `dy0/dz` row-major.
pub struct InitialPlan {
    pub tape: Tape,
    /// `y0` alone, for shots without partials (line-search trials).
    pub values: Tape,
    pub settings: Vec<f64>,
    pub dim: usize,
}

/// Least-squares start of the multipliers: at the end of the last arc,
/// outputs `dPsi/dx` (targets and event, row by row), then `lambda - dPhi/dx`,
/// then (free final time) `dPsi/dt` and `dPhi/dt`.
pub struct MultiplierStart {
    pub f: PointFn,
    pub first: usize,
    pub count: usize,
    pub n_states: usize,
    pub free_time: bool,
}

pub struct TablePlan {
    pub columns: Vec<String>,
    /// Per arc, every column.
    pub per_arc: Vec<PointFn>,
    pub unwrap: Vec<bool>,
    pub per_step: usize,
}

/// Everything a solve needs, with the settings applied.
pub struct Plan {
    pub t0: f64,
    pub initial: Arc<InitialPlan>,
    pub arcs: Vec<ArcPlan>,
    pub unknowns: Vec<Unknown>,
    /// Guesses of the declared unknowns (the multipliers follow, started by
    /// least squares).
    pub guess: Vec<f64>,
    pub n_declared: usize,
    pub conditions: Vec<CondPlan>,
    pub multipliers: Option<MultiplierStart>,
    pub figures: Vec<FigurePlan>,
    pub objective: Option<ObjectivePlan>,
    pub table: Option<TablePlan>,
    pub options: Options,
}

impl Plan {
    /// The shooting system (borrowing the plan's compiled pieces).
    pub fn system(&self, mode: PartialsMode) -> ShootingSystem<'_> {
        let init = Arc::clone(&self.initial);
        let k = self.unknowns.len();
        let initial: shooting::InitialState<'_> =
            Box::new(move |z: &[f64], y: &mut [f64], d: Option<&mut [f64]>| {
                let mut inp = init.settings.clone();
                inp.extend_from_slice(&z[..k.min(z.len())]);
                inp.resize(init.settings.len() + k, 0.0);
                let tape = if d.is_some() {
                    &init.tape
                } else {
                    &init.values
                };
                let mut out = vec![0.0; tape.len_outputs()];
                tape.eval(&inp, &mut out);
                y.copy_from_slice(&out[..init.dim]);
                if let Some(d) = d {
                    // `d` has the problem's sensitivity columns (the leading
                    // unknowns); the tape has every unknown's.
                    let kc = d.len() / init.dim.max(1);
                    for (i, row) in d.chunks_exact_mut(kc.max(1)).enumerate().take(init.dim) {
                        let from = init.dim + i * k;
                        row.copy_from_slice(&out[from..from + row.len()]);
                    }
                }
            });
        let arcs: Vec<shooting::Arc<'_>> = self
            .arcs
            .iter()
            .map(|a| {
                let end = match &a.end {
                    EndPlan::At(t) => End::At(*t),
                    EndPlan::Unknown(j) => End::Unknown(*j),
                    EndPlan::Event {
                        surface,
                        direction,
                        t_max,
                    } => End::Event {
                        surface: Surface::Custom(&**surface),
                        direction: *direction,
                        t_max: *t_max,
                    },
                };
                let mut arc = shooting::Arc::new(a.model, a.params.values.clone(), end);
                if let Some(i) = &a.params.inputs {
                    arc = arc.with_inputs(&**i);
                }
                for &(slot, j) in &a.params.unknowns {
                    arc = arc.with_param_unknown(slot, j);
                }
                if let Some(f) = a.flow {
                    arc = arc.with_flow(f);
                }
                arc
            })
            .collect();
        let junctions = self
            .arcs
            .iter()
            .skip(1)
            .map(|a| {
                let j: &(dyn Junction + Send + Sync) =
                    match a.junction.as_ref().expect("every later arc has a junction") {
                        JunctionPlan::Select(s) => s,
                        JunctionPlan::Expr(e) => &**e,
                    };
                Box::new(j) as Box<dyn Junction + Send + Sync + '_>
            })
            .collect();
        let problem = Problem {
            t0: self.t0,
            initial,
            arcs,
            junctions,
            n_unknowns: k,
            options: self.options.clone(),
            control_sensitivities: false,
            // The multipliers enter only the conditions.
            sensitivity_columns: Some(self.n_declared),
        };
        let conditions = self
            .conditions
            .iter()
            .map(|c| {
                let kind = Arc::clone(&c.kind);
                Condition::new(
                    c.name.clone(),
                    c.scale,
                    c.at,
                    move |t, y, z, d| match &*kind {
                        CondKind::Expr(f) => f.eval(t, y, z, d),
                        CondKind::Hamiltonian(h, f) => match d {
                            Some(d) => {
                                let a = h.eval(t, y, z, Some(&mut *d));
                                a + f.eval(t, y, z, Some(d))
                            }
                            None => h.eval(t, y, z, None) + f.eval(t, y, z, None),
                        },
                        CondKind::ModelFunction { model, k, params } => {
                            let p = params.at_time(z, t);
                            if let Some(d) = d {
                                let mut grad = vec![0.0; y.len()];
                                d.t += model.function_gradient(*k, t, y, &p, &mut grad);
                                for (a, g) in d.y.iter_mut().zip(&grad) {
                                    *a += g;
                                }
                                if !params.unknowns.is_empty() {
                                    let mut gp = vec![0.0; p.len()];
                                    if model.function_param_gradient(*k, t, y, &p, &mut gp) {
                                        for &(slot, j) in &params.unknowns {
                                            d.z[j] += gp[slot];
                                        }
                                    }
                                }
                            }
                            model.function(*k, t, y, &p)
                        }
                        CondKind::InitialMatching {
                            tape,
                            settings,
                            n_states,
                            k,
                        } => {
                            let mut inp = settings.clone();
                            inp.extend_from_slice(&z[..*k]);
                            let mut out = vec![0.0; tape.len_outputs()];
                            tape.eval(&inp, &mut out);
                            let n = *n_states;
                            // out[i] = dx0_i/dz_j; out[n + i*k + m] = d(dx0_i/dz_j)/dz_m.
                            let mut v = 0.0;
                            for i in 0..n {
                                v += y[n + i] * out[i];
                            }
                            if let Some(d) = d {
                                for i in 0..n {
                                    d.y[n + i] += out[i];
                                    for m in 0..*k {
                                        d.z[m] += y[n + i] * out[n + i * k + m];
                                    }
                                }
                            }
                            v
                        }
                    },
                )
            })
            .collect();
        ShootingSystem::new(problem, self.unknowns.clone(), conditions).with_mode(mode)
    }

    /// Multipliers by least squares from a shot at `z` (declared unknowns
    /// given, multipliers ignored): the `nu` that best satisfy the terminal
    /// costate conditions there. Returns `z` with them filled in.
    pub fn start_multipliers(&self, z: &mut [f64]) {
        let Some(m) = &self.multipliers else { return };
        for v in &mut z[m.first..m.first + m.count] {
            *v = 0.0;
        }
        let system = self.system(PartialsMode::Integrated);
        let Ok(traj) = system.problem.shoot(z, false) else {
            return;
        };
        let end = traj.last();
        let q = m.count;
        let n = m.n_states;
        let mut out = vec![0.0; m.f.tape.len_outputs()];
        let mut inp = vec![0.0; m.f.layout.len()];
        let last = self.arcs.len() - 1;
        let p = self.arcs[last].params.at_time(z, end.t);
        let l = &m.f.layout;
        inp[..l.ns].copy_from_slice(&m.f.settings);
        inp[l.z0()..l.z0() + l.k].copy_from_slice(&z[..l.k]);
        inp[l.t()] = end.t;
        inp[l.y0()..l.p0()].copy_from_slice(&end.y);
        inp[l.p0()..l.h()].copy_from_slice(&p);
        m.f.tape.eval(&inp, &mut out);
        let rows = n + usize::from(m.free_time);
        let mut a = nalgebra::DMatrix::<f64>::zeros(rows, q);
        let mut b = nalgebra::DVector::<f64>::zeros(rows);
        for i in 0..q {
            for j in 0..n {
                a[(j, i)] = out[i * n + j];
            }
        }
        for j in 0..n {
            b[j] = out[q * n + j];
        }
        if m.free_time {
            let h = self.arcs[last].model.hamiltonian(end.t, &end.y, &p);
            for i in 0..q {
                a[(n, i)] = out[q * n + n + i];
            }
            b[n] = -(h + out[q * n + n + q]);
        }
        if let Ok(nu) = a.svd(true, true).solve(&b, 1e-12) {
            for (i, v) in nu.iter().enumerate() {
                if v.is_finite() {
                    z[m.first + i] = *v;
                }
            }
        }
    }
}
