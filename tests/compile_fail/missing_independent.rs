use costate_macros::hamiltonian;

hamiltonian! {
    model Bad = "bad";
    state x -> lam_x;
    hamiltonian = lam_x;
}

fn main() {}
