//! The stadium: the cross-section of Yeadon's solids, a rectangle capped by two half discs.
//!
//! A stadium has radius `r` and straight sides of length `2 t` along its long axis (x, medio-lateral,
//! unless turned front to back): width `2 (t + r)`, depth `2 r`, perimeter `4 t + 2 pi r`. From a
//! perimeter `p` and width `w`: `t = (pi w - p) / (2 pi - 4)`, `r = (p - 2 w) / (2 pi - 4)`.

use std::f64::consts::PI;

/// Which way a stadium's long axis points.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Alignment {
    /// Along x, side to side (every stadium but the heel).
    MedioLateral,
    /// Along y, front to back (the heel, `Lj6`, `Lk6`).
    AnteroPosterior,
}

/// A stadium cross-section.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stadium {
    /// Radius of the half discs \[m\].
    pub radius: f64,
    /// Half the length of the straight sides \[m\]; zero for a circle.
    pub thickness: f64,
    /// Direction of the long axis.
    pub alignment: Alignment,
}

/// How a stadium was obtained from its measurements.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Fit {
    /// As measured.
    Exact(Stadium),
    /// The measurements give a negative thickness (perimeter/width at least pi, or depth greater
    /// than width); like the yeadon package, the stadium was made a circle: the same perimeter, or for
    /// a depth and width, the width as diameter. `ratio` is perimeter/width (or depth/width).
    MadeCircle {
        /// The circle used.
        stadium: Stadium,
        /// perimeter / width, or depth / width.
        ratio: f64,
    },
    /// The perimeter is at most twice the width: no stadium (nor any convex section) has it.
    Impossible,
}

impl Stadium {
    /// A circle of perimeter `perimeter`.
    pub fn circle(perimeter: f64) -> Stadium {
        Stadium { radius: perimeter / (2.0 * PI), thickness: 0.0, alignment: Alignment::MedioLateral }
    }

    /// A stadium of thickness `t` and radius `r`.
    pub fn new(thickness: f64, radius: f64) -> Stadium {
        Stadium { radius, thickness, alignment: Alignment::MedioLateral }
    }

    /// The stadium of perimeter `p` and width `w`.
    pub fn from_perimeter_width(p: f64, w: f64) -> Fit {
        let thickness = (PI * w - p) / (2.0 * PI - 4.0);
        let radius = (p - 2.0 * w) / (2.0 * PI - 4.0);
        if radius <= 0.0 {
            Fit::Impossible
        } else if thickness < 0.0 {
            Fit::MadeCircle { stadium: Stadium::circle(p), ratio: p / w }
        } else {
            Fit::Exact(Stadium::new(thickness, radius))
        }
    }

    /// The stadium of depth `d` (= 2 r) and width `w` (the shoulders, `Ls4`).
    pub fn from_depth_width(d: f64, w: f64) -> Fit {
        let radius = 0.5 * d;
        let thickness = 0.5 * w - radius;
        if thickness < 0.0 {
            Fit::MadeCircle { stadium: Stadium::new(0.0, 0.5 * w), ratio: d / w }
        } else {
            Fit::Exact(Stadium::new(thickness, radius))
        }
    }

    /// The same stadium with its long axis turned front to back.
    pub fn turned(self) -> Stadium {
        Stadium { alignment: Alignment::AnteroPosterior, ..self }
    }

    /// Full width along the long axis \[m\].
    pub fn width(&self) -> f64 {
        2.0 * (self.thickness + self.radius)
    }

    /// Perimeter \[m\].
    pub fn perimeter(&self) -> f64 {
        4.0 * self.thickness + 2.0 * PI * self.radius
    }

    /// Area \[m^2\].
    pub fn area(&self) -> f64 {
        4.0 * self.radius * self.thickness + PI * self.radius * self.radius
    }
}

impl Fit {
    /// The stadium, whether exact or made a circle; `None` if impossible.
    pub fn stadium(self) -> Option<Stadium> {
        match self {
            Fit::Exact(s) | Fit::MadeCircle { stadium: s, .. } => Some(s),
            Fit::Impossible => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(fit: Fit, expected: Option<(f64, f64, bool)>) {
        match (fit, expected) {
            (Fit::Exact(s), Some((t, r, false)))
            | (Fit::MadeCircle { stadium: s, .. }, Some((t, r, true))) => {
                assert!((s.thickness - t).abs() < 1e-15 && (s.radius - r).abs() < 1e-15, "{s:?}");
            }
            (Fit::Impossible, None) => {}
            (fit, expected) => panic!("got {fit:?}, expected {expected:?}"),
        }
    }

    #[test]
    fn perimeter_and_width_round_trip() {
        let s = Stadium::new(0.03, 0.1);
        check(Stadium::from_perimeter_width(s.perimeter(), s.width()), Some((0.03, 0.1, false)));
    }

    #[test]
    fn perimeter_too_long_for_its_width_makes_a_circle() {
        check(Stadium::from_perimeter_width(3.5, 1.0), Some((0.0, 3.5 / (2.0 * PI), true)));
        check(Stadium::from_depth_width(2.0, 1.0), Some((0.0, 0.5, true)));
    }

    #[test]
    fn perimeter_too_short_for_its_width_is_impossible() {
        check(Stadium::from_perimeter_width(2.0, 1.0), None);
        check(Stadium::from_perimeter_width(1.9, 1.0), None);
    }

    #[test]
    fn depth_and_width() {
        check(Stadium::from_depth_width(0.2, 0.5), Some((0.15, 0.1, false)));
        assert!((Stadium::circle(1.0).area() - 1.0 / (4.0 * PI)).abs() < 1e-15);
    }
}
