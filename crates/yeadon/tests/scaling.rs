//! Scaling every density to the measured total mass, per instance.

use approx::{abs_diff_eq, assert_abs_diff_eq, assert_relative_eq};
use yeadon::{Configuration, Human, Measurements, Options};

fn jason(total_mass: Option<f64>) -> Human {
    let mut m = Measurements::parse(include_str!("data/JasonYeadonMeas.txt"), "JasonYeadonMeas.txt").unwrap();
    m.total_mass = total_mass;
    let cfg = Configuration::parse(include_str!("data/JasonRigidYeadonCFG.txt"), "JasonRigidYeadonCFG.txt")
        .unwrap();
    Human::new(&m, &cfg, &Options::default()).unwrap()
}

fn check(total_mass: f64) {
    let unscaled = jason(None);
    let scaled = jason(Some(total_mass));
    let k = total_mass / unscaled.mass();
    assert_relative_eq!(scaled.mass(), total_mass, max_relative = 1e-13);
    assert_abs_diff_eq!(scaled.body().density_scale(), k, epsilon = 1e-15);
    assert!((scaled.center_of_mass() - unscaled.center_of_mass()).norm() < 1e-15);
    assert_abs_diff_eq!(scaled.inertia(), unscaled.inertia() * k, epsilon = 1e-13);
    for (a, b) in scaled.solids().iter().zip(unscaled.solids()) {
        assert!(abs_diff_eq!(a.density / b.density, k, epsilon = 1e-14), "{}", a.name);
    }
}

#[test]
fn jason_is_scaled_to_his_measured_mass() {
    assert_eq!(jason(Some(83.5)).body().measurements().total_mass, Some(83.5));
    check(83.5);
}

#[test]
fn any_total_mass_is_hit() {
    check(18.96);
    check(120.0);
}

#[test]
fn instances_do_not_share_densities() {
    let (light, heavy) = (jason(Some(50.0)), jason(Some(100.0)));
    let again = jason(Some(50.0));
    assert_eq!(light.mass(), again.mass());
    assert_abs_diff_eq!(heavy.mass(), 100.0, epsilon = 1e-12);
    assert!(jason(None).mass() > 60.0 && jason(None).body().density_scale() == 1.0);
}
