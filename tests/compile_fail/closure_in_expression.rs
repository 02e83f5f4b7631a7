use costate_macros::hamiltonian;

hamiltonian! {
    model Bad = "bad";
    independent t;
    state x -> lam_x;
    hamiltonian = lam_x * |y| y * 2;
}

fn main() {}
