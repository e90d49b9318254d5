//! `fogmwd can`: the tool's CAN message set (src/can) — the DBC file, the description the HIL
//! bench reads, FPGA frame logs as CAN frames, decoding CAN frames, the survey messages of a
//! station (a pipe for the bench), and the telemetry-budget table.
//!
//! CAN frames on text lines are candump's compact form: `ID#HEX` for a classic frame,
//! `ID##0HEX` for a CAN FD one (the flags nibble 0), the identifier in hex.

use crate::sensor_args::{self, SensorArgs};
use crate::well_args::WellArgs;
use fogmwd::can::{self, telemetry, BitBudget, Reassembler, SurveyReport};
use fogmwd::frame::FRAME_LEN;
use fogmwd::survey::Method;
use serde_json::json;
use std::io::{BufRead, Write};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct CanArgs {
    /// Write the DBC file of the message set to FILE (`-`: standard output)
    #[arg(long, value_name = "FILE")]
    pub dbc: Option<PathBuf>,
    /// Print the message set and the segmentation as JSON (for the HIL bench)
    #[arg(long)]
    pub describe: bool,
    /// Write the CAN frames of an FPGA frame log (58-byte frames) as candump lines to --out
    #[arg(long, value_name = "LOG")]
    pub encode_frames: Option<PathBuf>,
    /// With --encode-frames: one CAN FD frame per FPGA frame instead of 9 classic segments
    #[arg(long)]
    pub fd: bool,
    /// Output file of --encode-frames
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Decode candump lines from FILE (`-`: standard input) as JSON: every message's signals,
    /// and the FPGA frames reassembled from the raw frames with the reassembler's counts
    #[arg(long, value_name = "FILE")]
    pub decode: Option<PathBuf>,
    /// Read station reports (JSON, one a line) on standard input and write each station's CAN
    /// frames (candump, space-separated) on one line of standard output, flushed
    #[arg(long)]
    pub encode_surveys: bool,
    /// Print the telemetry-budget table: the uphole survey quantised to each budget (bits for
    /// I/A/T, comma-separated) on a simulated well's real-time stations, beside their 1σ
    #[arg(long, value_name = "BITS", num_args = 0..=1, default_missing_value = "32,40,48,56")]
    pub budget: Option<String>,
    /// With --budget: the estimator (m1 to m4)
    #[arg(long, default_value = "m3")]
    pub method: String,
    /// With --budget: noise seed
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// With --budget: the sensor errors
    #[command(flatten)]
    pub sensor: SensorArgs,
    /// With --budget: write the table's figures as JSON here too
    #[arg(long)]
    pub json: Option<PathBuf>,
    #[command(flatten)]
    pub well: WellArgs,
}

pub fn run(args: &CanArgs) -> Result<(), String> {
    let chosen = [
        args.dbc.is_some(),
        args.describe,
        args.encode_frames.is_some(),
        args.decode.is_some(),
        args.encode_surveys,
        args.budget.is_some(),
    ];
    if chosen.iter().filter(|&&c| c).count() != 1 {
        return Err(
            "give exactly one of --dbc FILE, --describe, --encode-frames LOG, --decode FILE, \
                    --encode-surveys, --budget [BITS]"
                .into(),
        );
    }
    if let Some(path) = &args.dbc {
        return write_text(path, &can::dbc());
    }
    if args.describe {
        println!(
            "{}",
            serde_json::to_string_pretty(&describe()).expect("plain data")
        );
        return Ok(());
    }
    if let Some(log) = &args.encode_frames {
        let out = args
            .out
            .as_ref()
            .ok_or("--encode-frames needs --out FILE")?;
        return encode_frames(log, out, args.fd);
    }
    if let Some(path) = &args.decode {
        return decode(path);
    }
    if args.encode_surveys {
        return encode_surveys();
    }
    budget(args)
}

fn write_text(path: &PathBuf, text: &str) -> Result<(), String> {
    if path.as_os_str() == "-" {
        print!("{text}");
        Ok(())
    } else {
        std::fs::write(path, text).map_err(|e| format!("cannot write {}: {e}", path.display()))
    }
}

fn describe() -> serde_json::Value {
    json!({
        "messages": can::message_set(),
        "segments": can::SEGMENTS,
        "segment_payload": can::SEGMENT_PAYLOAD,
        "segment_header": "byte 0: segment index in bits 0-3, frame sequence modulo 16 in bits 4-7",
        "fd_length": can::raw::FD_LEN,
        "frame_len": FRAME_LEN,
        "uphole_budget": BitBudget::default(),
        "classic_frame_bits": can::classic_frame_bits(8),
    })
}

fn hex(data: &[u8]) -> String {
    data.iter().map(|b| format!("{b:02X}")).collect()
}

/// One candump line: `ID#HEX` or `ID##FHEX`.
fn line(id: u32, data: &[u8], fd: bool) -> String {
    if fd {
        format!("{id:03X}##0{}", hex(data))
    } else {
        format!("{id:03X}#{}", hex(data))
    }
}

fn parse_line(n: usize, text: &str) -> Result<(u32, Vec<u8>), String> {
    let bad = |what: &str| {
        format!("line {n}: `{text}`: {what} (accepted: ID#HEX or ID##0HEX, ID in hex)")
    };
    let (id, rest) = text.split_once('#').ok_or_else(|| bad("no `#`"))?;
    let data = match rest.strip_prefix('#') {
        Some(fd) => fd
            .get(1..)
            .ok_or_else(|| bad("no flags nibble after `##`"))?,
        None => rest,
    };
    let id = u32::from_str_radix(id, 16).map_err(|_| bad("the identifier is not hex"))?;
    if id > 0x7FF {
        return Err(bad("the identifier is beyond 11 bits (0x7FF)"));
    }
    if data.len() % 2 != 0 || !data.bytes().all(|c| c.is_ascii_hexdigit()) {
        return Err(bad("the data is not whole hex bytes"));
    }
    let bytes = (0..data.len() / 2)
        .map(|k| u8::from_str_radix(&data[2 * k..2 * k + 2], 16).expect("hex checked"))
        .collect();
    Ok((id, bytes))
}

fn encode_frames(log: &PathBuf, out: &PathBuf, fd: bool) -> Result<(), String> {
    let raw = std::fs::read(log).map_err(|e| format!("--encode-frames {}: {e}", log.display()))?;
    if raw.len() % FRAME_LEN != 0 {
        return Err(format!(
            "--encode-frames {}: {} bytes is not a whole number of {FRAME_LEN}-byte frames",
            log.display(),
            raw.len()
        ));
    }
    let mut text = String::new();
    for (k, chunk) in raw.chunks(FRAME_LEN).enumerate() {
        let frame: &[u8; FRAME_LEN] = chunk.try_into().expect("58 bytes");
        if fd {
            text += &line(can::id::RAW_FD, &can::raw::fd_frame(frame, k as u8), true);
            text.push('\n');
        } else {
            for s in can::raw::segments(frame, (k % 16) as u8) {
                text += &line(can::id::RAW_SEGMENT, &s, false);
                text.push('\n');
            }
        }
    }
    write_text(out, &text)
}

fn decode(path: &PathBuf) -> Result<(), String> {
    let text = if path.as_os_str() == "-" {
        std::io::read_to_string(std::io::stdin())
            .map_err(|e| format!("reading standard input: {e}"))?
    } else {
        std::fs::read_to_string(path).map_err(|e| format!("--decode {}: {e}", path.display()))?
    };
    let mut messages = Vec::new();
    let mut frames = Vec::new();
    let mut r = Reassembler::new();
    for (n, l) in text.lines().enumerate() {
        let l = l.trim();
        if l.is_empty() {
            continue;
        }
        let (id, data) = parse_line(n + 1, l)?;
        let (m, raw) = can::decode(id, &data).map_err(|e| format!("line {}: {e}", n + 1))?;
        if id == can::id::RAW_SEGMENT || id == can::id::RAW_FD {
            if let Some(f) = r
                .push(id, &data)
                .map_err(|e| format!("line {}: {e}", n + 1))?
            {
                frames.push(hex(&f));
            }
        }
        let physical = m.physical(&raw);
        messages.push(json!({
            "id": id,
            "name": m.name,
            "raw": raw.iter().map(|&(k, v)| (k.to_string(), raw_json(v))).collect::<serde_json::Map<_, _>>(),
            "physical": physical.iter().map(|&(k, v)| (k.to_string(), json!(v))).collect::<serde_json::Map<_, _>>(),
        }));
    }
    let counts = r.finish();
    println!(
        "{}",
        serde_json::to_string(
            &json!({"messages": messages, "frames": frames, "reassembly": counts})
        )
        .expect("plain data")
    );
    Ok(())
}

/// A raw value as a JSON integer (unsigned 64-bit values beyond i64 included).
fn raw_json(v: i128) -> serde_json::Value {
    if v >= 0 {
        json!(v as u64)
    } else {
        json!(v as i64)
    }
}

fn encode_surveys() -> Result<(), String> {
    let stdin = std::io::stdin();
    let mut stdout = std::io::stdout().lock();
    let budget = BitBudget::default();
    for (n, l) in stdin.lock().lines().enumerate() {
        let l = l.map_err(|e| format!("reading standard input: {e}"))?;
        if l.trim().is_empty() {
            continue;
        }
        let report: SurveyReport = serde_json::from_str(&l)
            .map_err(|e| format!("station report on line {}: {e}", n + 1))?;
        let frames = report
            .encode(&budget)
            .map_err(|e| format!("station {}: {e}", report.station))?;
        let text: Vec<String> = frames.iter().map(|(id, d)| line(*id, d, false)).collect();
        writeln!(stdout, "{}", text.join(" ")).map_err(|e| format!("writing: {e}"))?;
        stdout.flush().map_err(|e| format!("writing: {e}"))?;
    }
    Ok(())
}

/// One budget's figures for one angle over the stations.
#[derive(serde::Serialize)]
struct AngleRow {
    angle: &'static str,
    bits: u32,
    lsb_deg: f64,
    /// The largest error over the stations (at most LSB/2).
    max_error_deg: f64,
    /// The RMS over the stations.
    station_rms_error_deg: f64,
    /// `LSB/√12`: the RMS over uniformly spread angles (the stations are too few to stand for it).
    rms_error_deg: f64,
    sigma_median_deg: f64,
    sigma_min_deg: f64,
    sigma_max_deg: f64,
    /// RMS quantisation error over the median 1σ.
    ratio: f64,
    /// How much the 1σ grows with the quantisation added in quadrature (median station, %).
    sigma_growth_percent: f64,
}

fn budget(args: &CanArgs) -> Result<(), String> {
    let totals: Vec<u32> = args
        .budget
        .as_deref()
        .unwrap_or_default()
        .split(',')
        .map(|t| match t.trim().parse::<u32>() {
            Ok(v) if (12..=72).contains(&v) => Ok(v),
            _ => Err(format!(
                "--budget `{t}`: accepted: whole numbers of bits, 12 to 72, comma-separated"
            )),
        })
        .collect::<Result<_, _>>()?;
    let method = Method::parse_aided(&args.method).map_err(|e| format!("{e} [flag --method]"))?;
    let trajectory = args.well.trajectory(args.seed)?;
    let source = args.sensor.source()?;
    // The filter assumes the noise it is fed (a record's own, as `simulate` and `survey`).
    let tuning = sensor_args::tuning(&source, &trajectory, false)?;
    let rate = trajectory.params().sample_rate_hz;
    let mut sensor = args.sensor.sensor(&source, rate, args.seed)?;
    eprintln!(
        "fogmwd: {} s of drilling with {method}, seed {}…",
        trajectory.params().duration_s,
        args.seed
    );
    let run =
        fogmwd::simulation::run_method(&trajectory, method, &tuning, |s| sensor.apply(s), None)
            .map_err(|e| e.to_string())?;
    // The real-time stations (what is sent at each connection), their angles and 1σ.
    let stations: Vec<([f64; 3], [f64; 3])> = run
        .stations
        .iter()
        .map(|s| {
            (
                s.angles.to_degrees(),
                can::angle_sigmas_deg(&s.angles, &s.attitude_covariance),
            )
        })
        .collect();
    if stations.is_empty() {
        return Err(
            "the well has no pipe connection: no station to quantise (lengthen --duration-s)"
                .into(),
        );
    }
    let median = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let sigma_median: [f64; 3] =
        std::array::from_fn(|k| median(stations.iter().map(|s| s.1[k]).collect()));
    let mut rows = Vec::new();
    for &total in &totals {
        let b = telemetry::allocate(total, sigma_median, 8);
        let q = b.quantisers();
        for (k, angle) in ["inclination", "azimuth", "toolface"]
            .into_iter()
            .enumerate()
        {
            let errors: Vec<f64> = stations
                .iter()
                .map(|s| q[k].error_deg(s.0[k]).map_err(|e| e.to_string()))
                .collect::<Result<_, _>>()?;
            let rms = (errors.iter().map(|e| e * e).sum::<f64>() / errors.len() as f64).sqrt();
            let sig: Vec<f64> = stations.iter().map(|s| s.1[k]).collect();
            let uniform = q[k].lsb_deg / 12f64.sqrt();
            let ratio = uniform / sigma_median[k];
            rows.push((
                total,
                AngleRow {
                    angle,
                    bits: q[k].bits,
                    lsb_deg: q[k].lsb_deg,
                    max_error_deg: errors.iter().fold(0.0, |m, e| m.max(e.abs())),
                    station_rms_error_deg: rms,
                    rms_error_deg: uniform,
                    sigma_median_deg: sigma_median[k],
                    sigma_min_deg: sig.iter().copied().fold(f64::INFINITY, f64::min),
                    sigma_max_deg: sig.iter().copied().fold(0.0, f64::max),
                    ratio,
                    sigma_growth_percent: ((1.0 + ratio * ratio).sqrt() - 1.0) * 100.0,
                },
            ));
        }
    }
    println!(
        "Uphole survey quantisation on {} real-time {method} stations (seed {}); 1σ from the filter's misalignment covariance; \
         bits allocated by `telemetry::allocate` to the median 1σ; the DBC's UPHOLE_SURVEY: {} bits ({}/{}/{}).\n",
        stations.len(),
        args.seed,
        BitBudget::default().angle_bits(),
        BitBudget::default().inclination_bits,
        BitBudget::default().azimuth_bits,
        BitBudget::default().toolface_bits,
    );
    println!("| I/A/T bits | angle | bits | LSB ° | max error at the stations ° | RMS error LSB/√12 ° | station 1σ ° median (min–max) | RMS / 1σ | 1σ grows by |");
    println!("|---|---|---|---|---|---|---|---|---|");
    for (total, r) in &rows {
        println!(
            "| {total} | {} | {} | {:.5} | {:.5} | {:.5} | {:.4} ({:.4}–{:.4}) | {:.3} | {:.2} % |",
            r.angle,
            r.bits,
            r.lsb_deg,
            r.max_error_deg,
            r.rms_error_deg,
            r.sigma_median_deg,
            r.sigma_min_deg,
            r.sigma_max_deg,
            r.ratio,
            r.sigma_growth_percent
        );
    }
    if let Some(path) = &args.json {
        let v = json!({
            "method": method.to_string(),
            "seed": args.seed,
            "stations": stations.len(),
            "budgets": rows.iter().map(|(t, r)| json!({"angle_bits": t, "row": r})).collect::<Vec<_>>(),
            "dbc_budget": BitBudget::default(),
        });
        write_text(path, &serde_json::to_string_pretty(&v).expect("plain data"))?;
    }
    Ok(())
}
