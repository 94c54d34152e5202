//! The front-wheel flywheel, the GyroBike (`models/src/gyro.rs`): its measured sets, adult and
//! child riders, and the flywheel alone to join to another bicycle's set.

use super::Component;

/// The `gyro` component.
pub struct Gyro;

impl Component for Gyro {
    fn name(&self) -> &'static str {
        "gyro"
    }
    fn chapter_set(&self) -> &'static str {
        "gyrobike"
    }
    fn own_set(&self) -> Option<&'static str> {
        Some("gyrobike-flywheel")
    }
}
