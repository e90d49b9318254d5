//! `fogmwd survey`: the station listing of one simulated run, as a drilling engineer reads it —
//! MD, inclination, azimuth, TVD, north, east, dogleg severity and the 1σ position uncertainty
//! (NEV and HLA covariances) at the tie-in and every pipe connection — from the definitive
//! (smoothed) survey or, with `--real-time`, the filter's; as a table, CSV, JSON, and plan- and
//! section-view plots with uncertainty ellipses.

use crate::listing_args::ListingArgs;
use crate::plot::{self, Figure, Series};
use crate::sensor_args::{self, SensorArgs};
use crate::well_args::{flag_error, FieldStatesArgs, WellArgs};
use fogmwd::error::check_positive;
use fogmwd::listing::{covariance_nev, station_listing, ListedStation, StationEstimate};
use fogmwd::simulation::{run_method_smoothed_on, Perturbations, StationCheck};
use fogmwd::survey::Method;
use nalgebra::{Matrix2, Matrix2x3, Vector2};
use serde_json::json;
use std::io::Write;
use std::path::{Path, PathBuf};

#[derive(clap::Args)]
pub struct SurveyArgs {
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    #[command(flatten)]
    pub sensor: SensorArgs,
    /// Tune the filter's ZUPT and NHC noise to the simulated tool's vibration (as `simulate
    /// --tune-to-tool`)
    #[arg(long)]
    pub tune_to_tool: bool,
    #[command(flatten)]
    pub field_states: FieldStatesArgs,
    #[command(flatten)]
    pub listing: ListingArgs,
    /// Write plan_view.png and section_view.png into this folder
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Ellipses at this many σ (2.45σ holds 95 % of a 2-D normal)
    #[arg(long, default_value_t = 2.45)]
    pub ellipse_sigma: f64,
    /// Magnify the ellipses by this factor (default: the largest spans ~6 % of the plot)
    #[arg(long)]
    pub ellipse_scale: Option<f64>,
    #[command(flatten)]
    pub well: WellArgs,
}

/// A listed station with its error against the truth (the simulation knows it).
struct Row {
    listed: ListedStation,
    truth: ListedStation,
}

pub fn run(args: &SurveyArgs) -> Result<(), String> {
    let method = args.listing.method()?;
    check_positive("ellipse_sigma", args.ellipse_sigma, 10.0, "").map_err(flag_error)?;
    if let Some(s) = args.ellipse_scale {
        check_positive("ellipse_scale", s, 1e6, "").map_err(flag_error)?;
    }
    let trajectory = args.well.trajectory(args.seed)?;
    let source = args.sensor.source()?;
    let tuning = sensor_args::tuning(&source, &trajectory, args.tune_to_tool)?;
    let tuning = args.field_states.apply(tuning, &trajectory, &args.well)?;
    let rate = trajectory.params().sample_rate_hz;
    let mut sensor = args.sensor.sensor(&source, rate, args.seed)?;
    eprintln!(
        "fogmwd: surveying {} s of drilling with {method}, seed {}{}…",
        trajectory.params().duration_s,
        args.seed,
        if args.listing.real_time {
            ""
        } else {
            " and smoothing"
        }
    );
    let run = run_method_smoothed_on(
        &trajectory,
        trajectory.epochs(),
        method,
        &tuning,
        |s: &fogmwd::sensor::ImuSample| sensor.apply(s),
        &Perturbations::none(),
        None,
        !args.listing.real_time,
    )
    .map_err(|e| e.to_string())?;
    let stations: &[StationCheck] = match &run.smoothed {
        Some(s) => &s.stations,
        None => &run.stations,
    };

    // The tie-in: known position and attitude with the filter's initial uncertainty.
    let init = trajectory.initial();
    let tie_in = StationEstimate {
        md: init.md,
        position: init.position,
        angles: init.angles,
        position_covariance: tuning
            .initial_covariance(&init.position)
            .fixed_view::<3, 3>(0, 0)
            .into_owned(),
    };
    let mut estimated = vec![tie_in];
    let mut truth = vec![StationEstimate {
        position_covariance: Default::default(),
        ..tie_in
    }];
    for s in stations {
        estimated.push(StationEstimate {
            md: s.md,
            position: s.nav.position,
            angles: s.angles,
            position_covariance: s.position_covariance,
        });
        truth.push(StationEstimate {
            md: s.truth.md,
            position: s.truth.position,
            angles: s.truth.angles,
            position_covariance: Default::default(),
        });
    }
    let listed = station_listing(&init.position, 0.0, &estimated);
    let true_listing = station_listing(&init.position, 0.0, &truth);
    let rows: Vec<Row> = listed
        .into_iter()
        .zip(true_listing)
        .map(|(listed, truth)| Row { listed, truth })
        .collect();

    let kind = args.listing.kind();
    print_table(&rows, method, kind);
    if let Some(path) = &args.listing.csv {
        std::fs::write(path, csv(&rows)).map_err(|e| format!("writing {}: {e}", path.display()))?;
        eprintln!("fogmwd: wrote {}", path.display());
    }
    if let Some(path) = &args.listing.json {
        let out = json!({
            "method": method.name(),
            "survey": kind,
            "seed": args.seed,
            "noise": format!("{:?}", args.sensor.noise),
            "tie_in": {"latitude_deg": init.position.latitude.to_degrees(),
                       "longitude_deg": init.position.longitude.to_degrees(),
                       "height_m": init.position.height},
            "units": {"md_m": "m", "angles": "deg", "dls": "deg/30 m", "covariance": "m^2",
                      "nev": "north, east, vertical (down)",
                      "hla": "high side, lateral (right looking down-hole), along hole"},
            "stations": rows.iter().map(|r| json!({
                "station": r.listed,
                "error": error_of(r),
            })).collect::<Vec<_>>(),
        });
        let text = serde_json::to_string_pretty(&out).expect("plain numbers");
        std::fs::write(path, text).map_err(|e| format!("writing {}: {e}", path.display()))?;
        eprintln!("fogmwd: wrote {}", path.display());
    }
    if let Some(dir) = &args.plot {
        write_plots(dir, &rows, &estimated, args, method, kind)?;
    }
    Ok(())
}

/// Estimated minus true: north, east, TVD (m), inclination, azimuth (deg).
fn error_of(r: &Row) -> serde_json::Value {
    json!({
        "north_m": r.listed.north_m - r.truth.north_m,
        "east_m": r.listed.east_m - r.truth.east_m,
        "tvd_m": r.listed.tvd_m - r.truth.tvd_m,
        "inclination_deg": r.listed.inclination_deg - r.truth.inclination_deg,
        "azimuth_deg": fogmwd::nav::angles::angle_difference(
            r.listed.azimuth_deg.to_radians(), r.truth.azimuth_deg.to_radians()).to_degrees(),
    })
}

fn print_table(rows: &[Row], method: Method, kind: &str) {
    let mut o = std::io::stdout().lock();
    let _ = writeln!(o, "FogMwd survey: {method}, {kind}; 1σ in metres");
    let _ = writeln!(
        o,
        "{:>7} {:>8} {:>8} {:>9} {:>9} {:>9} {:>6} | {:>6} {:>6} {:>6} | {:>6} {:>6} {:>6} | {:>7} {:>7}",
        "MD m", "incl", "azim", "TVD m", "north m", "east m", "DLS", "σN", "σE", "σV", "σH", "σL", "σA",
        "dN m", "dE m"
    );
    for r in rows {
        let s = &r.listed;
        let nev = s.sigma_nev_m();
        let hla = s.sigma_hla_m();
        let _ = writeln!(
            o,
            "{:>7.2} {:>8.4} {:>8.4} {:>9.3} {:>9.3} {:>9.3} {:>6.2} | {:>6.3} {:>6.3} {:>6.3} | {:>6.3} {:>6.3} {:>6.3} | {:>7.3} {:>7.3}",
            s.md_m, s.inclination_deg, s.azimuth_deg, s.tvd_m, s.north_m, s.east_m,
            s.dls_deg_per_30m, nev[0], nev[1], nev[2], hla[0], hla[1], hla[2],
            s.north_m - r.truth.north_m, s.east_m - r.truth.east_m
        );
    }
}

fn csv(rows: &[Row]) -> String {
    let mut out = format!(
        "{},error_north_m,error_east_m,error_tvd_m,error_inclination_deg\n",
        ListedStation::CSV_COLUMNS
    );
    for r in rows {
        let s = &r.listed;
        let errors = [
            s.north_m - r.truth.north_m,
            s.east_m - r.truth.east_m,
            s.tvd_m - r.truth.tvd_m,
            s.inclination_deg - r.truth.inclination_deg,
        ];
        out.push_str(&s.csv_line(&errors));
        out.push('\n');
    }
    out
}

/// Points of the ellipse `xᵀ C⁻¹ x = k²` around `centre`, magnified by `scale`.
pub(crate) fn ellipse(
    centre: Vector2<f64>,
    c: &Matrix2<f64>,
    k: f64,
    scale: f64,
) -> (Vec<f64>, Vec<f64>) {
    let eig = c.symmetric_eigen();
    let (mut xs, mut ys) = (Vec::new(), Vec::new());
    for i in 0..=72 {
        let t = i as f64 / 72.0 * std::f64::consts::TAU;
        let mut p = centre;
        for (j, u) in [t.cos(), t.sin()].into_iter().enumerate() {
            p += eig.eigenvectors.column(j) * (eig.eigenvalues[j].max(0.0).sqrt() * k * scale * u);
        }
        xs.push(p.x);
        ys.push(p.y);
    }
    (xs, ys)
}

/// Width over height of the plotting area of a 900 × 800 figure (axes and caption removed).
const PLOT_ASPECT: f64 = 796.0 / 700.0;

fn write_plots(
    dir: &Path,
    rows: &[Row],
    estimated: &[StationEstimate],
    args: &SurveyArgs,
    method: Method,
    kind: &str,
) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let last = rows.last().expect("the tie-in is always listed");
    // Vertical section along the direction from the tie-in to the last true station.
    let theta = last.truth.east_m.atan2(last.truth.north_m);
    let (st, ct) = theta.sin_cos();
    // Plan view (east, north) and section view (along the section, elevation = −TVD).
    let plan = Matrix2x3::new(0.0, 1.0, 0.0, 1.0, 0.0, 0.0);
    let section = Matrix2x3::new(ct, st, 0.0, 0.0, 0.0, -1.0);
    let views: [(&str, &str, &str, Matrix2x3<f64>); 2] = [
        ("plan_view", "east (m)", "north (m)", plan),
        (
            "section_view",
            "vertical section (m)",
            "elevation below the tie-in (m, −TVD)",
            section,
        ),
    ];
    for (name, x_label, y_label, m) in views {
        let project = |s: &ListedStation| m * nalgebra::Vector3::new(s.north_m, s.east_m, s.tvd_m);
        let est: Vec<Vector2<f64>> = rows.iter().map(|r| project(&r.listed)).collect();
        let tru: Vec<Vector2<f64>> = rows.iter().map(|r| project(&r.truth)).collect();
        let covs: Vec<Matrix2<f64>> = estimated
            .iter()
            .map(|e| {
                let c = covariance_nev(&e.position, &e.position_covariance);
                m * c * m.transpose()
            })
            .collect();
        let span = est.iter().chain(&tru).fold(
            (
                f64::INFINITY,
                f64::NEG_INFINITY,
                f64::INFINITY,
                f64::NEG_INFINITY,
            ),
            |b, p| (b.0.min(p.x), b.1.max(p.x), b.2.min(p.y), b.3.max(p.y)),
        );
        let extent = (span.1 - span.0).max(span.3 - span.2).max(1.0);
        let largest = covs
            .iter()
            .map(|c| c.symmetric_eigen().eigenvalues.max().max(0.0).sqrt() * args.ellipse_sigma)
            .fold(0.0, f64::max);
        let scale = args.ellipse_scale.unwrap_or(if largest > 0.0 {
            0.03 * extent / largest
        } else {
            1.0
        });
        let mut series = vec![
            Series {
                label: "true path".into(),
                x: tru.iter().map(|p| p.x).collect(),
                y: tru.iter().map(|p| p.y).collect(),
            },
            Series {
                label: format!("{method} {kind}"),
                x: est.iter().map(|p| p.x).collect(),
                y: est.iter().map(|p| p.y).collect(),
            },
            Series {
                label: format!("{}σ ellipses × {scale:.0}", args.ellipse_sigma),
                x: vec![],
                y: vec![],
            },
        ];
        for (p, c) in est.iter().zip(&covs) {
            let (x, y) = ellipse(*p, c, args.ellipse_sigma, scale);
            series.push(Series {
                label: String::new(),
                x,
                y,
            });
        }
        // Equal scales on both axes (so the ellipses keep their shape): two lone corner points,
        // which widen the axis ranges and draw nothing, for the plot area's ≈ 8:7 aspect.
        let all = || series.iter().flat_map(|s| s.x.iter().zip(&s.y));
        let (x0, x1) = all().fold((f64::INFINITY, f64::NEG_INFINITY), |b, p| {
            (b.0.min(*p.0), b.1.max(*p.0))
        });
        let (y0, y1) = all().fold((f64::INFINITY, f64::NEG_INFINITY), |b, p| {
            (b.0.min(*p.1), b.1.max(*p.1))
        });
        let half = (0.5 * (x1 - x0)).max(0.5 * (y1 - y0) * PLOT_ASPECT);
        let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
        for (x, y) in [
            (cx - half, cy - half / PLOT_ASPECT),
            (cx + half, cy + half / PLOT_ASPECT),
        ] {
            series.push(Series {
                label: String::new(),
                x: vec![x],
                y: vec![y],
            });
        }
        let fig = Figure {
            title: format!(
                "{} — {method} {kind}, seed {}",
                name.replace('_', " "),
                args.seed
            ),
            x_label: x_label.into(),
            y_label: y_label.into(),
            log_x: false,
            log_y: false,
            series,
        };
        let path = dir.join(format!("{name}.png"));
        plot::write_png(&fig, &path, 900, 800)?;
        eprintln!("fogmwd: wrote {}", path.display());
    }
    Ok(())
}
