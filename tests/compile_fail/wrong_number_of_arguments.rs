use costate_macros::hamiltonian;

hamiltonian! {
    model Bad = "bad";
    independent t;
    state x -> lam_x, y -> lam_y;
    hamiltonian = lam_x * atan2(y) + lam_y;
}

fn main() {}
