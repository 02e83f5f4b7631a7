//! Acceptance tests of the `max-radius` mission (Bryson & Ho §2.5).

#[path = "../../runtime/tests/common/polar_mass_hand.rs"]
mod polar_mass_hand;

use costate_models::missions::{self, Mission};
use costate_runtime::newton::System;
use costate_runtime::shooting::PartialsMode;
use costate_runtime::Model;

/// Written by hand from the Hamiltonian (runtime test fixture), to check the generated model.
static HAND: polar_mass_hand::PolarMassHand = polar_mass_hand::PolarMassHand;

/// The shipped declaration (`models/missions/max-radius.toml`).
fn mission() -> Mission {
    missions::load("max-radius").expect("max-radius loads")
}

/// Bryson and Ho (section 2.5) give r(tf) = 1.525 (three decimals printed).
const R_TF_PUBLISHED: f64 = 1.525;

#[test]
fn converges_from_the_generic_guess_to_the_published_radius() {
    let m = mission();
    let (outcome, table) = m.solve().unwrap();
    assert!(outcome.converged, "{}", outcome.report);
    assert!(outcome.residual_norm < 1e-10, "{}", outcome.residual_norm);
    let r_tf = outcome.figure("r_tf").unwrap();
    assert!((r_tf - R_TF_PUBLISHED).abs() < 5e-4, "r(tf) = {r_tf}");
    // The terminal orbit is circular and the mass is what the burn leaves.
    assert!(outcome.figure("u_tf").unwrap().abs() < 1e-10);
    assert!((outcome.figure("v_tf").unwrap() - (1.0 / r_tf).sqrt()).abs() < 1e-10);
    assert!((outcome.figure("m_tf").unwrap() - (1.0 - 0.0749 * 3.32)).abs() < 1e-10);
    let table = table.unwrap();
    assert_eq!(table.rows[0][0], 0.0);
    // Bryson and Ho's steering: the thrust starts outward of the horizontal,
    // turns continuously through the radial and the backward directions, and
    // ends pointing inward and forward (between 270 and 360 degrees).
    let phi = table.column("thrust_angle_deg").unwrap();
    assert!(phi[0] > 0.0 && phi[0] < 90.0, "{}", phi[0]);
    let last = *phi.last().unwrap();
    assert!(last > 270.0 && last < 360.0, "{last}");
    assert!(
        phi.windows(2).all(|w| w[1] > w[0] - 1e-9),
        "the angle only increases"
    );
    assert!((table.rows.last().unwrap()[0] - 3.32).abs() < 1e-12);
    assert!(outcome.report.contains("converged"));
}

#[test]
fn hamiltonian_is_constant_along_the_converged_trajectory() {
    let (outcome, table) = mission().solve().unwrap();
    assert!(outcome.converged);
    let h = table.unwrap().column("hamiltonian").unwrap();
    assert!(h.len() > 50, "{} samples", h.len());
    let drift = h.iter().fold(0.0f64, |a, v| a.max((v - h[0]).abs()));
    assert!(drift < 1e-10, "H drift {drift:e} (H = {})", h[0]);
    assert!(h[0].abs() > 1e-3, "H should be a nontrivial constant");
    assert!(outcome.figure("hamiltonian_drift").unwrap() < 1e-10);
}

/// The conditions the declaration's derivation replaces, as they were derived
/// by hand (multipliers eliminated): `u = 0`, `v = sqrt(gm/r)`,
/// `lam_r - 1 - lam_v sqrt(gm)/(2 r^1.5) = 0`, `lam_theta = 0`, `lam_m = 0`
/// at tf. The derived system's solution satisfies them to 1e-10, so it is
/// the solution of the hand-written mission.
#[test]
fn the_derived_conditions_reproduce_the_hand_derived_ones() {
    let m = mission();
    let sol = m.solve_full().unwrap();
    assert!(sol.outcome.converged);
    let plan = m.mission.plan().unwrap();
    let traj = plan
        .system(PartialsMode::Integrated)
        .problem
        .shoot(&sol.z, false)
        .unwrap();
    let y = &traj.last().y;
    let (r, u, v, lr, lt, lv, lm) = (y[0], y[2], y[3], y[5], y[6], y[8], y[9]);
    let hand = [
        u,
        v - (1.0 / r).sqrt(),
        lr - 1.0 - lv / (2.0 * r.powf(1.5)),
        lt,
        lm,
    ];
    for (i, c) in hand.iter().enumerate() {
        assert!(c.abs() < 1e-10, "hand condition {i} = {c:e}");
    }
    // The multipliers are the eliminated ones: nu_u = lam_u(tf), nu_circular = lam_v(tf).
    let nu = |n: &str| {
        sol.outcome
            .multipliers
            .iter()
            .find(|(k, _)| k == n)
            .unwrap()
            .1
    };
    assert!((nu("nu_u") - y[7]).abs() < 1e-10);
    assert!((nu("nu_circular") - lv).abs() < 1e-10);
    // Bryson and Ho's r(tf) to the digits the previous hand-written mission
    // printed (1.5252777006, converged to 4e-15).
    assert!((sol.outcome.figure("r_tf").unwrap() - 1.5252777006).abs() < 1e-9);
}

#[test]
fn tf_4_converges_by_continuation_from_the_declared_start() {
    let mut m = mission();
    m.set("tf", 4.0).unwrap();
    m.options.table = false;
    let (o, _) = m.solve().unwrap();
    assert!(o.converged, "{:?}", o.error);
    let (setting, path) = o.continuation.clone().expect("it continued");
    assert_eq!(setting, "tf");
    assert_eq!(path[0].value, 3.32);
    assert_eq!(path.last().unwrap().value, 4.0);
    assert!(
        o.to_json()["continuation"]["path"]
            .as_array()
            .unwrap()
            .len()
            >= 2
    );
    // Without continuation the same problem fails from the generic guess.
    let mut direct = m.clone();
    direct.options.auto_continue = false;
    let (d, _) = direct.solve().unwrap();
    assert!(!d.converged);
    // A longer burn reaches a larger orbit.
    assert!(o.figure("r_tf").unwrap() > 1.6);
}

/// splitmix64: a fixed-seed generator, so the 20 guesses are the same on every run.
struct SplitMix(u64);
impl SplitMix {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[test]
fn twenty_guesses_perturbed_by_up_to_twenty_percent_mostly_converge() {
    let base = mission().solve_full().unwrap();
    let (outcome, z) = (base.outcome, base.z);
    assert!(outcome.converged);
    let mut rng = SplitMix(20261213);
    let mut converged = 0;
    let mut r_values = Vec::new();
    for _ in 0..20 {
        let mut m = mission();
        m.options.table = false;
        let sets: Vec<(String, f64)> = outcome
            .unknowns
            .iter()
            .zip(&z)
            .map(|((n, _), zi)| (n.clone(), zi * (1.0 + 0.2 * (2.0 * rng.next() - 1.0))))
            .collect();
        m.set_all(&sets).unwrap();
        let (o, _) = m.solve().unwrap();
        if o.converged {
            converged += 1;
            r_values.push(o.figure("r_tf").unwrap());
        }
    }
    assert!(converged >= 18, "{converged} of 20 converged");
    let r0 = outcome.figure("r_tf").unwrap();
    for r in r_values {
        assert!(
            (r - r0).abs() < 1e-9,
            "converged to a different solution: {r} vs {r0}"
        );
    }
}

#[test]
fn integrated_partials_match_central_differences_of_whole_trajectories() {
    let m = mission();
    let z_star = m.solve_full().unwrap().z;
    let plan = m.mission.plan().unwrap();
    let k = plan.unknowns.len();
    let mut guess = z_star.clone();
    guess[..plan.n_declared].copy_from_slice(&plan.guess);
    plan.start_multipliers(&mut guess);
    for z in [guess, z_star] {
        let mut sys = plan.system(PartialsMode::Integrated);
        let mut r = vec![0.0; k];
        let mut ji = vec![0.0; k * k];
        sys.evaluate(&z, &mut r, Some(&mut ji)).unwrap();
        let mut jd = vec![0.0; k * k];
        sys.jacobian_by_differences(&z, 1e-5, &mut jd).unwrap();
        let size = ji.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        for i in 0..k * k {
            // Six significant digits relative to the Jacobian's size.
            assert!(
                (ji[i] - jd[i]).abs() < 1e-6 * size,
                "entry {i}: {} vs {}",
                ji[i],
                jd[i]
            );
        }
    }
}

#[test]
fn central_difference_partials_also_converge_here() {
    let mut m = mission();
    m.options.table = false;
    let a = m.solve().unwrap().0;
    m.set_partials(PartialsMode::CentralDifference {
        relative_step: 1e-6,
    });
    let b = m.solve().unwrap().0;
    assert!(a.converged && b.converged, "{}\n{}", a.report, b.report);
    assert!((a.figure("r_tf").unwrap() - b.figure("r_tf").unwrap()).abs() < 1e-9);
}

#[test]
fn json_has_the_contract_shape() {
    let (outcome, _) = mission().solve().unwrap();
    let j = outcome.to_json();
    assert_eq!(j["mission"], "max-radius");
    assert_eq!(j["converged"], true);
    assert!(j["iterations"].as_u64().unwrap() >= 1);
    assert!(j["residual_norm"].as_f64().unwrap() < 1e-10);
    for n in ["lam_r0", "lam_u0", "lam_v0", "lam_m0"] {
        assert!(j["unknowns"][n].is_number(), "{n}");
    }
    assert!((j["figures"]["r_tf"].as_f64().unwrap() - R_TF_PUBLISHED).abs() < 5e-4);
    assert!(j.get("error").is_none());
}

#[test]
fn a_failed_iteration_is_an_unconverged_outcome_with_a_reason() {
    let mut m = mission();
    m.options.newton.max_iterations = 2;
    m.options.auto_continue = false;
    let (o, _) = m.solve().unwrap();
    assert!(!o.converged);
    let j = o.to_json();
    assert_eq!(j["converged"], false);
    assert!(
        j["error"]
            .as_str()
            .unwrap()
            .contains("no convergence in 2 iterations"),
        "{j}"
    );
    // Zero thrust: the costates do not reach the orbit conditions at all.
    let mut m = mission();
    m.options.auto_continue = false;
    m.set("thrust", 0.0).unwrap();
    let (o, _) = m.solve().unwrap();
    assert!(!o.converged, "{}", o.report);
    assert!(o.error.is_some());
}

#[test]
fn parameters_change_the_answer_and_bad_values_are_refused() {
    let mut m = mission();
    m.set_all(&[("thrust".into(), 0.1), ("tf".into(), 4.0)])
        .unwrap();
    let (o, _) = m.solve().unwrap();
    assert!(o.converged, "{}", o.report);
    let r = o.figure("r_tf").unwrap();
    assert!(r > 1.2 && (r - R_TF_PUBLISHED).abs() > 1e-3, "{r}");

    let mut m = mission();
    assert!(m
        .set("bogus", 1.0)
        .unwrap_err()
        .contains("no setting `bogus`"));
    assert!(m.set("thrust", f64::NAN).is_err());
    assert!(m.set("m0", -1.0).is_err());
    assert!(m.set("tf", 20.0).unwrap_err().contains("mass runs out"));
    assert_eq!(
        m.mission.settings.get("tf"),
        Some(3.32),
        "a refused value leaves the setting unchanged"
    );
    // The whole setting is validated once: the order of the values does not matter.
    let mut a = mission();
    a.set_all(&[("tf".into(), 20.0), ("mdot".into(), 0.0)])
        .unwrap();
    let mut b = mission();
    b.set_all(&[("mdot".into(), 0.0), ("tf".into(), 20.0)])
        .unwrap();
    assert_eq!(a.mission.settings, b.mission.settings);
    assert!(mission()
        .set_all(&[("tf".into(), 4.0), ("tf".into(), 5.0)])
        .unwrap_err()
        .contains("given twice"));
    // Values that could only overflow are refused with the setting's name.
    for name in ["thrust", "gm", "u0", "lam_r0"] {
        let e = mission().set(name, 1e300).unwrap_err();
        assert!(e.contains(&format!("`{name}`")), "{e}");
    }
    assert!(m
        .parameters()
        .iter()
        .any(|p| p.name == "mdot" && p.value == 0.0749));
}

#[test]
fn hand_reference_and_registered_model_agree() {
    // The hand-written model is an independent derivation of the same equations.
    let gen = costate_models::registry::find("polar_mass").expect("polar_mass is registered");
    let y = [1.1, 0.3, 0.05, 0.9, 0.8, -1.2, 0.0, 0.7, 1.3, 0.2];
    let p = [1.0, 0.1405, 0.0749];
    let (mut a, mut b) = (vec![0.0; 10], vec![0.0; 10]);
    HAND.rhs(0.0, &y, &p, &mut a);
    gen.rhs(0.0, &y, &p, &mut b);
    for i in 0..10 {
        assert!((a[i] - b[i]).abs() < 1e-14, "rhs[{i}] {} vs {}", a[i], b[i]);
    }
    let (mut ja, mut jb) = (vec![0.0; 100], vec![0.0; 100]);
    HAND.jacobian(0.0, &y, &p, &mut ja);
    gen.jacobian(0.0, &y, &p, &mut jb);
    for i in 0..100 {
        assert!(
            (ja[i] - jb[i]).abs() < 1e-13,
            "jacobian[{i}] {} vs {}",
            ja[i],
            jb[i]
        );
    }
    assert!((HAND.hamiltonian(0.0, &y, &p) - gen.hamiltonian(0.0, &y, &p)).abs() < 1e-14);
}
