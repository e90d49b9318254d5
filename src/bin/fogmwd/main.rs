//! `fogmwd`: the command-line front end. Adapters only: parse, call the core, format.

mod allan;
mod can;
mod fmu;
mod frames;
mod listing_args;
mod noise;
mod other_listing;
mod plot;
mod process;
mod psins;
mod sensor_args;
mod simulate;
mod survey;
mod trajectory;
mod turntable;
mod well_args;
mod wellpath;
mod witsml;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "fogmwd",
    version,
    about = "FOG measurement-while-drilling surveying"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run the paper's semi-physical simulation on the standard trajectory and print the
    /// maximum-error table.
    Simulate(simulate::SimulateArgs),
    /// The station listing of one run (MD, I, A, TVD, N, E, DLS, NEV and HLA covariances) from the
    /// smoothed definitive survey or the real-time filter, as table, CSV, JSON and plots.
    Survey(survey::SurveyArgs),
    /// Encode a generated well, through the sensor model, as FPGA frames (the bench's FPGA side).
    Frames(frames::FramesArgs),
    /// Process a recorded run: the tool's frame log and the rig's depth log to the station
    /// listing (clock alignment, QC, table, CSV, JSON, LAS 2.0, plots; docs/process.md).
    Process(process::ProcessArgs),
    /// Turntable programs as FPGA frames, and the static analysis of a frame log (HIL bench).
    Turntable(turntable::TurntableArgs),
    /// Write a generated trajectory (truth and error-free 100 Hz sensor samples) as CSV.
    Trajectory(trajectory::TrajectoryArgs),
    /// Overlapping Allan deviation of a recorded-format noise file: table, PNG, derived figures.
    Allan(allan::AllanArgs),
    /// Write synthetic prototype sensor noise in the recorded-noise format.
    Noise(noise::NoiseArgs),
    /// Convert a PSINS text IMU log (e.g. lasergyro.imu) to the recorded-noise format.
    ConvertPsins(psins::ConvertPsinsArgs),
    /// Build the FMI 2.0 co-simulation FMU target/fmu/FogMwd.fmu (runs cargo build for the library).
    Fmu(fmu::FmuArgs),
    /// Compute station positions from a survey (MD, inclination, azimuth) with a well-path method.
    Wellpath(wellpath::WellpathArgs),
    /// The tool's CAN message set: the DBC file, CAN frames of a frame log, decoding, the
    /// survey messages of a station, the telemetry-budget table.
    Can(can::CanArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let done = |r: Result<(), String>| r.map(|()| ExitCode::SUCCESS);
    // A subcommand's own exit code (`turntable --analyse`: 1 when a limit is exceeded) comes
    // back through here; an error is exit code 2.
    let result = match cli.command {
        Command::Turntable(args) => turntable::run(&args),
        Command::Simulate(args) => done(simulate::run(&args)),
        Command::Survey(args) => done(survey::run(&args)),
        Command::Trajectory(args) => done(trajectory::run(&args)),
        Command::Frames(args) => done(frames::run(&args)),
        Command::Process(args) => done(process::run(&args)),
        Command::Wellpath(args) => done(wellpath::run(&args)),
        Command::Allan(args) => done(allan::run(&args)),
        Command::Noise(args) => done(noise::run(&args)),
        Command::ConvertPsins(args) => done(psins::run(&args)),
        Command::Fmu(args) => done(fmu::run(&args)),
        Command::Can(args) => done(can::run(&args)),
    };
    match result {
        Ok(code) => code,
        Err(message) => {
            eprintln!("fogmwd: error: {message}");
            ExitCode::from(2)
        }
    }
}
