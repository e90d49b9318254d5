//! `fogmwd frames`: the FPGA side of the bench — a generated well, through the sensor model,
//! encoded as 58-byte frames (src/frame), with a CSV of the drilling inputs and the truth.

use crate::sensor_args::SensorArgs;
use crate::well_args::flag_error;
use crate::well_args::WellArgs;
use fogmwd::frame::{FrameEncoder, FrameScales, TimingLimits};
use fogmwd::scenario::{PipeTally, Trip};
use fogmwd::sensor::VibrationSensitivity;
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
    pub depth: DepthLogArgs,
    /// in: the well drilled from the tie-in (the well flags' run); out: the tool tripped out of
    /// that well from where the run ends (TD) back up to MD 0, stopping at each break-out
    #[arg(long, default_value = "in")]
    pub trip: String,
    /// Speed of the trip out along the hole (m/min, 0.5 to 60)
    #[arg(long, default_value_t = fogmwd::scenario::trip::TRIP_SPEED_DEFAULT_M_PER_MIN)]
    pub trip_speed_m_per_min: f64,
    #[command(flatten)]
    pub well: WellArgs,
}

/// The rig's depth log of the same run (docs/process.md), on the rig's clock, with its faults.
#[derive(clap::Args)]
pub struct DepthLogArgs {
    /// Write the rig's depth log (CSV: rig_time_s,bit_depth_m,hole_depth_m,in_slips) here
    #[arg(long)]
    pub depth_log: Option<PathBuf>,
    /// The rig clock runs this far ahead of the tool's at tool time 0 (s, ±1e6)
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub clock_offset_s: f64,
    /// The rig clock runs this fast against the tool's (ppm, ±1000)
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub clock_drift_ppm: f64,
    /// Rig sample period of the depth log (s, 0.01 to 60)
    #[arg(long, default_value_t = 1.0)]
    pub depth_log_period_s: f64,
    /// Fault: this many single-row depth spikes (+7.5 m), spread evenly over the log
    #[arg(long, default_value_t = 0)]
    pub depth_spikes: usize,
    /// Fault: this many depth rollbacks (the depth reads 0.5 m shallower for 5 s), in the middle
    /// of the second stand on
    #[arg(long, default_value_t = 0)]
    pub depth_rollbacks: usize,
    /// Fault: the log misses stop number N (its rows from 15 s before to 15 s after; 0 = none)
    #[arg(long, default_value_t = 0)]
    pub depth_missing_connection: usize,
    /// Fault: the log starts half-way through the first stand
    #[arg(long)]
    pub depth_start_mid_stand: bool,
}

pub fn run(args: &FramesArgs) -> Result<(), String> {
    let Some(out) = &args.out else {
        println!(
            "{}",
            serde_json::to_string_pretty(&fogmwd::frame::describe()).expect("plain data")
        );
        return Ok(());
    };
    validate_depth_args(&args.depth)?;
    let trip: Trip = args.trip.parse().map_err(|_| {
        format!(
            "invalid trip: {:?} (accepted: in, out) [flag --trip]",
            args.trip
        )
    })?;
    let mut trajectory = args.well.trajectory(args.seed)?;
    if trip == Trip::Out {
        trajectory = trajectory
            .trip_out(args.trip_speed_m_per_min)
            .map_err(flag_error)?;
    }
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
    // In a field hole: its depth errors and the sensors' vibration effects, as `simulate` has.
    let mut tally = PipeTally::for_trajectory(&trajectory, 0.0);
    let (field, field_seed) = trajectory.field();
    let sensitivity = VibrationSensitivity::draw(field, field_seed);
    for epoch in trajectory.epochs() {
        let t = &epoch.truth;
        tally.advance(t);
        let reading = VibrationSensitivity::read(
            sensitivity.as_ref(),
            &epoch.imu,
            &epoch.vibration_mean_square,
            |s| sensor.apply(s),
        );
        bin.write_all(&enc.encode(&reading, &[25.0; 6]))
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
    if let Some(path) = &args.depth.depth_log {
        write_depth_log(path, &args.depth, &trajectory)?;
    }
    Ok(())
}

/// The depth log's flags, checked before any file is written.
fn validate_depth_args(a: &DepthLogArgs) -> Result<(), String> {
    let check = |name: &str, flag: &str, v: f64, lo: f64, hi: f64| {
        if v.is_finite() && v >= lo && v <= hi {
            Ok(())
        } else {
            Err(format!(
                "invalid {name}: {v} (accepted: {lo} to {hi}) [flag --{flag}]"
            ))
        }
    };
    check(
        "clock_offset_s",
        "clock-offset-s",
        a.clock_offset_s,
        -1e6,
        1e6,
    )?;
    check(
        "clock_drift_ppm",
        "clock-drift-ppm",
        a.clock_drift_ppm,
        -1000.0,
        1000.0,
    )?;
    check(
        "depth_log_period_s",
        "depth-log-period-s",
        a.depth_log_period_s,
        0.01,
        60.0,
    )?;
    Ok(())
}

fn write_depth_log(
    path: &PathBuf,
    a: &DepthLogArgs,
    trajectory: &fogmwd::scenario::Trajectory,
) -> Result<(), String> {
    let stops = trajectory.connections().len();
    if a.depth_missing_connection > stops {
        return Err(format!(
            "invalid depth_missing_connection: {} (accepted: 0 to {stops}, the run's stops) [flag --depth-missing-connection]",
            a.depth_missing_connection
        ));
    }
    let duration = trajectory.run_duration_s();
    // A rollback is the string going back against the trip: up the hole in, down it out.
    let sign = trajectory.trip().sign();
    let scale = 1.0 + a.clock_drift_ppm * 1e-6;
    let to_tool = |rig: f64| (rig - a.clock_offset_s) / scale;
    let period = a.depth_log_period_s;
    let first = (a.clock_offset_s / period).ceil() as i64;
    let mut rows = Vec::new();
    for k in first.. {
        let rig = k as f64 * period;
        let t = to_tool(rig);
        if t > duration {
            break;
        }
        if a.depth_start_mid_stand && t < trajectory.mid_stand(1) {
            continue;
        }
        if a.depth_missing_connection > 0 {
            let (s0, s1) = trajectory.stop_window(a.depth_missing_connection);
            if t > s0 - 15.0 && t < s1 + 15.0 {
                continue;
            }
        }
        let st = trajectory.depth_at(t);
        let mut depth = st.md;
        for r in 0..a.depth_rollbacks {
            let mid = trajectory.mid_stand(r + 2);
            if t >= mid && t < mid + 5.0 {
                depth -= sign * 0.5;
            }
        }
        rows.push(fogmwd::recorded::depth::DepthRow {
            rig_time_s: rig,
            bit_depth_m: depth,
            hole_depth_m: trajectory.hole_depth_at(t),
            in_slips: st.speed == 0.0,
        });
    }
    let n = rows.len();
    for s in 0..a.depth_spikes {
        let i = ((s as f64 + 0.5) / a.depth_spikes as f64 * n as f64) as usize;
        if let Some(r) = rows.get_mut(i) {
            r.bit_depth_m += 7.5;
        }
    }
    let mut text = format!(
        "# fogmwd depth log: rig clock {} s ahead of the tool's, {} ppm fast\n{}\n",
        a.clock_offset_s,
        a.clock_drift_ppm,
        fogmwd::recorded::depth::HEADER
    );
    for r in &rows {
        text.push_str(&fogmwd::recorded::depth::format_row(r));
        text.push('\n');
    }
    std::fs::write(path, text).map_err(|e| format!("writing {}: {e}", path.display()))?;
    eprintln!("fogmwd: wrote {n} depth-log rows to {}", path.display());
    Ok(())
}
