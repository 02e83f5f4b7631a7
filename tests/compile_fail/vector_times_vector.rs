use costate_macros::hamiltonian;

hamiltonian! {
    model Bad = "bad";
    independent t;
    state r: vec3 -> mu, v: vec3 -> lambda;
    hamiltonian = mu * v + dot(lambda, r);
}

fn main() {}
