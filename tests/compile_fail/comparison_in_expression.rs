use costate_macros::hamiltonian;

hamiltonian! {
    model Bad = "bad";
    independent t;
    state x -> lam_x;
    hamiltonian = lam_x * (x < 1);
}

fn main() {}
