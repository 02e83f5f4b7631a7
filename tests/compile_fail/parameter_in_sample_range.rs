use costate_macros::hamiltonian;

hamiltonian! {
    model Bad = "bad";
    independent t;
    param amax;
    state x -> lam_x;
    hamiltonian = lam_x * amax;
    sample x in 0.0..amax;
}

fn main() {}
