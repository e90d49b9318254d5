//! FogMwd: a fibre-optic-gyro measurement-while-drilling surveying unit in software.
//!
//! Data flows one way: [`scenario`] (truth kinematics, pipe tally, stops) →
//! [`sensor`] (samples, sensor errors) → the [`nav`] mechanization and, in later modules, the
//! Kalman filter → survey output. [`wellpath`] holds the survey calculation methods.
//! The numerical core knows nothing of files or the command line; the `fogmwd` binary does.

pub mod aiding;
pub mod can;
pub mod cpu;
pub mod engine;
pub mod error;
pub mod evaluate;
pub mod filter;
pub mod frame;
pub mod listing;
pub mod montecarlo;
pub mod nav;
pub mod recorded;
pub mod scenario;
pub mod sensor;
pub mod simulation;
pub mod smoother;
pub mod source;
pub mod survey;
pub mod turntable;
pub mod units;
pub mod wellpath;

pub use error::ParamError;
