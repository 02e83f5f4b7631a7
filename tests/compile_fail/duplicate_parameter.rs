use costate_macros::hamiltonian;

hamiltonian! {
    model Bad = "bad";
    independent t;
    param gm;
    param gm;
    state x -> lam_x;
    hamiltonian = lam_x * gm;
}

fn main() {}
