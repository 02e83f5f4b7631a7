use costate_macros::hamiltonian;

hamiltonian! {
    model Bad = "bad";
    independent t;
    state r -> lam_r, lam_r -> lam_lam;
    hamiltonian = lam_r * r;
}

fn main() {}
