//! The checked-in `generated/` code: fresh, deterministic, and equal to the engine's interpreter.

use bicycle::models::whipple::Whipple;
use kane::Interpreter;
use kane_runtime::Model;
use std::path::Path;

fn workspace() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("tests/ lives in the workspace")
}

#[test]
fn generated_code_is_fresh() {
    for (file, text) in models::generate_all() {
        let path = workspace().join("generated").join(&file);
        let on_disk = std::fs::read_to_string(&path).unwrap_or_default();
        assert!(on_disk == text, "generated/{file} is out of date: run `cargo xtask generate`");
    }
}

#[test]
fn generating_twice_gives_identical_bytes() {
    let first = models::generate_all();
    let second = models::generate_all();
    assert_eq!(first, second);
}

/// A small deterministic generator (xorshift64*), so failures reproduce.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

fn close(a: f64, b: f64, scale: f64) -> bool {
    (a - b).abs() <= 1e-12 * scale.max(1.0)
}

/// Every generated function of the Whipple model against the interpreter of the engine's own graph,
/// at 100 random states (random coordinates, speeds, inputs, accelerations, multipliers, parameters).
#[test]
fn whipple_functions_equal_the_interpreter_at_random_states() {
    let model = models::whipple::model();
    let eqs = &model.equations;
    let flat = |m: &kane::ExprMatrix| m.iter().flatten().copied().collect::<Vec<_>>();
    let (kq, ku) = eqs.kinematics_jacobian();
    let (rq, ru, rr) = eqs.dynamics_jacobian();
    let (cq, cu) = eqs.acceleration_constraint_jacobian();
    let groups: Vec<(&str, Vec<kane::Expr>)> = vec![
        ("kinematics", eqs.kinematics.clone()),
        ("kinematics_jacobian", [flat(&kq), flat(&ku)].concat()),
        ("mass_matrix", flat(&eqs.mass_matrix)),
        ("forcing", eqs.forcing.clone()),
        ("constraint_matrix", flat(&eqs.constraint_matrix)),
        ("constraint_bias", eqs.constraint_bias.clone()),
        ("outputs", model.outputs.iter().map(|o| o.2).collect()),
        ("holonomic", eqs.holonomic.clone()),
        ("holonomic_jacobian", flat(&eqs.holonomic_jacobian())),
        ("dynamics_jacobian", [flat(&rq), flat(&ru), flat(&rr)].concat()),
        ("velocity_constraint_jacobian", flat(&eqs.velocity_constraint_jacobian())),
        ("acceleration_constraint_jacobian", [flat(&cq), flat(&cu)].concat()),
    ];
    let interpreters: Vec<Interpreter> = groups.iter().map(|(_, e)| Interpreter::new(e)).collect();
    let vars: Vec<kane::Expr> = [
        eqs.coordinates.clone(),
        eqs.speeds.clone(),
        eqs.accelerations(),
        eqs.multipliers(),
        eqs.inputs.clone(),
        eqs.parameters.clone(),
    ]
    .concat();
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let w = Whipple;
    for _ in 0..100 {
        let values: Vec<f64> = vars.iter().map(|_| rng.range(-1.5, 1.5)).collect();
        let (q, rest) = values.split_at(8);
        let (u, rest) = rest.split_at(8);
        let (a, rest) = rest.split_at(8);
        let (lam, rest) = rest.split_at(5);
        let (r, p) = rest.split_at(3);
        // Radii and masses positive keep the square root of the contact geometry real.
        let p: Vec<f64> = p.iter().map(|x| x.abs() + 0.1).collect();
        let lookup = |s: kane::Symbol| {
            let i = vars.iter().position(|v| v.as_symbol() == Some(s)).expect("a variable");
            if i >= 8 + 8 + 8 + 5 + 3 {
                p[i - 32]
            } else {
                values[i]
            }
        };
        // The combined function equals the separate ones.
        let (mut m, mut f, mut b, mut bias) = (vec![0.0; 64], vec![0.0; 8], vec![0.0; 40], vec![0.0; 5]);
        w.state_terms(q, u, r, &p, &mut m, &mut f, &mut b, &mut bias);
        let (mut m2, mut f2, mut b2, mut bias2) = (vec![0.0; 64], vec![0.0; 8], vec![0.0; 40], vec![0.0; 5]);
        w.mass_matrix(q, &p, &mut m2);
        w.forcing(q, u, r, &p, &mut f2);
        w.constraint_matrix(q, &p, &mut b2);
        w.constraint_bias(q, u, &p, &mut bias2);
        for (x, y) in [m, f, b, bias].concat().iter().zip([m2, f2, b2, bias2].concat()) {
            assert!(close(*x, y, x.abs()), "state_terms {x} differs from the separate functions' {y}");
        }
        for ((name, exprs), interp) in groups.iter().zip(&interpreters) {
            let expected = interp.eval(lookup);
            let mut got = vec![0.0; exprs.len()];
            match *name {
                "kinematics" => w.kinematics(q, u, &p, &mut got),
                "kinematics_jacobian" => {
                    let (dq, du) = got.split_at_mut(64);
                    w.kinematics_jacobian(q, u, &p, dq, du)
                }
                "mass_matrix" => w.mass_matrix(q, &p, &mut got),
                "forcing" => w.forcing(q, u, r, &p, &mut got),
                "constraint_matrix" => w.constraint_matrix(q, &p, &mut got),
                "constraint_bias" => w.constraint_bias(q, u, &p, &mut got),
                "outputs" => w.outputs(q, u, &p, &mut got),
                "holonomic" => w.holonomic(q, &p, &mut got),
                "holonomic_jacobian" => w.holonomic_jacobian(q, &p, &mut got),
                "dynamics_jacobian" => {
                    let (dq, rest) = got.split_at_mut(64);
                    let (du, dr) = rest.split_at_mut(64);
                    w.dynamics_jacobian(q, u, a, lam, r, &p, dq, du, dr)
                }
                "velocity_constraint_jacobian" => w.velocity_constraint_jacobian(q, u, &p, &mut got),
                "acceleration_constraint_jacobian" => {
                    let (dq, du) = got.split_at_mut(40);
                    w.acceleration_constraint_jacobian(q, u, a, &p, dq, du)
                }
                _ => unreachable!(),
            }
            let scale = expected.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            for (i, (e, g)) in expected.iter().zip(&got).enumerate() {
                assert!(e.is_finite(), "{name}[{i}] is not finite at this state");
                assert!(close(*e, *g, scale), "{name}[{i}]: generated {g} but interpreter {e}");
            }
        }
    }
}

/// The operation count in each generated function's doc comment is what its body executes: count
/// arithmetic operators, negations and `f64` method calls in the parsed source of `generated/`.
#[test]
fn documented_operation_counts_are_what_the_code_executes() {
    use syn::visit::Visit;
    struct Ops(usize);
    impl<'a> Visit<'a> for Ops {
        fn visit_expr(&mut self, e: &'a syn::Expr) {
            match e {
                syn::Expr::Binary(_) => self.0 += 1,
                syn::Expr::Unary(u) if matches!(u.op, syn::UnOp::Neg(_)) => self.0 += 1,
                syn::Expr::MethodCall(_) => self.0 += 1,
                _ => {}
            }
            syn::visit::visit_expr(self, e);
        }
    }
    for (file, text) in models::generate_all() {
        let parsed = syn::parse_file(&text).expect("generated code parses");
        let mut checked = 0;
        for item in parsed.items {
            let syn::Item::Fn(f) = item else { continue };
            let doc: String = f
                .attrs
                .iter()
                .filter_map(|a| match &a.meta {
                    syn::Meta::NameValue(nv) if nv.path.is_ident("doc") => match &nv.value {
                        syn::Expr::Lit(syn::ExprLit { lit: syn::Lit::Str(s), .. }) => Some(s.value()),
                        _ => None,
                    },
                    _ => None,
                })
                .collect();
            let documented: usize = doc
                .trim_end_matches(" operations.")
                .rsplit(' ')
                .next()
                .and_then(|n| n.parse().ok())
                .unwrap_or_else(|| panic!("{file}: `{}` has no operation count in its doc", f.sig.ident));
            let mut ops = Ops(0);
            ops.visit_block(&f.block);
            assert_eq!(
                ops.0, documented,
                "{file}: `{}` executes {} operations but documents {documented}",
                f.sig.ident, ops.0
            );
            checked += 1;
        }
        assert!(checked >= 10, "{file}: only {checked} functions checked");
    }
}
