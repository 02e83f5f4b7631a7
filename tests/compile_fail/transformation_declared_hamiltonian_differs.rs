use costate_macros::hamiltonian;

hamiltonian! {
    model Free = "free";
    export source;
    independent t;
    param a;
    state x -> lam_x, v -> lam_v;
    hamiltonian = lam_x * v + lam_v * a;
}

hamiltonian! {
    model ByVelocity = "by_velocity";
    transformation of free {
        independent s = v;
        state t -> lam_t, x -> lam_x2;
        t = t;
        x = x;
        require a > 0;
        inverse {
            t = t;
            x = x;
            v = s;
            require a > 0;
        }
    }
    // The derived form is (lam_x2 s + lam_t)/a: this one halves it.
    hamiltonian = (lam_x2 * s + lam_t) / (2 * a);
}

fn main() {}
