use costate_macros::hamiltonian;

hamiltonian! {
    model Bad = "bad";
    independent t;
    state r -> lam_r, v -> r;
    hamiltonian = lam_r * v;
}

fn main() {}
