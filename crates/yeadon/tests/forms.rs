//! The 2011 (`name=value`, yeadon 0.8-0.95 names) and 2014 (`name: value`) file forms of the same
//! rider give the same body; old names in YAML files are renames.

use yeadon::{Configuration, Human, Measurements, Options};

fn human(meas: &str, meas_name: &str, cfg: &str, cfg_name: &str) -> Human {
    let m = Measurements::parse(meas, meas_name).unwrap();
    let c = Configuration::parse(cfg, cfg_name).unwrap();
    Human::new(&m, &c, &Options::default()).unwrap()
}

fn check_same(a: &Human, b: &Human) {
    assert_eq!(a.configuration(), b.configuration());
    assert_eq!(a.mass(), b.mass());
    assert_eq!(a.center_of_mass(), b.center_of_mass());
    assert_eq!(a.inertia(), b.inertia());
}

#[test]
fn jason_2011_and_2014_files_are_the_same_body() {
    let new = human(
        include_str!("data/JasonYeadonMeas.txt"),
        "JasonYeadonMeas.txt",
        include_str!("data/JasonRigidYeadonCFG.txt"),
        "JasonRigidYeadonCFG.txt",
    );
    let old = human(
        include_str!("data/JasonYeadonMeas2011.txt"),
        "JasonYeadonMeas2011.txt",
        include_str!("data/JasonRigidYeadonCFG2011.txt"),
        "JasonRigidYeadonCFG2011.txt",
    );
    check_same(&new, &old);
    assert_eq!(new.configuration().get("somersault"), Some(0.284488668));
}

#[test]
fn a_byte_order_mark_is_accepted() {
    let meas = include_str!("data/male1.txt");
    let a = human(meas, "male1.txt", "", "none");
    let b = human(&format!("\u{feff}{meas}"), "male1.txt", "\u{feff}somersault: 0\n", "cfg");
    check_same(&a, &b);
}

/// The same pose written three ways: current names, old names in YAML (yeadon 1.0 sense, a pure
/// rename) and old names in the 2011 form (yeadon 0.8 sense).
#[test]
fn old_names_mean_what_their_yeadon_version_meant() {
    let meas = include_str!("data/male1.txt");
    let current = "CA1extension: -0.4\nCA1adduction: -0.2\nCA1rotation: 0.3\nA1A2extension: -0.9\n\
                   CB1extension: -0.4\nCB1abduction: -0.2\nCB1rotation: -0.3\nB1B2extension: -0.9\n\
                   PJ1extension: -1.0\nPK1extension: -1.0\nJ1J2flexion: 0.5\nK1K2flexion: 0.5\nPTbending: 0.1\n";
    let yaml = "CA1elevation: -0.4\nCA1abduction: -0.2\nCA1rotation: 0.3\nA1A2flexion: -0.9\n\
                CB1elevation: -0.4\nCB1abduction: -0.2\nCB1rotation: -0.3\nB1B2flexion: -0.9\n\
                PJ1flexion: -1.0\nPK1flexion: -1.0\nJ1J2flexion: 0.5\nK1K2flexion: 0.5\nPTfrontalFlexion: 0.1\n";
    let old = "CA1elevation=0.4\nCA1abduction=0.2\nCA1rotation=0.3\nA1A2flexion=0.9\n\
               CB1elevation=0.4\nCB1abduction=-0.2\nCB1rotation=0.3\nB1B2flexion=0.9\n\
               PJ1flexion=1.0\nPK1flexion=1.0\nJ1J2flexion=0.5\nK1K2flexion=0.5\nPTfrontalFlexion=0.1\n";
    let a = human(meas, "male1.txt", current, "current.txt");
    check_same(&a, &human(meas, "male1.txt", yaml, "yaml.txt"));
    check_same(&a, &human(meas, "male1.txt", old, "old.txt"));
}
