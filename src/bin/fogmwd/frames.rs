//! `fogmwd frames`: the FPGA side of the bench — a generated well, through the sensor model,
//! encoded as 58-byte frames (src/frame), with a CSV of the drilling inputs and the truth.

use crate::sensor_args::SensorArgs;
use crate::well_args::WellArgs;
use fogmwd::frame::{FrameEncoder, FrameScales, TimingLimits};
use fogmwd::scenario::PipeTally;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct FramesArgs {
    /// Binary frame log to write (58 bytes per frame, src/frame/mod.rs layout)
    #[arg(long, required_unless_present = "describe")]
    pub out: Option<PathBuf>,
    /// Print the frame layout, status bits, CRC and scales as JSON (for tools such as the HIL
    /// bench, which patch frames without restating the layout) and exit
    #[arg(long, conflicts_with = "out")]
    pub describe: bool,
    /// CSV of the drilling inputs and the truth per frame (default: OUT with .csv appended)
    #[arg(long)]
    pub inputs: Option<PathBuf>,
    #[command(flatten)]
    pub sensor: SensorArgs,
    /// Seed of the synthetic noise
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    #[command(flatten)]
    pub well: WellArgs,
}

pub fn run(args: &FramesArgs) -> Result<(), String> {
    let Some(out) = &args.out else {
        println!(
            "{}",
            serde_json::to_string_pretty(&fogmwd::frame::describe()).expect("plain data")
        );
        return Ok(());
    };
    let trajectory = args.well.trajectory(args.seed)?;
    let source = args.sensor.source()?;
    let rate = trajectory.params().sample_rate_hz;
    let mut sensor = args.sensor.sensor(&source, rate, args.seed)?;
    let mut enc = FrameEncoder::new(FrameScales::prototype(), &TimingLimits::default());
    let inputs = args
        .inputs
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("{}.csv", out.display())));
    let create = |p: &PathBuf| {
        File::create(p)
            .map(BufWriter::new)
            .map_err(|e| format!("cannot create {}: {e}", p.display()))
    };
    let (mut bin, mut csv) = (create(out)?, create(&inputs)?);
    let io = |e: std::io::Error| format!("writing frames: {e}");
    writeln!(csv, "time_s,drilling,tally_md_m,connection,truth_inclination_deg,truth_azimuth_deg,truth_toolface_deg").map_err(io)?;
    let mut n = 0u64;
    // The tally: the measured depth of the last pipe connection (changes only at connections).
    let mut tally = PipeTally::new(0.0, trajectory.initial().md);
    for epoch in trajectory.epochs() {
        let t = &epoch.truth;
        tally.advance(t);
        bin.write_all(&enc.encode(&sensor.apply(&epoch.imu), &[25.0; 6]))
            .map_err(io)?;
        let [i, a, f] = t.angles.to_degrees();
        writeln!(
            csv,
            "{},{},{},{},{i},{a},{f}",
            t.time,
            u8::from(t.moving),
            tally.md(),
            u8::from(t.connection)
        )
        .map_err(io)?;
        n += 1;
    }
    bin.flush().map_err(io)?;
    csv.flush().map_err(io)?;
    eprintln!(
        "fogmwd: wrote {n} frames to {} and their inputs to {}",
        out.display(),
        inputs.display()
    );
    Ok(())
}
