//! The front-wheel flywheel, the GyroBike (`models/src/gyro.rs`): its measured sets, adult and
//! child riders, and the flywheel alone to join to another bicycle's set.

use super::Component;

/// The `gyro` component.
pub struct Gyro;

impl Component for Gyro {
    fn name(&self) -> &'static str {
        "gyro"
    }
    fn sets(&self) -> &'static [(&'static str, &'static str)] {
        &[
            ("gyrobike", include_str!("../../data/params/gyrobike.toml")),
            ("gyrobike-child", include_str!("../../data/params/gyrobike-child.toml")),
            ("gyrobike-frame", include_str!("../../data/params/gyrobike-frame.toml")),
            ("gyrobike-flywheel", include_str!("../../data/params/gyrobike-flywheel.toml")),
        ]
    }
    fn chapter_set(&self) -> &'static str {
        "gyrobike"
    }
    fn own_set(&self) -> Option<&'static str> {
        Some("gyrobike-flywheel")
    }
}
