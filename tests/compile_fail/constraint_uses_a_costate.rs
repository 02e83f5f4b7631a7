use costate_macros::hamiltonian;

hamiltonian! {
    model Bad = "bad";
    independent t;
    state x -> lam_x;
    control u in -1..1;
    constraint cap = lam_x - 1;
    hamiltonian = lam_x*u;
}

fn main() {}
