use costate_macros::hamiltonian;

hamiltonian! {
    model Bad = "bad";
    independent t;
    state x -> lam_x;
    control u = lam_x;
    hamiltonian = lam_x * u;
    sample u in 0.0..1.0;
}

fn main() {}
