use costate_macros::hamiltonian;

hamiltonian! {
    model Bad = "bad";
    independent t;
    state x -> lam_x;
    control u in 0..1;
    hamiltonian = lam_x*u^2;
}

fn main() {}
