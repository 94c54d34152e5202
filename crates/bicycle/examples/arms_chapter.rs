//! The arms model against the eigenvalues printed on the chapter's phasor figures (4.6-4.9), with
//! Jason seated by today's and by the 2011 rules, and the sensitivity of each eigenvalue to each arm
//! parameter (the change for a 10% change of the parameter). Run:
//! `cargo run --release -p bicycle --example arms_chapter`.

use bicycle::components::seated_set_with;
use bicycle::modes::eigenvalues_at;
use bicycle::params::ParameterSet;
use bicycle::rider::{BicycleGeometry, Rider, Seating};
use bicycle::System;

/// The chapter's eigenvalues: speed, then the real modes and the oscillatory pair (re, im).
const CHAPTER: [(f64, [f64; 2], [f64; 2]); 4] = [
    (0.5, [-2.958, 2.882], [-0.355, 1.875]),
    (3.0, [-2.764, 2.253], [-2.106, 1.449]),
    (5.0, [-5.147, 1.450], [-2.086, 1.860]),
    (8.0, [-9.065, 0.596], [-2.061, 3.806]),
];

/// The two real eigenvalues (ascending) and the oscillatory pair, if the model has that shape at `v`.
fn modes(system: &System, v: f64) -> Option<([f64; 2], [f64; 2])> {
    let e = eigenvalues_at(system, v).ok()?;
    let mut real: Vec<f64> = e.iter().filter(|z| z.im == 0.0).map(|z| z.re).collect();
    real.sort_by(f64::total_cmp);
    let pair = e.iter().find(|z| z.im > 0.0)?;
    (real.len() == 2).then(|| ([real[0], real[1]], [pair.re, pair.im]))
}

/// The arms model with `set` (written to a file, as a user would pass it) and `overrides`.
fn system(set: &ParameterSet, overrides: &[(String, f64)]) -> System {
    let file = std::env::temp_dir().join(format!("arms-{}.toml", std::process::id()));
    std::fs::write(&file, set.to_toml()).expect("a temporary file");
    let s = System::new("arms", file.to_str().expect("a UTF-8 path"), overrides).expect("the arms model");
    let _ = std::fs::remove_file(&file);
    s
}

fn main() {
    let info = bicycle::models::find("arms").expect("the arms model").info();
    let components = info.components;
    for (label, seating) in
        [("today", Seating::bicycleparameters()), ("2011", Seating::bicycleparameters_2011())]
    {
        let (rigid, jason) = (BicycleGeometry::builtin("rigid").unwrap(), Rider::builtin("jason").unwrap());
        let set = seated_set_with(&rigid, &jason, components, &seating, "rigid+jason")
            .expect("Jason seats on Rigid");
        let s = system(&set, &[]);
        println!("== Jason on Rigid, seating rules of {label}");
        for (v, real, pair) in CHAPTER {
            let (r, p) = modes(&s, v).expect("two real modes and a pair");
            println!(
                "{v:>4} m/s  ours {:>7.3} {:>6.3} {:>6.3}±{:.3}j   chapter {:>7.3} {:>6.3} {:>6.3}±{:.3}j",
                r[0], r[1], p[0], p[1], real[0], real[1], pair[0], pair[1]
            );
        }
        if label != "2011" {
            continue;
        }
        println!("-- change of each eigenvalue at 5 m/s for +10% of each arm parameter (2011 seating)");
        let (r0, p0) = modes(&s, 5.0).expect("two real modes and a pair");
        for name in
            ["d6", "d7", "d8", "d9", "d10", "d11", "d12", "d13", "l5", "l6", "mg", "mh", "ig11", "ih11"]
        {
            let x = s.parameter(name).expect("an arms parameter");
            // Both arms change together for the masses and inertias.
            let mirror = |n: &str| match n {
                "mg" => Some("mi"),
                "mh" => Some("mj"),
                "ig11" => Some("ii11"),
                "ih11" => Some("ij11"),
                _ => None,
            };
            let mut overrides = vec![(name.to_string(), 1.1 * x)];
            if let Some(m) = mirror(name) {
                overrides.push((m.to_string(), 1.1 * s.parameter(m).expect("the other arm")));
            }
            // Lengths change the nominal arm angles: solved again from the model's guesses.
            match modes(&system(&set, &overrides), 5.0) {
                Some((r, p)) => println!(
                    "{name:>5} {x:>9.5}: real {:+.3} {:+.3}, pair {:+.3} {:+.3}j",
                    r[0] - r0[0],
                    r[1] - r0[1],
                    p[0] - p0[0],
                    p[1] - p0[1]
                ),
                None => println!("{name:>5} {x:>9.5}: no nominal configuration or another mode shape"),
            }
        }
    }
}
