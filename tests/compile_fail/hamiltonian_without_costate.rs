use costate_macros::hamiltonian;

hamiltonian! {
    model Bad = "bad";
    independent t;
    param k;
    state x -> lam_x;
    let rate = k * x;
    hamiltonian = rate^2 / 2;
}

fn main() {}
