//! `fogmwd trajectory`: the truth and the error-free sensor samples as CSV.

use crate::well_args::WellArgs;
use fogmwd::scenario::TruthSample;
use fogmwd::sensor::ImuSample;
use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct TrajectoryArgs {
    /// Output CSV file ("-" for standard output)
    #[arg(long)]
    pub out: PathBuf,
    /// Write every N-th sample only (1 = all samples)
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..))]
    pub every: u64,
    /// Seed of the tool vibration's realisation (with --vibration-* flags)
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    #[command(flatten)]
    pub well: WellArgs,
}

/// Column names with units; row 0 is the initial instant, where no sample interval ends, so its
/// sensor columns are `nan`.
pub const HEADER: &str = "time_s,latitude_deg,longitude_deg,height_m,vel_east_m_s,vel_north_m_s,\
vel_up_m_s,inclination_deg,azimuth_deg,toolface_deg,md_m,moving,connection,\
gyro_x_rad_s,gyro_y_rad_s,gyro_z_rad_s,accel_x_m_s2,accel_y_m_s2,accel_z_m_s2";

pub fn run(args: &TrajectoryArgs) -> Result<(), String> {
    let trajectory = args.well.trajectory(args.seed)?;
    let sink: Box<dyn Write> = if args.out.as_os_str() == "-" {
        Box::new(io::stdout().lock())
    } else {
        Box::new(
            File::create(&args.out)
                .map_err(|e| format!("cannot create {}: {e}", args.out.display()))?,
        )
    };
    let mut w = BufWriter::new(sink);
    let io_err = |e: io::Error| format!("writing {}: {e}", args.out.display());
    writeln!(w, "{HEADER}").map_err(io_err)?;
    write_row(&mut w, &trajectory.initial(), None).map_err(io_err)?;
    let mut rows = 1u64;
    for (k, epoch) in trajectory.epochs().enumerate() {
        if (k as u64 + 1) % args.every == 0 {
            write_row(&mut w, &epoch.truth, Some(&epoch.imu)).map_err(io_err)?;
            rows += 1;
        }
    }
    w.flush().map_err(io_err)?;
    if args.out.as_os_str() != "-" {
        eprintln!(
            "fogmwd: wrote {rows} rows ({} s at {} Hz, every {}) to {}",
            trajectory.params().duration_s,
            trajectory.params().sample_rate_hz,
            args.every,
            args.out.display()
        );
    }
    Ok(())
}

/// One CSV row; floats use the shortest representation that reads back bit-identically.
fn write_row(w: &mut impl Write, t: &TruthSample, imu: Option<&ImuSample>) -> io::Result<()> {
    let [inc, azi, tool] = t.angles.to_degrees();
    let values = [
        t.time,
        t.position.latitude.to_degrees(),
        t.position.longitude.to_degrees(),
        t.position.height,
        t.velocity.x,
        t.velocity.y,
        t.velocity.z,
        inc,
        azi,
        tool,
        t.md,
    ];
    for (i, v) in values.iter().enumerate() {
        if i > 0 {
            w.write_all(b",")?;
        }
        write_float(w, *v)?;
    }
    write!(w, ",{},{}", u8::from(t.moving), u8::from(t.connection))?;
    match imu {
        Some(s) => {
            for v in s.gyro.iter().chain(s.accel.iter()) {
                w.write_all(b",")?;
                write_float(w, *v)?;
            }
            writeln!(w)
        }
        None => writeln!(w, ",nan,nan,nan,nan,nan,nan"),
    }
}

/// Shortest round-trip text, in scientific notation when plain notation would be long.
fn write_float(w: &mut impl Write, v: f64) -> io::Result<()> {
    let a = v.abs();
    if a == 0.0 || (1e-4..1e7).contains(&a) {
        write!(w, "{v}")
    } else {
        write!(w, "{v:e}")
    }
}
