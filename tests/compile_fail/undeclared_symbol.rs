use costate_macros::hamiltonian;

hamiltonian! {
    /// The Hamiltonian uses `w`, which is never declared.
    model Bad = "bad";
    independent t;
    state x -> lam_x;
    hamiltonian = lam_x * w;
}

fn main() {}
