//! `costate-macros`: the `hamiltonian!` proc-macro.
