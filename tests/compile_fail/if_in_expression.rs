use costate_macros::hamiltonian;

hamiltonian! {
    model Bad = "bad";
    independent t;
    state x -> lam_x;
    hamiltonian = lam_x * if x > 0 { x } else { -x };
}

fn main() {}
