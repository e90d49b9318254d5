//! Navigation core: frames and survey angles, the Earth model, the strapdown mechanization.

pub mod alignment;
pub mod angles;
pub mod earth;
pub mod strapdown;
pub mod trig;

pub use angles::SurveyAngles;
pub use earth::Position;
pub use strapdown::{NavState, Strapdown};
