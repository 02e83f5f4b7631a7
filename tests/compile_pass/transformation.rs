//! A model declared as a transformation of another: the velocity as the
//! independent variable of a constant-acceleration motion (ds/dt = a).

use costate_macros::hamiltonian;
use costate_runtime::transformation::{map_backward, map_forward};
use costate_runtime::Model;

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
        state t -> lam_t, x -> lam_xs;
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
}

fn main() {
    let m = ByVelocity;
    assert_eq!(m.order(), ["t", "x", "lam_t", "lam_xs"]);
    // dx/ds = v/a, dt/ds = 1/a
    let mut dy = [0.0; 4];
    m.rhs(3.0, &[0.5, 1.0, 0.2, 0.7], &[2.0], &mut dy);
    assert!((dy[0] - 0.5).abs() < 1e-15 && (dy[1] - 1.5).abs() < 1e-15, "{dy:?}");
    let tr = ByVelocityMap;
    let z = [0.5, 1.0, 3.0, 0.7, -0.4];
    let names = ["s", "t", "x", "lam_t", "lam_xs"];
    let image = map_forward(&tr, &z, &[2.0], &names).unwrap();
    assert_eq!(image.z[0], 3.0); // s = v
    let back = map_backward(&tr, &image.z, &image.p, &names).unwrap();
    for (a, b) in back.z.iter().zip(&z) {
        assert!((a - b).abs() < 1e-14, "{back:?}");
    }
    assert!(map_forward(&tr, &z, &[-1.0], &names).unwrap_err().contains("a > 0"));
    let _ = Free.name();
}
