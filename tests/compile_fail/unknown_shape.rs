use costate_macros::hamiltonian;

hamiltonian! {
    model Bad = "bad";
    independent t;
    state r: vec2 -> mu;
    hamiltonian = dot(mu, r);
}

fn main() {}
