//! FogMwd as an FMI 2.0 co-simulation FMU: the C ABI over the `fogmwd` engine.
//!
//! The FMI plumbing (the 34 functions, the state machine, no panic across the ABI, the saved
//! state) is the workspace's one implementation in the `fmi2` crate, shared with the
//! DrillModel FMU; this crate supplies what is FogMwd's own: the variable table
//! ([`variables`]), what an instance simulates ([`model`]), and the saved-state identity
//! ([`state`]). The [`fmi2::Model`] implementation below is the whole seam.
// The FMI standard names its types, constants and functions in C style; we keep its spelling.
#![allow(non_snake_case)]
// The variable table's rows are normalised one by one (fmi2::variables!): one level per row.
#![recursion_limit = "512"]

pub mod model;
pub mod state;
pub mod variables;

pub use fmi2::types::*;
pub use fmi2::State;
use model::{Model, Values};
use std::path::Path;
use variables::VARIABLES;

/// What the FMU state (§2.1.8) saves: everything that evolves, nothing that belongs to the
/// importer (callbacks, instance name, logging).
pub type Saved = fmi2::Saved<Model>;

impl fmi2::Model for Model {
    const NAME: &'static str = "FogMwd";
    const DESCRIPTION: fmi2::Description = variables::DESCRIPTION;
    const STATE_MAGIC: &'static [u8; 16] = state::MAGIC;
    const STATE_VERSION: u32 = state::FORMAT_VERSION;

    fn initialize(values: &Values, resources: Option<&Path>, t0: f64) -> Result<Self, String> {
        Model::new(values, resources, t0)
    }

    fn write_outputs(&self, values: &mut Values) {
        Model::write_outputs(self, values)
    }

    fn advance(&mut self, t_end: f64, values: &Values) -> fmi2::StepReport {
        let report = self.advance_to(t_end, values);
        fmi2::StepReport {
            events: report.events,
            ended: report.past_end.then(|| {
                format!(
                    "the built-in trajectory ends at {} s (plan.duration), before t + h = {t_end} s; the outputs are those at its end",
                    self.time()
                )
            }),
        }
    }

    fn time_reached(&self) -> f64 {
        self.time()
    }

    fn check_step(&self, t: f64, h: f64, values: &Values) -> Result<(), String> {
        Model::check_step(self, t, h, values)
    }

    fn check_restored(&self, values: &Values, start_time: f64, time: f64) -> Result<(), String> {
        Model::check_restored(self, values, start_time, time)
    }
}

fmi2::export_fmi2!(Model);

/// The value reference of a variable by name (for tests and tools).
pub fn value_reference(name: &str) -> Option<u32> {
    VARIABLES.iter().find(|v| v.name == name).map(|v| v.vr)
}
