//! Tyre laws: a bicycle tyre's lateral force and self-aligning moment from its slip angle, camber
//! angle and normal load, linear (per unit load) or Pacejka's Magic Formula 1989 as fitted to
//! measured bicycle tyres, each with the relaxation length over which the force builds up.
//!
//! One convention throughout, in the tyre's own axes at the contact (x along the wheel's heading in
//! the ground plane, y to the right, z down, as Moore's ground frame): the slip angle
//! `alpha = atan2(v_y, v_x)` of the contact point's velocity (positive sliding to the right), the
//! camber angle `gamma` positive when the wheel's top leans to the right, the normal load `fz >= 0`,
//! the ground's force on the tyre `fy` along y and its moment `mz` about z (positive turns the wheel
//! to the right). A real tyre's slip force opposes the sliding (`fy < 0` for `alpha > 0`), its camber
//! thrust points towards the lean (`fy > 0` for `gamma > 0`) and its aligning moment turns the wheel
//! towards its velocity (`mz > 0` for `alpha > 0`): the tests check every built-in tyre for all three.

mod magic_formula;

pub use magic_formula::MagicFormula89;

use serde::Deserialize;

/// The force and moment of a tyre on the ground.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TyreForces {
    /// Lateral force on the tyre along y (to the right) \[N\].
    pub fy: f64,
    /// Moment on the wheel about z (down) \[N m\].
    pub mz: f64,
}

/// The linear law: force and moment proportional to the normal load, linear in slip and camber.
#[derive(Clone, Copy, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Linear {
    /// Cornering stiffness per unit load, `-(dfy/dalpha) / fz` \[1/rad\].
    pub cornering: f64,
    /// Camber stiffness per unit load, `(dfy/dgamma) / fz` \[1/rad\].
    pub camber: f64,
    /// Aligning stiffness per unit load, `(dmz/dalpha) / fz` \[m/rad\] (the pneumatic trail times
    /// the cornering stiffness).
    pub aligning: f64,
    /// Camber (twisting) moment stiffness per unit load, `(dmz/dgamma) / fz` \[m/rad\].
    pub camber_moment: f64,
}

impl Linear {
    /// The force and moment at slip angle `alpha`, camber `gamma` \[rad\] and normal load `fz` \[N\].
    pub fn forces(&self, alpha: f64, gamma: f64, fz: f64) -> TyreForces {
        TyreForces {
            fy: fz * (-self.cornering * alpha + self.camber * gamma),
            mz: fz * (self.aligning * alpha + self.camber_moment * gamma),
        }
    }
}

/// A tyre's law.
#[derive(Clone, Debug, PartialEq)]
pub enum TyreLaw {
    /// Linear in slip and camber, proportional to the load.
    Linear(Linear),
    /// Pacejka's Magic Formula (1989): 32 coefficients, boxed.
    MagicFormula89(Box<MagicFormula89>),
}

impl TyreLaw {
    /// The force and moment at slip angle `alpha`, camber `gamma` \[rad\] and normal load `fz` \[N\].
    pub fn forces(&self, alpha: f64, gamma: f64, fz: f64) -> TyreForces {
        match self {
            TyreLaw::Linear(l) => l.forces(alpha, gamma, fz),
            TyreLaw::MagicFormula89(mf) => mf.forces(alpha, gamma, fz),
        }
    }

    /// The linear law with this law's slopes at zero slip and camber under the load `fz` \[N\]:
    /// what a linear analysis of a model with this tyre uses.
    pub fn linearised(&self, fz: f64) -> Linear {
        match self {
            TyreLaw::Linear(l) => *l,
            TyreLaw::MagicFormula89(mf) => mf.linearised(fz),
        }
    }
}

/// A tyre: its law, its relaxation length and where its numbers come from.
#[derive(Clone, Debug, PartialEq)]
pub struct Tyre {
    /// Its name (`schwalbe-500kpa`).
    pub name: String,
    /// Where its numbers come from.
    pub source: String,
    /// Its law.
    pub law: TyreLaw,
    /// The distance rolled over which the lateral force builds up to its steady value \[m\]:
    /// `(sigma / v) dF/dt + F = F_ss`.
    pub relaxation_length: f64,
}

/// The built-in tyres, each from `data/tyres/NAME.toml`.
pub const BUILTIN_TYRES: [&str; 5] =
    ["schwalbe-300kpa", "schwalbe-400kpa", "schwalbe-500kpa", "kickplate-linear", "kickplate-as-published"];

/// A tyre file's text: a name, a source, a relaxation length and one law table.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TyreFile {
    name: String,
    source: String,
    relaxation_length: f64,
    linear: Option<Linear>,
    magic_formula_89: Option<MagicFormula89>,
}

impl Tyre {
    /// A built-in tyre ([`BUILTIN_TYRES`]).
    pub fn builtin(name: &str) -> Result<Tyre, String> {
        let text = match name {
            "schwalbe-300kpa" => include_str!("../../data/tyres/schwalbe-300kpa.toml"),
            "schwalbe-400kpa" => include_str!("../../data/tyres/schwalbe-400kpa.toml"),
            "schwalbe-500kpa" => include_str!("../../data/tyres/schwalbe-500kpa.toml"),
            "kickplate-linear" => include_str!("../../data/tyres/kickplate-linear.toml"),
            "kickplate-as-published" => include_str!("../../data/tyres/kickplate-as-published.toml"),
            other => {
                return Err(format!(
                    "`{}` is not a built-in tyre ({})",
                    crate::limits::clip(other),
                    BUILTIN_TYRES.join(", ")
                ))
            }
        };
        Tyre::from_toml(text, name)
    }

    /// A tyre from the text of a tyre file (`file` names it in messages): one sentence naming the
    /// culprit where it is not one.
    pub fn from_toml(text: &str, file: &str) -> Result<Tyre, String> {
        let f: TyreFile = toml::from_str(text).map_err(|e| format!("{file}: {}", e.message()))?;
        let law = match (f.linear, f.magic_formula_89) {
            (Some(l), None) => TyreLaw::Linear(l),
            (None, Some(mf)) => TyreLaw::MagicFormula89(Box::new(mf)),
            _ => return Err(format!("{file}: a tyre has one law: a [linear] or a [magic_formula_89] table")),
        };
        if !(f.relaxation_length.is_finite() && f.relaxation_length >= 0.0) {
            return Err(format!(
                "{file}: `relaxation_length = {}` must be a distance, zero or more [m]",
                f.relaxation_length
            ));
        }
        Ok(Tyre { name: f.name, source: f.source, law, relaxation_length: f.relaxation_length })
    }
}

/// Whether a TOML text is a tyre file (it gives a relaxation length) rather than a parameter set.
pub fn is_tyre_file(text: &str) -> bool {
    toml::from_str::<toml::Table>(text).is_ok_and(|t| t.contains_key("relaxation_length"))
}

/// The tyres of a parameter set, rear and front (a part names both, `schwalbe-400kpa`, or one,
/// `rear:schwalbe-500kpa`; a later part wins for its wheels), for the `tyres` component: its
/// linear law's parameters are each tyre's slopes at zero slip and camber per unit load, taken at
/// the wheel's static load (`loads`, found when a system is first built from the set; an edit of
/// the masses afterwards keeps the slopes per unit load, and the forces still scale with the
/// load). A simulation may use the full law instead ([`crate::simulate`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Mounted {
    /// The rear tyre, if named.
    pub rear: Option<Tyre>,
    /// The front tyre, if named.
    pub front: Option<Tyre>,
    /// The static loads \[N\] the slopes were taken at, rear and front; `None` before.
    pub loads: Option<[f64; 2]>,
}

/// The wheels a set part may name a tyre for alone: `rear:NAME`, `front:NAME`.
pub const WHEELS: [&str; 2] = ["rear", "front"];

impl Mounted {
    /// `tyre` on both wheels, its slopes not yet taken.
    pub fn both(tyre: Tyre) -> Mounted {
        Mounted { rear: Some(tyre.clone()), front: Some(tyre), loads: None }
    }

    /// `tyre` on the wheel `wheel` (`rear` or `front`) alone.
    pub fn on(wheel: &str, tyre: Tyre) -> Mounted {
        let (rear, front) = if wheel == WHEELS[0] { (Some(tyre), None) } else { (None, Some(tyre)) };
        Mounted { rear, front, loads: None }
    }

    /// These tyres with `later`'s on the wheels it names, the slopes not yet taken.
    pub fn joined(&self, later: &Mounted) -> Mounted {
        let pick = |a: &Option<Tyre>, b: &Option<Tyre>| b.clone().or_else(|| a.clone());
        Mounted { rear: pick(&self.rear, &later.rear), front: pick(&self.front, &later.front), loads: None }
    }

    /// The rear and front tyres, or the wheel that has none.
    pub fn pair(&self) -> Result<[&Tyre; 2], &'static str> {
        match (&self.rear, &self.front) {
            (Some(rear), Some(front)) => Ok([rear, front]),
            (None, _) => Err(WHEELS[0]),
            (_, None) => Err(WHEELS[1]),
        }
    }
}

/// A set part that names a tyre for one wheel (`rear:schwalbe-500kpa`): the wheel and the rest.
pub fn wheel_part(part: &str) -> Option<(&'static str, &str)> {
    let (wheel, rest) = part.split_once(':')?;
    WHEELS.iter().find(|w| **w == wheel).map(|w| (*w, rest))
}

#[cfg(test)]
mod tests;
