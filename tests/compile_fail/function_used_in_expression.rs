use costate_macros::hamiltonian;

hamiltonian! {
    model Bad = "bad";
    independent t;
    state x -> lam_x;
    boundary target = x - 1;
    hamiltonian = lam_x * target;
}

fn main() {}
