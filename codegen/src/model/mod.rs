//! Model-level derivation and emission: from a model specification (built by the
//! `hamiltonian!` parser) to canonical equations, closed-loop Jacobian, function
//! gradients, generated checks and audit text.
