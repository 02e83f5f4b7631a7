use costate_macros::hamiltonian;

hamiltonian! {
    model Bad = "bad";
    independent t;
    input a;
    state x -> lam_x;
    hamiltonian = lam_x * a;
    sample x in 0.5..a;
}

fn main() {}
