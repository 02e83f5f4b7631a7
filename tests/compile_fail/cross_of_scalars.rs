use costate_macros::hamiltonian;

hamiltonian! {
    model Bad = "bad";
    independent t;
    state x -> lam_x, y -> lam_y;
    let c = cross(x, y);
    hamiltonian = lam_x * c[0] + lam_y;
}

fn main() {}
