//! A transformed model's declared Hamiltonian: the paper's simplified form of
//! the derived one, used for the equations only once the two agree.
//!
//! The derived Hamiltonian `(H + lam_t) / B` is exact, but written in the new
//! variables it keeps what the paper simplifies by hand: in de Veubeke's
//! orbital parameters the Kepler part of `H0` vanishes identically ((1.10)),
//! which the simplifier cannot see (it would need `1/(r u_theta) = z` through
//! the inverse map and `sin^2 + cos^2 = 1`). Its canonical equations then
//! carry terms of value zero: about three times the operations, and an audit a
//! reader cannot lay beside (4.5) and (4.13). A transformed model may
//! therefore declare `hamiltonian = ...;` itself, the form the paper prints.
//! The generator derives the model both ways and compares, at sample points
//! of the model's `sample` ranges (0.5..1.5 where none is given), the
//! Hamiltonian and every closed-loop canonical equation; the declared form is
//! used only when all agree to `1e-9` relative, and is otherwise a compile
//! error at its `hamiltonian` keyword naming the first equation that differs
//! and the point. The audit shows both forms and the largest difference.
//! Agreement at random points is evidence, not proof; the generated
//! dual-number checks and the round-trip checks of the maps still run on the
//! model as emitted.

use super::super::derive::Derived;
use super::super::error::ModelError;
use super::super::spec::{Decl, Loc, ModelSpec};
use super::super::validate::Checked;
use super::err;
use crate::Sym;

/// The target's own Hamiltonian and the model that uses it.
pub struct DeclaredForm {
    /// Where the target declares it (errors point here).
    pub keyword: Loc,
    pub spec: ModelSpec,
}

/// The model with the target's `hamiltonian = ...` in place of the derived
/// one, when the target declares one.
pub fn declared_form(target: &ModelSpec, derived: &ModelSpec) -> Option<DeclaredForm> {
    let (keyword, value) = target.decls.iter().find_map(|d| match d {
        Decl::Hamiltonian { keyword, value } => Some((*keyword, value.clone())),
        _ => None,
    })?;
    let mut spec = derived.clone();
    for d in &mut spec.decls {
        if let Decl::Hamiltonian {
            keyword: k,
            value: v,
        } = d
        {
            *k = keyword;
            *v = value.clone();
        }
    }
    Some(DeclaredForm { keyword, spec })
}

/// Points compared, and how many must be finite in both forms.
const POINTS: usize = 24;
const NEEDED: usize = 12;
const REL: f64 = 1e-9;

/// Compares the derived and the declared form (see the module doc); on
/// agreement returns the line the audit adds.
pub fn compare(
    keyword: Loc,
    derived: (&Checked<'_>, &Derived),
    declared: (&Checked<'_>, &Derived),
) -> Result<String, Vec<ModelError>> {
    let (cd, dd) = derived;
    let (_, de) = declared;
    let (ld, le) = (&dd.lowered, &de.lowered);
    let syms = |l: &super::super::lower::Lowered| -> Vec<Sym> {
        std::iter::once(l.t)
            .chain(l.y.iter().copied())
            .chain(l.p.iter().copied())
            .collect()
    };
    let (sd, se) = (syms(ld), syms(le));
    if sd.len() != se.len() {
        return Err(err(
            keyword,
            "the declared Hamiltonian's model has other variables than the derived one; this is a bug of the generator",
        ));
    }
    let names: Vec<String> = sd.iter().map(|&s| ld.g.sym_name(s).to_string()).collect();
    let ranges: Vec<(f64, f64)> = names
        .iter()
        .map(|n| cd.samples.get(n).copied().unwrap_or((0.5, 1.5)))
        .collect();
    let mut roots_d = vec![dd.hamiltonian];
    roots_d.extend(&dd.rhs);
    let mut roots_e = vec![de.hamiltonian];
    roots_e.extend(&de.rhs);
    let labels: Vec<String> = std::iter::once("H".to_string())
        .chain(
            ld.y.iter()
                .map(|&s| format!("{}'", ld.g.sym_name(s).trim_start_matches("new:"))),
        )
        .collect();
    let mut rng = 0x2545_F491_4F6C_DD1Du64;
    let mut unit = || {
        rng = rng.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = rng;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    };
    let (mut finite, mut worst) = (0, 0.0f64);
    for _ in 0..POINTS {
        let x: Vec<f64> = ranges
            .iter()
            .map(|&(lo, hi)| lo + (hi - lo) * unit())
            .collect();
        let env_d = |s: Sym| sd.iter().position(|&q| q == s).map_or(f64::NAN, |i| x[i]);
        let env_e = |s: Sym| se.iter().position(|&q| q == s).map_or(f64::NAN, |i| x[i]);
        let vd = ld.g.eval_all(&roots_d, &env_d);
        let ve = le.g.eval_all(&roots_e, &env_e);
        if !vd.iter().chain(&ve).all(|v| v.is_finite()) {
            continue;
        }
        finite += 1;
        for (k, (a, b)) in vd.iter().zip(&ve).enumerate() {
            let rel = (a - b).abs() / a.abs().max(b.abs()).max(1.0);
            worst = worst.max(rel);
            if rel > REL {
                let at: Vec<String> = names
                    .iter()
                    .zip(&x)
                    .map(|(n, v)| format!("{}={v:.6}", n.trim_start_matches("new:")))
                    .collect();
                return Err(err(
                    keyword,
                    format!(
                        "the declared Hamiltonian is not the one the transformation derives: {} = {a:.10e} derived, {b:.10e} declared, at {}; correct the declared form or remove it (the derived one is then used)",
                        labels[k],
                        at.join(", ")
                    ),
                ));
            }
        }
    }
    if finite < NEEDED {
        return Err(err(
            keyword,
            format!(
                "the declared Hamiltonian could not be compared with the derived one: only {finite} of {POINTS} sample points are finite in both; give `sample` ranges inside the model's domain"
            ),
        ));
    }
    Ok(format!(
        "\nDeclared Hamiltonian (used for the equations above): equal to the derived one, with every canonical equation, at {finite} sample points (largest relative difference {worst:.1e})\n"
    ))
}
