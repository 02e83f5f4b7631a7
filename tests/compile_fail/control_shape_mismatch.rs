use costate_macros::hamiltonian;

hamiltonian! {
    model Bad = "bad";
    independent t;
    state v: vec3 -> lambda;
    control f: vec3 = norm(lambda);
    hamiltonian = dot(lambda, f * v);
}

fn main() {}
