//! `fogmwd simulate`: the paper's semi-physical simulation (§4) and its maximum-error tables
//! (Tables 5 and 6) for free INS, M1, M2, M3 and our M4 (optionally smoothed), over one seed or a
//! Monte Carlo of many; the paper's figures stand beside the methods it has (INS to M3).

use crate::plot::{self, Figure, Series};
use crate::sensor_args::{self, Noise, SensorArgs};
use crate::well_args::{flag_error, FieldStatesArgs, WellArgs};
use fogmwd::engine::lockout::LOCKOUT_REJECTIONS;
use fogmwd::evaluate::{MaxErrors, NavError};
use fogmwd::montecarlo::{
    maxima_percentile, monte_carlo, smoothed_runs, station_attitude_axes, station_hole_axes,
    station_nees, RunOptions,
};
use fogmwd::scenario::Trajectory;
use fogmwd::sensor::ImuSample;
use fogmwd::simulation::{MethodRun, Perturbations, RunError};
use fogmwd::survey::{FilterTuning, Method};
use indicatif::{ProgressBar, ProgressStyle};
use serde_json::{json, Map, Value};
use std::path::{Path, PathBuf};

#[derive(clap::Args)]
pub struct SimulateArgs {
    /// Methods to run: ins, m1, m2, m3, m4 (comma-separated), or all
    #[arg(long, default_value = "all")]
    pub method: String,
    /// Seed of the first noise realisation
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Monte Carlo runs (seeds seed … seed+runs−1), in parallel across cores
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..=100_000))]
    pub runs: u64,
    #[command(flatten)]
    pub sensor: SensorArgs,
    /// Also smooth each aided method's run (the definitive survey: RTS over the filter history);
    /// reported as rows `M4+smoother` etc., evaluated at the filter epochs
    #[arg(long)]
    pub smooth: bool,
    /// Consistency set-up (synthetic noise only): every seed draws its constant biases from
    /// their 1σ, the INS's initial error from P₀ and each pipe's tally error, all from what the
    /// filter assumes, so the station NEES measures the filter (the paper's set-up gives every
    /// seed the same biases and an exact start)
    #[arg(long)]
    pub consistency: bool,
    /// Tune the filter's ZUPT and NHC noise to the simulated tool's vibration (the
    /// --vibration-* flags; floors for a tool that does not vibrate) instead of the shipped
    /// tuning for a vibrating tool (5 mm/s, 1 mm/s)
    #[arg(long)]
    pub tune_to_tool: bool,
    #[command(flatten)]
    pub field_states: FieldStatesArgs,
    /// Print one JSON object instead of the tables
    #[arg(long)]
    pub json: bool,
    /// Write error-versus-time PNG plots (first seed) into this folder
    #[arg(long)]
    pub plot: Option<PathBuf>,
    #[command(flatten)]
    pub well: WellArgs,
}

/// The paper's Table 5/6 figures (max absolute error over the run), for the rows beside ours.
fn paper_row(m: Method) -> Option<MaxErrors> {
    let row = |i, t, a, e, n, v, h| MaxErrors {
        inclination_deg: i,
        toolface_deg: t,
        azimuth_deg: a,
        east_m: e,
        north_m: n,
        vertical_m: v,
        horizontal_m: h,
        velocity_m_s: f64::NAN,
    };
    match m {
        Method::M1 => Some(row(0.0097, 0.0802, 0.6653, 53.55, 22.05, 22.46, 57.32)),
        Method::M2 => Some(row(0.0117, 0.0470, 0.6354, 31.60, 2.19, 4.56, 31.67)),
        Method::M3 => Some(row(0.0077, 0.0230, 0.5832, 11.23, 1.12, 2.34, 11.29)),
        Method::Ins | Method::M4 => None,
    }
}

fn parse_methods(s: &str) -> Result<Vec<Method>, String> {
    if s.eq_ignore_ascii_case("all") {
        return Ok(Method::ALL.to_vec());
    }
    let mut out = Vec::new();
    for part in s.split(',') {
        let m: Method = part
            .trim()
            .parse()
            .map_err(|e: fogmwd::ParamError| format!("{e} or all [flag --method]"))?;
        if !out.contains(&m) {
            out.push(m);
        }
    }
    Ok(out)
}

pub fn run(args: &SimulateArgs) -> Result<(), String> {
    let trajectory = args.well.trajectory(args.seed)?;
    let methods = parse_methods(&args.method)?;
    let source = args.sensor.source()?;
    // The filter assumes the noise it is fed: the prototype's, or the recording's own.
    let tuning = sensor_args::tuning(&source, &trajectory, args.tune_to_tool)?;
    let tuning = args.field_states.apply(tuning, &trajectory, &args.well)?;
    if args.consistency && !matches!(args.sensor.noise, Noise::Synthetic) {
        return Err("--consistency needs --noise synthetic (it draws the sensor's biases)".into());
    }
    let source = if args.consistency {
        sensor_args::consistency_source()
    } else {
        source
    };
    let seeds = args_seeds(args);
    let rate = trajectory.params().sample_rate_hz;
    // Fail early (and once) on a noise source that cannot be built.
    drop(args.sensor.sensor(&source, rate, args.seed)?);

    let total = (methods.len() * seeds.len()) as u64;
    let bar = ProgressBar::new(total);
    bar.set_style(
        ProgressStyle::with_template(
            "{msg} [{bar:40}] {pos}/{len} runs, {elapsed} elapsed, ETA {eta}",
        )
        .expect("static template")
        .progress_chars("=> "),
    );
    bar.set_message("simulating");
    let history_every = args.plot.as_ref().map(|_| 100);
    let results = monte_carlo(
        &trajectory,
        &methods,
        &tuning,
        &seeds,
        |seed| {
            let mut sensor = source.sensor(rate, seed).expect("checked above");
            move |s: &ImuSample| sensor.apply(s)
        },
        |seed| {
            if args.consistency {
                Perturbations::for_run(&tuning, &trajectory, seed)
            } else {
                Perturbations::none()
            }
        },
        RunOptions {
            history_every,
            smooth: args.smooth,
        },
        &|| bar.inc(1),
    )
    .map_err(|e| match e {
        RunError::Param(p) => flag_error(p),
        e => e.to_string(),
    })?;
    bar.finish_and_clear();

    if let Some(dir) = &args.plot {
        write_plots(dir, &results)?;
    }
    // One row per method, and after it its smoothed twin when asked for.
    let mut rows: Vec<Row> = Vec::new();
    for (m, runs) in methods.iter().zip(results) {
        let smoothed = smoothed_runs(&runs);
        rows.push(Row {
            name: m.name().to_string(),
            method: *m,
            paper: paper_row(*m),
            smoothed: false,
            runs,
        });
        if let Some(runs) = smoothed {
            rows.push(Row {
                name: format!("{}+smoother", m.name()),
                method: *m,
                paper: None,
                smoothed: true,
                runs,
            });
        }
    }
    if args.json {
        print_json(args, &trajectory, &tuning, &rows);
    } else {
        print_tables(args, &trajectory, &rows);
    }
    Ok(())
}

/// One row of the tables (and one key of the JSON): a method, or a method's smoothed survey.
struct Row {
    name: String,
    method: Method,
    paper: Option<MaxErrors>,
    smoothed: bool,
    runs: Vec<MethodRun>,
}

fn args_seeds(args: &SimulateArgs) -> Vec<u64> {
    (0..args.runs).map(|i| args.seed.wrapping_add(i)).collect()
}

fn print_json(args: &SimulateArgs, trajectory: &Trajectory, tuning: &FilterTuning, rows: &[Row]) {
    let mut per_method = Map::new();
    for Row {
        name, runs, paper, ..
    } in rows
    {
        let median = maxima_percentile(runs, 0.5);
        let mut v = serde_json::to_value(median).expect("plain numbers");
        if let Value::Object(obj) = &mut v {
            obj.insert("runs".into(), json!(runs.len()));
            // The paper's Table 5/6 figures beside the method it has, so reports need no copy.
            if let Some(paper) = paper {
                obj.insert(
                    "paper".into(),
                    serde_json::to_value(paper).expect("plain numbers"),
                );
            }
            obj.insert(
                "p95".into(),
                serde_json::to_value(maxima_percentile(runs, 0.95)).expect("plain numbers"),
            );
            obj.insert(
                "station_nees".into(),
                serde_json::to_value(station_nees(runs)).expect("plain numbers"),
            );
            obj.insert(
                "station_attitude_axes".into(),
                serde_json::to_value(station_attitude_axes(runs)).expect("plain numbers"),
            );
            let per_run: Vec<Value> = runs
                .iter()
                .zip(&args_seeds(args))
                .map(|(r, seed)| {
                    let mut run = json!({
                        "seed": seed,
                        "maxima": r.maxima,
                        "final_error_m": [r.final_error.east_m, r.final_error.north_m, r.final_error.vertical_m],
                    });
                    // Each station's NEES of this run (position, attitude): which runs make the
                    // averages of `station_nees`.
                    if let Value::Object(o) = &mut run {
                        let nees: Vec<[f64; 2]> = r
                            .stations
                            .iter()
                            .map(|s| [s.nees_position, s.nees_attitude])
                            .collect();
                        o.insert("station_nees".into(), json!(nees));
                        o.insert("event_counts".into(), json!(r.counts));
                        // Where the azimuth's whole-run maximum lies, and the azimuth error at
                        // the end (TD): whether a run's maximum is its end's.
                        o.insert("azimuth_max_at".into(), json!(r.azimuth_max_at));
                        o.insert("final_azimuth_deg".into(), json!(r.final_error.azimuth_deg));
                    }
                    if let (Some(f), Value::Object(o)) = (&r.field_states, &mut run) {
                        o.insert("field_states".into(), json!(f));
                    }
                    run
                })
                .collect();
            obj.insert("per_run".into(), Value::Array(per_run));
            let counts: Vec<_> = runs.iter().map(|r| r.counts).collect();
            obj.insert(
                "event_counts_first_run".into(),
                serde_json::to_value(counts[0]).expect("plain numbers"),
            );
        }
        // A field hole's stations split into the hole frame (the ideal hole's output is as it
        // was).
        if let (Value::Object(obj), false) = (&mut v, trajectory.field().0.is_ideal()) {
            obj.insert(
                "station_hole_axes".into(),
                serde_json::to_value(station_hole_axes(runs)).expect("plain numbers"),
            );
        }
        per_method.insert(name.clone(), v);
    }
    let mut out = json!({
        "methods": per_method,
        "statistic": if args.runs > 1 { "median over runs (p95 beside)" } else { "single run" },
        "seeds": {"first": args.seed, "runs": args.runs},
        "noise": args.sensor.describe(),
        "consistency_setup": args.consistency,
        "trajectory": trajectory.params(),
        "tuning": tuning,
    });
    // A field hole's parameters beside the well's (the ideal hole's output is as it was).
    let (field, _) = trajectory.field();
    if !field.is_ideal() {
        out["field"] = serde_json::to_value(field).expect("plain numbers");
    }
    println!(
        "{}",
        serde_json::to_string_pretty(&out).expect("plain numbers")
    );
}

const COLUMNS: [&str; 8] = [
    "",
    "incl deg",
    "toolface deg",
    "azimuth deg",
    "east m",
    "north m",
    "vertical m",
    "horizontal m",
];

fn header() {
    print!("{:<16}", "method");
    for c in &COLUMNS[1..] {
        print!("{c:>14}");
    }
    println!();
}

fn row(name: &str, m: &MaxErrors) {
    print!("{name:<16}");
    // The paper's seven columns (the velocity maximum is not in its tables).
    for x in m.values().into_iter().take(7) {
        if x.abs() >= 1e5 || (x != 0.0 && x.abs() < 1e-3) {
            print!("{x:>14.3e}");
        } else {
            print!("{x:>14.4}");
        }
    }
    println!();
}

fn print_tables(args: &SimulateArgs, trajectory: &Trajectory, rows: &[Row]) {
    let p = trajectory.params();
    let md = trajectory.profile().at(p.duration_s).md;
    println!(
        "FogMwd semi-physical simulation: {} s, {md:.1} m drilled, {} pipe connections, {} Hz",
        p.duration_s,
        trajectory.connections().len(),
        p.sample_rate_hz
    );
    println!("sensor errors: {}", args.sensor.describe());
    let stat = if args.runs > 1 {
        format!(
            "median (and 95th percentile) over {} seeds from {}",
            args.runs, args.seed
        )
    } else {
        format!("seed {}", args.seed)
    };
    println!("statistic: {stat}\n");
    println!("Maximum absolute errors over the whole run (paper Tables 5 and 6)");
    header();
    for r in rows {
        row(&r.name, &maxima_percentile(&r.runs, 0.5).whole_run);
        if args.runs > 1 {
            row(
                &format!("{} p95", r.name),
                &maxima_percentile(&r.runs, 0.95).whole_run,
            );
        }
        if let Some(paper) = &r.paper {
            row(&format!("{} paper", r.name), paper);
        }
    }
    if let Some(first) = trajectory.connections().first() {
        println!(
            "\nMaximum absolute errors after the first pipe connection (t >= {} s)",
            first.time
        );
        header();
        for r in rows {
            row(
                &r.name,
                &maxima_percentile(&r.runs, 0.5).after_first_connection,
            );
            if args.runs > 1 {
                row(
                    &format!("{} p95", r.name),
                    &maxima_percentile(&r.runs, 0.95).after_first_connection,
                );
            }
        }
    }
    if args.runs >= 10 {
        println!("\nAverage NEES at the pipe-connection stations (3 dof each; 95 % interval for the average)");
        for r in rows {
            if r.method == Method::Ins {
                continue;
            }
            let nees = station_nees(&r.runs);
            let Some(first) = nees.first() else { continue };
            let inside = |v: f64| v >= first.lower && v <= first.upper;
            let pos_in = nees.iter().filter(|s| inside(s.position)).count();
            let att_in = nees.iter().filter(|s| inside(s.attitude)).count();
            println!(
                "{:<12} interval [{:.2}, {:.2}]: position inside at {pos_in}/{n} stations, attitude at {att_in}/{n}",
                r.name,
                first.lower,
                first.upper,
                n = nees.len()
            );
            let fmt = |f: fn(&fogmwd::montecarlo::StationNees) -> f64| {
                nees.iter()
                    .map(|s| format!("{:.2}", f(s)))
                    .collect::<Vec<_>>()
                    .join(" ")
            };
            println!("     position: {}", fmt(|s| s.position));
            println!("     attitude: {}", fmt(|s| s.attitude));
        }
    }
    // The smoothed rows repeat their method's counts.
    let filters = || rows.iter().filter(|r| !r.smoothed);
    let rejected: u64 = filters()
        .flat_map(|r| &r.runs)
        .map(|r| r.counts.updates_rejected)
        .sum();
    let accepted: u64 = filters()
        .flat_map(|r| &r.runs)
        .map(|r| r.counts.updates_accepted)
        .sum();
    let lockouts: u64 = filters()
        .flat_map(|r| &r.runs)
        .map(|r| r.counts.gate_lockouts)
        .sum();
    let recovered = if lockouts > 0 {
        format!(" ({lockouts} lockouts of {LOCKOUT_REJECTIONS} in a row recovered by scaling the navigation covariance)")
    } else {
        String::new()
    };
    println!(
        "\nfilter updates: {accepted} accepted, {rejected} rejected by the innovation gate{recovered}"
    );
}

/// A plotted quantity: file stem, axis label, and how to take it from an error.
type Quantity = (&'static str, &'static str, fn(&NavError) -> f64);

fn write_plots(dir: &Path, results: &[Vec<MethodRun>]) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let quantities: [Quantity; 6] = [
        ("horizontal", "horizontal position error (m)", |e| {
            e.horizontal_m()
        }),
        ("vertical", "vertical position error (m)", |e| e.vertical_m),
        ("east", "east position error (m)", |e| e.east_m),
        ("inclination", "inclination error (deg)", |e| {
            e.inclination_deg
        }),
        ("toolface", "toolface error (deg)", |e| e.toolface_deg),
        ("azimuth", "azimuth error (deg)", |e| e.azimuth_deg),
    ];
    for (name, label, f) in quantities {
        let series: Vec<Series> = results
            .iter()
            .filter(|runs| runs[0].method != Method::Ins)
            .map(|runs| Series {
                label: runs[0].method.name().to_string(),
                x: runs[0].history.iter().map(|h| h.time).collect(),
                y: runs[0].history.iter().map(|h| f(&h.error)).collect(),
            })
            .collect();
        if series.is_empty() {
            continue;
        }
        let fig = Figure {
            title: format!("{label} versus time (first seed)"),
            x_label: "time (s)".into(),
            y_label: label.into(),
            log_x: false,
            log_y: false,
            series,
        };
        let path = dir.join(format!("error_{name}.png"));
        plot::write_png(&fig, &path, 1000, 600)?;
        eprintln!("fogmwd: wrote {}", path.display());
    }
    Ok(())
}
