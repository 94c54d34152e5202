//! The general model builder: names and components, bodies with their weight, elements with their
//! reactions and potential energy, and descriptions checked before emission.

use kane::{Element, Expr, Inertia, MechanicsError, Particle, Point, ReferenceFrame, RigidBody, System};

/// A planar pendulum on the builder: a rod of mass `m`, length `l` about `n3`, gravity `g` along `n1`.
fn pendulum() -> (System, Expr, Expr, ReferenceFrame, Point) {
    let n = ReferenceFrame::new("N");
    let mut sys = System::new("pendulum", n, Point::new("O"));
    let (q, u) = sys.add_coordinate("q", "angle from the vertical", "rad").unwrap();
    let m = sys.add_parameter("m", "mass", "kg").unwrap();
    let l = sys.add_parameter("l", "length", "m").unwrap();
    let g = sys.add_parameter("g", "gravity", "m/s^2").unwrap();
    let b = ReferenceFrame::new("B").orient_axis(n, &n.z(), q);
    let bob = sys.origin().locate_new("P", l * b.x());
    sys.add_particle(Particle::new("bob", bob, m));
    sys.set_gravity(g * n.x());
    (sys, q, u, b, bob)
}

#[test]
fn bodies_carry_their_weight_and_its_potential_energy() {
    kane::with_new_arena(|| {
        let (sys, q, _, _, _) = pendulum();
        let model = sys.describe("pendulum", "a pendulum", "test").unwrap();
        assert_eq!(model.equations.forcing[0].to_string(), "-m*l*g*sin(q)");
        assert_eq!(model.equations.speeds[0].to_string(), "u");
        let potential = &model.outputs.iter().find(|o| o.name == "potential_energy").unwrap().expr;
        let (m, l, g) = (Expr::constant("m"), Expr::constant("l"), Expr::constant("g"));
        assert_eq!(*potential, -(m * g * l * q.cos()));
        let var = model.variable(Expr::dynamic("u")).unwrap();
        assert_eq!((var.doc.as_str(), var.unit.as_str()), ("rate of q: angle from the vertical", "rad/s"));
    })
}

#[test]
fn elements_apply_their_reaction_and_store_their_energy() {
    kane::with_new_arena(|| {
        let (mut sys, q, u, b, _) = pendulum();
        let k = sys.add_parameter("k", "stiffness", "N m/rad").unwrap();
        let c = sys.add_parameter("c", "damping", "N m s/rad").unwrap();
        let t = sys.add_input("T", "motor torque", "N m").unwrap();
        let n = sys.frame();
        sys.add_element(Element::TorsionalSpringDamper {
            stiffness: k,
            damping: c,
            angle: q,
            axis: n.z(),
            on: b,
            from: n,
        });
        sys.add_element(Element::Torque { torque: t, axis: n.z(), on: b, from: n });
        let model = sys.describe("pendulum", "a sprung pendulum", "test").unwrap();
        let (m, l, g) = (Expr::constant("m"), Expr::constant("l"), Expr::constant("g"));
        assert_eq!(model.equations.forcing[0], -(m * l * g * q.sin()) - k * q - c * u + t);
        let potential = model.outputs.iter().find(|o| o.name == "potential_energy").unwrap().expr;
        assert_eq!(potential, -(m * g * l * q.cos()) + Expr::rational(1, 2) * k * q * q);
    })
}

#[test]
fn reactions_on_a_moving_body_cancel_in_the_whole() {
    // A torque between two bodies of a free double rotor about one axis: no net generalised force on
    // the common rotation.
    kane::with_new_arena(|| {
        let n = ReferenceFrame::new("N");
        let mut sys = System::new("rotor", n, Point::new("O"));
        let (q1, _) = sys.add_coordinate("q1", "rotor angle", "rad").unwrap();
        let (q2, _) = sys.add_coordinate("q2", "inner rotor angle relative to the rotor", "rad").unwrap();
        let i = sys.add_parameter("i", "inertia", "kg m^2").unwrap();
        let t = sys.add_input("T", "torque on the inner rotor from the rotor", "N m").unwrap();
        let a = ReferenceFrame::new("A").orient_axis(n, &n.z(), q1);
        let b = ReferenceFrame::new("B").orient_axis(a, &a.z(), q2);
        let z = Expr::zero();
        for (name, frame) in [("rotor", a), ("inner", b)] {
            sys.add_body(RigidBody::new(name, sys.origin(), frame, i, Inertia::diagonal(frame, z, z, i)));
        }
        sys.add_element(Element::Torque { torque: t, axis: a.z(), on: b, from: a });
        let model = sys.describe("rotor", "two rotors", "test").unwrap();
        assert_eq!(model.equations.forcing[0], Expr::zero(), "no net torque on the whole");
        assert_eq!(model.equations.forcing[1], t);
    })
}

#[test]
fn a_body_is_described_with_its_pose_in_the_inertial_frame() {
    // A rod turned by `q` about `n3` with its mass centre `l` along its `b1`; a second one whose
    // inertia is given in `C`, turned back by `q` about `b3` (so parallel to `N`): the pose is that of
    // the inertia's frame.
    kane::with_new_arena(|| {
        let (mut sys, q, _, b, _) = pendulum();
        let (m, l) = (sys.parameter("m").unwrap(), sys.parameter("l").unwrap());
        let c = ReferenceFrame::new("C").orient_axis(b, &b.z(), -q);
        let center = sys.origin().locate_new("Bo", l * b.x());
        sys.add_body(RigidBody::new("rod", center, b, m, Inertia::diagonal(b, m, m, m)));
        sys.add_body(RigidBody::new("level rod", center, b, m, Inertia::diagonal(c, m, m, m)));
        let model = sys.describe("pendulum", "a rod", "test").unwrap();
        let (s, co, z, one) = (q.sin(), q.cos(), Expr::zero(), Expr::one());
        assert_eq!(model.bodies[0].position, [l * co, l * s, z]);
        // dcm[i][j] = n_i . b_j: b1 = cos q n1 + sin q n2 is the first column.
        assert_eq!(model.bodies[0].dcm, [[co, -s, z], [s, co, z], [z, z, one]]);
        assert_eq!(model.bodies[1].dcm, [[one, z, z], [z, one, z], [z, z, one]]);
    });
    kane::with_new_arena(|| {
        let (mut sys, _, _, b, _) = pendulum();
        let m = sys.parameter("m").unwrap();
        let center = sys.origin().locate_new("Bo", Expr::constant("h") * sys.frame().z());
        sys.add_body(RigidBody::new("rod", center, b, m, Inertia::diagonal(b, m, m, m)));
        let err = sys.describe("pendulum", "", "test").unwrap_err();
        assert_eq!(
            err.to_string(),
            "the pose of body `rod` depends on `h`, which is not a declared coordinate or parameter"
        );
    });
}

#[test]
fn a_parameter_two_extensions_share_is_qualified_in_both() {
    kane::with_new_arena(|| {
        let (mut sys, _, _, _, _) = pendulum();
        sys.qualify(&["k".to_string()]);
        sys.begin_component("spring");
        let k1 = sys.add_parameter("k", "spring stiffness", "N/m").unwrap();
        sys.begin_component("brake");
        let k2 = sys.add_parameter("k", "brake gain", "N m s").unwrap();
        let own = sys.add_parameter("kb", "brake offset", "N m").unwrap();
        assert_eq!(
            (k1.to_string(), k2.to_string(), own.to_string()),
            ("k_spring".into(), "k_brake".into(), "kb".into())
        );
        assert_eq!(sys.parameter("k_spring").unwrap(), k1);
        assert_eq!(sys.parameter("m").unwrap(), Expr::constant("m"), "base parameters by their name");
        assert_eq!(sys.parameters_of("brake"), ["k", "kb"]);
        // Not declared shared, a second `kb` is an error.
        sys.begin_component("motor");
        let err = sys.add_parameter("kb", "motor constant", "N m/A").unwrap_err();
        assert_eq!(err.to_string(), "`kb` is declared twice (by component `brake` and by component `motor`)");
    })
}

#[test]
fn names_are_checked() {
    let check = |result: Result<Expr, MechanicsError>, expected: &str| {
        assert_eq!(result.unwrap_err().to_string(), expected);
    };
    kane::with_new_arena(|| {
        let (mut sys, _, _, _, _) = pendulum();
        check(
            sys.add_parameter("m", "again", "kg"),
            "`m` is declared twice (by component `pendulum` and by component `pendulum`)",
        );
        sys.begin_component("cart");
        check(
            sys.add_parameter("l", "cart length", "m"),
            "component `cart` declares parameter `l`, which the base model `pendulum` already has: look it up with `parameter(\"l\")` instead",
        );
        check(
            sys.add_input("q", "a clash", "N"),
            "`q` is declared twice (by component `pendulum` and by component `cart`)",
        );
        let err = sys
            .add_coordinate("x", "", "m")
            .map(|_| ())
            .and_then(|_| sys.add_coordinate("x", "", "m").map(|_| ()));
        assert_eq!(
            err.unwrap_err().to_string(),
            "`x` is declared twice (by component `cart` and by component `cart`)"
        );
        assert_eq!(sys.parameter("zeta").unwrap_err().to_string(), "the model has no parameter `zeta`");
    })
}

#[test]
fn descriptions_refuse_what_the_emitter_cannot_place() {
    kane::with_new_arena(|| {
        let (mut sys, q, _, _, _) = pendulum();
        sys.add_output("height", "bob height", "m", Expr::constant("h") * q.cos());
        let err = sys.describe("pendulum", "", "test").unwrap_err();
        assert_eq!(
            err.to_string(),
            "output `height` depends on `h`, which is not a declared coordinate, speed or parameter"
        );
    });
    kane::with_new_arena(|| {
        let (mut sys, q, _, _, _) = pendulum();
        let t = sys.add_input("T", "torque", "N m").unwrap();
        sys.add_output("power", "input power", "W", t * q);
        let err = sys.describe("pendulum", "", "test").unwrap_err();
        assert!(err.to_string().starts_with("output `power` depends on `T`, an input"), "{err}");
    });
    kane::with_new_arena(|| {
        let (mut sys, _, _, _, bob) = pendulum();
        let f = Expr::dynamic("F");
        sys.add_element(Element::Force { force: f * sys.frame().y(), on: bob, from: sys.origin() });
        let err = sys.describe("pendulum", "", "test").unwrap_err();
        assert_eq!(
            err.to_string(),
            "the equations depend on `F`, which is not a declared coordinate, speed, input or parameter"
        );
    });
}

/// A sliding puck with its speeds in its own turning frame (`u1` forward, `u2` to the left,
/// `u3` its turning rate): `q1' = cos(q3) u1 - sin(q3) u2`, `q2' = sin(q3) u1 + cos(q3) u2`. Kane's
/// equations are then `m (u1' - u3 u2) = F`, `m (u2' + u3 u1) = 0`, `I u3' = 0` for a force `F`
/// along the puck's heading: checked in numbers at a random state. A knife edge (no sideways
/// sliding, `u2 = 0`) taken back leaves the sliding speed independent again.
#[test]
fn coordinates_may_have_kinematics_of_their_own() {
    kane::with_new_arena(|| {
        let n = ReferenceFrame::new("N");
        let mut sys = System::new("puck", n, Point::new("O"));
        let (q1, u1) = sys.add_coordinate("q1", "x", "m").unwrap();
        let (q2, u2) = sys.add_coordinate("q2", "y", "m").unwrap();
        let (q3, u3) = sys.add_coordinate("q3", "heading", "rad").unwrap();
        let m = sys.add_parameter("m", "mass", "kg").unwrap();
        let i = sys.add_parameter("i", "moment of inertia", "kg m^2").unwrap();
        let f = sys.add_input("F", "push along the heading", "N").unwrap();
        sys.set_kinematics(q1, q3.cos() * u1 - q3.sin() * u2).unwrap();
        sys.set_kinematics(q2, q3.sin() * u1 + q3.cos() * u2).unwrap();
        let a = ReferenceFrame::new("A").orient_axis(n, &n.z(), q3);
        let centre = sys.origin().locate_new("P", q1 * n.x() + q2 * n.y());
        let z = Expr::zero();
        sys.add_body(RigidBody::new("puck", centre, a, m, Inertia::new(a, z, z, i, z, z, z)));
        sys.add_element(Element::Force { force: f * a.x(), on: centre, from: sys.origin() });
        // A knife edge, then taken back.
        let knife = centre.vel(n).unwrap().dot(&a.y()).unwrap();
        sys.add_nonholonomic_constraint(knife);
        sys.make_speed_dependent(u2);
        sys.remove_nonholonomic_constraint(knife).unwrap();
        sys.make_speed_independent(u2);
        assert!(sys.remove_nonholonomic_constraint(knife).is_err(), "taken back once only");
        let eqs = sys.describe("puck", "a sliding puck", "test").unwrap().equations;
        assert!(eqs.dependent_speeds.is_empty() && eqs.constraint_matrix.is_empty());
        assert_eq!(eqs.kinematics[0], q3.cos() * u1 - q3.sin() * u2);
        let values = [
            (q1, 0.3),
            (q2, -1.2),
            (q3, 0.7),
            (u1, 2.0),
            (u2, -0.4),
            (u3, 1.3),
            (m, 3.0),
            (i, 0.5),
            (f, 5.0),
        ];
        let at = |e: Expr| {
            kane::Interpreter::new(&[e])
                .eval(|s| values.iter().find(|v| v.0 == s.expr()).map_or(f64::NAN, |v| v.1))[0]
        };
        let (mm, ff) = (&eqs.mass_matrix, &eqs.forcing);
        let expected_m = [[3.0, 0.0, 0.0], [0.0, 3.0, 0.0], [0.0, 0.0, 0.5]];
        // M u' = F with F = [F + m u3 u2, -m u3 u1, 0].
        let expected_f = [5.0 + 3.0 * 1.3 * -0.4, -3.0 * 1.3 * 2.0, 0.0];
        for r in 0..3 {
            for c in 0..3 {
                assert!((at(mm[r][c]) - expected_m[r][c]).abs() < 1e-14, "M[{r}][{c}]");
            }
            assert!((at(ff[r]) - expected_f[r]).abs() < 1e-14, "F[{r}] = {}", at(ff[r]));
        }
        let bad = Expr::dynamic("q9");
        assert!(sys.set_kinematics(bad, u1).unwrap_err().to_string().contains("q9"));
    })
}

/// The reduced linear model's speeds: a reduced coordinate brings its own, and a speed may be kept
/// without its coordinate (an ignorable one's: the puck's sideways sliding); a dependent speed may
/// not be kept.
#[test]
fn reduced_speeds_follow_their_coordinates_or_stand_alone() {
    kane::with_new_arena(|| {
        let build = |knife: bool| {
            let n = ReferenceFrame::new("N");
            let mut sys = System::new("puck", n, Point::new("O"));
            let (q1, u1) = sys.add_coordinate("q1", "x", "m").unwrap();
            let (q2, u2) = sys.add_coordinate("q2", "y", "m").unwrap();
            let (q3, u3) = sys.add_coordinate("q3", "heading", "rad").unwrap();
            let m = sys.add_parameter("m", "mass", "kg").unwrap();
            sys.set_kinematics(q1, q3.cos() * u1 - q3.sin() * u2).unwrap();
            sys.set_kinematics(q2, q3.sin() * u1 + q3.cos() * u2).unwrap();
            let a = ReferenceFrame::new("A").orient_axis(n, &n.z(), q3);
            let centre = sys.origin().locate_new("P", q1 * n.x() + q2 * n.y());
            let z = Expr::zero();
            sys.add_body(RigidBody::new("puck", centre, a, m, Inertia::new(a, z, z, m, z, z, z)));
            if knife {
                sys.add_nonholonomic_constraint(centre.vel(n).unwrap().dot(&a.y()).unwrap());
                sys.make_speed_dependent(u2);
            }
            sys.add_reduced_coordinate(q3);
            sys.add_reduced_speed(u2);
            (sys.describe("puck", "a puck", "test"), u2, u3)
        };
        let (model, u2, u3) = build(false);
        assert_eq!(model.unwrap().roles.reduced_speeds, [u3, u2]);
        let refused = build(true).0.unwrap_err().to_string();
        assert!(refused.contains("reduced speed") && refused.contains("u2"), "{refused}");
    })
}

/// A first-order state without a speed: a cart pushed by a force `f` that lags a commanded force
/// `F` with time constant `tau` (`f' = (F - f) / tau`), as a tyre's relaxed force lags its slip.
/// The cart's equation is `m u' = f`; the state's rate is its own; the reduced model may keep it.
/// A state given no kinematics is refused.
#[test]
fn a_state_without_a_speed_has_its_own_rate() {
    kane::with_new_arena(|| {
        let build = |rate: bool| {
            let n = ReferenceFrame::new("N");
            let mut sys = System::new("cart", n, Point::new("O"));
            let (x, u) = sys.add_coordinate("x", "position", "m").unwrap();
            let f = sys.add_state("f", "the force on the cart, lagging", "N").unwrap();
            let m = sys.add_parameter("m", "mass", "kg").unwrap();
            let tau = sys.add_parameter("tau", "time constant", "s").unwrap();
            let command = sys.add_input("F", "commanded force", "N").unwrap();
            if rate {
                sys.set_kinematics(f, (command - f) / tau).unwrap();
            }
            let cart = sys.origin().locate_new("P", x * n.x());
            sys.add_particle(Particle::new("cart", cart, m));
            sys.add_element(Element::Force { force: f * n.x(), on: cart, from: sys.origin() });
            sys.add_reduced_coordinate(x);
            sys.add_reduced_coordinate(f);
            (sys.describe("cart", "a cart with a lagging force", "test"), [x, f, u, m, tau, command])
        };
        let (model, [x, f, u, m, tau, command]) = build(true);
        let model = model.unwrap();
        let eqs = &model.equations;
        assert_eq!((eqs.coordinates.len(), eqs.speeds.len()), (2, 1));
        assert_eq!(eqs.kinematics, [u, (command - f) / tau]);
        assert_eq!(eqs.mass_matrix, [[m]]);
        assert_eq!(eqs.forcing, [f]);
        assert_eq!(
            (model.roles.reduced_coordinates.clone(), model.roles.reduced_speeds.clone()),
            (vec![x, f], vec![u])
        );
        // The emitter takes it: two coordinates, one speed.
        let source = kane::emit_model(&model);
        assert!(source.contains("NQ: usize = 2") && source.contains("NU: usize = 1"), "{}", &source[..3000]);
        let refused = build(false).0.unwrap_err().to_string();
        assert!(refused.contains("`f` has no kinematic differential equation"), "{refused}");
    })
}

/// A state's rate and an output may be written with other coordinates' rates (a tyre's relaxed
/// slip with its contact point's velocity): a damper's lagging force `f' = (c x' - f) / tau` on a
/// cart whose position rate is its speed, and its power `f x'` as an output; both come out in the
/// speeds.
#[test]
fn rates_in_a_states_kinematics_and_an_output_are_the_speeds() {
    kane::with_new_arena(|| {
        let n = ReferenceFrame::new("N");
        let mut sys = System::new("cart", n, Point::new("O"));
        let (x, u) = sys.add_coordinate("x", "position", "m").unwrap();
        let f = sys.add_state("f", "the damper's force, lagging", "N").unwrap();
        let m = sys.add_parameter("m", "mass", "kg").unwrap();
        let c = sys.add_parameter("c", "damping", "N s/m").unwrap();
        let tau = sys.add_parameter("tau", "time constant", "s").unwrap();
        sys.set_kinematics(f, (c * x.dt() - f) / tau).unwrap();
        let cart = sys.origin().locate_new("P", x * n.x());
        sys.add_particle(Particle::new("cart", cart, m));
        sys.add_element(Element::Force { force: -(f * n.x()), on: cart, from: sys.origin() });
        let power = -(f * cart.vel(n).unwrap().dot(&n.x()).unwrap());
        sys.add_output("power", "the damper's power on the cart", "W", power);
        let model = sys.describe("cart", "a cart with a lagging damper", "test").unwrap();
        assert_eq!(model.equations.kinematics, [u, (c * u - f) / tau]);
        let output = model.outputs.iter().find(|o| o.name == "power").unwrap();
        let at = output.expr.eval(&[(u, 0.7), (f, 3.0), (x, 0.2)]);
        assert!((at + 3.0 * 0.7).abs() < 1e-15, "{}", output.expr);
    })
}
