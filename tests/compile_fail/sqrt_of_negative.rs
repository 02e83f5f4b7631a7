use costate_macros::hamiltonian;

hamiltonian! {
    model Bad = "bad";
    independent t;
    state x -> lam_x;
    let c = 2 * sqrt(-1);
    hamiltonian = lam_x * c * x;
}

fn main() {}
