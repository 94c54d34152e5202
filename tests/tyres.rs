//! Tyres that slip (`models/src/tyres.rs`, `bicycle::tyre`): the knife-edge limit, the energy
//! balance, the static loads, standstill.

use bicycle::simulate::{simulate, Pulse, SimulationConfig};
use bicycle::System;
use kane_runtime::{eigenvalues, Complex};

/// The reduced model's eigenvalues at speed `v`.
fn eigs(system: &System, v: f64) -> Vec<Complex<f64>> {
    eigenvalues(&bicycle::linear::linearize_reduced(system, v).unwrap().a).unwrap()
}

/// The benchmark bicycle on the kick-plate model's linear tyre with the cornering stiffness
/// times `k` and the relaxation length over `k`, and no camber twisting moment (the one tyre
/// term a knife edge has no counterpart of, which does not vanish as the tyre stiffens).
fn stiffened(k: f64) -> System {
    let set: Vec<(String, f64)> = [("ca", 11.46 * k), ("sigma", 0.175 / k), ("cmg", 0.0)]
        .iter()
        .flat_map(|&(name, x)| ["r", "f"].map(|w| (format!("{name}_{w}"), x)))
        .collect();
    System::new("whipple+tyres", "benchmark+kickplate-linear", &set).unwrap()
}

/// The largest distance from each of `knife`'s eigenvalues to the nearest of `slipping`'s.
fn distance(knife: &[Complex<f64>], slipping: &[Complex<f64>]) -> f64 {
    knife
        .iter()
        .map(|z| slipping.iter().map(|w| (w - z).norm()).fold(f64::INFINITY, f64::min))
        .fold(0.0, f64::max)
}

#[test]
fn stiff_tyres_tend_to_the_knife_edge_as_one_over_the_stiffness() {
    let knife_edge = System::new("whipple", "benchmark", &[]).unwrap();
    for v in [1.0, 3.0, 5.0, 8.0] {
        let knife = eigs(&knife_edge, v);
        let errors: Vec<f64> =
            [1e2, 1e3, 1e4].iter().map(|&k| distance(&knife, &eigs(&stiffened(k), v))).collect();
        // Each tenfold stiffening takes a tenth of the difference: first order in 1/k.
        for pair in errors.windows(2) {
            let ratio = pair[0] / pair[1];
            assert!((9.0..11.0).contains(&ratio), "at {v} m/s the errors {errors:?} do not fall as 1/k");
        }
        assert!(errors[2] < 1e-3, "at {v} m/s: {errors:?}");
        // The four tyre eigenvalues leave: relaxation at v / sigma and lateral tyre springs.
        let fast = eigs(&stiffened(1e4), v).iter().filter(|z| z.norm() > 1e3).count();
        assert_eq!(fast, 4, "at {v} m/s: {:?}", eigs(&stiffened(1e4), v));
    }
}

#[test]
fn at_standstill_the_tyres_are_undamped_springs() {
    let system = System::new("whipple+tyres", "benchmark+schwalbe-400kpa", &[]).unwrap();
    let values = eigs(&system, 0.0);
    assert!(values.iter().all(|z| z.re.is_finite() && z.im.is_finite()));
    let oscillating: Vec<&Complex<f64>> = values.iter().filter(|z| z.im.abs() > 10.0).collect();
    assert_eq!(oscillating.len(), 4, "{values:?}");
    for z in oscillating {
        assert!(z.re.abs() < 1e-10 * z.norm(), "a tyre mode at standstill {z} is damped");
    }
}

#[test]
fn the_tyres_slopes_are_taken_at_the_benchmark_static_loads() {
    // The benchmark bicycle's weight split by its mass centres (Meijaard et al. 2007, Table 1).
    let (g, w) = (9.81, 1.02);
    let masses = [(2.0, 0.0), (85.0, 0.3), (4.0, 0.9), (3.0, w)];
    let front = g * masses.iter().map(|(m, x)| m * x).sum::<f64>() / w;
    let rear = g * masses.iter().map(|(m, _)| m).sum::<f64>() - front;
    let system = System::new("whipple+tyres", "benchmark+schwalbe-400kpa", &[]).unwrap();
    let loads = system.set().tyres().unwrap().loads.unwrap();
    assert!((loads[0] - rear).abs() < 1e-10 * rear && (loads[1] - front).abs() < 1e-10 * front, "{loads:?}");
    let tyre = bicycle::tyre::Tyre::builtin("schwalbe-400kpa").unwrap();
    for (load, wheel) in [(rear, "r"), (front, "f")] {
        let slopes = tyre.law.linearised(load);
        let close = |name: &str, x: f64| {
            (system.value(&format!("{name}_{wheel}")).unwrap() - x).abs() < 1e-12 * x.abs()
        };
        assert!(close("ca", slopes.cornering) && close("cmg", slopes.camber_moment), "{wheel}: {slopes:?}");
    }
    // An edit keeps the slopes per unit load: they are not taken again.
    let heavier = system.with_values(&[("mc".into(), 95.0)]).unwrap();
    assert_eq!(heavier.value("ca_r").unwrap(), system.value("ca_r").unwrap());
}

/// The tyres' power at each output of a simulation of `system`: each lateral force times its
/// contact's lateral velocity and each moment times its wheel's rate about the vertical, the
/// forces by the mounted tyres' full laws when `full`, else the model's linear law.
fn tyre_power(system: &System, q: &[f64], u: &[f64], full: bool) -> f64 {
    let info = system.info();
    let mut out = vec![0.0; info.outputs.len()];
    system.model().outputs(q, u, system.p(), &mut out);
    let o = |name: &str| out[info.output(name).unwrap()];
    let tyres = system.set().tyres().unwrap().pair().unwrap();
    let mut power = 0.0;
    for (tyre, w) in tyres.into_iter().zip(["r", "f"]) {
        let (fy, mz) = if full {
            let slip = q[info.coordinate(&format!("alpha_{w}")).unwrap()].atan();
            let f = tyre.law.forces(slip, o(&format!("camber_{w}")), o(&format!("load_{w}")));
            (f.fy, f.mz)
        } else {
            (o(&format!("force_{w}")), o(&format!("moment_{w}")))
        };
        power += fy * o(&format!("slip_velocity_{w}")) + mz * o(&format!("wheel_yaw_rate_{w}"));
    }
    power
}

#[test]
fn the_tyres_power_is_the_energy_the_bicycle_loses() {
    for (params, full) in [("benchmark+kickplate-linear", false), ("benchmark+schwalbe-400kpa", true)] {
        let system = System::new("whipple+tyres", params, &[]).unwrap();
        let config = SimulationConfig {
            speed: 5.0,
            t_end: 3.0,
            outputs: 3001,
            initial: vec![("u4".into(), 0.5), ("u7".into(), -0.5)],
            linear_tyres: !full,
            ..Default::default()
        };
        let sim = simulate(&system, &config).unwrap();
        assert_eq!(sim.fell, None);
        let power: Vec<f64> =
            sim.q.iter().zip(&sim.u).map(|(q, u)| tyre_power(&system, q, u, full)).collect();
        // Simpson's rule over the even number of intervals.
        let h = sim.t[1] - sim.t[0];
        let mut work = 0.0;
        for k in (0..power.len() - 2).step_by(2) {
            work += h / 3.0 * (power[k] + 4.0 * power[k + 1] + power[k + 2]);
        }
        let lost = sim.energy.last().unwrap() - sim.energy[0];
        assert!(lost < -0.5, "{params}: the tyres dissipate ({lost} J)");
        // 5e-10 and 4e-9 of it measured (the integrator's 1e-10 and Simpson's rule).
        assert!((work - lost).abs() < 5e-8 * lost.abs(), "{params}: work {work} J, energy change {lost} J");
        assert!(sim.residual.iter().all(|r| *r < 1e-10));
    }
}

#[test]
fn a_kick_at_the_rear_contact_pushes_the_bicycle_and_it_recovers() {
    // Inside the self-stable speeds on the Schwalbe tyre (4.04-4.58 m/s), the kick plate's push.
    let system = System::new("whipple+tyres", "benchmark+schwalbe-400kpa", &[]).unwrap();
    let pulse = Pulse::parse("Fyr=100:0.5:0.6").unwrap();
    let config = SimulationConfig {
        speed: 4.3,
        t_end: 12.0,
        outputs: 1201,
        pulses: vec![pulse],
        ..Default::default()
    };
    let sim = simulate(&system, &config).unwrap();
    let info = system.info();
    let (roll, slip) = (info.coordinate("q4").unwrap(), info.coordinate("alpha_r").unwrap());
    // Nothing before the kick; the rear tyre slides right under it.
    assert!(sim.q[..50].iter().all(|q| q[roll].abs() < 1e-12 && q[slip].abs() < 1e-12));
    let peak_slip = sim.q[50..70].iter().map(|q| q[slip]).fold(f64::NEG_INFINITY, f64::max);
    assert!(peak_slip > 1e-3, "rear slip under the kick {peak_slip}");
    let peak = sim.q.iter().map(|q| q[roll].abs()).fold(0.0, f64::max);
    let late = sim.q[1100..].iter().map(|q| q[roll].abs()).fold(0.0, f64::max);
    assert!(peak > 1e-3 && late < peak / 5.0, "roll peak {peak}, late {late}");
}

/// The kick-plate model's numbers (docs/research/kickplate/: its own code run and linearised by
/// central differences): variant `a` as published, `b` with the camber terms' physical signs.
fn kickplate_csv(file: &str) -> Vec<Vec<f64>> {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/research/kickplate").join(file);
    let text = std::fs::read_to_string(&path).unwrap();
    let rows = text.lines().filter(|l| !l.starts_with('#')).skip(1);
    rows.map(|l| l.split(',').map(|x| x.trim().parse::<f64>().unwrap()).collect()).collect()
}

#[test]
fn the_kick_plate_models_eigenvalues_with_its_relaxation_and_bicycle() {
    for (tyre, file) in
        [("kickplate-as-published", "eigenvalues_a.csv"), ("kickplate-linear", "eigenvalues_b.csv")]
    {
        let params = format!("kickplate-balanceassistv1-gabriele+{tyre}");
        let system = System::new("whipple+kickplate_tyres", &params, &[]).unwrap();
        for row in kickplate_csv(file) {
            let v = row[0];
            let theirs: Vec<Complex<f64>> = row[1..].chunks(2).map(|z| Complex::new(z[0], z[1])).collect();
            let ours = eigs(&system, v);
            // Ours are its lateral roots; its four others are the bounce and pitch of its
            // vertical tyre springs (the same at every speed), which a rigid contact has not.
            assert_eq!(ours.len(), theirs.len() - 4, "{tyre} at {v} m/s");
            for z in &ours {
                let nearest = theirs.iter().map(|w| (w - z).norm()).fold(f64::INFINITY, f64::min);
                assert!(
                    nearest < 2e-8 * z.norm().max(1.0),
                    "{tyre} at {v} m/s: {z} is {nearest} from its nearest"
                );
            }
        }
    }
}

#[test]
fn the_kick_plate_models_response_to_its_kick() {
    // Its variant b, 50 N along n2 at the rear contact for 0.1 s at 5 m/s, uncontrolled.
    let system =
        System::new("whipple+kickplate_tyres", "kickplate-balanceassistv1-gabriele+kickplate-linear", &[])
            .unwrap();
    let pulse = Pulse::parse("Fyr=50:0.5:0.6").unwrap();
    let config =
        SimulationConfig { speed: 5.0, t_end: 1.5, outputs: 151, pulses: vec![pulse], ..Default::default() };
    let sim = simulate(&system, &config).unwrap();
    let info = system.info();
    let theirs = kickplate_csv("kick_response_b.csv");
    // Its columns: t, q3, q4, q7, u3, u4, u7, q2, Fry, Ffy, Mrz, Mfz.
    for (column, name) in [(2, "q4"), (3, "q7"), (1, "q3"), (7, "q2")] {
        let k = info.coordinate(name).unwrap();
        let peak = theirs[..151].iter().map(|r| r[column].abs()).fold(0.0, f64::max);
        for (row, q) in theirs.iter().zip(&sim.q) {
            // Its vertical tyre springs and its operating point's 3.2 mm front contact offset
            // are what is left: a few parts in 10^4 of the motion by 1.5 s.
            assert!(
                (row[column] - q[k]).abs() < 5e-4 * peak,
                "{name} at {} s: {} against {}",
                row[0],
                q[k],
                row[column]
            );
        }
    }
}

/// Doria, Roa and Muñoz (2019): "when tire sliding is included, the capsize mode is always
/// stable"; Bulsink et al. (2015): the capsize is stabilised and the weave destabilised "mainly
/// [by] the twisting torque". On the benchmark bicycle that holds for a twisting torque towards
/// the lean of about 0.01 m/rad per unit load, not for the measured Schwalbe tyre as its Magic
/// Formula fit has it (a twisting torque near zero and of either sign at the two wheels' loads).
#[test]
fn the_capsize_is_stabilised_by_the_twisting_torque() {
    let critical = |set: &[(&str, f64)]| {
        let set: Vec<(String, f64)> = set.iter().map(|(n, x)| (n.to_string(), *x)).collect();
        let system = System::new("whipple+tyres", "benchmark+schwalbe-400kpa", &set).unwrap();
        bicycle::modes::critical_speeds(&system, 30.0).unwrap()
    };
    let knife =
        bicycle::modes::critical_speeds(&System::new("whipple", "benchmark", &[]).unwrap(), 30.0).unwrap();
    let measured = critical(&[]);
    let capsize = measured.capsize.expect("the measured tyre's capsize is unstable at speed");
    assert!((4.5..4.7).contains(&capsize), "{measured:?}");
    let twisting = critical(&[("cmg_r", 0.01), ("cmg_f", 0.01)]);
    assert_eq!(twisting.capsize, None, "{twisting:?}");
    assert!(twisting.weave.unwrap() > measured.weave.unwrap() + 0.5, "{twisting:?} against {measured:?}");
    // Without the tyre's moments, the capsize speed is nearly the knife edge's.
    let forces_only = critical(&[("cma_r", 0.0), ("cma_f", 0.0), ("cmg_r", 0.0), ("cmg_f", 0.0)]);
    let ratio = forces_only.capsize.unwrap() / knife.capsize.unwrap();
    assert!((0.97..1.0).contains(&ratio), "{forces_only:?} against {knife:?}");
}

/// A tyre of one's own, as a file among the parts of a set; a file that is not one is refused in one
/// sentence naming it.
#[test]
fn a_tyre_file_is_a_part_of_a_set() {
    let dir = std::env::temp_dir().join(format!("tyre-file-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("my-tyre.toml");
    let text = "name = \"mine\"\nsource = \"a test\"\nrelaxation_length = 0.2\n\n[linear]\ncornering = 12.0\ncamber = 0.8\naligning = 0.25\ncamber_moment = 0.004\n";
    std::fs::write(&file, text).unwrap();
    let params = format!("benchmark+{}", file.display());
    let system = System::new("whipple+tyres", &params, &[]).unwrap();
    assert_eq!((system.value("ca_f").unwrap(), system.value("sigma_r").unwrap()), (12.0, 0.2));
    assert!(system.warnings().is_empty(), "{:?}", system.warnings());
    std::fs::write(&file, text.replace("relaxation_length = 0.2", "relaxation_length = -1")).unwrap();
    let err = System::new("whipple+tyres", &params, &[]).unwrap_err().to_string();
    assert!(
        err.contains("my-tyre.toml") && err.contains("relaxation_length") && !err.contains('\n'),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A tyre for each wheel (`rear:NAME`, `front:NAME`; a later part wins for its wheel), each wheel's
/// slopes at its own load; a wheel left without one is named.
#[test]
fn each_wheel_may_have_its_own_tyre() {
    let system = System::new("whipple+tyres", "benchmark+schwalbe-300kpa+rear:schwalbe-500kpa", &[]).unwrap();
    let loads = system.set().tyres().unwrap().loads.unwrap();
    let slope =
        |name: &str, load: f64| bicycle::tyre::Tyre::builtin(name).unwrap().law.linearised(load).cornering;
    let close = |a: f64, b: f64| (a - b).abs() < 1e-12 * b;
    assert!(close(system.value("ca_r").unwrap(), slope("schwalbe-500kpa", loads[0])));
    assert!(close(system.value("ca_f").unwrap(), slope("schwalbe-300kpa", loads[1])));
    let err = System::new("whipple+tyres", "benchmark+front:schwalbe-300kpa", &[]).unwrap_err().to_string();
    assert!(err.starts_with("the rear wheel has no tyre: name one for it (`rear:schwalbe-400kpa`"), "{err}");
    let apart =
        System::new("whipple+tyres", "benchmark+front:schwalbe-300kpa+rear:schwalbe-500kpa", &[]).unwrap();
    assert_eq!(apart.p(), system.p());
}
