use costate_macros::hamiltonian;

hamiltonian! {
    model Bad = "bad";
    independent t;
    state x -> lam_x, v -> lam_v;
    control u in -1..1;
    constraint cap = x - 1;
    hamiltonian = lam_x*v + lam_v*u;
}

fn main() {}
