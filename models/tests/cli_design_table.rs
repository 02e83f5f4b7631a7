//! The model table of docs/cli.md is a **contract**: `costate eval` addresses
//! variables by these names. Every registered model must also describe itself
//! consistently (its `order` is what its states declare), since `costate eval`
//! reads and prints points through that description.

use costate_models::registry;
use costate_runtime::Shape;

const V: Shape = Shape::Vector3;
const S: Shape = Shape::Scalar;

/// (model, independent, [(state, costate, shape)], [parameter or input]) from docs/cli.md.
#[allow(clippy::type_complexity)]
const TABLE: &[(&str, &str, &[(&str, &str, Shape)], &[&str])] = &[
    (
        "polar_mass",
        "t",
        &[
            ("r", "lam_r", S),
            ("theta", "lam_theta", S),
            ("u", "lam_u", S),
            ("v", "lam_v", S),
            ("m", "lam_m", S),
        ],
        &["gm", "thrust", "mdot"],
    ),
    (
        "polar_veubeke",
        "t",
        &[
            ("r", "lam_r", S),
            ("theta", "lam_theta", S),
            ("u_r", "lam_ur", S),
            ("u_theta", "lam_utheta", S),
            ("mu", "lam_mu", S),
        ],
        &["a", "c", "xi"],
    ),
    (
        "orbital_veubeke",
        "phi",
        &[
            ("t", "lam_t", S),
            ("theta", "cap_lam_theta", S),
            ("z", "lam_z", S),
            ("a_orb", "lam_a", S),
            ("b_orb", "lam_b", S),
        ],
        &["a", "c"],
    ),
    (
        "orbital_veubeke_theta",
        "theta",
        &[
            ("t", "lam_t", S),
            ("z", "lam_z", S),
            ("a_orb", "lam_a", S),
            ("b_orb", "lam_b", S),
            ("mu", "lam_mu", S),
        ],
        &["a", "c", "xi"],
    ),
    (
        "launch_singular_planar",
        "t",
        &[("r", "mu", V), ("v", "lambda", V)],
        &["gm", "a", "n"],
    ),
    (
        "launch_regular_planar",
        "t",
        &[("r", "mu", V), ("v", "lambda", V), ("f", "sigma", V)],
        &["gm", "a", "n", "omega_max"],
    ),
    (
        "launch_regular_free",
        "t",
        &[("r", "mu", V), ("v", "lambda", V), ("f", "sigma", V)],
        &["gm", "a", "omega_max"],
    ),
    (
        "launch_singular_free",
        "t",
        &[("r", "mu", V), ("v", "lambda", V)],
        &["gm", "a"],
    ),
    (
        "space_tug",
        "t",
        &[
            ("v", "lambda", V),
            ("r", "mu", V),
            ("m", "sigma", S),
            ("tau", "rho", S),
        ],
        &["gm", "c", "beta", "u"],
    ),
];

fn slot_names(name: &str, shape: Shape) -> Vec<String> {
    match shape {
        Shape::Scalar => vec![name.to_string()],
        Shape::Vector3 => (0..3).map(|k| format!("{name}[{k}]")).collect(),
    }
}

#[test]
fn every_model_of_the_design_table_is_registered_with_its_names() {
    for (name, independent, states, params) in TABLE {
        let model = registry::find(name).unwrap_or_else(|| panic!("{name} is not registered"));
        assert_eq!(model.name(), *name);
        assert_eq!(
            model.independent(),
            *independent,
            "{name}: independent variable"
        );
        let got: Vec<(&str, &str, Shape)> = model
            .states()
            .iter()
            .map(|s| (s.name, s.costate, s.shape))
            .collect();
        assert_eq!(got, states.to_vec(), "{name}: states (costates)");
        let mut got: Vec<&str> = model.parameters().iter().map(|p| p.name).collect();
        let mut want = params.to_vec();
        got.sort_unstable();
        want.sort_unstable();
        assert_eq!(got, want, "{name}: parameters and inputs");
        if params.contains(&"n") {
            let n = model.parameters().iter().find(|p| p.name == "n").unwrap();
            assert_eq!(n.shape, Shape::Vector3, "{name}: n is a unit vector");
        }
    }
}

#[test]
fn every_registered_model_describes_its_layout_consistently() {
    let models = registry::models();
    assert!(models.len() >= TABLE.len());
    for model in models {
        let name = model.name();
        let mut order: Vec<String> = Vec::new();
        for s in model.states() {
            order.extend(slot_names(s.name, s.shape));
        }
        for s in model.states() {
            order.extend(slot_names(s.costate, s.shape));
        }
        assert_eq!(model.order(), order.as_slice(), "{name}: order");
        assert_eq!(model.dim(), order.len(), "{name}: dim");
        let n_params: usize = model.parameters().iter().map(|p| p.shape.len()).sum();
        assert_eq!(model.n_params(), n_params, "{name}: parameter slots");
        for p in model.parameters() {
            let slot = model
                .param_slot(p.name)
                .expect("every parameter has a slot");
            let first = &model.param_order()[slot];
            let want = slot_names(p.name, p.shape).remove(0);
            assert_eq!(
                *first, want,
                "{name}: param_order at the slot of {}",
                p.name
            );
        }
        assert_eq!(
            registry::models()
                .iter()
                .filter(|m| m.name() == name)
                .count(),
            1,
            "{name} registered once"
        );
    }
}
