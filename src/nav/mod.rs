//! Navigation core: frames and survey angles, the Earth model, the strapdown mechanization.

pub mod alignment;
pub mod angles;
pub mod earth;
#[cfg(target_arch = "x86_64")]
pub(crate) mod lanes;
pub mod strapdown;
#[cfg(target_arch = "x86_64")]
mod strapdown_avx;
pub mod trig;

pub use angles::SurveyAngles;
pub use earth::Position;
pub use strapdown::{NavState, Strapdown};
