//! The error-state Kalman filter: error model (F, G, Φ, Q_d), the error state's blocks,
//! predict/update, and the fixed-interval smoother over its history.

pub mod augmented;
pub mod error_state;
pub mod kalman;
pub mod kernels;
pub mod model;
pub mod smoother;

pub use kalman::{Kalman, Observation, UpdateOutcome};
pub use model::{ProcessNoise, StateMat, StateVec};
