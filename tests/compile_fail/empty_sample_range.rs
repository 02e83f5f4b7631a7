use costate_macros::hamiltonian;

hamiltonian! {
    model Bad = "bad";
    independent t;
    state x -> lam_x;
    hamiltonian = lam_x * x;
    sample x in 2.0..1.0;
}

fn main() {}
