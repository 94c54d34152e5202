//! Polar panels in SVG: a disc of radius 1 with rings and spokes in degrees, and each series
//! through `(angle [deg], radius)` points (phasors from the centre), its legend beside the disc.

use super::scale::tick_label;
use super::svg::{color, escape, legend, legend_width};
use super::Panel;
use std::fmt::Write;

/// Radius of a polar panel's disc.
pub(super) const POLAR_RADIUS: f64 = 100.0;
/// Room left of a polar disc and above and below it, for the angle labels.
pub(super) const POLAR_MARGIN: f64 = 44.0;
/// Rings of a polar panel (its radius axis, 0 to 1).
const POLAR_RINGS: [f64; 5] = [0.2, 0.4, 0.6, 0.8, 1.0];
/// Angle of a polar panel's spokes and labels, in degrees.
pub(super) const POLAR_SPOKES: [u32; 8] = [0, 45, 90, 135, 180, 225, 270, 315];

/// Width of a polar panel's cell: the disc with its angle labels and the legend.
pub(super) fn width(panel: &Panel) -> f64 {
    2.0 * (POLAR_RADIUS + POLAR_MARGIN) + legend_width(panel)
}

/// Height of a polar panel: the disc with its angle labels.
pub(super) fn height() -> f64 {
    2.0 * (POLAR_RADIUS + POLAR_MARGIN)
}

/// Draw a polar panel whose cell starts at `x0` and whose disc's room starts at `top` (its title
/// above): rings at [`POLAR_RINGS`] labelled along the spoke at 22.5 degrees, spokes at
/// [`POLAR_SPOKES`] labelled outside the disc, then each series through its `(angle [deg],
/// radius)` points, wider the earlier it is (so a phasor drawn over another leaves it visible),
/// with a dot at its last point if `tip`; points outside the disc are clipped.
pub(super) fn draw(w: &mut String, panel: &Panel, index: usize, x0: f64, top: f64) {
    let r = POLAR_RADIUS;
    let (cx, cy) = (x0 + POLAR_MARGIN + r, top + POLAR_MARGIN + r);
    let at = |angle: f64, radius: f64| {
        let a = angle.to_radians();
        (cx + r * radius * a.cos(), cy - r * radius * a.sin())
    };
    if !panel.title.is_empty() {
        let _ =
            writeln!(w, r#"<text x="{:.2}" y="{:.2}">{}</text>"#, x0 + 10.0, top - 6.0, escape(&panel.title));
    }
    let clip = format!("clip{index}");
    let _ = writeln!(
        w,
        r#"<clipPath id="{clip}"><circle cx="{cx:.2}" cy="{cy:.2}" r="{:.2}"/></clipPath>"#,
        r * 1.04
    );
    for ring in POLAR_RINGS {
        let stroke = if ring == 1.0 { "#000000" } else { "#d0d0d0" };
        let _ = writeln!(
            w,
            r#"<circle cx="{cx:.2}" cy="{cy:.2}" r="{:.2}" fill="none" stroke="{stroke}"/>"#,
            r * ring
        );
    }
    for spoke in POLAR_SPOKES {
        let (ex, ey) = at(spoke.into(), 1.0);
        let _ =
            writeln!(w, r##"<line x1="{cx:.2}" y1="{cy:.2}" x2="{ex:.2}" y2="{ey:.2}" stroke="#d0d0d0"/>"##);
        // Outside the disc, anchored on the side facing it.
        let (lx, ly) = at(spoke.into(), 1.0 + 8.0 / r);
        let (anchor, dy) = match f64::from(spoke).to_radians().cos() {
            c if c > 0.3 => ("start", 4.0),
            c if c < -0.3 => ("end", 4.0),
            _ if spoke == 90 => ("middle", -2.0),
            _ => ("middle", 12.0),
        };
        let _ = writeln!(w, r#"<text x="{lx:.2}" y="{:.2}" text-anchor="{anchor}">{spoke}°</text>"#, ly + dy);
    }
    for ring in POLAR_RINGS {
        let (lx, ly) = at(22.5, ring);
        let _ = writeln!(
            w,
            r##"<text x="{:.2}" y="{:.2}" font-size="10" fill="#606060">{}</text>"##,
            lx + 2.0,
            ly - 2.0,
            tick_label(ring)
        );
    }
    let _ = writeln!(w, r#"<g clip-path="url(#{clip})">"#);
    let n = panel.series.len();
    for (k, s) in panel.series.iter().enumerate() {
        let color = color(s);
        let points: Vec<(f64, f64)> =
            s.points.iter().filter(|p| p.0.is_finite() && p.1.is_finite()).map(|&(a, d)| at(a, d)).collect();
        let width = 1.8 + 1.2 * (n - 1 - k).min(3) as f64;
        if s.markers {
            for (px, py) in &points {
                let _ = writeln!(w, r#"<circle cx="{px:.2}" cy="{py:.2}" r="2.2" fill="{color}"/>"#);
            }
        } else if points.len() > 1 {
            let dash = if s.dashed { r#" stroke-dasharray="6 4""# } else { "" };
            let text: Vec<String> = points.iter().map(|(px, py)| format!("{px:.2},{py:.2}")).collect();
            let _ = writeln!(
                w,
                r#"<polyline fill="none" stroke="{color}" stroke-width="{width:.1}" stroke-linecap="round"{dash} points="{}"/>"#,
                text.join(" ")
            );
        }
        if let (true, Some((px, py))) = (s.tip, points.last()) {
            let _ = writeln!(w, r#"<circle cx="{px:.2}" cy="{py:.2}" r="3.5" fill="{color}"/>"#);
        }
    }
    let _ = writeln!(w, "</g>");
    legend(w, panel, cx + r + POLAR_MARGIN, top);
}
