//! Table I of NASA TM X-67886 by the approximate (`space-tug`) and exact
//! (`space-tug-exact`) methods, beside the printed values, with solve times.
//!
//! `cargo run --release -p costate-models --example space_tug_table`
//!
//! The rows are read as `docs/space-tug.md` explains (TAT of rows 1-2 exchanged,
//! MF 0.90 in row 6).

use std::time::Instant;

use costate_models::missions;

fn main() {
    // TTT h, TAT min, alpha, MF, C3, printed exact, printed approximate.
    let rows: [(f64, f64, f64, f64, f64, f64, f64); 6] = [
        (24.0, 6.0, 1.0, 0.87, 15.0, 0.1227, 0.1227),
        (24.0, 3.0, 1.0, 0.87, 15.0, 0.1287, 0.1287),
        (24.0, 6.0, 1.0, 0.90, 15.0, 0.2108, 0.2108),
        (24.0, 6.0, 1.0, 0.90, 5.0, 0.2937, 0.2936),
        (12.0, 3.0, 0.3, 0.90, 25.0, 0.1003, 0.1003),
        (12.0, 0.0, 0.3, 0.90, 25.0, 0.1121, 0.1119),
    ];
    println!("row  TTT  TAT alpha   MF  C3 | printed exact approx | approx  exact   | approx-printed exact-printed");
    let (mut t_approx, mut t_exact) = (0.0, 0.0);
    for (i, &(ttt, tat, alpha, mf, c3, pe, pa)) in rows.iter().enumerate() {
        let sets: Vec<(String, f64)> = [
            ("ttt_h", ttt),
            ("tat_min", tat),
            ("alpha", alpha),
            ("mf", mf),
            ("c3", c3),
            ("isp", 444.0),
        ]
        .iter()
        .map(|(n, v)| (n.to_string(), *v))
        .collect();
        let solve = |name: &str| {
            let mut m = missions::load(name).expect("shipped");
            m.options.table = false;
            m.set_all(&sets).expect("valid settings");
            let start = Instant::now();
            let (o, _) = m.solve().expect("builds");
            let dt = start.elapsed().as_secs_f64();
            assert!(o.converged, "{name} row {}: {}", i + 1, o.report);
            (o.figure("payload_fraction").expect("figure"), dt)
        };
        let (a, da) = solve("space-tug");
        let (e, de) = solve("space-tug-exact");
        t_approx += da;
        t_exact += de;
        println!(
            "{:>3} {ttt:>4} {tat:>4} {alpha:>5} {mf:>4} {c3:>3} |        {pe:.4}  {pa:.4} | {a:.5} {e:.5} |        {:+.5}       {:+.5}",
            i + 1,
            a - pa,
            e - pe
        );
    }
    println!(
        "six rows: approximate {:.0} ms, exact {:.0} ms (the exact solves include their approximate warm start)",
        1e3 * t_approx,
        1e3 * t_exact
    );
}
