use costate_macros::hamiltonian;

hamiltonian! {
    model Bad = "bad";
    independent t;
    state r: vec3 -> mu;
    hamiltonian = mu[3] * r[0];
}

fn main() {}
