use costate_macros::hamiltonian;

hamiltonian! {
    model Bad = "bad";
    independent t;
    state x;
    hamiltonian = x;
}

fn main() {}
