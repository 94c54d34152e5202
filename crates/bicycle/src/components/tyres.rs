//! Tyres that slip (`models/src/tyres.rs`): a contact, so any model's chapter set with the
//! measured Schwalbe tyre at 400 kPa joined (its slopes at zero slip at the bicycle's static loads,
//! `crate::tyre::Mounted`).

use super::Component;
use crate::params::ParameterSet;
use crate::tyre::{Mounted, Tyre, TyreLaw};
use kane_runtime::ModelInfo;

/// The `tyres` component.
pub struct Tyres;

impl Component for Tyres {
    fn name(&self) -> &'static str {
        "tyres"
    }
    fn chapter_set(&self) -> &'static str {
        "benchmark+schwalbe-400kpa"
    }
    fn own_set(&self) -> Option<&'static str> {
        Some("schwalbe-400kpa")
    }
    fn contact(&self) -> bool {
        true
    }
}

/// The tyre parameters of `info` (by name: `ca_r`, ...) for `tyres` (rear, front) at the static loads `loads`
/// \[N\], rear and front: each tyre's slopes at zero slip and camber and its relaxation length (of
/// the force, and `sigmaz` of the moment where the model relaxes it apart).
pub(crate) fn parameters(tyres: [&Tyre; 2], loads: [f64; 2], info: &ModelInfo) -> Vec<(String, f64)> {
    let mut values = Vec::new();
    for ((tyre, wheel), load) in tyres.into_iter().zip(["r", "f"]).zip(loads) {
        let l = tyre.law.linearised(load);
        let sigma = tyre.relaxation_length;
        let numbers = [l.cornering, l.camber, l.aligning, l.camber_moment, sigma, sigma];
        for (name, value) in ["ca", "cg", "cma", "cmg", "sigma", "sigmaz"].into_iter().zip(numbers) {
            let name = format!("{name}_{wheel}");
            if info.parameter(&name).is_some() {
                values.push((name, value));
            }
        }
    }
    values
}

/// The static normal loads \[N\], rear and front, from a model's outputs `out`; `None` for a model
/// without tyres.
pub(crate) fn static_loads(info: &ModelInfo, out: &[f64]) -> Option<[f64; 2]> {
    Some([out[info.output("load_r")?], out[info.output("load_f")?]])
}

/// Where a model keeps what one tyre's full law needs and gives: its relaxed slip (a coordinate),
/// its camber, load, and the linear law's force and moment (outputs), and its force and moment
/// inputs (which take the full law's difference from the linear one).
pub(crate) struct Wheel<'a> {
    /// The tyre's full law.
    pub law: &'a TyreLaw,
    /// The relaxed slip's coordinate.
    pub slip: usize,
    /// Camber, load, force and moment outputs.
    pub outputs: [usize; 4],
    /// Force and moment inputs.
    pub inputs: [usize; 2],
}

/// The wheels of a model (`info`) whose set mounts tyres with full laws (empty for a model without
/// tyres or a set that gives only the linear law's numbers).
pub(crate) fn wheels<'a>(info: &ModelInfo, set: &'a ParameterSet) -> Vec<Wheel<'a>> {
    let Some(Ok(tyres)) = set.tyres().map(Mounted::pair) else { return Vec::new() };
    let mut wheels = Vec::new();
    for (tyre, wheel) in tyres.into_iter().zip(["r", "f"]) {
        let output = |what: &str| info.output(&format!("{what}_{wheel}"));
        let input = |what: &str| info.inputs.iter().position(|v| v.name == format!("{what}{wheel}"));
        let found = || {
            Some(Wheel {
                law: &tyre.law,
                slip: info.coordinate(&format!("alpha_{wheel}"))?,
                outputs: [output("camber")?, output("load")?, output("force")?, output("moment")?],
                inputs: [input("Fy")?, input("Mz")?],
            })
        };
        wheels.extend(found());
    }
    wheels
}

/// The `kickplate_tyres` component: the kick-plate model's relaxation, for comparing with it by
/// name, with that model's tyre as it applies it and its bicycle.
pub struct KickplateTyres;

impl Component for KickplateTyres {
    fn name(&self) -> &'static str {
        "kickplate_tyres"
    }
    fn chapter_set(&self) -> &'static str {
        "kickplate-balanceassistv1-gabriele+kickplate-as-published"
    }
    fn own_set(&self) -> Option<&'static str> {
        Some("kickplate-as-published")
    }
    fn contact(&self) -> bool {
        true
    }
}
