use costate_macros::hamiltonian;

hamiltonian! {
    model Bad = "bad";
    independent t;
    state r: vec3 -> mu;
    hamiltonian = dot(mu, [r[0], r[1]]);
}

fn main() {}
