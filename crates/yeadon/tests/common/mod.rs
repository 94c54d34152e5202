//! What several test files share.

use yeadon::Configuration;

/// yeadon/tests/test_human.py `test_crazy_CFG_regression`: all 21 angles nonzero.
pub fn crazy() -> Configuration {
    let pi = std::f64::consts::PI;
    let mut cfg = Configuration::zero();
    for (name, fraction) in [
        ("somersault", 0.20),
        ("tilt", 0.10),
        ("twist", 0.30),
        ("PTsagittalFlexion", 0.35),
        ("PTbending", -0.18),
        ("TCspinalTorsion", -0.08),
        ("TCsagittalSpinalFlexion", 0.13),
        ("CA1extension", -0.42),
        ("CA1adduction", 0.19),
        ("CA1rotation", 0.38),
        ("CB1extension", -0.13),
        ("CB1abduction", 0.32),
        ("CB1rotation", 0.48),
        ("A1A2extension", -0.45),
        ("B1B2extension", -0.31),
        ("PJ1extension", 0.26),
        ("PJ1adduction", 0.37),
        ("PK1extension", -0.21),
        ("PK1abduction", 0.29),
        ("J1J2flexion", 0.23),
        ("K1K2flexion", 0.41),
    ] {
        cfg.set(name, fraction * pi).unwrap();
    }
    cfg
}
