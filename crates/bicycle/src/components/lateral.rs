//! The lateral force input (`models/src/lateral.rs`): the chapter's 1 m point, and the Davis Rigid
//! with rider Jason whose set gives the point BicycleParameters measured.

use super::Component;

/// The `lateral` component.
pub struct Lateral;

impl Component for Lateral {
    fn name(&self) -> &'static str {
        "lateral"
    }
    fn chapter_set(&self) -> &'static str {
        "benchmark+lateral-1m"
    }
    fn own_set(&self) -> Option<&'static str> {
        Some("lateral-1m")
    }
}
