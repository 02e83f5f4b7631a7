use costate_macros::hamiltonian;

hamiltonian! {
    model Bad = "bad";
    independent t;
    param thrust;
    state x -> lam_x;
    hamiltonian = lam_x * thrsut;
}

fn main() {}
