use costate_macros::hamiltonian;

hamiltonian! {
    model Bad = "bad";
    independent t;
    state m -> lam_m;
    hamiltonian = lam_m * m[0];
}

fn main() {}
