//! The error-state Kalman filter: error model (F, G, Φ, Q_d) and predict/update.

pub mod kalman;
pub mod model;

pub use kalman::{Kalman, Observation, UpdateOutcome};
pub use model::{ProcessNoise, StateMat, StateVec};
