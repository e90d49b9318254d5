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
use crate::sensor_args::{Noise, SensorArgs};
use crate::well_args::flag_error;
use fogmwd::error::check_range;
use fogmwd::frame::FRAME_LEN;
use fogmwd::scenario::turntable::TurntableProgram;
use fogmwd::sensor::RecordedNoise;
use fogmwd::turntable::{
    analyse, parse_inputs, parse_positions, program_steps, run_program, Description, Injected, Lab,
    Limits, ProgramNoise, ProgramSetup, RATE_HZ,
};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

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
    #[command(flatten)]
    pub sensor: SensorArgs,
    /// Format of the recorded-noise file
    #[arg(long, value_enum, default_value = "recorded")]
    pub noise_format: NoiseFormat,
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

/// The limits of `--analyse` (boxed in the arguments: they are most of their size); the
/// defaults are [`Limits::default`]'s.
#[derive(clap::Args)]
pub struct LimitArgs {
    /// Largest static inclination error accepted at inclinations of 5° to 175° (deg)
    #[arg(long, default_value_t = Limits::default().max_inclination_error_deg)]
    pub max_inclination_error_deg: f64,
    /// Largest static toolface error accepted at inclinations of 5° to 175° (deg)
    #[arg(long, default_value_t = Limits::default().max_toolface_error_deg)]
    pub max_toolface_error_deg: f64,
    /// Largest gyrocompass azimuth error accepted (deg; default: reported, not checked)
    #[arg(long)]
    pub max_azimuth_error_deg: Option<f64>,
    /// Frames rejected by the timing checker accepted
    #[arg(long, default_value_t = Limits::default().max_rejected_frames)]
    pub max_rejected_frames: u64,
    /// Frames repaired (after a gap) accepted
    #[arg(long, default_value_t = Limits::default().max_repaired_frames)]
    pub max_repaired_frames: u64,
    /// Frames with a saturated accelerometer or an A/D fault accepted (they are always excluded
    /// from the means)
    #[arg(long, default_value_t = Limits::default().max_saturated_frames)]
    pub max_saturated_frames: u64,
    /// Largest deviation of a frame interval from the nominal 10 ms accepted (µs)
    #[arg(long, default_value_t = Limits::default().max_jitter_us)]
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

impl LimitArgs {
    fn limits(&self) -> Limits {
        Limits {
            max_inclination_error_deg: self.max_inclination_error_deg,
            max_toolface_error_deg: self.max_toolface_error_deg,
            max_azimuth_error_deg: self.max_azimuth_error_deg,
            max_rejected_frames: self.max_rejected_frames,
            max_repaired_frames: self.max_repaired_frames,
            max_saturated_frames: self.max_saturated_frames,
            max_jitter_us: self.max_jitter_us,
            max_accel_bias_error_ug: self.max_accel_bias_error_ug,
            max_accel_scale_factor_error_ppm: self.max_accel_scale_factor_error_ppm,
            max_gyro_bias_error_deg_h: self.max_gyro_bias_error_deg_h,
            max_gyro_scale_factor_error_ppm: self.max_gyro_scale_factor_error_ppm,
        }
    }
}

/// Three numbers `x,y,z`, each checked against `range`.
fn triple(flag: &str, spec: &str, range: (f64, f64), unit: &str) -> Result<[f64; 3], String> {
    let v: Vec<f64> = spec
        .split(',')
        .map(|x| x.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|e| format!("--{flag} `{spec}`: {e} (accepted: three numbers x,y,z)"))?;
    let [x, y, z] = v[..] else {
        return Err(format!(
            "--{flag} `{spec}`: accepted: three finite numbers x,y,z from {} to {} {unit}",
            range.0, range.1
        ));
    };
    let name = flag.replace('-', "_");
    for a in [x, y, z] {
        check_range(&name, a, range.0, range.1, unit).map_err(flag_error)?;
    }
    Ok([x, y, z])
}

/// The injected errors of the flags (the paper's biases by default; nothing with `--noise none`).
fn injected(args: &TurntableArgs) -> Result<Injected, String> {
    let flags = [
        &args.accel_bias_m_s2,
        &args.accel_scale_factor_ppm,
        &args.gyro_bias_deg_h,
        &args.gyro_scale_factor_ppm,
    ];
    if matches!(args.sensor.noise, Noise::None) {
        if flags.iter().any(|f| f.is_some()) {
            return Err("--noise none injects nothing: drop the --accel-*/--gyro-* \
                        flags or choose --noise bias|synthetic|recorded:FILE"
                .into());
        }
        return Ok(Injected::zero());
    }
    let paper = Injected::paper();
    let get = |f: &Option<String>, name, range, unit, default: [f64; 3]| match f {
        Some(s) => triple(name, s, range, unit),
        None => Ok(default),
    };
    let sf = Injected::SCALE_FACTOR_RANGE_PPM;
    Ok(Injected {
        accel_bias_m_s2: get(
            &args.accel_bias_m_s2,
            "accel-bias-m-s2",
            Injected::ACCEL_BIAS_RANGE_M_S2,
            "m/s²",
            paper.accel_bias_m_s2,
        )?,
        accel_scale_factor_ppm: get(
            &args.accel_scale_factor_ppm,
            "accel-scale-factor-ppm",
            sf,
            "ppm",
            paper.accel_scale_factor_ppm,
        )?,
        gyro_bias_deg_h: get(
            &args.gyro_bias_deg_h,
            "gyro-bias-deg-h",
            Injected::GYRO_BIAS_RANGE_DEG_H,
            "°/h",
            paper.gyro_bias_deg_h,
        )?,
        gyro_scale_factor_ppm: get(
            &args.gyro_scale_factor_ppm,
            "gyro-scale-factor-ppm",
            sf,
            "ppm",
            paper.gyro_scale_factor_ppm,
        )?,
    })
}

/// Exit code 0 when the log is within every limit, 1 when a limit is exceeded (each named on
/// stderr); bad input is an error (exit code 2).
pub fn run(args: &TurntableArgs) -> Result<ExitCode, String> {
    let lab = Lab {
        latitude_deg: args.latitude_deg,
        longitude_deg: args.longitude_deg,
        height_m: args.height_m,
    };
    lab.validate().map_err(flag_error)?;
    check_range("dwell_s", args.dwell_s, 0.0, 1e6, "s").map_err(flag_error)?;
    let limits = args.limits.limits();
    limits.validate().map_err(flag_error)?;
    match (&args.out, &args.analyse) {
        (Some(out), None) => write_program(args, lab, out).map(|()| ExitCode::SUCCESS),
        (None, Some(log)) => analyse_log(args, &lab, &limits, log),
        _ => Err("give --out FILE (write a program's frames) or --analyse FILE".into()),
    }
}

fn write_program(args: &TurntableArgs, lab: Lab, out: &Path) -> Result<(), String> {
    let set = parse_positions(&args.positions)?;
    let steps = program_steps(&set, args.dwell_s, args.rates.as_deref())?;
    let program = TurntableProgram::new(lab.position(), steps, RATE_HZ)
        .map_err(|e| format!("{e} [see --positions, --dwell-s, --rates, --latitude-deg]"))?;
    let injected = injected(args)?;
    let recording = args.sensor.recording_with(|p| match args.noise_format {
        NoiseFormat::Recorded => RecordedNoise::load(p),
        NoiseFormat::Psins => psins::load(p),
    })?;
    let record_window_s = recording.as_ref().and_then(|r| r.1);
    let noise = match (&args.sensor.noise, recording) {
        (Noise::Recorded(_), Some((record, _))) => ProgramNoise::Recorded(record),
        (Noise::Synthetic, _) => ProgramNoise::Synthetic,
        _ => ProgramNoise::None,
    };
    let setup = ProgramSetup {
        lab,
        injected,
        noise: &noise,
        noise_label: match &args.sensor.noise {
            Noise::None => "none".into(),
            Noise::Bias => "bias".into(),
            Noise::Synthetic => format!("synthetic (paper Table 3), seed {}", args.seed),
            Noise::Recorded(p) => format!("recorded {}", p.display()),
        },
        record_window_s,
        dwell_s: args.dwell_s,
        seed: args.seed,
    };
    let run = run_program(&program, &setup).map_err(|e| match &args.sensor.noise {
        Noise::Recorded(path) => format!("{}: {e}", path.display()),
        _ => e,
    })?;
    let csv_path = args
        .inputs
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("{}.csv", out.display())));
    let json_path = PathBuf::from(format!("{}.json", out.display()));
    std::fs::write(out, &run.frames).map_err(|e| format!("writing {}: {e}", out.display()))?;
    std::fs::write(&csv_path, &run.inputs_csv)
        .map_err(|e| format!("writing {}: {e}", csv_path.display()))?;
    let d = &run.description;
    std::fs::write(
        &json_path,
        serde_json::to_string_pretty(d).expect("plain data"),
    )
    .map_err(|e| format!("writing {}: {e}", json_path.display()))?;
    eprintln!(
        "fogmwd: wrote {} frames ({} static × {} s, {} rate steps) to {}, {} and {}{}",
        run.frames.len() / FRAME_LEN,
        set.len(),
        args.dwell_s,
        program.steps.len() - set.len(),
        out.display(),
        csv_path.display(),
        json_path.display(),
        if d.recorded_rows.is_some_and(|rows| d.frames > rows) {
            format!(
                " (the program is longer than the record: its rows were replayed again, {} wraps)",
                d.recorded_wraps
            )
        } else {
            String::new()
        }
    );
    Ok(())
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
    let d = Description::parse(&text)
        .map_err(|e| format!("{}: {e} [--description]", path.display()))?;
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

fn analyse_log(
    args: &TurntableArgs,
    lab: &Lab,
    limits: &Limits,
    log: &Path,
) -> Result<ExitCode, String> {
    let bytes = std::fs::read(log).map_err(|e| format!("reading {}: {e}", log.display()))?;
    let csv_path = args
        .inputs
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("{}.csv", log.display())));
    let text = std::fs::read_to_string(&csv_path)
        .map_err(|e| format!("reading {}: {e}", csv_path.display()))?;
    let rows = parse_inputs(&text, &csv_path.display().to_string())?;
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
    let report = analyse(
        &lab.position(),
        lab.latitude_deg,
        &bytes,
        &rows,
        description.as_ref(),
        limits,
    )
    .map_err(flag_error)?;
    if args.json {
        let text = serde_json::to_string_pretty(&report.to_json()).expect("plain numbers");
        println!("{text}");
    } else {
        print!("{}", report.table());
    }
    if report.pass {
        return Ok(ExitCode::SUCCESS);
    }
    for v in &report.violations {
        eprintln!("fogmwd: limit exceeded: {v}");
    }
    // Exit code 1: the log was read and a limit is exceeded (2 is kept for bad input).
    Ok(ExitCode::from(1))
}
