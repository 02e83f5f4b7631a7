use costate_macros::hamiltonian;

hamiltonian! {
    model Bad = "bad";
    independent t;
    state m -> lam_m;
    hamiltonian = lam_m * log(m);
}

fn main() {}
