use costate_macros::hamiltonian;

hamiltonian! {
    model Bad = "bad";
    independent t;
    state r: vec3 -> mu;
    hamiltonian = dot(mu, r);
    boundary position = r;
}

fn main() {}
