//! The audit: the derived equations as text and LaTeX, built at expansion time
//! so that a reviewer can hold them against a paper (`costate audit MODEL`).

use crate::latex_listing::latex_listing;
use crate::listing::{listing, Section};
use crate::print::latex_name;
use crate::{ExprId, OpCount, Program};

use super::derive::Derived;
use super::lower::Value;
use super::validate::Checked;

/// Audit strings and operation counts of a derived model.
#[derive(Debug, Clone)]
pub struct Audit {
    pub text: String,
    pub latex: String,
    pub rhs_ops: OpCount,
    pub jacobian_ops: OpCount,
    /// Right-hand side and Jacobian computed together (shared temporaries).
    pub both_ops: OpCount,
}

/// Nonzero entries of a matrix, with names `d(row)/d(column)` and their LaTeX.
fn nonzero(
    d: &Derived,
    rows: &[Vec<ExprId>],
    row_names: &[String],
    col_names: &[String],
) -> (Vec<ExprId>, Vec<String>, Vec<String>) {
    let g = &d.lowered.g;
    let mut outs = Vec::new();
    let mut names = Vec::new();
    let mut latex = Vec::new();
    for (i, row) in rows.iter().enumerate() {
        for (j, &e) in row.iter().enumerate() {
            if g.as_const(e) != Some(0.0) {
                outs.push(e);
                names.push(format!("d({})/d({})", row_names[i], col_names[j]));
                latex.push(format!(
                    "\\frac{{\\partial {}}}{{\\partial {}}}",
                    tex_rate_or_name(&row_names[i]),
                    latex_name(&col_names[j])
                ));
            }
        }
    }
    (outs, names, latex)
}

/// `r[0]'` as `\dot{r_{0}}`; any other name as a symbol.
fn tex_rate_or_name(name: &str) -> String {
    match name.strip_suffix('\'') {
        Some(base) => format!("\\dot{{{}}}", latex_name(base)),
        None => latex_name(name),
    }
}

/// Builds the audit of a derived model.
pub fn audit(m: &Checked, d: &Derived) -> Audit {
    let l = &d.lowered;
    let g = &l.g;
    let name_of = |s| g.sym_name(s).to_string();
    let order: Vec<String> = l.y.iter().map(|&s| name_of(s)).collect();
    let porder: Vec<String> = l.p.iter().map(|&s| name_of(s)).collect();
    let rates: Vec<String> = order.iter().map(|n| format!("{n}'")).collect();
    let control_names: Vec<String> = d.control_map.iter().map(|(s, _)| name_of(*s)).collect();

    let laws: Vec<ExprId> = d.control_map.iter().map(|(_, e)| *e).collect();
    let rhs_prog = Program::new(g, &d.rhs);
    let (jac_outs, jac_names, jac_tex) = nonzero(d, &d.jacobian, &rates, &order);
    let jac_prog = Program::new(g, &jac_outs);
    let (pjac_outs, pjac_names, pjac_tex) = nonzero(d, &d.param_jacobian, &rates, &porder);
    let pjac_prog = Program::new(g, &pjac_outs);
    let both: Vec<ExprId> = d.rhs.iter().chain(&jac_outs).copied().collect();
    let both_prog = Program::new(g, &both);

    let mut f_outs = Vec::new();
    let mut f_names = Vec::new();
    let mut f_tex = Vec::new();
    for (((f, grad), pgrad), decl) in d
        .functions
        .iter()
        .zip(&d.function_gradients)
        .zip(&d.function_param_gradients)
        .zip(&m.functions)
    {
        f_outs.push(*f);
        f_names.push(decl.name.text.clone());
        f_tex.push(latex_name(&decl.name.text));
        let cols: Vec<String> = order
            .iter()
            .cloned()
            .chain([m.independent.text.clone()])
            .collect();
        let (o, n, tex) = nonzero(
            d,
            std::slice::from_ref(grad),
            std::slice::from_ref(&decl.name.text),
            &cols,
        );
        f_outs.extend(o);
        f_names.extend(n);
        f_tex.extend(tex);
        // The parameter gradient (`function_param_gradient`) shares the listing.
        let (o, n, tex) = nonzero(
            d,
            std::slice::from_ref(pgrad),
            std::slice::from_ref(&decl.name.text),
            &porder,
        );
        f_outs.extend(o);
        f_names.extend(n);
        f_tex.extend(tex);
    }

    let spec = m.spec;
    let mut header = format!(
        "model {} ({}), independent variable {}\n",
        spec.name, spec.type_name, m.independent.text
    );
    let list = |items: Vec<String>| {
        if items.is_empty() {
            "none".to_string()
        } else {
            items.join(", ")
        }
    };
    header.push_str(&format!(
        "states (costates): {}\n",
        list(
            m.states
                .iter()
                .map(|s| format!("{} ({})", s.name.text, s.costate.text))
                .collect()
        )
    ));
    header.push_str(&format!("y = [{}]\n", order.join(", ")));
    header.push_str(&format!(
        "p = [{}] (parameters, then inputs)\n",
        porder.join(", ")
    ));
    header.push_str(&format!(
        "inputs: {}\ncontrols: {}\n",
        list(m.inputs.iter().map(|(n, _)| n.text.clone()).collect()),
        list(control_names.clone())
    ));

    let mut declared = String::from("As declared:\n");
    for letd in &m.lets {
        declared.push_str(&format!("  let {} = {}\n", letd.name.text, letd.value));
    }
    for c in &m.controls {
        declared.push_str(&format!("  control {} = {}\n", c.name.text, c.value));
    }
    declared.push_str(&format!("  H = {}\n", m.hamiltonian));
    for f in &m.functions {
        declared.push_str(&format!("  function {} = {}\n", f.name.text, f.value));
    }

    // Counted as emitted: with the shared reciprocals of `crate::recip`.
    let emitted = |p: &Program| p.with_fewer_divisions().op_count();
    let (rhs_ops, jacobian_ops, both_ops) =
        (emitted(&rhs_prog), emitted(&jac_prog), emitted(&both_prog));
    let ops = format!(
        "Operation counts:\n  rhs: {rhs_ops}\n  jacobian: {jacobian_ops}\n  rhs and jacobian together: {both_ops}\n  param jacobian: {}\n",
        emitted(&pjac_prog)
    );

    let mut named = std::collections::HashMap::new();
    for (name, value) in &l.lets {
        match value {
            Value::Scalar(e) => {
                named.insert(*e, name.clone());
            }
            Value::Vector(v) => {
                for (i, e) in v.0.iter().enumerate() {
                    named.insert(*e, format!("{name}[{i}]"));
                }
            }
        }
    }
    for (s, law) in &d.control_map {
        named.insert(*law, name_of(*s));
    }
    let mut sections = vec![
        Section {
            title: "Canonical equations, controls held fixed (x' = dH/dlambda, lambda' = -dH/dx):"
                .into(),
            outputs: d.rhs_open.clone(),
            names: rates.clone(),
        },
        Section {
            title: "Control laws, in closed form (substituted into the equations above):".into(),
            outputs: laws.clone(),
            names: control_names.clone(),
        },
        Section {
            title: "Closed-loop Jacobian d rhs / d y (nonzero entries):".into(),
            outputs: jac_outs.clone(),
            names: jac_names.clone(),
        },
        Section {
            title: "Parameter Jacobian d rhs / d p (nonzero entries):".into(),
            outputs: pjac_outs.clone(),
            names: pjac_names.clone(),
        },
        Section {
            title: "Hamiltonian with the control laws substituted:".into(),
            outputs: vec![d.hamiltonian],
            names: vec!["H".to_string()],
        },
    ];
    if !f_outs.is_empty() {
        sections.push(Section {
            title: "Boundary and switching functions and their gradients:".into(),
            outputs: f_outs.clone(),
            names: f_names.clone(),
        });
    }
    let listing = listing(g, &sections, &named);

    let mut text = header.clone();
    text.push('\n');
    text.push_str(&declared);
    text.push('\n');
    let vector = super::vector_form::vector_form(m);
    if let Some(v) = &vector {
        text.push_str(&v.text);
        text.push('\n');
    }
    text.push_str(&listing.text);
    text.push('\n');
    text.push_str(&ops);

    // The program of the text listing, with its temporaries' names: each is
    // defined once for the whole document and keeps its name in every section.
    let rate_tex: Vec<String> = rates.iter().map(|r| tex_rate_or_name(r)).collect();
    let law_tex: Vec<String> = control_names.iter().map(|n| latex_name(n)).collect();
    let tex_sections = [
        rate_tex,
        law_tex,
        jac_tex,
        pjac_tex,
        vec!["H".to_string()],
        f_tex,
    ];
    let doc_outputs: Vec<ExprId> = d
        .rhs_open
        .iter()
        .chain(&laws)
        .chain(&jac_outs)
        .chain(&pjac_outs)
        .chain([&d.hamiltonian])
        .chain(&f_outs)
        .copied()
        .collect();
    let (temps_tex, blocks) = latex_listing(g, &doc_outputs, &tex_sections, &listing.temp_names);
    let titles = [
        "Canonical equations, controls held fixed",
        "Control laws",
        "Closed-loop Jacobian (nonzero entries)",
        "Parameter Jacobian (nonzero entries)",
        "Hamiltonian with the control laws substituted",
        "Boundary and switching functions and their gradients",
    ];
    let mut tex_parts = vec![
        (
            "Canonical equations in vector form, controls held fixed",
            vector.map(|v| v.latex).unwrap_or_default(),
        ),
        (
            "Temporaries (defined once, used by the sections below)",
            temps_tex,
        ),
    ];
    tex_parts.extend(titles.into_iter().zip(blocks));
    let latex = latex_document(&LatexParts {
        title: &format!("Audit of model {} ({})", spec.name, spec.type_name),
        header: &header,
        declared: &declared,
        sections: &tex_parts,
        ops: &ops,
    });

    Audit {
        text,
        latex,
        rhs_ops,
        jacobian_ops,
        both_ops,
    }
}

/// What the LaTeX audit holds.
struct LatexParts<'a> {
    title: &'a str,
    header: &'a str,
    declared: &'a str,
    /// Title and `aligned` block of each section (empty: left out).
    sections: &'a [(&'a str, String)],
    ops: &'a str,
}

/// A complete LaTeX document (`pdflatex` compiles it with `amsmath` only): the
/// declared source verbatim, then one `align*` per section, which may break
/// across pages.
fn latex_document(p: &LatexParts) -> String {
    let mut out = String::from(
        "\\documentclass{article}\n\\usepackage{amsmath}\n\\allowdisplaybreaks\n\\begin{document}\n",
    );
    out += &format!("\\section*{{{}}}\n", p.title.replace('_', "\\_"));
    out += "\\begin{verbatim}\n";
    out += p.header;
    out += "\\end{verbatim}\n\\subsection*{Declared source}\n\\begin{verbatim}\n";
    out += p
        .declared
        .strip_prefix("As declared:\n")
        .unwrap_or(p.declared);
    out += "\\end{verbatim}\n";
    for (title, block) in p.sections {
        if block.is_empty() {
            continue;
        }
        out += &format!("\\subsection*{{{title}}}\n");
        // `aligned` blocks of the scalar listings become `align*`, which may
        // break across pages; the vector form is already `align*`.
        out += &block
            .replace("\\begin{aligned}", "\\begin{align*}")
            .replace("\\end{aligned}", "\\end{align*}");
    }
    out += "\\subsection*{Operation counts}\n\\begin{verbatim}\n";
    out += p.ops.strip_prefix("Operation counts:\n").unwrap_or(p.ops);
    out += "\\end{verbatim}\n\\end{document}\n";
    out
}
