//! `fogmwd process`: a recorded run (the tool's frame log and the rig's depth log) to the station
//! listing — definitive (smoothed) or real-time — as table, CSV, JSON, LAS 2.0 and plots, with
//! the clock alignment and the QC report (src/recorded, docs/process.md).

use crate::listing_args::ListingArgs;
use crate::other_listing::{angles_of, read_listing, tie_in_stations};
use crate::plot::{self, Figure, Series};
use crate::well_args::StartArgs;
use fogmwd::listing::{covariance_nev, station_listing, ListedStation};
use fogmwd::nav::earth::Position;
use fogmwd::recorded::inout::{self, Angles};
use fogmwd::recorded::{self, depth, Options, Processed, TieIn};
use fogmwd::scenario::Trip;
use fogmwd::survey::{FilterTuning, Method};
use nalgebra::{Matrix2, Matrix2x3, Vector3};
use serde_json::json;
use std::io::Write;
use std::path::{Path, PathBuf};

#[derive(clap::Args)]
pub struct ProcessArgs {
    /// The tool's memory log (FPGA frames, `fogmwd frames --describe`)
    #[arg(long)]
    pub frames: PathBuf,
    /// The rig's depth log (CSV: rig_time_s,bit_depth_m,hole_depth_m,in_slips)
    #[arg(long)]
    pub depth: PathBuf,
    /// Per-stand pipe tally (CSV: stand,length_m): connection depths from it instead of the log
    #[arg(long)]
    pub tally: Option<PathBuf>,
    #[command(flatten)]
    pub listing: ListingArgs,
    /// Write the listing as LAS 2.0 here
    #[arg(long)]
    pub las: Option<PathBuf>,
    /// Write plan_view.png, section_view.png and qc_timeline.png into this folder
    #[arg(long)]
    pub plot: Option<PathBuf>,
    #[command(flatten)]
    pub start: StartArgs,
    /// Tie-in measured depth (m)
    #[arg(long, default_value_t = 0.0)]
    pub start_md_m: f64,
    /// Tie in at the first stop with the angles from levelling and gyrocompassing there (their
    /// σ enter P₀) instead of the reference survey; the tie-in position is then the first stop's
    #[arg(long)]
    pub gyrocompass_at_first_stop: bool,
    /// In-run/out-run QC: compare the stations with those of another run over the same stations
    /// (the `--json` of its `fogmwd process` or `fogmwd survey`), station by station
    #[arg(long)]
    pub compare_with: Option<PathBuf>,
    /// Tie in at the first stop to another survey's station there (the `--json` of the in-run's
    /// `fogmwd process`: its position, inclination and azimuth; the toolface levelled at the
    /// stop); the listing is then relative to that survey's tie-in. For an out-run
    #[arg(long)]
    pub tie_in_from: Option<PathBuf>,
    /// Write the listing as a WITSML 1.4.1.1 trajectory object (XML)
    #[arg(long)]
    pub witsml: Option<PathBuf>,
    /// The rig-minus-tool clock offset the clocks were nominally set to (s): picks between
    /// offsets a stand cycle apart when the stops' pattern repeats
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub clock_offset_guess_s: f64,
}

fn check(name: &str, v: f64, lo: f64, hi: f64) -> Result<(), String> {
    if v.is_finite() && v >= lo && v <= hi {
        Ok(())
    } else {
        Err(format!(
            "invalid {name}: {v} (accepted: {lo} to {hi}) [flag --{}]",
            name.replace('_', "-")
        ))
    }
}

pub fn run(args: &ProcessArgs) -> Result<(), String> {
    let method = args.listing.method()?;
    args.start.check()?;
    check("start_md_m", args.start_md_m, 0.0, 20_000.0)?;
    check("clock_offset_guess_s", args.clock_offset_guess_s, -1e6, 1e6)?;
    let read = |p: &Path| {
        std::fs::read_to_string(p).map_err(|e| format!("cannot read {}: {e}", p.display()))
    };
    let name = args.depth.display().to_string();
    let rows = depth::read_depth_log(&name, &read(&args.depth)?).map_err(|e| e.to_string())?;
    if depth::trip(&rows) == Trip::Out && args.tie_in_from.is_none() && args.start_md_m == 0.0 {
        return Err(format!(
            "{name} is an out-run (the bit depth falls): its tie-in is at the first stop, not MD 0; \
             give --tie-in-from IN.json (the in-run's listing) or --start-md-m with the tie-in \
             survey flags"
        ));
    }
    let tally = match &args.tally {
        Some(p) => Some(
            depth::read_tally(&p.display().to_string(), &read(p)?).map_err(|e| e.to_string())?,
        ),
        None => None,
    };
    if !args.frames.exists() {
        return Err(format!(
            "cannot open {}: no such file [flag --frames]",
            args.frames.display()
        ));
    }
    let tie_in = TieIn {
        position: args.start.position(),
        angles: args.start.angles(),
        md_m: args.start_md_m,
        gyrocompass: args.gyrocompass_at_first_stop,
    };
    let reference = match &args.tie_in_from {
        Some(path) => Some(read_listing(path, "tie-in-from")?),
        None => None,
    };
    let tie_in_stations = match &reference {
        Some(r) => Some(tie_in_stations(
            r,
            args.tie_in_from.as_deref().unwrap_or(Path::new("")),
        )?),
        None => None,
    };
    let opts = Options {
        method,
        smooth: !args.listing.real_time,
        tuning: FilterTuning::default(),
        tie_in,
        tally,
        clock_guess_s: args.clock_offset_guess_s,
        tie_in_stations,
    };
    let mut p = recorded::process(&args.frames, &rows, &opts)?;
    // The listing's origin: the other survey's tie-in when tied in to it, else this run's.
    let origin = reference
        .as_ref()
        .and_then(|r| r.origin)
        .unwrap_or(p.stations[0].position);
    if p.trip == Trip::Out {
        // Listed down the hole, like the in-run (the tie-in at TD last).
        p.stations.reverse();
    }
    let listed = station_listing(&origin, 0.0, &p.stations);
    let kind = match p.trip {
        Trip::In => args.listing.kind().to_string(),
        Trip::Out => format!("{}, out-run", args.listing.kind()),
    };
    let kind = kind.as_str();
    print_table(&listed, &p, method, kind);
    let comparison = match &args.compare_with {
        Some(path) => {
            let other = read_listing(path, "compare-with")?;
            let ours: Vec<Angles> = listed.iter().map(angles_of).collect();
            let c = inout::compare(&ours, &other.stations);
            print_comparison(&c, path);
            Some(c)
        }
        None => None,
    };
    if let Some(path) = &args.listing.csv {
        write(path, &csv(&listed))?;
    }
    if let Some(path) = &args.listing.json {
        write(
            path,
            &json_text(&listed, &origin, &p, method, kind, comparison.as_ref()),
        )?;
    }
    if let Some(path) = &args.witsml {
        write(
            path,
            &crate::witsml::trajectory(&listed, &origin, method.name(), kind),
        )?;
    }
    if let Some(path) = &args.las {
        write(path, &las(&listed, method, kind))?;
    }
    if let Some(dir) = &args.plot {
        write_plots(dir, &listed, &p, method, kind)?;
    }
    Ok(())
}

fn write(path: &Path, text: &str) -> Result<(), String> {
    std::fs::write(path, text).map_err(|e| format!("writing {}: {e}", path.display()))?;
    eprintln!("fogmwd: wrote {}", path.display());
    Ok(())
}

fn print_table(rows: &[ListedStation], p: &Processed, method: Method, kind: &str) {
    let mut o = std::io::stdout().lock();
    let c = &p.clock;
    let _ = writeln!(
        o,
        "FogMwd processed run: {method}, {kind}; rig clock {:+.4} s ± {:.4} s, {:+.2} ± {:.2} ppm \
         ({} speed changes on {} stops)",
        c.offset_s, c.offset_sigma_s, c.drift_ppm, c.drift_sigma_ppm, c.pairs, c.stops_matched
    );
    let _ = writeln!(
        o,
        "{:>8} {:>8} {:>8} {:>9} {:>9} {:>9} {:>6} | {:>6} {:>6} {:>6}",
        "MD m", "incl", "azim", "TVD m", "north m", "east m", "DLS", "σN", "σE", "σV"
    );
    for s in rows {
        let nev = s.sigma_nev_m();
        let _ = writeln!(
            o,
            "{:>8.2} {:>8.4} {:>8.4} {:>9.3} {:>9.3} {:>9.3} {:>6.2} | {:>6.3} {:>6.3} {:>6.3}",
            s.md_m,
            s.inclination_deg,
            s.azimuth_deg,
            s.tvd_m,
            s.north_m,
            s.east_m,
            s.dls_deg_per_30m,
            nev[0],
            nev[1],
            nev[2]
        );
    }
    let q = &p.qc;
    let _ = writeln!(
        o,
        "QC: frames {} received, {} rejected ({} CRC, {} duplicates), {} missing in {} repaired gaps; \
         depth log: {} spikes, {} rollbacks, {} gaps{}; {} tool stops without a depth-log stop; \
         {} connections",
        q.frames.received, q.frames.rejected, q.frames.crc_failures, q.frames.duplicates,
        q.frames.missing_frames, q.frames.repaired, q.depth.spikes.len(), q.depth.rollbacks.len(),
        q.depth.gaps.len(), if q.depth.starts_mid_stand { ", starts mid-stand" } else { "" },
        q.missing_connections_tool_s.len(), q.connections
    );
}

fn csv(rows: &[ListedStation]) -> String {
    let mut out = format!("{}\n", ListedStation::CSV_COLUMNS);
    for s in rows {
        out.push_str(&s.csv_line(&[]));
        out.push('\n');
    }
    out
}

fn print_comparison(c: &inout::Comparison, other: &Path) {
    let mut o = std::io::stdout().lock();
    let _ = writeln!(
        o,
        "In-run/out-run against {}: tolerances ΔI {}°, ΔA {}° (I ≥ {}°) / {}° below, ≥ {} stations",
        other.display(),
        inout::INCLINATION_TOLERANCE_DEG,
        inout::AZIMUTH_TOLERANCE_DEG,
        inout::NEAR_VERTICAL_DEG,
        inout::AZIMUTH_TOLERANCE_NEAR_VERTICAL_DEG,
        inout::MIN_STATIONS
    );
    for s in &c.stations {
        let _ = writeln!(
            o,
            "{:>8.2} ΔI {:>+8.4}° ΔA {:>+8.4}° {}",
            s.md_m,
            s.inclination_difference_deg,
            s.azimuth_difference_deg,
            if s.pass { "pass" } else { "FAIL" }
        );
    }
    let _ = writeln!(
        o,
        "{}: {} compared, {} failed, {} unpaired",
        if c.pass { "PASS" } else { "FAIL" },
        c.stations.len(),
        c.failed,
        c.unpaired
    );
}

fn json_text(
    rows: &[ListedStation],
    tie: &Position,
    p: &Processed,
    method: Method,
    kind: &str,
    comparison: Option<&inout::Comparison>,
) -> String {
    let c = &p.clock;
    let mut out = json!({
        "method": method.name(),
        "survey": kind,
        "tie_in": {"latitude_deg": tie.latitude.to_degrees(),
                   "longitude_deg": tie.longitude.to_degrees(),
                   "height_m": tie.height,
                   "gyrocompass": p.alignment.map(|(a, s)| json!({
                       "inclination_deg": a.inclination.to_degrees(),
                       "azimuth_deg": a.azimuth.to_degrees(),
                       "toolface_deg": a.toolface.to_degrees(),
                       "tilt_sigma_deg": s[0].to_degrees(),
                       "heading_sigma_deg": s[1].to_degrees()}))},
        "units": {"md_m": "m", "angles": "deg", "dls": "deg/30 m", "covariance": "m^2",
                  "nev": "north, east, vertical (down)",
                  "hla": "high side, lateral (right looking down-hole), along hole"},
        "stations": rows.iter().map(|s| json!({"station": s})).collect::<Vec<_>>(),
        "clock": {"offset_s": c.offset_s, "drift_ppm": c.drift_ppm,
                  "offset_sigma_s": c.offset_sigma_s, "drift_sigma_ppm": c.drift_sigma_ppm,
                  "pairs": c.pairs, "stops_matched": c.stops_matched,
                  "rms_residual_s": c.rms_residual_s,
                  "equally_good_offsets": c.equally_good_offsets},
        "qc": p.qc,
        "stops": p.stops,
        "in_out_run": comparison,
    });
    // Only where they apply, so an in-run's listing keeps its keys.
    if p.trip == Trip::Out {
        out["trip"] = json!(p.trip.name());
    }
    if let Some((s, toolface)) = &p.tie_in_station {
        out["tie_in"]["station"] = json!({"md_m": s.md_m, "inclination_deg": s.inclination_deg,
            "azimuth_deg": s.azimuth_deg, "toolface_deg": toolface.to_degrees(),
            "position_sigma_m": s.position_sigma_m});
    }
    serde_json::to_string_pretty(&out).expect("plain numbers")
}

/// LAS 2.0 (CWLS): one row per station, depth index MD (irregular, STEP 0).
fn las(rows: &[ListedStation], method: Method, kind: &str) -> String {
    let first = rows.first().map_or(0.0, |s| s.md_m);
    let last = rows.last().map_or(0.0, |s| s.md_m);
    let mut o = String::new();
    o.push_str("~VERSION INFORMATION\n");
    o.push_str(" VERS.                  2.0 : CWLS LOG ASCII STANDARD - VERSION 2.0\n");
    o.push_str(" WRAP.                   NO : ONE LINE PER DEPTH STEP\n");
    o.push_str("~WELL INFORMATION\n");
    o.push_str(&format!(" STRT.M    {first:.4} : START DEPTH\n"));
    o.push_str(&format!(" STOP.M    {last:.4} : STOP DEPTH\n"));
    o.push_str(" STEP.M    0.0000 : STEP (IRREGULAR STATIONS)\n");
    o.push_str(" NULL.     -999.25 : NULL VALUE\n");
    o.push_str(" COMP.     : COMPANY\n");
    o.push_str(" WELL.     : WELL\n");
    o.push_str(&format!(
        " SRVC.     FogMwd {} : SERVICE COMPANY\n",
        env!("CARGO_PKG_VERSION")
    ));
    o.push_str(&format!(
        " METH.     {} {kind} : SURVEY METHOD\n",
        method.name()
    ));
    o.push_str("~CURVE INFORMATION\n");
    for (m, u, d) in [
        ("DEPT", "M", "MEASURED DEPTH"),
        ("INCL", "DEG", "INCLINATION"),
        ("AZIM", "DEG", "AZIMUTH (TRUE NORTH)"),
        ("TVD", "M", "TRUE VERTICAL DEPTH"),
        ("NORTH", "M", "NORTH OF THE TIE-IN"),
        ("EAST", "M", "EAST OF THE TIE-IN"),
        ("DLS", "DEG/30M", "DOGLEG SEVERITY"),
        ("SIGN", "M", "1 SIGMA NORTH"),
        ("SIGE", "M", "1 SIGMA EAST"),
        ("SIGV", "M", "1 SIGMA VERTICAL"),
    ] {
        o.push_str(&format!(" {m}.{u}   : {d}\n"));
    }
    o.push_str("~ASCII\n");
    for s in rows {
        let n = s.sigma_nev_m();
        o.push_str(&format!(
            "{:.4} {:.6} {:.6} {:.4} {:.4} {:.4} {:.4} {:.4} {:.4} {:.4}\n",
            s.md_m,
            s.inclination_deg,
            s.azimuth_deg,
            s.tvd_m,
            s.north_m,
            s.east_m,
            s.dls_deg_per_30m,
            n[0],
            n[1],
            n[2]
        ));
    }
    o
}

fn write_plots(
    dir: &Path,
    rows: &[ListedStation],
    p: &Processed,
    method: Method,
    kind: &str,
) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let last = rows.last().expect("the tie-in is always listed");
    let theta = last.east_m.atan2(last.north_m);
    let (st, ct) = theta.sin_cos();
    let views: [(&str, &str, &str, Matrix2x3<f64>); 2] = [
        (
            "plan_view",
            "east (m)",
            "north (m)",
            Matrix2x3::new(0.0, 1.0, 0.0, 1.0, 0.0, 0.0),
        ),
        (
            "section_view",
            "vertical section (m)",
            "elevation below the tie-in (m, −TVD)",
            Matrix2x3::new(ct, st, 0.0, 0.0, 0.0, -1.0),
        ),
    ];
    const K: f64 = 2.45;
    for (name, xl, yl, m) in views {
        let pts: Vec<_> = rows
            .iter()
            .map(|s| m * Vector3::new(s.north_m, s.east_m, s.tvd_m))
            .collect();
        let covs: Vec<Matrix2<f64>> = p
            .stations
            .iter()
            .map(|e| m * covariance_nev(&e.position, &e.position_covariance) * m.transpose())
            .collect();
        let extent = pts.iter().map(|q| (q - pts[0]).norm()).fold(1.0, f64::max);
        let largest = covs
            .iter()
            .map(|c| c.symmetric_eigen().eigenvalues.max().max(0.0).sqrt() * K)
            .fold(0.0, f64::max);
        let scale = if largest > 0.0 {
            0.03 * extent / largest
        } else {
            1.0
        };
        let mut series = vec![
            Series {
                label: format!("{method} {kind}"),
                x: pts.iter().map(|q| q.x).collect(),
                y: pts.iter().map(|q| q.y).collect(),
            },
            Series {
                label: format!("{K}σ ellipses × {scale:.0}"),
                x: vec![],
                y: vec![],
            },
        ];
        for (c, q) in covs.iter().zip(&pts) {
            let (x, y) = crate::survey::ellipse(*q, c, K, scale);
            series.push(Series {
                label: String::new(),
                x,
                y,
            });
        }
        let fig = Figure {
            title: format!(
                "{} — processed run, {method} {kind}",
                name.replace('_', " ")
            ),
            x_label: xl.into(),
            y_label: yl.into(),
            log_x: false,
            log_y: false,
            series,
        };
        let path = dir.join(format!("{name}.png"));
        plot::write_png(&fig, &path, 900, 800)?;
        eprintln!("fogmwd: wrote {}", path.display());
    }
    // The QC timeline: rest (1) against drilling (0), and a tick per event on its own level.
    let q = &p.qc;
    let mut rest = Series {
        label: "at rest (1) / drilling (0)".into(),
        x: vec![0.0],
        y: vec![0.0],
    };
    for s in &p.stops {
        let (a, b) = (s.from_s.max(0.0), s.to_s);
        rest.x.extend([a, a, b, b]);
        rest.y.extend([0.0, 1.0, 1.0, 0.0]);
    }
    let mut series = vec![rest];
    // One two-point series per tick (a line series has no breaks), the label on the first.
    let ticks = |label: &str, level: f64, times: &[f64], series: &mut Vec<Series>| {
        for (k, t) in times.iter().enumerate() {
            series.push(Series {
                label: if k == 0 {
                    format!("{label} ({})", times.len())
                } else {
                    String::new()
                },
                x: vec![*t, *t],
                y: vec![level - 0.3, level + 0.3],
            });
        }
    };
    let conns: Vec<f64> = p
        .stops
        .iter()
        .filter(|s| s.depth_stop.is_some())
        .map(|s| s.from_s)
        .collect();
    ticks("connections", 2.0, &conns, &mut series);
    ticks(
        "rejected frames",
        3.0,
        &q.rejected_frame_times_s,
        &mut series,
    );
    ticks("repaired gaps", 3.0, &q.repaired_gap_times_s, &mut series);
    ticks("depth spikes", 4.0, &q.spike_tool_times_s, &mut series);
    ticks(
        "depth rollbacks",
        4.0,
        &q.rollback_tool_times_s,
        &mut series,
    );
    ticks(
        "tool stops missing from the depth log",
        5.0,
        &q.missing_connections_tool_s,
        &mut series,
    );
    let fig = Figure {
        title: "QC timeline — processed run (tool time)".into(),
        x_label: "tool time (s)".into(),
        y_label: "event".into(),
        log_x: false,
        log_y: false,
        series,
    };
    let path = dir.join("qc_timeline.png");
    plot::write_png(&fig, &path, 1200, 500)?;
    eprintln!("fogmwd: wrote {}", path.display());
    Ok(())
}
