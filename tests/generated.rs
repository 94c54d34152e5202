//! The checked-in `generated` crate: fresh, deterministic, and equal to the engine's interpreter.

use approx::abs_diff_eq;
use kane::Interpreter;
use std::path::Path;

fn workspace() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("tests/ lives in the workspace")
}

/// The checked-in files are what generation gives (fresh), and generating again in the same process
/// gives the same bytes (generation is a pure function of the model descriptions).
#[test]
fn generated_code_is_fresh_and_generating_twice_gives_identical_bytes() {
    let first = models::generate_all().expect("the catalogue generates");
    for (file, text) in &first {
        let path = workspace().join("generated").join(file);
        let on_disk = std::fs::read_to_string(&path).unwrap_or_default();
        assert!(on_disk == *text, "generated/{file} is out of date: run `cargo xtask generate`");
    }
    let second = models::generate_all().expect("the catalogue generates");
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

/// How many times its first-order rounding bound (`f64::EPSILON` times the interpreter's magnitude,
/// see `Interpreter::eval_with_magnitudes`) a generated value may differ from the interpreter's when it
/// is not within 1e-12 of the output's scale: the chains of operations are a few dozen deep.
const ROUNDING: f64 = 64.0;

/// Within 1e-12 of `scale` (at least one).
fn close(a: f64, b: f64, scale: f64) -> bool {
    abs_diff_eq!(a, b, epsilon = 1e-12 * scale.max(1.0))
}

/// Every generated function of every catalogue model against the interpreter of the engine's own
/// graph, at 100 random states (random coordinates, speeds, inputs, accelerations, multipliers and
/// parameters; parameters positive so square roots of the contact geometry stay real).
#[test]
fn generated_functions_equal_the_interpreter_at_random_states() {
    for name in models::CATALOGUE {
        check_against_interpreter(name);
    }
}

fn check_against_interpreter(name: &str) {
    let model = models::derive(name).expect("every catalogue model derives");
    let generated = bicycle::models::find(name).expect("every catalogue model is compiled in");
    let eqs = &model.equations;
    let flat = |m: &kane::ExprMatrix| m.iter().flatten().copied().collect::<Vec<_>>();
    let (kq, ku) = eqs.kinematics_jacobian();
    let (rq, ru, rr) = eqs.dynamics_jacobian();
    let (cq, cu) = eqs.acceleration_constraint_jacobian();
    let groups: Vec<(&str, Vec<Vec<kane::Expr>>)> = vec![
        ("kinematics", vec![eqs.kinematics.clone()]),
        ("kinematics_jacobian", vec![flat(&kq), flat(&ku)]),
        (
            "state_terms",
            vec![
                flat(&eqs.mass_matrix),
                eqs.forcing.clone(),
                flat(&eqs.constraint_matrix),
                eqs.constraint_bias.clone(),
            ],
        ),
        ("outputs", vec![model.outputs.iter().map(|o| o.expr).collect()]),
        ("holonomic", vec![eqs.holonomic.clone()]),
        ("holonomic_jacobian", vec![flat(&eqs.holonomic_jacobian())]),
        ("dynamics_jacobian", vec![flat(&rq), flat(&ru), flat(&rr)]),
        ("velocity_constraint_jacobian", vec![flat(&eqs.velocity_constraint_jacobian())]),
        ("acceleration_constraint_jacobian", vec![flat(&cq), flat(&cu)]),
        ("body_poses", vec![poses(&model, generated.info())]),
    ];
    let interpreters: Vec<Interpreter> = groups.iter().map(|(_, e)| Interpreter::new(&e.concat())).collect();
    let sizes = [
        eqs.coordinates.len(),
        eqs.speeds.len(),
        eqs.speeds.len(),
        eqs.constraint_matrix.len(),
        eqs.inputs.len(),
    ];
    let vars: Vec<kane::Expr> = [
        eqs.coordinates.clone(),
        eqs.speeds.clone(),
        eqs.accelerations(),
        eqs.multipliers(),
        eqs.inputs.clone(),
        eqs.parameters.clone(),
    ]
    .concat();
    let first_parameter: usize = sizes.iter().sum();
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    for _ in 0..100 {
        let values: Vec<f64> = (0..vars.len())
            .map(|i| if i >= first_parameter { rng.range(0.1, 1.6) } else { rng.range(-1.5, 1.5) })
            .collect();
        let mut parts = Vec::new();
        let mut at = 0;
        for n in sizes {
            parts.push(&values[at..at + n]);
            at += n;
        }
        let (q, u, a, lam, r, p) =
            (parts[0], parts[1], parts[2], parts[3], parts[4], &values[first_parameter..]);
        let lookup =
            |s: kane::Symbol| values[vars.iter().position(|v| v.as_symbol() == Some(s)).expect("a variable")];
        for ((function, outputs), interp) in groups.iter().zip(&interpreters) {
            let (expected, magnitudes) = interp.eval_with_magnitudes(lookup);
            let mut bufs: Vec<Vec<f64>> = outputs.iter().map(|o| vec![0.0; o.len()]).collect();
            let mut it = bufs.iter_mut();
            let mut next = || it.next().expect("one buffer per output").as_mut_slice();
            match *function {
                "kinematics" => generated.kinematics(q, u, p, next()),
                "kinematics_jacobian" => generated.kinematics_jacobian(q, u, p, next(), next()),
                "state_terms" => generated.state_terms(q, u, r, p, next(), next(), next(), next()),
                "outputs" => generated.outputs(q, u, p, next()),
                "holonomic" => generated.holonomic(q, p, next()),
                "holonomic_jacobian" => generated.holonomic_jacobian(q, p, next()),
                "dynamics_jacobian" => {
                    generated.dynamics_jacobian(q, u, a, lam, r, p, next(), next(), next())
                }
                "velocity_constraint_jacobian" => generated.velocity_constraint_jacobian(q, u, p, next()),
                "acceleration_constraint_jacobian" => {
                    generated.acceleration_constraint_jacobian(q, u, a, p, next(), next())
                }
                "body_poses" => assert!(generated.body_poses(q, p, next()), "{name} has body_poses"),
                _ => unreachable!(),
            }
            let got = bufs.concat();
            let scale = expected.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            for (i, (e, g)) in expected.iter().zip(&got).enumerate() {
                assert!(e.is_finite(), "{name}: {function}[{i}] is not finite at this state");
                let rounding = (e - g).abs() / (f64::EPSILON * magnitudes[i]);
                assert!(
                    close(*e, *g, scale) || rounding <= ROUNDING,
                    "{name}: {function}[{i}]: generated {g} but interpreter {e} ({rounding:.0} times the rounding bound)"
                );
            }
        }
        upright_jacobians_equal_the_general_ones(name, generated, q, u, a, lam, r, p);
        // The separate functions equal the combined one.
        let nu = sizes[1];
        let nc = sizes[3];
        let (mut m, mut f, mut b, mut bias) =
            (vec![0.0; nu * nu], vec![0.0; nu], vec![0.0; nc * nu], vec![0.0; nc]);
        generated.mass_matrix(q, p, &mut m);
        generated.forcing(q, u, r, p, &mut f);
        generated.constraint_matrix(q, p, &mut b);
        generated.constraint_bias(q, u, p, &mut bias);
        let (mut m2, mut f2, mut b2, mut bias2) = (m.clone(), f.clone(), b.clone(), bias.clone());
        generated.state_terms(q, u, r, p, &mut m2, &mut f2, &mut b2, &mut bias2);
        for (x, y) in [m, f, b, bias].concat().iter().zip([m2, f2, b2, bias2].concat()) {
            assert!(
                close(*x, y, x.abs()),
                "{name}: state_terms {y} differs from the separate functions' {x}"
            );
        }
    }
}

/// The bodies' poses as `body_poses` lists them: each body of `ModelInfo::physics` (found in the
/// description by name), its mass centre and then its direction cosines row-major.
fn poses(model: &kane::ModelDescription, info: &kane_runtime::ModelInfo) -> Vec<kane::Expr> {
    let body = |b: &kane_runtime::Body| {
        let found = model.bodies.iter().find(|d| d.name == b.name && d.component == b.component);
        found.unwrap_or_else(|| panic!("{}: body `{}` is described", model.name, b.name))
    };
    let pose = |d: &kane::BodyDescription| {
        d.position.iter().chain(d.dcm.iter().flatten()).copied().collect::<Vec<_>>()
    };
    info.physics.bodies.iter().flat_map(|b| pose(body(b))).collect()
}

/// At the state with the zeros of an upright motion put into `q` and `u` (the dependent variables
/// keep their random values: the specialisation substitutes only those zeros), the upright Jacobians
/// are the general ones.
#[allow(clippy::too_many_arguments)]
fn upright_jacobians_equal_the_general_ones(
    name: &str,
    model: &dyn kane_runtime::Model,
    q: &[f64],
    u: &[f64],
    a: &[f64],
    lam: &[f64],
    r: &[f64],
    p: &[f64],
) {
    let info = model.info();
    let (mut q, mut u) = (q.to_vec(), u.to_vec());
    let moving = |i: usize| {
        info.roles.forward_speed.is_some_and(|f| f.speed == i) || info.roles.nominal_rates.contains(&i)
    };
    for i in info.independent_coordinates() {
        q[i] = 0.0;
    }
    for i in info.independent_speeds().into_iter().filter(|&i| !moving(i)) {
        u[i] = 0.0;
    }
    assert!(info.is_upright(&q, &u), "{name}: the zeroed state is upright");
    let (nq, nu, nc, nr) = (info.nq(), info.nu(), info.nc(), info.nr());
    let sizes = [nq * nq, nq * nu, nu * nq, nu * nu, nu * nr, nc * nq, nc * nq, nc * nu];
    let mut general: Vec<Vec<f64>> = sizes.iter().map(|&n| vec![0.0; n]).collect();
    let mut upright = general.clone();
    if let [kq, ku, rq, ru, rr, gq, cq, cu] = &mut general[..] {
        model.kinematics_jacobian(&q, &u, p, kq, ku);
        model.dynamics_jacobian(&q, &u, a, lam, r, p, rq, ru, rr);
        model.velocity_constraint_jacobian(&q, &u, p, gq);
        model.acceleration_constraint_jacobian(&q, &u, a, p, cq, cu);
    }
    if let [kq, ku, rq, ru, rr, gq, cq, cu] = &mut upright[..] {
        let out = kane_runtime::Jacobians { kq, ku, rq, ru, rr, gq, cq, cu };
        assert!(model.upright_jacobians(&q, &u, a, lam, r, p, out), "{name} has upright Jacobians");
    }
    let (nh, mut fh, mut jac) = (info.nh(), vec![0.0; info.nh()], vec![0.0; info.nh() * nq]);
    if nh > 0 {
        model.holonomic(&q, p, &mut fh);
        model.holonomic_jacobian(&q, p, &mut jac);
        general.extend([fh.clone(), jac.clone()]);
        assert!(
            model.upright_holonomic(&q, p, &mut fh, &mut jac),
            "{name} has an upright holonomic function"
        );
        upright.extend([fh, jac]);
    }
    let what = ["kq", "ku", "rq", "ru", "rr", "gq", "cq", "cu", "fh", "jh"];
    for ((g, x), what) in general.iter().zip(&upright).zip(what) {
        let scale = g.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for (i, (g, x)) in g.iter().zip(x).enumerate() {
            assert!(close(*g, *x, scale), "{name}: upright {what}[{i}] = {x}, general {g}");
        }
    }
}

/// The operation count in each generated function's doc comment is what its body executes: count
/// arithmetic operators, negations and `f64` method calls in the parsed source of `generated/src/`.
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
    // Every model file (`src/lib.rs` is the catalogue, with no model functions).
    let files = models::generate_all().expect("the catalogue generates");
    for (file, text) in files.into_iter().filter(|(file, _)| file != "src/lib.rs") {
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

/// Each model's own elimination (pivots fixed at generation) agrees with the runtime's partial
/// pivoting wherever it reports its pivots safe, at random states and parameters.
#[test]
fn generated_eliminations_equal_the_general_solve() {
    for name in models::CATALOGUE {
        let model = bicycle::models::find(name).expect("every catalogue model is compiled in");
        let info = model.info();
        let mut rng = Rng(0x51ab_7e00_0000_0001);
        let mut ws = kane_runtime::Workspace::new(model);
        let (mut compared, mut refused) = (0, 0);
        let heading =
            info.coordinates.iter().position(|c| c.name == "q3").expect("every bicycle has a heading");
        for _ in 0..200 {
            let mut draw =
                |n: usize, lo: f64, hi: f64| (0..n).map(|_| rng.range(lo, hi)).collect::<Vec<f64>>();
            let (mut q, u, r, p) = (
                draw(info.nq(), -1.0, 1.0),
                draw(info.nu(), -1.0, 1.0),
                draw(info.nr(), -1.0, 1.0),
                draw(info.np(), 0.2, 1.5),
            );
            // The heading over the whole circle: the elimination is evaluated at zero heading and
            // its ground-plane accelerations turned back (`kane::heading`).
            q[heading] = rng.range(-std::f64::consts::PI, std::f64::consts::PI);
            let Ok((general, _)) = kane_runtime::accelerations(model, &q, &u, &r, &p, &mut ws) else {
                continue;
            };
            let general = general.to_vec();
            let mut fast = vec![0.0; info.nu()];
            match model.fixed_accelerations(&q, &u, &r, &p, &mut fast) {
                Some(true) => {
                    compared += 1;
                    let scale = general.iter().fold(1.0f64, |m, x| m.max(x.abs()));
                    for (i, (g, f)) in general.iter().zip(&fast).enumerate() {
                        assert!(
                            abs_diff_eq!(g, f, epsilon = 1e-9 * scale),
                            "{name}: u{i}' general {g}, fixed {f}"
                        );
                    }
                }
                Some(false) => refused += 1,
                None => panic!("{name} has no elimination of its own"),
            }
        }
        assert!(compared > 0, "{name}: the fixed pivots were never safe ({refused} refused)");
    }
}

/// The heading symmetry (`kane::heading`) is used wherever it holds and only there: every catalogue
/// model but those with the lateral force, which acts along the ground's `n2`, and those on tyres,
/// whose speeds are the yaw frame's (their equations do not depend on the heading at all).
#[test]
fn state_accelerations_are_at_zero_heading_where_no_force_is_fixed_in_the_ground() {
    for (file, text) in models::generate_all().expect("the catalogue generates") {
        let Some(doc) = text.lines().find(|l| l.starts_with("/// The constrained accelerations at a state"))
        else {
            continue;
        };
        let without = file.starts_with("src/lateral") || file.contains("tyres");
        assert_eq!(doc.contains("at zero heading"), !without, "{file}: {doc}");
    }
}
