use costate_macros::hamiltonian;

hamiltonian! {
    model Particle = "particle";
    export source;
    independent t;
    state x -> lam_x;
    hamiltonian = lam_x^2 / 2;
}

// With s = x, lam_x = p_s and K = p_s^2/2 + lam_t is not affine in p_s.
hamiltonian! {
    model ByPosition = "by_position";
    transformation of particle {
        independent s = x;
        state t -> lam_t;
        t = t;
        inverse {
            t = t;
            x = s;
        }
    }
}

fn main() {}
