//! The de Lorenzo flexible rider (`models/src/flexible_rider.rs`): the published sets. Its bodies
//! (lower body on the seat spring, upper body leaning and twisting) are not Yeadon segments, so no
//! Yeadon rider seats on it.

use super::{Component, RiderPart};

/// The `flexible_rider` component.
pub struct FlexibleRider;

impl Component for FlexibleRider {
    fn name(&self) -> &'static str {
        "flexible_rider"
    }
    fn chapter_set(&self) -> &'static str {
        "delorenzo"
    }
    fn rider(&self) -> RiderPart {
        RiderPart::Unsupported(
            "its lower and upper bodies are de Lorenzo's (a seat spring, a lumbar joint with lean and \
             twist), which do not map onto Yeadon's segments without joint stiffnesses and damping that \
             Yeadon measurements do not give",
        )
    }
}
