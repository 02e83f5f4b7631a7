use costate_macros::hamiltonian;

hamiltonian! {
    model Bad = "bad";
    independent t;
    state x -> lam_x;
    constraint cap = x - 1;
    hamiltonian = lam_x*x;
}

fn main() {}
