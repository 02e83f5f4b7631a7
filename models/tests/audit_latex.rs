//! `costate audit MODEL --latex` is a complete LaTeX document for every model:
//! structurally (environments opened and closed in order, braces balanced, the
//! papers' symbols for compound names) and, where a TeX engine is installed
//! (`pdflatex`, Debian's `texlive-latex-base`), compiled by it without errors.

use std::process::Command;

fn latex(model: &str) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_costate"))
        .args(["audit", model, "--latex"])
        .output()
        .expect("the costate binary runs");
    assert!(out.status.success());
    String::from_utf8(out.stdout).unwrap()
}

const MODELS: [&str; 8] = [
    "polar_mass",
    "polar_veubeke",
    "orbital_veubeke",
    "launch_singular_planar",
    "launch_regular_planar",
    "launch_regular_free",
    "launch_singular_free",
    "space_tug",
];

#[test]
fn every_latex_audit_is_a_well_formed_document() {
    for model in MODELS {
        let tex = latex(model);
        assert!(tex.starts_with("\\documentclass{article}"), "{model}");
        assert!(tex.trim_end().ends_with("\\end{document}"), "{model}");
        // Environments nest properly.
        let mut stack = Vec::new();
        let mut rest = tex.as_str();
        while let Some(k) = rest
            .find("\\begin{")
            .into_iter()
            .chain(rest.find("\\end{"))
            .min()
        {
            let is_begin = rest[k..].starts_with("\\begin{");
            let start = k + if is_begin { 7 } else { 5 };
            let end = start + rest[start..].find('}').unwrap();
            let env = &rest[start..end];
            if is_begin {
                stack.push(env.to_string());
            } else {
                assert_eq!(stack.pop().as_deref(), Some(env), "{model}: \\end{{{env}}}");
            }
            rest = &rest[end..];
        }
        assert!(stack.is_empty(), "{model}: unclosed {stack:?}");
        // Braces balance outside the verbatim blocks.
        let mut depth = 0i64;
        for part in tex.split("\\begin{verbatim}") {
            let math = part.split("\\end{verbatim}").last().unwrap_or("");
            for c in math.chars() {
                depth += match c {
                    '{' => 1,
                    '}' => -1,
                    _ => 0,
                };
                assert!(depth >= 0, "{model}: unbalanced braces");
            }
        }
        assert_eq!(depth, 0, "{model}: unbalanced braces");
        for section in [
            "Declared source",
            "Parameter Jacobian",
            "Hamiltonian with",
            "Control laws",
        ] {
            assert!(tex.contains(section), "{model}: {section}");
        }
    }
    let orbital = latex("orbital_veubeke");
    assert!(orbital.contains("\\Lambda_{\\theta}") && orbital.contains("\\sin\\psi"));
    assert!(!orbital.contains("\\mathrm{cap}"));
    // The vector form, typeset: (3b) and the (B2) block of TN D-5117.
    let launch = latex("launch_singular_free");
    assert!(launch.contains(
        "\\dot{\\mu} &= -\\frac{3\\,\\mathrm{gm}\\,(\\lambda \\cdot r)\\,r}{\\lvert r\\rvert^{5}} + \\frac{\\mathrm{gm}\\,\\lambda}{\\lvert r\\rvert^{3}}"
    ), "{launch}");
    assert!(launch.contains("\\frac{\\partial \\dot{v}}{\\partial \\lambda} &= "));
    let polar = latex("polar_veubeke");
    assert!(polar.contains("\\lambda_{u_{r}}") && polar.contains("\\lambda_{u_{\\theta}}"));
}

#[test]
fn every_latex_audit_compiles_where_pdflatex_is_installed() {
    let have_tex = Command::new("pdflatex")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    if !have_tex {
        eprintln!("pdflatex not installed: the structural test above stands in for it");
        return;
    }
    let dir = std::env::temp_dir().join(format!("costate-latex-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for model in MODELS {
        let file = dir.join(format!("{model}.tex"));
        std::fs::write(&file, latex(model)).unwrap();
        let out = Command::new("pdflatex")
            .args(["-interaction=nonstopmode", "-halt-on-error"])
            .arg(&file)
            .current_dir(&dir)
            .output()
            .unwrap();
        let log = String::from_utf8_lossy(&out.stdout);
        assert!(out.status.success(), "{model}: pdflatex failed:\n{log}");
        assert!(dir.join(format!("{model}.pdf")).exists(), "{model}: no PDF");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Like the text audit, the LaTeX document defines each temporary once for the
/// whole document, before the sections that use it, under the text's names
/// (`t3` is `t_{3}`, `|r|` is `\lvert r\rvert`), and a temporary keeps its
/// name from section to section (the Jacobian uses the `t_k` of the rates).
#[test]
fn latex_temporaries_are_defined_once_for_the_whole_document() {
    for model in MODELS {
        let tex = latex(model);
        let temps_start = tex
            .find("\\subsection*{Temporaries")
            .unwrap_or_else(|| panic!("{model}: no temporaries section"));
        let first_section = tex
            .find("\\subsection*{Canonical equations, controls held fixed}")
            .unwrap();
        assert!(temps_start < first_section, "{model}");
        let mut defined = std::collections::HashSet::new();
        for line in tex.lines() {
            if let Some(rest) = line.strip_prefix("t_{") {
                let k = &rest[..rest.find('}').unwrap()];
                assert!(
                    defined.insert(k.to_owned()),
                    "{model}: t_{{{k}}} defined twice"
                );
            }
        }
        // Every definition sits in the one temporaries section.
        let temps = &tex[temps_start..first_section];
        assert_eq!(
            temps.lines().filter(|l| l.starts_with("t_{")).count(),
            defined.len(),
            "{model}"
        );
        // The same temporaries as the text audit, under the same names.
        let text = Command::new(env!("CARGO_BIN_EXE_costate"))
            .args(["audit", model])
            .output()
            .unwrap();
        let text = String::from_utf8(text.stdout).unwrap();
        let text_temps = &text[text.find("Temporaries").unwrap()..];
        let text_temps = &text_temps[..text_temps.find("\n\n").unwrap()];
        let text_names: Vec<&str> = text_temps
            .lines()
            .skip(1)
            .filter_map(|l| l.trim().split(" = ").next())
            .collect();
        let tex_count = temps.lines().filter(|l| l.contains(" &= ")).count();
        assert_eq!(tex_count, text_names.len(), "{model}");
        for name in text_names.iter().filter(|n| n.starts_with('t')) {
            let k = name.trim_start_matches('t');
            if k.chars().all(|c| c.is_ascii_digit()) {
                assert!(defined.contains(k), "{model}: {name} is not t_{{{k}}}");
            }
        }
        // And a temporary is used by more than one section.
        let sections: Vec<&str> = tex[first_section..].split("\\subsection*").collect();
        let shared = defined.iter().any(|k| {
            let name = format!("t_{{{k}}}");
            sections.iter().filter(|s| s.contains(&name)).count() > 1
        });
        assert!(shared, "{model}: no temporary shared between sections");
    }
}

#[test]
fn latex_temporaries_are_named_like_the_text() {
    let tex = latex("launch_singular_free");
    // |r| and the control law f = lambda/|lambda| by name, as in the text.
    assert!(tex.contains("\\lvert r\\rvert &= \\sqrt{"), "{tex}");
    assert!(
        tex.contains("f_{0} &= \\frac{\\lambda_{0}}{\\lvert \\lambda\\rvert}"),
        "{tex}"
    );
    assert!(tex.contains("{\\lvert r\\rvert}^{3}"), "{tex}");
}
