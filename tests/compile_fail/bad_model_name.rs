use costate_macros::hamiltonian;

hamiltonian! {
    model Bad = "Bad Model";
    independent t;
    state x -> lam_x;
    hamiltonian = lam_x;
}

fn main() {}
