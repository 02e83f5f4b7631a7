//! The traits that generated models implement and the solver consumes.
//!
//! This module is the meeting point of the project: `costate-codegen` emits
//! `impl Model for ...` and `impl DualModel for ...` blocks (by path, without a
//! crate dependency), and everything else in the runtime is written against
//! these traits only. Nothing here knows how a model was produced, so a model
//! written by hand is just as welcome (the runtime's own tests use some).
//!
//! # Layout of the combined vector `y`
//!
//! `y` holds every scalar of the states, in declaration order, followed by
//! every scalar of the costates in the same order (so `y.len() == 2 * n_states`).
//! A 3-vector state `r` occupies three consecutive slots `r[0], r[1], r[2]`.
//! [`Model::order`] lists the slot names exactly as `costate eval` prints them.
//!
//! # Layout of the parameter vector `p`
//!
//! `p` holds every scalar of the declared parameters, then every scalar of the
//! declared time-dependent inputs (such as the thrust acceleration `a(t)` of a
//! staged vehicle). The runtime writes the input slots before each evaluation;
//! the model treats them as constants at that instant.

use num_dual::DualNum;

/// Whether a declared quantity is a scalar or a 3-vector.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shape {
    Scalar,
    Vector3,
}

impl Shape {
    /// Number of scalar slots the quantity occupies.
    pub const fn len(self) -> usize {
        match self {
            Shape::Scalar => 1,
            Shape::Vector3 => 3,
        }
    }

    /// Always false; present so that `len` reads naturally to clippy.
    pub const fn is_empty(self) -> bool {
        false
    }
}

/// A state and the name of its costate (adjoint) variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StateInfo {
    pub name: &'static str,
    pub costate: &'static str,
    pub shape: Shape,
}

/// Whether a parameter is constant along an arc or supplied as a function of the
/// independent variable by the runtime.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ParamKind {
    Constant,
    Input,
}

/// A declared parameter or time-dependent input.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ParamInfo {
    pub name: &'static str,
    pub shape: Shape,
    pub kind: ParamKind,
}

/// A declared control (a quantity given by a control law of the model).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ControlInfo {
    pub name: &'static str,
    pub shape: Shape,
}

/// What a declared scalar function of (independent, y, p) is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FunctionKind {
    /// A terminal or initial condition (orbit radius, inclination, energy, ...).
    Boundary,
    /// A switching function whose zeros are arc boundaries (throttle, relight, ...).
    Switching,
}

/// A declared boundary or switching function.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FunctionInfo {
    pub name: &'static str,
    pub kind: FunctionKind,
}

/// A closed-loop canonical system `y' = F(t, y, p)` derived from a Hamiltonian.
///
/// Every method that writes into a slice writes all of it and allocates nothing;
/// slice lengths are the caller's responsibility (`dim()`, `n_params()`, ...) and
/// are checked only by debug assertions, since these calls sit in the innermost
/// integration loop.
pub trait Model: Send + Sync {
    /// The model's registered name (for example `launch_singular_free`).
    fn name(&self) -> &'static str;
    /// One-paragraph description, from the model's doc comment.
    fn description(&self) -> &'static str {
        ""
    }
    /// Name of the independent variable (`t`, `phi`, ...).
    fn independent(&self) -> &'static str;
    /// Declared states, in order, with their costates.
    fn states(&self) -> &'static [StateInfo];
    /// Declared parameters and inputs, in order (constants and inputs interleaved
    /// as declared; `p` holds constants first, then inputs, see the module docs).
    fn parameters(&self) -> &'static [ParamInfo];
    /// Declared controls, in order.
    fn controls(&self) -> &'static [ControlInfo];
    /// Declared boundary and switching functions, in order.
    fn functions(&self) -> &'static [FunctionInfo];
    /// Names of the scalar slots of `y`: states first, then costates (`r[0]`, `m`, `mu[2]`, ...).
    fn order(&self) -> &'static [&'static str];
    /// Names of the scalar slots of `p`.
    fn param_order(&self) -> &'static [&'static str];

    /// Length of `y` (twice the number of state scalars).
    fn dim(&self) -> usize {
        self.order().len()
    }
    /// Number of state scalars (the first half of `y`).
    fn n_states(&self) -> usize {
        self.dim() / 2
    }
    /// Length of `p`.
    fn n_params(&self) -> usize {
        self.param_order().len()
    }
    /// Number of control scalars.
    fn n_controls(&self) -> usize {
        self.controls().iter().map(|c| c.shape.len()).sum()
    }

    /// Closed-loop right-hand side: `dy = [dH/dlambda; -dH/dx]` with the control law substituted.
    fn rhs(&self, t: f64, y: &[f64], p: &[f64], dy: &mut [f64]);
    /// Jacobian `d rhs / d y` of the closed-loop system, row-major, `dim * dim`.
    fn jacobian(&self, t: f64, y: &[f64], p: &[f64], jac: &mut [f64]);
    /// Right-hand side and Jacobian together (generated code shares temporaries).
    fn rhs_and_jacobian(&self, t: f64, y: &[f64], p: &[f64], dy: &mut [f64], jac: &mut [f64]) {
        self.rhs(t, y, p, dy);
        self.jacobian(t, y, p, jac);
    }
    /// The structurally nonzero entries of the Jacobian, as `(row, column)`
    /// pairs in the order [`Model::rhs_and_jacobian_sparse`] writes their
    /// values (generated models: row by row, every entry that is not the
    /// literal zero). `None` (the default): dense, all `dim * dim` entries
    /// row-major.
    fn jacobian_pattern(&self) -> Option<&'static [(u32, u32)]> {
        None
    }
    /// Number of values [`Model::rhs_and_jacobian_sparse`] writes.
    fn jacobian_nnz(&self) -> usize {
        self.jacobian_pattern()
            .map_or(self.dim() * self.dim(), |p| p.len())
    }
    /// Right-hand side and the Jacobian's structurally nonzero entries in
    /// one call: `values[k]` is `J[pattern[k].0][pattern[k].1]`
    /// ([`Model::jacobian_pattern`]), `jacobian_nnz` scalars. Generated
    /// models compute both in one straight-line program and write nothing
    /// else (no zero fill); the default is [`Model::rhs_and_jacobian`]
    /// (dense, row-major).
    fn rhs_and_jacobian_sparse(
        &self,
        t: f64,
        y: &[f64],
        p: &[f64],
        dy: &mut [f64],
        values: &mut [f64],
    ) {
        self.rhs_and_jacobian(t, y, p, dy, values);
    }
    /// [`Model::rhs_and_jacobian_sparse`] at four points at once, one per
    /// lane of [`F64x4`](crate::lanes::F64x4): `y[i].0[l]` is `y_i` of point
    /// `l` (`dim` entries), `dy` likewise, `values[k].0[l]` entry `k` of the
    /// pattern at point `l` (`jacobian_nnz` entries); `t` and `p` are shared.
    /// Generated models evaluate the four points in one straight-line
    /// program over the lanes (vector arithmetic) when the model uses only
    /// operations that act lane by lane (no `min`, `max`, `sign`, `atan2`, or
    /// powers with a variable exponent), and make four scalar calls through
    /// stack buffers otherwise. The default makes four scalar calls and
    /// allocates its scratch per call (a fallback for hand-written models,
    /// not a hot path).
    fn rhs_and_jacobian_sparse_x4(
        &self,
        t: f64,
        y: &[crate::lanes::F64x4],
        p: &[f64],
        dy: &mut [crate::lanes::F64x4],
        values: &mut [crate::lanes::F64x4],
    ) {
        let (dim, nnz) = (self.dim(), self.jacobian_nnz());
        let (mut yl, mut dyl, mut vl) = (vec![0.0; dim], vec![0.0; dim], vec![0.0; nnz]);
        for lane in 0..4 {
            for (a, b) in yl.iter_mut().zip(y) {
                *a = b.0[lane];
            }
            self.rhs_and_jacobian_sparse(t, &yl, p, &mut dyl, &mut vl);
            for (a, b) in dy.iter_mut().zip(&dyl) {
                a.0[lane] = *b;
            }
            for (a, b) in values.iter_mut().zip(&vl) {
                a.0[lane] = *b;
            }
        }
    }
    /// [`Model::rhs`] at four points at once, one per lane of
    /// [`F64x4`](crate::lanes::F64x4), each at its own time `t.0[l]`
    /// (four trajectories of [`Vern9x4`](crate::integrate::Vern9x4)); `p`
    /// is shared. Generated models evaluate the four points in one
    /// straight-line program over the lanes when every operation acts lane
    /// by lane (as [`Model::rhs_and_jacobian_sparse_x4`]), and make four
    /// scalar calls through stack buffers otherwise. The default makes four
    /// scalar calls (through stack buffers up to 32 equations, allocating
    /// above).
    fn rhs_x4(
        &self,
        t: crate::lanes::F64x4,
        y: &[crate::lanes::F64x4],
        p: &[f64],
        dy: &mut [crate::lanes::F64x4],
    ) {
        const STACK: usize = 32;
        let dim = self.dim();
        let (mut ys, mut dys) = ([0.0; STACK], [0.0; STACK]);
        let (mut yh, mut dyh) = (Vec::new(), Vec::new());
        let (yl, dyl): (&mut [f64], &mut [f64]) = if dim <= STACK {
            (&mut ys[..dim], &mut dys[..dim])
        } else {
            yh.resize(dim, 0.0);
            dyh.resize(dim, 0.0);
            (&mut yh, &mut dyh)
        };
        for lane in 0..4 {
            for (a, b) in yl.iter_mut().zip(y) {
                *a = b.0[lane];
            }
            self.rhs(t.0[lane], yl, p, dyl);
            for (a, b) in dy.iter_mut().zip(dyl.iter()) {
                a.0[lane] = *b;
            }
        }
    }
    /// Jacobian `d rhs / d p`, row-major, `dim * n_params` (for parameter unknowns).
    fn param_jacobian(&self, t: f64, y: &[f64], p: &[f64], jac: &mut [f64]);
    /// Value of the Hamiltonian with the control law substituted.
    fn hamiltonian(&self, t: f64, y: &[f64], p: &[f64]) -> f64;
    /// Values of the controls given by the control laws, `n_controls` scalars.
    fn control_values(&self, t: f64, y: &[f64], p: &[f64], u: &mut [f64]);
    /// Value of declared function `k` (index into [`Model::functions`]).
    fn function(&self, k: usize, t: f64, y: &[f64], p: &[f64]) -> f64;
    /// Gradient of declared function `k` with respect to `y` (written into `grad`,
    /// `dim` scalars); returns its partial derivative with respect to the
    /// independent variable.
    fn function_gradient(&self, k: usize, t: f64, y: &[f64], p: &[f64], grad: &mut [f64]) -> f64;
    /// Gradient of declared function `k` with respect to `p` (written into
    /// `grad`, `n_params` scalars), for event surfaces that move with a
    /// parameter unknown. Returns whether the model provides it: the default
    /// writes nothing and returns `false`, and callers then difference
    /// [`Model::function`] instead. Generated models return the exact gradient.
    fn function_param_gradient(
        &self,
        _k: usize,
        _t: f64,
        _y: &[f64],
        _p: &[f64],
        _grad: &mut [f64],
    ) -> bool {
        false
    }

    /// The derived equations as plain text (state and costate equations, Jacobian,
    /// CSE temporaries named before use, operation counts), for an audit against a
    /// paper. Generated models return the text produced at macro-expansion time.
    fn audit_text(&self) -> Option<&'static str> {
        None
    }
    /// The same derived equations as LaTeX.
    fn audit_latex(&self) -> Option<&'static str> {
        None
    }
    /// Where the model is meant to be evaluated: `(scalar name, low, high)`
    /// for the scalars whose range the model declares (`sample` lines of the
    /// DSL, and the defaults used by the generated checks). Tools that sample
    /// a model (`costate verify`) read it; hand-written models may leave it
    /// empty.
    fn sample_ranges(&self) -> &'static [(&'static str, f64, f64)] {
        &[]
    }

    /// Index of a declared function by name.
    fn function_index(&self, name: &str) -> Option<usize> {
        self.functions().iter().position(|f| f.name == name)
    }
    /// Index of the first slot of state or costate `name` in `y`.
    fn slot(&self, name: &str) -> Option<usize> {
        let mut offset = 0;
        let n = self.n_states();
        for s in self.states() {
            if s.name == name {
                return Some(offset);
            }
            if s.costate == name {
                return Some(n + offset);
            }
            offset += s.shape.len();
        }
        None
    }
    /// Index of the first slot of parameter or input `name` in `p`.
    fn param_slot(&self, name: &str) -> Option<usize> {
        let mut offset = 0;
        for kind in [ParamKind::Constant, ParamKind::Input] {
            for q in self.parameters().iter().filter(|q| q.kind == kind) {
                if q.name == name {
                    return Some(offset);
                }
                offset += q.shape.len();
            }
        }
        None
    }

    /// Right-hand side (into `dy`) and the Jacobian applied to `cols`
    /// directions: `ds_c = J(t, y, p) s_c` with `s` and `ds` holding
    /// `dim * cols` scalars column by column (the variational equations
    /// `S' = J S`). `jac` (`dim * dim`) is scratch and holds nothing useful
    /// afterwards. The default forms the dense Jacobian with
    /// [`Model::rhs_and_jacobian`] and multiplies; generated models multiply
    /// by the structurally nonzero entries only and leave `jac` untouched.
    #[allow(clippy::too_many_arguments)]
    fn jacobian_times(
        &self,
        t: f64,
        y: &[f64],
        p: &[f64],
        s: &[f64],
        cols: usize,
        dy: &mut [f64],
        ds: &mut [f64],
        jac: &mut [f64],
    ) {
        let dim = y.len();
        self.rhs_and_jacobian(t, y, p, dy, jac);
        let (s, ds) = (&s[..dim * cols], &mut ds[..dim * cols]);
        for (sc, dsc) in s.chunks_exact(dim).zip(ds.chunks_exact_mut(dim)) {
            for (row, d) in jac.chunks_exact(dim).zip(dsc.iter_mut()) {
                // Four partial sums: a sequential sum fixes the order of the
                // additions, so it cannot be vectorized.
                let mut acc = [0.0_f64; 4];
                let (rows4, sc4) = (row.chunks_exact(4), sc.chunks_exact(4));
                let (row_tail, sc_tail) = (rows4.remainder(), sc4.remainder());
                for (a, b) in rows4.zip(sc4) {
                    for k in 0..4 {
                        acc[k] += a[k] * b[k];
                    }
                }
                let tail: f64 = row_tail.iter().zip(sc_tail).map(|(a, b)| a * b).sum();
                *d = (acc[0] + acc[1]) + (acc[2] + acc[3]) + tail;
            }
        }
    }
}

/// The same model evaluated with any dual-number type: what the generated checks
/// differentiate. Not object-safe (generic methods), hence separate from [`Model`].
pub trait DualModel: Model {
    /// Closed-loop right-hand side over dual numbers.
    fn rhs_dual<D: DualNum<Primitive = f64> + Copy>(&self, t: D, y: &[D], p: &[D], dy: &mut [D]);
    /// Hamiltonian with the controls given explicitly (held fixed), not by their law.
    /// `rhs` must equal the symplectic gradient of this at `u = control_values(...)`.
    fn hamiltonian_open_loop_dual<D: DualNum<Primitive = f64> + Copy>(
        &self,
        t: D,
        y: &[D],
        p: &[D],
        u: &[D],
    ) -> D;
    /// Hamiltonian with the control law substituted, over dual numbers.
    fn hamiltonian_dual<D: DualNum<Primitive = f64> + Copy>(&self, t: D, y: &[D], p: &[D]) -> D;
    /// Declared function `k` over dual numbers.
    fn function_dual<D: DualNum<Primitive = f64> + Copy>(
        &self,
        k: usize,
        t: D,
        y: &[D],
        p: &[D],
    ) -> D;
}
