use costate_macros::hamiltonian;

hamiltonian! {
    model Bad = "bad";
    independent t;
    state x -> lam_x;
    control u = lam_x / (1 + u^2);
    hamiltonian = lam_x * u - u^2 / 2;
}

fn main() {}
