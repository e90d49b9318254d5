//! `fogmwd convert-psins`: the PSINS text IMU log (e.g. `data/recorded-imu/lasergyro.imu`)
//! to the recorded-noise format. A foreign format, so it lives here at the edge, not in the core.
//!
//! PSINS layout (see the data's README): `%` comment lines; three header rows (initial attitude
//! and velocity; latitude, longitude, height, t0 (s), sampling interval (ms), g (m/s²); gyro and
//! accelerometer count scale factors in arcsec and µg·s); then rows of six integer counts, the
//! angle and velocity increments over each interval. Decoding (README):
//! `rate = count · gf · (π/180/3600) / Δt`, `f = count · af · 1e-6 · g / Δt`.

use fogmwd::sensor::RecordedNoise;
use fogmwd::units::arcsec_to_rad;
use std::path::{Path, PathBuf};

#[derive(clap::Args)]
pub struct ConvertPsinsArgs {
    /// PSINS text log (`.imu`).
    #[arg(long)]
    pub input: PathBuf,
    /// Recorded-noise file to write.
    #[arg(long)]
    pub out: PathBuf,
}

pub fn run(args: &ConvertPsinsArgs) -> Result<(), String> {
    let noise = load(&args.input)?;
    let file = std::fs::File::create(&args.out)
        .map_err(|e| format!("creating {}: {e}", args.out.display()))?;
    let mut w = std::io::BufWriter::new(file);
    noise
        .write(&mut w)
        .map_err(|e| format!("writing {}: {e}", args.out.display()))?;
    println!(
        "wrote {} rows at {} Hz ({:.1} s) to {}",
        noise.len(),
        noise.sample_rate_hz,
        noise.duration_s(),
        args.out.display()
    );
    Ok(())
}

/// Reads and decodes a PSINS text log.
pub fn load(path: &Path) -> Result<RecordedNoise, String> {
    let text =
        std::fs::read_to_string(path).map_err(|e| format!("reading {}: {e}", path.display()))?;
    parse(&text, &path.display().to_string()).map_err(|e| format!("{}: {e}", path.display()))
}

fn numbers(line: &str, n: usize, what: &str, line_no: usize) -> Result<Vec<f64>, String> {
    let v: Vec<f64> = line
        .split_whitespace()
        .map(|f| f.parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| format!("line {line_no}: {what}: not numbers"))?;
    if v.len() != n || v.iter().any(|x| !x.is_finite()) {
        return Err(format!(
            "line {line_no}: {what}: expected {n} finite numbers, found {}",
            v.len()
        ));
    }
    Ok(v)
}

pub fn parse(text: &str, source: &str) -> Result<RecordedNoise, String> {
    let mut rows = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('%'));
    let mut header = |what: &str, n: usize| -> Result<Vec<f64>, String> {
        let (i, l) = rows
            .next()
            .ok_or_else(|| format!("missing header row: {what}"))?;
        numbers(l, n, what, i)
    };
    let _attitude = header("pitch, roll, yaw, VE, VN, VU", 6)?;
    let site = header("latitude, longitude, height, t0, interval (ms), g", 6)?;
    let scale = header("gyro and accelerometer scale factors", 6)?;
    let interval_ms = site[4];
    let g = site[5];
    // 0.01 ms is the recorded-noise format's highest rate, 100 kHz.
    if !(0.01..=1.0e4).contains(&interval_ms) {
        return Err(format!(
            "sampling interval {interval_ms:?} ms (accepted: 0.01 to 10000 ms)"
        ));
    }
    if !(9.7..=9.9).contains(&g) {
        return Err(format!("g = {g:?} m/s^2 (accepted: 9.7 to 9.9 m/s^2)"));
    }
    let dt = interval_ms * 1e-3;
    // arcsec per count → rad/s; µg·s per count → m/s².
    let gyro_scale = [0, 1, 2].map(|k| arcsec_to_rad(scale[k]) / dt);
    let accel_scale = [3, 4, 5].map(|k| scale[k] * 1e-6 * g / dt);
    let mut gyro = Vec::new();
    let mut accel = Vec::new();
    let mut lines = Vec::new();
    for (i, l) in rows {
        let v = numbers(l, 6, "increment counts", i)?;
        gyro.push([0, 1, 2].map(|k| v[k] * gyro_scale[k]));
        accel.push([0, 1, 2].map(|k| v[3 + k] * accel_scale[k]));
        lines.push(i);
    }
    if gyro.is_empty() {
        return Err("no data rows".into());
    }
    let noise = RecordedNoise {
        sample_rate_hz: 1.0 / dt,
        start_time_s: site[3] + dt,
        source: format!(
            "PSINS log {source}; lat {} deg, lon {} deg, h {} m, g {g} m/s^2",
            site[0], site[1], site[2]
        ),
        gyro_rad_s: gyro,
        accel_m_s2: accel,
    };
    // The decoded record must be one the recorded-noise format holds (what `convert-psins`
    // writes, its loader reads back): header products that overflow, or a t0 too far out, are
    // refused here, naming the line.
    noise.validate().map_err(|e| match e.strip_prefix("row ") {
        Some(rest) => {
            let (row, why) = rest.split_once(':').unwrap_or((rest, ""));
            let line = row.parse::<usize>().ok().and_then(|r| lines.get(r - 1));
            match line {
                Some(l) => format!(
                    "line {l}: decoded reading:{why} (check the scale factors and interval in the header)"
                ),
                None => e.clone(),
            }
        }
        None => format!("{e} (from the header's t0 and interval)"),
    })?;
    Ok(noise)
}
