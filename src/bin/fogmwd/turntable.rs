//! `fogmwd turntable`: the turntable + FPGA side of the HIL bench, and the analysis of a frame log.
//!
//! `fogmwd turntable --out FRAMES.bin` encodes a program (static positions, then constant-rate
//! steps) through a sensor error source as 58-byte frames, with `FRAMES.bin.csv` (per frame: time,
//! step, angles, rate axis and rate) and `FRAMES.bin.json` (the program's description: lab,
//! noise, the injected biases and scale factors, the gyro noise over a dwell).
//! `fogmwd turntable --analyse FRAMES.bin` decodes and timing-checks a log (this program's or a
//! real turntable's, with its CSV), averages each step (saturated frames excluded), levels and
//! gyrocompasses the static steps, checks the rate steps' scale factor, runs the multi-position
//! calibration, compares with the injected values when the description is there, and exits 1
//! naming each limit exceeded (2 for bad input).

use crate::psins;
use crate::simulate::{parse_noise, Noise};
use fogmwd::frame::{
    status, FrameEncoder, FrameScales, FrameStream, TimingCounts, TimingLimits, Verdict, FRAME_LEN,
};
use fogmwd::nav::alignment::static_survey;
use fogmwd::nav::angles::{angle_difference, SurveyAngles};
use fogmwd::nav::earth::{self, Position};
use fogmwd::scenario::turntable::{
    axis_rate_rad_s, TurntableProgram, TurntableStep, SIX_POSITIONS_DEG,
};
use fogmwd::sensor::allan::std_of_averages;
use fogmwd::sensor::calibration::{multi_position, Calibration, PositionMeans};
use fogmwd::sensor::params::STANDARD_GRAVITY_M_S2;
use fogmwd::sensor::recorded::RAD_S_PER_DEG_H;
use fogmwd::sensor::{FixedBias, ImuSample, RecordedNoise, SensorErrorParams, SensorModel};
use nalgebra::Vector3;
use serde_json::{json, Value};
use std::io::Write;
use std::path::{Path, PathBuf};

/// Sample rate of the programs and of the frames (the FPGA's 100 Hz).
const RATE_HZ: f64 = 100.0;
/// First line of the program description written beside the frames.
const DESCRIPTION_FORMAT: &str = "fogmwd turntable program v1";
const AXES: [&str; 3] = ["x", "y", "z"];

#[derive(Clone, Copy, clap::ValueEnum)]
pub enum NoiseFormat {
    /// The recorded-noise format of this project (README).
    Recorded,
    /// A PSINS text IMU log (e.g. `lasergyro.imu`), read where it lies.
    Psins,
}

#[derive(clap::Args)]
pub struct TurntableArgs {
    /// Write the program's frames here (and FILE.csv, FILE.json beside it)
    #[arg(long, conflicts_with = "analyse")]
    pub out: Option<PathBuf>,
    /// Analyse this frame log (with FILE.csv, or --inputs)
    #[arg(long)]
    pub analyse: Option<PathBuf>,
    /// CSV of the log's commanded angles per frame (default: the log with .csv appended)
    #[arg(long)]
    pub inputs: Option<PathBuf>,
    /// With --analyse: the program description with the injected values (default: the log with
    /// .json appended, when it exists; a real turntable's log has none)
    #[arg(long)]
    pub description: Option<PathBuf>,
    /// Static positions "I,A,T;I,A,T;…" in degrees, "six-position" (each axis up and down), or
    /// "none"
    #[arg(long, default_value = "six-position")]
    pub positions: String,
    /// Dwell per static position (s)
    #[arg(long, default_value_t = 60.0)]
    pub dwell_s: f64,
    /// Constant-rate steps after the positions: "AXIS,RATE_DEG_S,DURATION_S[,I,A,T];…" — turning
    /// about body axis x, y (the tool axis) or z from the attitude I,A,T (default 90,0,0)
    #[arg(long)]
    pub rates: Option<String>,
    /// Sensor errors: none | bias | synthetic | recorded:FILE
    #[arg(long, default_value = "synthetic", value_parser = parse_noise)]
    pub noise: Noise,
    /// Format of the recorded-noise file
    #[arg(long, value_enum, default_value = "recorded")]
    pub noise_format: NoiseFormat,
    /// With recorded noise: replay only the record from this time on (s, from its first row)
    #[arg(long)]
    pub record_from_s: Option<f64>,
    /// With recorded noise: replay only the record up to this time (s, from its first row)
    #[arg(long)]
    pub record_to_s: Option<f64>,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Injected accelerometer bias x,y,z (m/s²; default the paper's 1e-3 on every axis)
    #[arg(long, allow_hyphen_values = true)]
    pub accel_bias_m_s2: Option<String>,
    /// Injected accelerometer scale-factor error x,y,z (ppm; default 0)
    #[arg(long, allow_hyphen_values = true)]
    pub accel_scale_factor_ppm: Option<String>,
    /// Injected gyro bias x,y,z (°/h; default the paper's 0.2 on every axis)
    #[arg(long, allow_hyphen_values = true)]
    pub gyro_bias_deg_h: Option<String>,
    /// Injected gyro scale-factor error x,y,z (ppm; default 0)
    #[arg(long, allow_hyphen_values = true)]
    pub gyro_scale_factor_ppm: Option<String>,
    /// Lab position (the paper's data were taken near Xi'an)
    #[arg(long, default_value_t = 34.246, allow_hyphen_values = true)]
    pub latitude_deg: f64,
    #[arg(long, default_value_t = 108.910, allow_hyphen_values = true)]
    pub longitude_deg: f64,
    #[arg(long, default_value_t = 380.0, allow_hyphen_values = true)]
    pub height_m: f64,
    #[command(flatten)]
    pub limits: Box<LimitArgs>,
    /// Print the report as JSON
    #[arg(long)]
    pub json: bool,
}

/// The limits of `--analyse` (boxed in the arguments: they are most of their size).
#[derive(clap::Args)]
pub struct LimitArgs {
    /// Largest static inclination error accepted at inclinations of 5° to 175° (deg)
    #[arg(long, default_value_t = 0.05)]
    pub max_inclination_error_deg: f64,
    /// Largest static toolface error accepted at inclinations of 5° to 175° (deg)
    #[arg(long, default_value_t = 0.1)]
    pub max_toolface_error_deg: f64,
    /// Largest gyrocompass azimuth error accepted (deg; default: reported, not checked)
    #[arg(long)]
    pub max_azimuth_error_deg: Option<f64>,
    /// Frames rejected by the timing checker accepted
    #[arg(long, default_value_t = 0)]
    pub max_rejected_frames: u64,
    /// Frames repaired (after a gap) accepted
    #[arg(long, default_value_t = 0)]
    pub max_repaired_frames: u64,
    /// Frames with a saturated accelerometer or an A/D fault accepted (they are always excluded
    /// from the means)
    #[arg(long, default_value_t = 0)]
    pub max_saturated_frames: u64,
    /// Largest deviation of a frame interval from the nominal 10 ms accepted (µs)
    #[arg(long, default_value_t = 100.0)]
    pub max_jitter_us: f64,
    /// With a description: largest calibration error of an accelerometer bias (µg; default not
    /// checked)
    #[arg(long)]
    pub max_accel_bias_error_ug: Option<f64>,
    /// With a description: largest accelerometer scale-factor error (ppm; default not checked)
    #[arg(long)]
    pub max_accel_scale_factor_error_ppm: Option<f64>,
    /// With a description: largest gyro bias error (°/h; default not checked)
    #[arg(long)]
    pub max_gyro_bias_error_deg_h: Option<f64>,
    /// With a description: largest gyro scale-factor error from a rate step (ppm; default not
    /// checked)
    #[arg(long)]
    pub max_gyro_scale_factor_error_ppm: Option<f64>,
}

fn triple(flag: &str, spec: &str, range: (f64, f64), unit: &str) -> Result<[f64; 3], String> {
    let v: Vec<f64> = spec
        .split(',')
        .map(|x| x.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|e| format!("--{flag} `{spec}`: {e} (accepted: three numbers x,y,z)"))?;
    match v[..] {
        [x, y, z]
            if v.iter()
                .all(|a| a.is_finite() && (range.0..=range.1).contains(a)) =>
        {
            Ok([x, y, z])
        }
        _ => Err(format!(
            "--{flag} `{spec}`: accepted: three finite numbers x,y,z from {} to {} {unit}",
            range.0, range.1
        )),
    }
}

fn angles_deg(what: &str, v: &[f64]) -> Result<(f64, f64, f64), String> {
    match v {
        [i, a, t] if (0.0..=180.0).contains(i) && a.is_finite() && t.is_finite() => {
            Ok((*i, *a, *t))
        }
        _ => Err(format!(
            "{what}: accepted: I,A,T in degrees with I from 0 to 180 and finite A, T"
        )),
    }
}

fn numbers(flag: &str, p: &str) -> Result<Vec<f64>, String> {
    p.split(',')
        .map(|x| x.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|e| format!("--{flag} `{p}`: {e}"))
}

fn positions(spec: &str) -> Result<Vec<(f64, f64, f64)>, String> {
    match spec {
        "six-position" => Ok(SIX_POSITIONS_DEG.to_vec()),
        "none" => Ok(Vec::new()),
        _ => spec
            .split(';')
            .map(|p| angles_deg(&format!("--positions `{p}`"), &numbers("positions", p)?))
            .collect(),
    }
}

/// `AXIS,RATE_DEG_S,DURATION_S[,I,A,T]` entries.
fn rate_steps(spec: &str) -> Result<Vec<TurntableStep>, String> {
    spec.split(';')
        .map(|p| {
            let fields: Vec<&str> = p.split(',').map(str::trim).collect();
            let axis = match fields.first().copied() {
                Some("x") => 0,
                Some("y") => 1,
                Some("z") => 2,
                _ => {
                    return Err(format!(
                    "--rates `{p}`: axis accepted: x, y or z, then RATE_DEG_S,DURATION_S[,I,A,T]"
                ))
                }
            };
            let v = numbers("rates", &fields[1..].join(","))?;
            let (rate, duration, start) = match v[..] {
                [r, d] => (r, d, (90.0, 0.0, 0.0)),
                [r, d, i, a, t] => (r, d, angles_deg(&format!("--rates `{p}`"), &[i, a, t])?),
                _ => {
                    return Err(format!(
                        "--rates `{p}`: accepted: AXIS,RATE_DEG_S,DURATION_S[,I,A,T]"
                    ))
                }
            };
            Ok(TurntableStep::Rate {
                start: SurveyAngles::from_degrees(start.0, start.1, start.2),
                axis,
                rate_deg_s: rate,
                duration_s: duration,
            })
        })
        .collect()
}

/// The errors put on the ideal signals (the truth the calibration is compared with).
#[derive(Debug, Clone, Copy, serde::Serialize, serde::Deserialize)]
struct Injected {
    accel_bias_m_s2: [f64; 3],
    accel_scale_factor_ppm: [f64; 3],
    gyro_bias_deg_h: [f64; 3],
    gyro_scale_factor_ppm: [f64; 3],
}

impl Injected {
    fn from_args(args: &TurntableArgs) -> Result<Injected, String> {
        let flags = [
            &args.accel_bias_m_s2,
            &args.accel_scale_factor_ppm,
            &args.gyro_bias_deg_h,
            &args.gyro_scale_factor_ppm,
        ];
        if matches!(args.noise, Noise::None) {
            if flags.iter().any(|f| f.is_some()) {
                return Err("--noise none injects nothing: drop the --accel-*/--gyro-* \
                            flags or choose --noise bias|synthetic|recorded:FILE"
                    .into());
            }
            return Ok(Injected {
                accel_bias_m_s2: [0.0; 3],
                accel_scale_factor_ppm: [0.0; 3],
                gyro_bias_deg_h: [0.0; 3],
                gyro_scale_factor_ppm: [0.0; 3],
            });
        }
        // The paper's fixed biases (§4.2), as the preset states them.
        let paper = SensorErrorParams::paper();
        let get = |f: &Option<String>, name, range, unit, default: [f64; 3]| match f {
            Some(s) => triple(name, s, range, unit),
            None => Ok(default),
        };
        Ok(Injected {
            accel_bias_m_s2: get(
                &args.accel_bias_m_s2,
                "accel-bias-m-s2",
                (-1.0, 1.0),
                "m/s²",
                paper.accel.map(|a| a.constant_bias_m_s2),
            )?,
            accel_scale_factor_ppm: get(
                &args.accel_scale_factor_ppm,
                "accel-scale-factor-ppm",
                (-1e4, 1e4),
                "ppm",
                [0.0; 3],
            )?,
            gyro_bias_deg_h: get(
                &args.gyro_bias_deg_h,
                "gyro-bias-deg-h",
                (-1e3, 1e3),
                "°/h",
                paper.gyro.map(|g| g.constant_bias_deg_per_h),
            )?,
            gyro_scale_factor_ppm: get(
                &args.gyro_scale_factor_ppm,
                "gyro-scale-factor-ppm",
                (-1e4, 1e4),
                "ppm",
                [0.0; 3],
            )?,
        })
    }

    fn gyro_bias_rad_s(&self) -> Vector3<f64> {
        Vector3::from(self.gyro_bias_deg_h) * RAD_S_PER_DEG_H
    }

    /// The ideal sample through the scale-factor errors (`(1 + s)·x`).
    fn scaled(&self, s: &ImuSample) -> ImuSample {
        let k = |ppm: [f64; 3]| Vector3::from(ppm).map(|p| 1.0 + 1e-6 * p);
        ImuSample {
            gyro: s.gyro.component_mul(&k(self.gyro_scale_factor_ppm)),
            accel: s.accel.component_mul(&k(self.accel_scale_factor_ppm)),
            ..*s
        }
    }
}

/// The program's description, written beside the frames and read by the analysis.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
struct Description {
    format: String,
    latitude_deg: f64,
    longitude_deg: f64,
    height_m: f64,
    noise: String,
    /// Replay window of the record (s from its first row), its rows, and how often the replay
    /// came back to the record's first row (1 when the program is exactly as long as the record).
    record_window_s: Option<[f64; 2]>,
    recorded_rows: Option<usize>,
    recorded_wraps: usize,
    dwell_s: f64,
    frames: usize,
    injected: Injected,
    /// 1σ of the gyro noise averaged over one dwell, per axis (°/h): the standard deviation of
    /// the dwell-long moving averages of `reading − (1 + s)·ideal − bias` over the static steps.
    gyro_noise_over_dwell_deg_h: Option<[f64; 3]>,
    /// Mean of that residual over the whole program (°/h and m/s²): zero to rounding when the
    /// program replays a record exactly once (mean removed, the injected biases added).
    residual_mean_gyro_deg_h: [f64; 3],
    residual_mean_accel_m_s2: [f64; 3],
}

pub fn run(args: &TurntableArgs) -> Result<(), String> {
    for (name, v) in [
        ("--latitude-deg", args.latitude_deg),
        ("--longitude-deg", args.longitude_deg),
        ("--height-m", args.height_m),
        ("--dwell-s", args.dwell_s),
        (
            "--max-inclination-error-deg",
            args.limits.max_inclination_error_deg,
        ),
        (
            "--max-toolface-error-deg",
            args.limits.max_toolface_error_deg,
        ),
        ("--max-jitter-us", args.limits.max_jitter_us),
    ] {
        if !v.is_finite() {
            return Err(format!("{name} {v}: accepted: a finite number"));
        }
    }
    for (name, v) in [
        ("--max-azimuth-error-deg", args.limits.max_azimuth_error_deg),
        (
            "--max-accel-bias-error-ug",
            args.limits.max_accel_bias_error_ug,
        ),
        (
            "--max-accel-scale-factor-error-ppm",
            args.limits.max_accel_scale_factor_error_ppm,
        ),
        (
            "--max-gyro-bias-error-deg-h",
            args.limits.max_gyro_bias_error_deg_h,
        ),
        (
            "--max-gyro-scale-factor-error-ppm",
            args.limits.max_gyro_scale_factor_error_ppm,
        ),
    ] {
        if let Some(v) = v {
            if !(v.is_finite() && v >= 0.0) {
                return Err(format!("{name} {v}: accepted: a finite number ≥ 0"));
            }
        }
    }
    if !(-89.0..=89.0).contains(&args.latitude_deg) {
        return Err(format!(
            "--latitude-deg {}: accepted: -89 to 89 deg (gyrocompassing needs a horizontal Earth rate)",
            args.latitude_deg
        ));
    }
    let lab = Position::from_degrees(args.latitude_deg, args.longitude_deg, args.height_m);
    match (&args.out, &args.analyse) {
        (Some(out), None) => write_program(args, &lab, out),
        (None, Some(log)) => analyse(args, &lab, log),
        _ => Err("give --out FILE (write a program's frames) or --analyse FILE".into()),
    }
}

/// A record (or its window) and the window's bounds.
type Recording = (RecordedNoise, Option<[f64; 2]>);

fn load_recording(args: &TurntableArgs) -> Result<Option<Recording>, String> {
    let Noise::Recorded(path) = &args.noise else {
        if args.record_from_s.is_some() || args.record_to_s.is_some() {
            return Err("--record-from-s/--record-to-s need --noise recorded:FILE".into());
        }
        return Ok(None);
    };
    let rec = match args.noise_format {
        NoiseFormat::Recorded => RecordedNoise::load(path)?,
        NoiseFormat::Psins => psins::load(path)?,
    };
    if args.record_from_s.is_none() && args.record_to_s.is_none() {
        return Ok(Some((rec, None)));
    }
    let from = args.record_from_s.unwrap_or(0.0);
    let to = args.record_to_s.unwrap_or(rec.duration_s());
    let w = rec
        .window(from, to)
        .map_err(|e| format!("{e} [flags --record-from-s/--record-to-s]"))?;
    Ok(Some((w, Some([from, to]))))
}

fn write_program(args: &TurntableArgs, lab: &Position, out: &Path) -> Result<(), String> {
    let set = positions(&args.positions)?;
    let mut steps: Vec<TurntableStep> = set
        .iter()
        .map(|&(i, a, t)| TurntableStep::Static {
            angles: SurveyAngles::from_degrees(i, a, t),
            dwell_s: args.dwell_s,
        })
        .collect();
    if let Some(spec) = &args.rates {
        steps.extend(rate_steps(spec)?);
    }
    let program = TurntableProgram::new(*lab, steps, RATE_HZ)
        .map_err(|e| format!("{e} [see --positions, --dwell-s, --rates, --latitude-deg]"))?;
    let injected = Injected::from_args(args)?;
    let recording = load_recording(args)?;
    let rec = recording.as_ref().map(|r| &r.0);
    let bias = FixedBias {
        gyro: injected.gyro_bias_rad_s(),
        accel: injected.accel_bias_m_s2.into(),
    };
    // The source of the errors on (1 + s)·ideal: the injected biases plus the noise.
    let mut recorded_model = None;
    let mut sensor: Box<dyn FnMut(&ImuSample) -> ImuSample> = match &args.noise {
        // No noise: the injected biases (zero with --noise none) on the scaled ideal signal.
        Noise::None | Noise::Bias => Box::new(move |s: &ImuSample| bias.apply(s)),
        Noise::Synthetic => {
            // The paper's preset (Table 3 noise), its constant biases replaced by the injected
            // ones; the scale factors are applied before, on the ideal signal.
            let mut p = SensorErrorParams::paper();
            p.sample_rate_hz = RATE_HZ;
            for k in 0..3 {
                p.accel[k].constant_bias_m_s2 = injected.accel_bias_m_s2[k];
                p.gyro[k].constant_bias_deg_per_h = injected.gyro_bias_deg_h[k];
            }
            let mut m = SensorModel::new(p, args.seed).map_err(|e| e.to_string())?;
            Box::new(move |s: &ImuSample| m.apply(s))
        }
        Noise::Recorded(path) => {
            let rec = rec.expect("loaded above");
            // Paper §4.2: the record's mean removed, the (injected) fixed biases added.
            let m = SensorModel::recorded(rec, bias, RATE_HZ)
                .map_err(|e| format!("{}: {e}", path.display()))?;
            recorded_model = Some(std::rc::Rc::new(std::cell::RefCell::new(m)));
            let m = recorded_model.clone().expect("just set");
            Box::new(move |s: &ImuSample| m.borrow_mut().apply(s))
        }
    };
    let mut enc = FrameEncoder::new(FrameScales::prototype(), &TimingLimits::default());
    let mut bin = Vec::new();
    let mut csv =
        String::from("time_s,step,inclination_deg,azimuth_deg,toolface_deg,rate_axis,rate_deg_s\n");
    let mut noise_static: [Vec<f64>; 3] = Default::default();
    let (mut sum_g, mut sum_a, mut n) = (Vector3::zeros(), Vector3::zeros(), 0usize);
    for s in program.samples() {
        let ideal = injected.scaled(&s.imu);
        let reading = sensor(&ideal);
        bin.extend_from_slice(&enc.encode(&reading, &[25.0; 6]));
        let rg = reading.gyro - ideal.gyro - bias.gyro;
        let ra = reading.accel - ideal.accel - bias.accel;
        sum_g += rg;
        sum_a += ra;
        n += 1;
        let (angles, axis, rate) = match program.steps[s.step] {
            TurntableStep::Static { angles, .. } => {
                for k in 0..3 {
                    noise_static[k].push(rg[k]);
                }
                (angles, -1, 0.0)
            }
            TurntableStep::Rate {
                axis, rate_deg_s, ..
            } => (s.angles, axis as i64, rate_deg_s),
        };
        let [i, a, t] = angles.to_degrees();
        csv.push_str(&format!(
            "{},{},{i},{a},{t},{axis},{rate}\n",
            s.imu.time, s.step
        ));
    }
    if n == 0 {
        return Err(
            "the program has no samples: --dwell-s and the rate durations must be at \
                    least 0.01 s"
                .into(),
        );
    }
    let sigma = (0..3)
        .map(|k| std_of_averages(&noise_static[k], 1.0 / RATE_HZ, args.dwell_s))
        .collect::<Option<Vec<f64>>>()
        .map(|v| [v[0], v[1], v[2]].map(|x| x / RAD_S_PER_DEG_H));
    let wraps = recorded_model
        .as_ref()
        .map_or(0, |m| m.borrow().recorded_wraps());
    let description = Description {
        format: DESCRIPTION_FORMAT.into(),
        latitude_deg: args.latitude_deg,
        longitude_deg: args.longitude_deg,
        height_m: args.height_m,
        noise: match &args.noise {
            Noise::None => "none".into(),
            Noise::Bias => "bias".into(),
            Noise::Synthetic => format!("synthetic (paper Table 3), seed {}", args.seed),
            Noise::Recorded(p) => format!("recorded {}", p.display()),
        },
        record_window_s: recording.as_ref().and_then(|r| r.1),
        recorded_rows: rec.map(RecordedNoise::len),
        recorded_wraps: wraps,
        dwell_s: args.dwell_s,
        frames: n,
        injected,
        gyro_noise_over_dwell_deg_h: sigma,
        residual_mean_gyro_deg_h: (sum_g / n as f64 / RAD_S_PER_DEG_H).into(),
        residual_mean_accel_m_s2: (sum_a / n as f64).into(),
    };
    let csv_path = args
        .inputs
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("{}.csv", out.display())));
    let json_path = PathBuf::from(format!("{}.json", out.display()));
    std::fs::write(out, &bin).map_err(|e| format!("writing {}: {e}", out.display()))?;
    std::fs::write(&csv_path, csv).map_err(|e| format!("writing {}: {e}", csv_path.display()))?;
    std::fs::write(
        &json_path,
        serde_json::to_string_pretty(&description).expect("plain data"),
    )
    .map_err(|e| format!("writing {}: {e}", json_path.display()))?;
    eprintln!(
        "fogmwd: wrote {} frames ({} static × {} s, {} rate steps) to {}, {} and {}{}",
        bin.len() / FRAME_LEN,
        set.len(),
        args.dwell_s,
        program.steps.len() - set.len(),
        out.display(),
        csv_path.display(),
        json_path.display(),
        if rec.is_some_and(|r| n > r.len()) {
            format!(" (the program is longer than the record: its rows were replayed again, {wraps} wraps)")
        } else {
            String::new()
        }
    );
    Ok(())
}

/// One CSV row: the step, the angles at the frame, and the rate step's axis and rate.
struct Row {
    step: usize,
    angles: SurveyAngles,
    rate: Option<(usize, f64)>,
}

fn read_rows(csv_path: &Path) -> Result<Vec<Row>, String> {
    let text = std::fs::read_to_string(csv_path)
        .map_err(|e| format!("reading {}: {e}", csv_path.display()))?;
    let mut rows = Vec::new();
    for (n, line) in text.lines().enumerate().skip(1) {
        let at = || format!("{} line {}", csv_path.display(), n + 1);
        let v: Vec<f64> = line
            .split(',')
            .map(|x| x.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|e| format!("{}: {e}", at()))?;
        if !(v.len() == 5 || v.len() == 7) || v.iter().any(|x| !x.is_finite()) {
            return Err(format!(
                "{}: accepted: 5 or 7 finite columns time_s,step,inclination_deg,azimuth_deg,\
                 toolface_deg[,rate_axis,rate_deg_s]",
                at()
            ));
        }
        if v[1] < 0.0 || v[1].fract() != 0.0 || v[1] > 1e6 {
            return Err(format!(
                "{}: step {}: accepted: an integer 0 to 1e6",
                at(),
                v[1]
            ));
        }
        let angles = angles_deg(&at(), &v[2..5])?;
        let rate = if v.len() == 7 && v[5] >= 0.0 {
            if !(v[5] == 0.0 || v[5] == 1.0 || v[5] == 2.0) {
                return Err(format!(
                    "{}: rate_axis {}: accepted: -1 (static), 0, 1, 2 (x, y, z)",
                    at(),
                    v[5]
                ));
            }
            Some((v[5] as usize, v[6]))
        } else {
            None
        };
        rows.push(Row {
            step: v[1] as usize,
            angles: SurveyAngles::from_degrees(angles.0, angles.1, angles.2),
            rate,
        });
    }
    Ok(rows)
}

/// What one step of the log averaged to.
struct StepSums {
    gyro: Vector3<f64>,
    accel: Vector3<f64>,
    used: usize,
    excluded: usize,
    first: Option<SurveyAngles>,
    rate: Option<(usize, f64)>,
}

fn analyse(args: &TurntableArgs, lab: &Position, log: &Path) -> Result<(), String> {
    let bytes = std::fs::read(log).map_err(|e| format!("reading {}: {e}", log.display()))?;
    let csv_path = args
        .inputs
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("{}.csv", log.display())));
    let rows = read_rows(&csv_path)?;
    if bytes.len() % FRAME_LEN != 0 || bytes.len() / FRAME_LEN != rows.len() {
        return Err(format!(
            "{} holds {} bytes: expected {} frames of {FRAME_LEN} bytes, one per row of {}",
            log.display(),
            bytes.len(),
            rows.len(),
            csv_path.display()
        ));
    }
    let description = read_description(args, log)?;
    let injected = description.as_ref().map(|d| d.injected);

    let mut stream = FrameStream::new(FrameScales::prototype(), TimingLimits::default());
    let steps = rows.iter().map(|r| r.step).max().map_or(0, |m| m + 1);
    let mut sums: Vec<StepSums> = (0..steps)
        .map(|_| StepSums {
            gyro: Vector3::zeros(),
            accel: Vector3::zeros(),
            used: 0,
            excluded: 0,
            first: None,
            rate: None,
        })
        .collect();
    let mut saturated = [0u64; 3];
    let mut adc_faults = 0u64;
    for (frame, row) in bytes.chunks(FRAME_LEN).zip(&rows) {
        let e = &mut sums[row.step];
        e.first.get_or_insert(row.angles);
        e.rate = row.rate;
        let (Verdict::Accepted { .. } | Verdict::Repaired { .. }, Some(fs)) = stream.push(frame)
        else {
            continue;
        };
        let bad = fs.status
            & (status::ACCEL_SATURATED_X
                | status::ACCEL_SATURATED_Y
                | status::ACCEL_SATURATED_Z
                | status::ADC_FAULT);
        if bad != 0 {
            // A clipped word is not the specific force: keep it out of the means, count it.
            for (k, s) in saturated.iter_mut().enumerate() {
                *s += u64::from(fs.status & (1 << k) != 0);
            }
            adc_faults += u64::from(fs.status & status::ADC_FAULT != 0);
            e.excluded += 1;
            continue;
        }
        e.gyro += fs.sample.gyro;
        e.accel += fs.sample.accel;
        e.used += 1;
    }

    let w_h = earth::OMEGA * lab.latitude.cos();
    let mut violations: Vec<String> = Vec::new();
    let mut means = Vec::new();
    for (k, s) in sums.iter().enumerate() {
        if s.rate.is_none() && s.used > 0 {
            means.push((
                k,
                PositionMeans {
                    commanded: s.first.expect("a used step has a row"),
                    mean_gyro: s.gyro / s.used as f64,
                    mean_accel: s.accel / s.used as f64,
                },
            ));
        }
    }
    let calibration = multi_position(lab, &means.iter().map(|m| m.1).collect::<Vec<_>>()).ok();

    // Static steps: levelling and gyrocompassing against the commanded angles.
    let mut report = Vec::new();
    for (k, p) in &means {
        let commanded = p.commanded;
        let got = static_survey(&p.mean_accel, &p.mean_gyro);
        let inc = commanded.inclination.to_degrees();
        let di = (got.inclination - commanded.inclination).to_degrees();
        let dt = angle_difference(got.toolface, commanded.toolface).to_degrees();
        let da = angle_difference(got.azimuth, commanded.azimuth).to_degrees();
        // The gyrocompass limit ε_h/(Ω cos L): the horizontal part of the gyro bias at this
        // attitude (the injected one; for a real log the calibrated one).
        let c_bn = commanded.c_bn();
        let (bias, source) = match (&injected, &calibration) {
            (Some(i), _) => (Some(i.gyro_bias_rad_s()), "injected"),
            (None, Some(c)) => (Some(Vector3::from(c.gyro_bias_rad_s)), "calibration"),
            _ => (None, "none"),
        };
        let limit = bias.map(|b| ((c_bn * b).xy().norm() / w_h).to_degrees());
        // The noise term: the east component of the dwell-averaged gyro noise, 1σ.
        let noise = description
            .as_ref()
            .and_then(|d| d.gyro_noise_over_dwell_deg_h)
            .map(|s| {
                let var: f64 = (0..3)
                    .map(|j| (c_bn[(0, j)] * s[j] * RAD_S_PER_DEG_H).powi(2))
                    .sum();
                (var.sqrt() / w_h).to_degrees()
            });
        let checked = (5.0..=175.0).contains(&inc);
        let s = &sums[*k];
        let mut pass = true;
        if checked && di.abs() > args.limits.max_inclination_error_deg {
            violations.push(format!(
                "accuracy: step {k} (I {inc:.2} deg): inclination error {di:.4} deg beyond --max-inclination-error-deg {}",
                args.limits.max_inclination_error_deg
            ));
            pass = false;
        }
        if checked && dt.abs() > args.limits.max_toolface_error_deg {
            violations.push(format!(
                "accuracy: step {k} (I {inc:.2} deg): toolface error {dt:.4} deg beyond --max-toolface-error-deg {}",
                args.limits.max_toolface_error_deg
            ));
            pass = false;
        }
        if let Some(m) = args.limits.max_azimuth_error_deg {
            if da.abs() > m {
                violations.push(format!(
                    "accuracy: step {k} (I {inc:.2} deg): azimuth error {da:.3} deg beyond --max-azimuth-error-deg {m}"
                ));
                pass = false;
            }
        }
        report.push(json!({
            "step": k, "kind": "static", "frames": s.used, "excluded_frames": s.excluded,
            "commanded_deg": commanded.to_degrees(), "estimated_deg": got.to_degrees(),
            "inclination_error_deg": di, "toolface_error_deg": dt, "azimuth_error_deg": da,
            "azimuth_limit_deg": limit, "azimuth_limit_source": source,
            "azimuth_noise_deg": noise,
            "checked": checked, "pass": pass,
        }));
    }

    // Rate steps: the measured mean rate about the turning axis against the commanded one.
    let mut rates = Vec::new();
    for (k, s) in sums.iter().enumerate() {
        let (Some((axis, rate_deg_s)), Some(start)) = (s.rate, s.first) else {
            continue;
        };
        if s.used == 0 {
            continue;
        }
        let commanded = axis_rate_rad_s(lab, &start, axis, rate_deg_s.to_radians());
        let measured = s.gyro[axis] / s.used as f64;
        // The bias is taken off with the calibration's estimate when there is one.
        let bias = calibration.map_or(0.0, |c| c.gyro_bias_rad_s[axis]);
        let sf_ppm = ((measured - bias) / commanded - 1.0) * 1e6;
        let injected_ppm = injected.map(|i| i.gyro_scale_factor_ppm[axis]);
        let error_ppm = injected_ppm.map(|i| sf_ppm - i);
        if let (Some(m), Some(e)) = (args.limits.max_gyro_scale_factor_error_ppm, error_ppm) {
            if e.abs() > m {
                violations.push(format!(
                    "calibration: step {k} gyro {} scale factor {sf_ppm:.1} ppm, {e:.1} ppm from the injected value, beyond --max-gyro-scale-factor-error-ppm {m}",
                    AXES[axis]
                ));
            }
        }
        rates.push(json!({
            "step": k, "kind": "rate", "axis": AXES[axis], "frames": s.used,
            "excluded_frames": s.excluded,
            "table_rate_deg_s": rate_deg_s,
            "commanded_axis_rate_deg_s": commanded.to_degrees(),
            "measured_axis_rate_deg_s": measured.to_degrees(),
            "bias_removed_deg_h": bias / RAD_S_PER_DEG_H,
            "scale_factor_ppm": sf_ppm,
            "injected_scale_factor_ppm": injected_ppm,
            "scale_factor_error_ppm": error_ppm,
        }));
    }

    let calibration_json = calibration_report(
        args,
        calibration.as_ref(),
        injected.as_ref(),
        &mut violations,
    );

    let counts = stream.checker.counts();
    let jitter = stream.checker.jitter();
    timing_violations(args, &counts, jitter.max_abs_us, &mut violations);
    let sat_total: u64 = sums.iter().map(|s| s.excluded as u64).sum();
    if sat_total > args.limits.max_saturated_frames {
        let axes: Vec<String> = (0..3)
            .filter(|&k| saturated[k] > 0)
            .map(|k| format!("{} {}", AXES[k], saturated[k]))
            .collect();
        violations.push(format!(
            "saturation: accelerometer saturated in {sat_total} frames ({}{}; excluded from the means) beyond --max-saturated-frames {}",
            axes.join(", "),
            if adc_faults > 0 {
                format!(", A/D fault {adc_faults}")
            } else {
                String::new()
            },
            args.limits.max_saturated_frames
        ));
    }
    let out = json!({
        "positions": report,
        "rates": rates,
        "calibration": calibration_json,
        "timing": counts,
        "jitter": jitter,
        "saturated_frames": {"x": saturated[0], "y": saturated[1], "z": saturated[2],
                             "adc_fault": adc_faults, "excluded": sat_total},
        "description": description,
        "latitude_deg": args.latitude_deg,
        "violations": violations,
        "pass": violations.is_empty(),
    });
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&out).expect("plain numbers")
        );
    } else {
        print_tables(&out);
    }
    if violations.is_empty() {
        return Ok(());
    }
    for v in &violations {
        eprintln!("fogmwd: limit exceeded: {v}");
    }
    // Exit code 1: the log was read and a limit is exceeded (2 is kept for bad input).
    let _ = std::io::stdout().flush();
    std::process::exit(1);
}

fn read_description(args: &TurntableArgs, log: &Path) -> Result<Option<Description>, String> {
    let path = match &args.description {
        Some(p) => p.clone(),
        None => {
            let p = PathBuf::from(format!("{}.json", log.display()));
            if !p.exists() {
                return Ok(None);
            }
            p
        }
    };
    let text =
        std::fs::read_to_string(&path).map_err(|e| format!("reading {}: {e}", path.display()))?;
    let d: Description = serde_json::from_str(&text).map_err(|e| {
        format!(
            "{}: not a program description ({e}) [--description]",
            path.display()
        )
    })?;
    if d.format != DESCRIPTION_FORMAT {
        return Err(format!(
            "{}: format `{}` (accepted: `{DESCRIPTION_FORMAT}`)",
            path.display(),
            d.format
        ));
    }
    if (d.latitude_deg - args.latitude_deg).abs() > 1e-9 {
        return Err(format!(
            "{}: the program ran at latitude {} deg, the analysis is at --latitude-deg {}",
            path.display(),
            d.latitude_deg,
            args.latitude_deg
        ));
    }
    Ok(Some(d))
}

fn calibration_report(
    args: &TurntableArgs,
    cal: Option<&Calibration>,
    injected: Option<&Injected>,
    violations: &mut Vec<String>,
) -> Value {
    let Some(c) = cal else {
        return Value::Null;
    };
    let ug = 1e-6 * STANDARD_GRAVITY_M_S2;
    let gyro_deg_h = c.gyro_bias_rad_s.map(|x| x / RAD_S_PER_DEG_H);
    let mut out = json!({
        "accel_bias_m_s2": c.accel_bias_m_s2,
        "accel_bias_ug": c.accel_bias_m_s2.map(|b| b / ug),
        "accel_scale_factor_ppm": c.accel_scale_factor_ppm,
        "gyro_bias_deg_h": gyro_deg_h,
    });
    if let Some(i) = injected {
        let ab: Vec<f64> = (0..3)
            .map(|k| (c.accel_bias_m_s2[k] - i.accel_bias_m_s2[k]) / ug)
            .collect();
        let sf: Vec<f64> = (0..3)
            .map(|k| c.accel_scale_factor_ppm[k] - i.accel_scale_factor_ppm[k])
            .collect();
        let gb: Vec<f64> = (0..3)
            .map(|k| gyro_deg_h[k] - i.gyro_bias_deg_h[k])
            .collect();
        for (what, errs, limit, flag, unit) in [
            (
                "accelerometer bias",
                &ab,
                args.limits.max_accel_bias_error_ug,
                "max-accel-bias-error-ug",
                "ug",
            ),
            (
                "accelerometer scale factor",
                &sf,
                args.limits.max_accel_scale_factor_error_ppm,
                "max-accel-scale-factor-error-ppm",
                "ppm",
            ),
            (
                "gyro bias",
                &gb,
                args.limits.max_gyro_bias_error_deg_h,
                "max-gyro-bias-error-deg-h",
                "deg/h",
            ),
        ] {
            let Some(m) = limit else { continue };
            for k in 0..3 {
                if errs[k].abs() > m {
                    violations.push(format!(
                        "calibration: {what} {} error {:.4} {unit} beyond --{flag} {m}",
                        AXES[k], errs[k]
                    ));
                }
            }
        }
        out["injected"] = json!(i);
        out["errors"] = json!({
            "accel_bias_ug": ab, "accel_scale_factor_ppm": sf, "gyro_bias_deg_h": gb,
        });
    }
    out
}

fn timing_violations(args: &TurntableArgs, c: &TimingCounts, jitter_us: f64, v: &mut Vec<String>) {
    if c.rejected > args.limits.max_rejected_frames {
        let parts: Vec<String> = [
            ("crc", c.crc_failures),
            ("malformed", c.malformed),
            ("duplicate", c.duplicates),
            ("reordered", c.reordered),
            ("timestamp", c.timestamp_faults),
            ("mux skew", c.mux_skew),
            ("gap too long", c.gaps_too_long),
        ]
        .iter()
        .filter(|p| p.1 > 0)
        .map(|p| format!("{} {}", p.0, p.1))
        .collect();
        v.push(format!(
            "timing: {} frames rejected ({}) beyond --max-rejected-frames {}",
            c.rejected,
            parts.join(", "),
            args.limits.max_rejected_frames
        ));
    }
    if c.repaired > args.limits.max_repaired_frames {
        v.push(format!(
            "timing: repaired {} frames (gaps: {} frames missing) beyond --max-repaired-frames {}",
            c.repaired, c.missing_frames, args.limits.max_repaired_frames
        ));
    }
    if jitter_us > args.limits.max_jitter_us {
        v.push(format!(
            "timing: jitter {jitter_us} us beyond --max-jitter-us {}",
            args.limits.max_jitter_us
        ));
    }
}

fn print_tables(out: &Value) {
    let f = |v: &Value| v.as_f64().unwrap_or(f64::NAN);
    let mut o = std::io::stdout().lock();
    let _ = writeln!(
        o,
        "step   I cmd   A cmd   T cmd   I est   T est   A est     dI deg     dT deg     dA deg  limit deg  noise deg  pass"
    );
    for r in out["positions"].as_array().into_iter().flatten() {
        let (c, e) = (&r["commanded_deg"], &r["estimated_deg"]);
        let _ = writeln!(
            o,
            "{:>4} {:>7.1} {:>7.1} {:>7.1} {:>7.3} {:>7.3} {:>7.2} {:>10.4} {:>10.4} {:>10.3} {:>10.3} {:>10.3}  {}",
            r["step"],
            f(&c[0]), f(&c[1]), f(&c[2]), f(&e[0]), f(&e[2]), f(&e[1]),
            f(&r["inclination_error_deg"]),
            f(&r["toolface_error_deg"]),
            f(&r["azimuth_error_deg"]),
            f(&r["azimuth_limit_deg"]),
            f(&r["azimuth_noise_deg"]),
            if r["checked"] == true { r["pass"].to_string() } else { "-".into() }
        );
    }
    for r in out["rates"].as_array().into_iter().flatten() {
        let _ = writeln!(
            o,
            "rate step {} about {}: commanded {:.6} deg/s, measured {:.6} deg/s, scale factor {:.1} ppm (injected {})",
            r["step"], r["axis"].as_str().unwrap_or("?"),
            f(&r["commanded_axis_rate_deg_s"]), f(&r["measured_axis_rate_deg_s"]),
            f(&r["scale_factor_ppm"]), r["injected_scale_factor_ppm"]
        );
    }
    let _ = writeln!(o, "timing: {}", out["timing"]);
    let _ = writeln!(o, "jitter: {}", out["jitter"]);
    let _ = writeln!(o, "calibration: {}", out["calibration"]);
}
