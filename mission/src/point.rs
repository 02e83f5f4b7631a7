//! Compiled functions of a point of the trajectory, and the runtime pieces
//! built from them: conditions, event surfaces and junctions.
//!
//! Every function of a point reads the input vector
//! `[settings..., z..., t, y..., p..., H]` ([`Layout`]); its tape computes the
//! value and, for conditions, the exact partial derivatives with respect to
//! `t`, `y`, `p` and `z`, which the shooting system chains with the point's
//! total derivatives.

use std::sync::Mutex;

use costate_runtime::shooting::{ConditionPartials, EventFunction, Junction};
use costate_runtime::Model;

use crate::tape::Tape;

/// Slots of the input vector of a point of arc `i`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Layout {
    pub ns: usize,
    pub k: usize,
    pub dim: usize,
    pub np: usize,
    /// Control scalars after `H` (figures and tables only).
    pub nc: usize,
}

/// What an input slot is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Slot {
    Setting(usize),
    Unknown(usize),
    T,
    Y(usize),
    P(usize),
    H,
}

impl Layout {
    pub fn z0(&self) -> usize {
        self.ns
    }
    pub fn t(&self) -> usize {
        self.ns + self.k
    }
    pub fn y0(&self) -> usize {
        self.t() + 1
    }
    pub fn p0(&self) -> usize {
        self.y0() + self.dim
    }
    pub fn h(&self) -> usize {
        self.p0() + self.np
    }
    pub fn len(&self) -> usize {
        self.h() + 1 + self.nc
    }
    pub fn is_empty(&self) -> bool {
        false
    }

    pub fn slot(&self, i: usize) -> Slot {
        if i < self.z0() {
            Slot::Setting(i)
        } else if i < self.t() {
            Slot::Unknown(i - self.z0())
        } else if i == self.t() {
            Slot::T
        } else if i < self.p0() {
            Slot::Y(i - self.y0())
        } else if i < self.h() {
            Slot::P(i - self.p0())
        } else {
            Slot::H
        }
    }
}

/// A model's time-dependent inputs as expressions of the settings and the
/// independent variable (`a = "thrust/(m0 - mdot*t)"`): writes their slots of
/// `p` at `t`, without allocating (the runtime calls it before every
/// right-hand-side evaluation).
pub struct InputFn {
    /// Outputs: the input scalars, in the order of `slots`; the settings are
    /// folded in, so the tape reads `[t]` alone.
    pub tape: Tape,
    pub slots: Vec<usize>,
}

impl std::fmt::Debug for InputFn {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("InputFn")
            .field("slots", &self.slots)
            .finish()
    }
}

/// Inputs per arc that are written without allocating (more go through a
/// buffer on the heap).
const FEW: usize = 8;

impl InputFn {
    /// `tape` reads `[settings..., t]`.
    pub fn new(tape: Tape, slots: Vec<usize>, settings: &[f64]) -> Self {
        InputFn {
            tape: tape.binding(settings),
            slots,
        }
    }

    pub fn write(&self, t: f64, p: &mut [f64]) {
        let mut few = [0.0; FEW];
        let mut many = Vec::new();
        let out = if self.slots.len() <= FEW {
            &mut few[..self.slots.len()]
        } else {
            many.resize(self.slots.len(), 0.0);
            &mut many[..]
        };
        self.tape.eval(&[t], out);
        for (&slot, &v) in self.slots.iter().zip(out.iter()) {
            p[slot] = v;
        }
    }
}

/// The runtime's form of an arc's inputs (`costate_runtime::shooting::Inputs`).
pub type InputClosure = std::sync::Arc<dyn Fn(f64, &mut [f64]) + Send + Sync>;

/// Parameters of an arc: fixed values, some replaced by unknowns, and the
/// time-dependent inputs.
#[derive(Clone)]
pub struct ArcParams {
    pub values: Vec<f64>,
    /// `(slot in p, unknown index)`.
    pub unknowns: Vec<(usize, usize)>,
    pub inputs: Option<InputClosure>,
    /// `d input / dt`, written into the input slots (the others untouched).
    pub input_rates: Option<InputClosure>,
}

impl std::fmt::Debug for ArcParams {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ArcParams")
            .field("values", &self.values)
            .field("unknowns", &self.unknowns)
            .field("inputs", &self.inputs.is_some())
            .finish()
    }
}

impl ArcParams {
    /// `p` for unknowns `z` (input slots as declared at `t = 0`; see [`ArcParams::at_time`]).
    pub fn at(&self, z: &[f64]) -> Vec<f64> {
        let mut p = self.values.clone();
        for &(slot, j) in &self.unknowns {
            if let Some(v) = z.get(j) {
                p[slot] = *v;
            }
        }
        p
    }

    /// `p` at a point of the trajectory: unknowns and the inputs at `t`.
    pub fn at_time(&self, z: &[f64], t: f64) -> Vec<f64> {
        let mut p = self.at(z);
        if let Some(i) = &self.inputs {
            i(t, &mut p);
        }
        p
    }
}

/// A compiled function of a point: output 0 is the value, output `1 + i` the
/// derivative with respect to input `grad_slots[i]`.
#[derive(Debug)]
pub struct PointFn {
    pub tape: Tape,
    pub layout: Layout,
    pub grad_slots: Vec<usize>,
    pub settings: Vec<f64>,
    pub params: ArcParams,
}

impl PointFn {
    /// `extra` is `[H, controls...]` where the function may use them (figures
    /// and tables), empty elsewhere.
    fn fill(
        &self,
        t: f64,
        y: &[f64],
        z: &[f64],
        p: Option<&[f64]>,
        extra: &[f64],
        inp: &mut [f64],
    ) {
        let l = &self.layout;
        inp[..l.ns].copy_from_slice(&self.settings);
        let zk = z.len().min(l.k);
        inp[l.z0()..l.z0() + zk].copy_from_slice(&z[..zk]);
        inp[l.t()] = t;
        inp[l.y0()..l.p0()].copy_from_slice(&y[..l.dim]);
        match p {
            Some(p) => inp[l.p0()..l.h()].copy_from_slice(&p[..l.np]),
            None => {
                let p = self.params.at_time(z, t);
                inp[l.p0()..l.h()].copy_from_slice(&p);
            }
        }
        let tail = &mut inp[l.h()..];
        tail.fill(f64::NAN);
        let m = extra.len().min(tail.len());
        tail[..m].copy_from_slice(&extra[..m]);
    }

    /// Value at a point of the trajectory, with `[H, controls...]` there.
    pub fn value(&self, t: f64, y: &[f64], z: &[f64], extra: &[f64]) -> f64 {
        let mut inp = vec![0.0; self.layout.len()];
        self.fill(t, y, z, None, extra, &mut inp);
        self.tape.eval1(&inp)
    }

    /// Every output (no partials: a function compiled with several values).
    pub fn values(&self, t: f64, y: &[f64], z: &[f64], extra: &[f64], out: &mut [f64]) {
        let mut inp = vec![0.0; self.layout.len()];
        self.fill(t, y, z, None, extra, &mut inp);
        self.tape.eval(&inp, out);
    }

    /// Value and partials (added into `d`, which the caller zeroed).
    pub fn eval(&self, t: f64, y: &[f64], z: &[f64], d: Option<&mut ConditionPartials<'_>>) -> f64 {
        // Conditions and event partials are evaluated at every shot; their
        // input and output vectors fit on the stack for the missions here.
        let (mut inp_s, mut out_s) = ([0.0; STACK], [0.0; STACK]);
        let (mut inp_h, mut out_h) = (Vec::new(), Vec::new());
        let inp = buffer(&mut inp_s, &mut inp_h, self.layout.len());
        let out = buffer(&mut out_s, &mut out_h, self.tape.len_outputs());
        self.fill(t, y, z, None, &[], inp);
        self.tape.eval(inp, out);
        if let Some(d) = d {
            for (i, &slot) in self.grad_slots.iter().enumerate() {
                let g = out[i + 1];
                match self.layout.slot(slot) {
                    Slot::T => d.t += g,
                    Slot::Y(j) => d.y[j] += g,
                    Slot::Unknown(j) => d.z[j] += g,
                    Slot::P(j) => {
                        for &(ps, zj) in &self.params.unknowns {
                            if ps == j {
                                d.z[zj] += g;
                            }
                        }
                    }
                    Slot::Setting(_) | Slot::H => {}
                }
            }
        }
        out[0]
    }
}

/// Vectors of at most this many values are kept on the stack by [`buffer`].
const STACK: usize = 256;

/// `len` zeros: a prefix of `stack` when it is long enough, else `heap`.
fn buffer<'a>(stack: &'a mut [f64; STACK], heap: &'a mut Vec<f64>, len: usize) -> &'a mut [f64] {
    if len <= STACK {
        &mut stack[..len]
    } else {
        heap.resize(len, 0.0);
        &mut heap[..]
    }
}

/// The closed-loop Hamiltonian of an arc's model as a term of a condition.
/// Its gradient with respect to `y` is the canonical one,
/// `dH/dx = -lambda'`, `dH/dlambda = x'`, read off the generated right-hand
/// side: exact when the control law maximizes H (stationary interior laws, or
/// bang laws away from their switches), which is what every arc that ends at a
/// free time uses. The independent variable is taken not to appear explicitly
/// (the models of this round are autonomous; time-dependent inputs enter
/// through `p`).
pub struct HamiltonianTerm {
    pub model: &'static dyn Model,
    pub params: ArcParams,
}

impl HamiltonianTerm {
    pub fn eval(&self, t: f64, y: &[f64], z: &[f64], d: Option<&mut ConditionPartials<'_>>) -> f64 {
        let p = self.params.at_time(z, t);
        let h = self.model.hamiltonian(t, y, &p);
        if let Some(d) = d {
            let n = self.model.n_states();
            let mut f = vec![0.0; y.len()];
            self.model.rhs(t, y, &p, &mut f);
            for j in 0..n {
                d.y[j] += -f[n + j];
                d.y[n + j] += f[j];
            }
            // Explicit time dependence through the inputs: dH/dt = sum over
            // input slots s of (dH/dp_s)(dp_s/dt), with the canonical
            // dH/dp_s = sum_j lambda_j d(x_j')/dp_s (H = lambda . x', the
            // control at its maximum, so its own dependence on p drops out).
            if let Some(rates) = &self.params.input_rates {
                let np = p.len();
                let mut pr = vec![0.0; np];
                rates(t, &mut pr);
                let mut jac = vec![0.0; y.len() * np];
                self.model.param_jacobian(t, y, &p, &mut jac);
                for (s, &rate) in pr.iter().enumerate() {
                    if rate != 0.0 {
                        let dh: f64 = (0..n).map(|j| y[n + j] * jac[j * np + s]).sum();
                        d.t += dh * rate;
                    }
                }
            }
        }
        h
    }
}

/// An event surface given by an expression of the arc's variables.
pub struct ExprEvent {
    pub value: PointFn,
    /// Tape of value and partials (`grad_slots` of `value` apply).
    pub gradient: PointFn,
    buffers: Mutex<(Vec<f64>, Vec<f64>)>,
}

impl ExprEvent {
    pub fn new(value: PointFn, gradient: PointFn) -> Self {
        let (n, m) = (gradient.layout.len(), gradient.tape.len_outputs());
        ExprEvent {
            value,
            gradient,
            buffers: Mutex::new((vec![0.0; n], vec![0.0; m])),
        }
    }

    fn run(&self, t: f64, y: &[f64], p: &[f64], mut each: impl FnMut(Slot, f64)) -> f64 {
        let mut guard = match self.buffers.lock() {
            Ok(g) => g,
            Err(e) => e.into_inner(),
        };
        let (inp, out) = &mut *guard;
        self.gradient.fill(t, y, &[], Some(p), &[], inp);
        self.gradient.tape.eval(inp, out);
        for (i, &slot) in self.gradient.grad_slots.iter().enumerate() {
            each(self.gradient.layout.slot(slot), out[i + 1]);
        }
        out[0]
    }
}

impl EventFunction for ExprEvent {
    fn value(&self, t: f64, y: &[f64], p: &[f64]) -> f64 {
        let mut guard = match self.buffers.lock() {
            Ok(g) => g,
            Err(e) => e.into_inner(),
        };
        let (inp, _) = &mut *guard;
        self.value.fill(t, y, &[], Some(p), &[], inp);
        self.value.tape.eval1(inp)
    }

    fn gradient(&self, t: f64, y: &[f64], p: &[f64], grad: &mut [f64]) -> f64 {
        grad.fill(0.0);
        let mut dt = 0.0;
        self.run(t, y, p, |s, g| match s {
            Slot::T => dt += g,
            Slot::Y(j) => grad[j] += g,
            _ => {}
        });
        dt
    }

    fn param_gradient(&self, t: f64, y: &[f64], p: &[f64], grad: &mut [f64]) -> bool {
        grad.fill(0.0);
        self.run(t, y, p, |s, g| {
            if let Slot::P(j) = s {
                grad[j] += g
            }
        });
        true
    }
}

/// A junction given by expressions: `y+ = J(t, y-, z)`, with exact Jacobians.
pub struct ExprJunction {
    /// Outputs: `y+` (`out_dim`), then the partials of each output with
    /// respect to `grad_slots`.
    pub map: PointFn,
    pub out_dim: usize,
}

impl Junction for ExprJunction {
    fn output_dim(&self, _input_dim: usize) -> usize {
        self.out_dim
    }

    fn apply(&self, t: f64, y: &[f64], z: &[f64], out: &mut [f64]) {
        let mut inp = vec![0.0; self.map.layout.len()];
        self.map.fill(t, y, z, None, &[], &mut inp);
        let mut all = vec![0.0; self.map.tape.len_outputs()];
        self.map.tape.eval(&inp, &mut all);
        out.copy_from_slice(&all[..self.out_dim]);
    }

    fn jacobian(
        &self,
        t: f64,
        y: &[f64],
        z: &[f64],
        jy: &mut [f64],
        jt: &mut [f64],
        jz: &mut [f64],
    ) {
        let (n_in, k) = (y.len(), z.len());
        let mut inp = vec![0.0; self.map.layout.len()];
        self.map.fill(t, y, z, None, &[], &mut inp);
        let mut all = vec![0.0; self.map.tape.len_outputs()];
        self.map.tape.eval(&inp, &mut all);
        jy.fill(0.0);
        jt.fill(0.0);
        jz.fill(0.0);
        let g = self.map.grad_slots.len();
        for row in 0..self.out_dim {
            for (i, &slot) in self.map.grad_slots.iter().enumerate() {
                let v = all[self.out_dim + row * g + i];
                match self.map.layout.slot(slot) {
                    Slot::T => jt[row] += v,
                    Slot::Y(j) => jy[row * n_in + j] += v,
                    Slot::Unknown(j) => jz[row * k + j] += v,
                    Slot::P(j) => {
                        for &(ps, zj) in &self.map.params.unknowns {
                            if ps == j {
                                jz[row * k + zj] += v;
                            }
                        }
                    }
                    Slot::Setting(_) | Slot::H => {}
                }
            }
        }
    }
}
