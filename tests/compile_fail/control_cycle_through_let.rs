use costate_macros::hamiltonian;

hamiltonian! {
    model Bad = "bad";
    independent t;
    state x -> lam_x;
    let q = lam_x * u;
    control u = sqrt(q);
    hamiltonian = lam_x * u;
}

fn main() {}
