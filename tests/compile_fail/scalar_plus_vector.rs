use costate_macros::hamiltonian;

hamiltonian! {
    model Bad = "bad";
    independent t;
    state r: vec3 -> mu, m -> lam_m;
    hamiltonian = dot(mu, r + m) + lam_m;
}

fn main() {}
