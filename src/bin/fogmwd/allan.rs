//! `fogmwd allan`: overlapping Allan deviation of a recorded-noise (or PSINS) file per axis, as a
//! table, a log-log PNG and the derived noise figures beside the paper's Table 3.

use crate::plot;
use crate::psins;
use fogmwd::sensor::allan::{
    log_spaced_factors, noise_figures, overlapping_adev, std_of_averages, AllanPoint,
};
use fogmwd::sensor::params::{
    BIAS_STABILITY_AVERAGING_S, TABLE3_ACCEL_NOISE_1SIGMA_M_S2, TABLE3_ARW_DEG_PER_SQRT_H,
    TABLE3_GYRO_BIAS_STABILITY_DEG_PER_H,
};
use fogmwd::sensor::RecordedNoise;
use fogmwd::units::{m_s2_to_ug, rad_s_to_deg_h};
use serde_json::{json, Value};
use std::path::{Path, PathBuf};

#[derive(Clone, Copy, clap::ValueEnum)]
pub enum InputFormat {
    /// The recorded-noise format of this project (README).
    Recorded,
    /// A PSINS text IMU log (e.g. `lasergyro.imu`).
    Psins,
}

#[derive(clap::Args)]
pub struct AllanArgs {
    /// Input file.
    #[arg(long)]
    pub input: PathBuf,
    /// Format of the input file.
    #[arg(long, value_enum, default_value = "recorded")]
    pub format: InputFormat,
    /// Write the gyro curves to this PNG, and the accelerometer curves beside it (`_accel`
    /// inserted before the extension).
    #[arg(long)]
    pub png: Option<PathBuf>,
    /// Print one JSON object (curves and figures) instead of the tables.
    #[arg(long)]
    pub json: bool,
    /// Analyse only from this time after the start of the record (s).
    #[arg(long)]
    pub from_s: Option<f64>,
    /// Analyse only up to this time after the start of the record (s).
    #[arg(long)]
    pub to_s: Option<f64>,
    /// Averaging times per decade of τ.
    #[arg(long, default_value_t = 10)]
    pub per_decade: usize,
}

const AXES: [&str; 3] = ["x", "y", "z"];

pub fn run(args: &AllanArgs) -> Result<(), String> {
    let mut noise = match args.format {
        InputFormat::Recorded => RecordedNoise::load(&args.input)?,
        InputFormat::Psins => psins::load(&args.input)?,
    };
    if args.from_s.is_some() || args.to_s.is_some() {
        let from = args.from_s.unwrap_or(0.0);
        let to = args.to_s.unwrap_or(noise.duration_s());
        noise = noise.window(from, to).map_err(|e| e.to_string())?;
    }
    if !(1..=100).contains(&args.per_decade) {
        return Err(format!(
            "invalid --per-decade: {} (accepted: 1 to 100)",
            args.per_decade
        ));
    }
    let tau0 = 1.0 / noise.sample_rate_hz;
    let n = noise.len();
    let factors = log_spaced_factors(n, args.per_decade);
    if factors.is_empty() {
        return Err(format!("{n} rows: too short for an Allan deviation"));
    }
    // Columns in display units: gyro °/h, accelerometer m/s².
    let columns: Vec<Vec<f64>> = (0..6)
        .map(|k| {
            let c = noise.column(k);
            if k < 3 {
                c.iter().map(|&v| rad_s_to_deg_h(v)).collect()
            } else {
                c
            }
        })
        .collect();
    let curves: Vec<Vec<AllanPoint>> = columns
        .iter()
        .map(|c| overlapping_adev(c, tau0, &factors))
        .collect();

    let mut figures = serde_json::Map::new();
    for k in 0..3 {
        let f = noise_figures(&curves[k]);
        let bs = std_of_averages(&columns[k], tau0, BIAS_STABILITY_AVERAGING_S);
        figures.insert(
            format!("gyro_{}", AXES[k]),
            json!({
                // N in °/h·√s; 1 √h = 60 √s (IEEE 952 Annex C).
                "arw_deg_per_sqrt_h": f.white_density.map(|v| v / 60.0),
                "bias_instability_deg_per_h": f.bias_instability.map(|b| b.0),
                "bias_instability_tau_s": f.bias_instability.map(|b| b.1),
                // K in °/h/√s → °/h/√h: × 60.
                "rate_random_walk_deg_per_h_per_sqrt_h": f.random_walk.map(|r| r.0 * 60.0),
                "rate_random_walk_tau_s": f.random_walk.map(|r| r.1),
                "bias_stability_1sigma_deg_per_h": bs,
                "table3_arw_deg_per_sqrt_h": TABLE3_ARW_DEG_PER_SQRT_H[k],
                "table3_bias_stability_1sigma_deg_per_h": TABLE3_GYRO_BIAS_STABILITY_DEG_PER_H[k],
            }),
        );
    }
    for k in 0..3 {
        let f = noise_figures(&curves[3 + k]);
        let bs = std_of_averages(&columns[3 + k], tau0, BIAS_STABILITY_AVERAGING_S);
        // Table 3's accelerometer figure is the 1σ of the samples (sensor::params docs).
        let sample_sigma = std_of_averages(&columns[3 + k], tau0, tau0);
        figures.insert(
            format!("accel_{}", AXES[k]),
            json!({
                // σ(1 s) in m/s² = VRW in m/s/√s; × 60 → m/s/√h; / g · 1e6 → µg/√Hz.
                "vrw_m_per_s_per_sqrt_h": f.white_density.map(|v| v * 60.0),
                "vrw_ug_per_sqrt_hz": f.white_density.map(m_s2_to_ug),
                "bias_instability_m_s2": f.bias_instability.map(|b| b.0),
                "bias_instability_tau_s": f.bias_instability.map(|b| b.1),
                "acceleration_random_walk_m_s2_per_sqrt_s": f.random_walk.map(|r| r.0),
                "bias_stability_1sigma_m_s2": bs,
                "noise_1sigma_m_s2": sample_sigma,
                "table3_noise_1sigma_m_s2": TABLE3_ACCEL_NOISE_1SIGMA_M_S2[k],
            }),
        );
    }

    if let Some(png) = &args.png {
        draw(
            png,
            &curves[..3],
            "gyro",
            "Allan deviation (deg/h)",
            &noise.source,
        )?;
        draw(
            &with_suffix(png, "_accel"),
            &curves[3..],
            "accel",
            "Allan deviation (m/s^2)",
            &noise.source,
        )?;
    }

    if args.json {
        let mut adev = serde_json::Map::new();
        for k in 0..6 {
            let name = if k < 3 {
                format!("gyro_{}_deg_h", AXES[k])
            } else {
                format!("accel_{}_m_s2", AXES[k - 3])
            };
            adev.insert(
                name,
                Value::from(curves[k].iter().map(|p| p.adev).collect::<Vec<_>>()),
            );
        }
        let out = json!({
            "input": args.input.display().to_string(),
            "source": noise.source,
            "sample_rate_hz": noise.sample_rate_hz,
            "rows": n,
            "bias_stability_averaging_s": BIAS_STABILITY_AVERAGING_S,
            "tau_s": curves[0].iter().map(|p| p.tau_s).collect::<Vec<_>>(),
            "m": curves[0].iter().map(|p| p.m).collect::<Vec<_>>(),
            "adev": adev,
            "figures": figures,
        });
        println!("{out}");
        return Ok(());
    }

    println!(
        "Overlapping Allan deviation of {} ({n} rows at {} Hz, {:.1} s)",
        args.input.display(),
        noise.sample_rate_hz,
        noise.duration_s()
    );
    println!(
        "{:>10} {:>11} {:>11} {:>11} {:>11} {:>11} {:>11}",
        "tau_s", "gyro_x", "gyro_y", "gyro_z", "accel_x", "accel_y", "accel_z"
    );
    println!(
        "{:>10} {:>11} {:>11} {:>11} {:>11} {:>11} {:>11}",
        "", "deg/h", "deg/h", "deg/h", "m/s^2", "m/s^2", "m/s^2"
    );
    for (i, p) in curves[0].iter().enumerate() {
        print!("{:>10.2}", p.tau_s);
        for c in &curves {
            print!(" {:>11.4e}", c[i].adev);
        }
        println!();
    }
    let get = |axis: &str, key: &str| figures[axis][key].as_f64();
    let fmt = |v: Option<f64>, prec: usize| match v {
        Some(v) => format!("{v:.prec$}"),
        None => "-".into(),
    };
    let fmte = |v: Option<f64>| match v {
        Some(v) => format!("{v:.3e}"),
        None => "-".into(),
    };
    println!();
    println!(
        "FOG (bias stability = 1 sigma of {BIAS_STABILITY_AVERAGING_S} s averages; Table 3 in brackets)"
    );
    println!(
        "{:>5} {:>22} {:>22} {:>18} {:>16} {:>24}",
        "axis",
        "ARW deg/sqrt(h)",
        "bias stab. deg/h",
        "bias inst. deg/h",
        "at tau s",
        "RRW deg/h/sqrt(h)"
    );
    for a in AXES {
        let ax = format!("gyro_{a}");
        println!(
            "{a:>5} {:>22} {:>22} {:>18} {:>16} {:>24}",
            format!(
                "{} [{}]",
                fmt(get(&ax, "arw_deg_per_sqrt_h"), 4),
                fmt(get(&ax, "table3_arw_deg_per_sqrt_h"), 4)
            ),
            format!(
                "{} [{}]",
                fmt(get(&ax, "bias_stability_1sigma_deg_per_h"), 3),
                fmt(get(&ax, "table3_bias_stability_1sigma_deg_per_h"), 3)
            ),
            fmt(get(&ax, "bias_instability_deg_per_h"), 4),
            fmt(get(&ax, "bias_instability_tau_s"), 1),
            fmt(get(&ax, "rate_random_walk_deg_per_h_per_sqrt_h"), 4),
        );
    }
    println!();
    println!("Accelerometer");
    println!(
        "{:>5} {:>16} {:>14} {:>26} {:>18} {:>10}",
        "axis",
        "VRW m/s/sqrt(h)",
        "ug/sqrt(Hz)",
        "1 sigma [Table 3] m/s^2",
        "bias inst. m/s^2",
        "at tau s"
    );
    for a in AXES {
        let ax = format!("accel_{a}");
        println!(
            "{a:>5} {:>16} {:>14} {:>26} {:>18} {:>10}",
            fmte(get(&ax, "vrw_m_per_s_per_sqrt_h")),
            fmt(get(&ax, "vrw_ug_per_sqrt_hz"), 2),
            format!(
                "{} [{}]",
                fmte(get(&ax, "noise_1sigma_m_s2")),
                fmte(get(&ax, "table3_noise_1sigma_m_s2"))
            ),
            fmte(get(&ax, "bias_instability_m_s2")),
            fmt(get(&ax, "bias_instability_tau_s"), 1),
        );
    }
    Ok(())
}

fn with_suffix(path: &Path, suffix: &str) -> PathBuf {
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let name = match path.extension() {
        Some(ext) => format!("{stem}{suffix}.{}", ext.to_string_lossy()),
        None => format!("{stem}{suffix}"),
    };
    path.with_file_name(name)
}

fn draw(
    path: &Path,
    curves: &[Vec<AllanPoint>],
    sensor: &str,
    y_label: &str,
    source: &str,
) -> Result<(), String> {
    let fig = plot::Figure {
        title: format!("Overlapping Allan deviation, {sensor}: {source}")
            .chars()
            .take(90)
            .collect(),
        x_label: "averaging time tau (s)".into(),
        y_label: y_label.into(),
        log_x: true,
        log_y: true,
        series: curves
            .iter()
            .zip(AXES)
            .map(|(c, a)| plot::Series {
                label: format!("{sensor} {a}"),
                x: c.iter().map(|p| p.tau_s).collect(),
                y: c.iter().map(|p| p.adev).collect(),
            })
            .collect(),
    };
    plot::write_png(&fig, path, 900, 600)
}
