use costate_macros::hamiltonian;

hamiltonian! {
    model Bad = "bad";
    independent t;
    state r -> r;
    hamiltonian = r;
}

fn main() {}
