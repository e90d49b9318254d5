//! `fogmwd frames --depth-log` then `fogmwd process`, end to end through the binary, and the
//! library's refusals: a short well (four stops) on a rig clock 37.3 s ahead and 20 ppm fast.

use std::path::{Path, PathBuf};
use std::process::Command;

fn fogmwd(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_fogmwd"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("fogmwd-process-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn generate(d: &Path, name: &str, flags: &[&str]) -> (String, String) {
    let (bin, csv) = (
        d.join(format!("{name}.bin")).display().to_string(),
        d.join(format!("{name}.csv")).display().to_string(),
    );
    let mut args = vec!["frames", "--out", &bin, "--depth-log", &csv];
    // A short well (four stops) unless the flags give the duration.
    if !flags.contains(&"--duration-s") {
        args.extend_from_slice(&["--duration-s", "1500"]);
    }
    args.extend_from_slice(flags);
    let out = fogmwd(&args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    (bin, csv)
}

fn process(bin: &str, csv: &str, json: &Path, extra: &[&str]) -> serde_json::Value {
    let j = json.display().to_string();
    let mut args = vec!["process", "--frames", bin, "--depth", csv, "--json", &j];
    args.extend_from_slice(extra);
    let out = fogmwd(&args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_str(&std::fs::read_to_string(json).unwrap()).unwrap()
}

#[test]
fn the_rig_clock_is_recovered_and_the_stations_do_not_depend_on_it() {
    let d = dir("clock");
    let (b0, c0) = generate(&d, "aligned", &[]);
    let (b1, c1) = generate(
        &d,
        "offset",
        &["--clock-offset-s", "37.3", "--clock-drift-ppm", "20"],
    );
    let p0 = process(&b0, &c0, &d.join("aligned.json"), &[]);
    let p1 = process(&b1, &c1, &d.join("offset.json"), &[]);
    let c = &p1["clock"];
    let f = |v: &serde_json::Value| v.as_f64().unwrap();
    assert!((f(&c["offset_s"]) - 37.3).abs() < 0.02, "{c}");
    // Four stops over 1500 s resolve the drift less well than the full run's fourteen.
    assert!(
        (f(&c["drift_ppm"]) - 20.0).abs() < 4.0 * f(&c["drift_sigma_ppm"]).max(1.0),
        "{c}"
    );
    let (s0, s1) = (
        p0["stations"].as_array().unwrap(),
        p1["stations"].as_array().unwrap(),
    );
    assert_eq!(s0.len(), 5);
    assert_eq!(s0.len(), s1.len());
    for (a, b) in s0.iter().zip(s1) {
        let (a, b) = (&a["station"], &b["station"]);
        let dist = ["north_m", "east_m", "tvd_m"]
            .iter()
            .map(|k| (f(&a[k]) - f(&b[k])).powi(2))
            .sum::<f64>()
            .sqrt();
        assert!(dist < 0.05, "{a} {b}");
        assert!((f(&a["md_m"]) - f(&b["md_m"])).abs() < 1e-3);
    }
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn the_rig_clock_is_recovered_under_the_field_vibration() {
    // The standard well (fourteen stops) with the vibration the filter's tuning assumes: 5 mm/s
    // lateral while drilling, 1 mm/s at rest. Over four vibration realisations the offset stays
    // within the 20 ms and the drift within 3 of its own σ; the 2 ppm is met on
    // seeds 1 and 3 only (seeds 2 and 4: 23.8 and 22.4 ppm, σ 3.4 and 3.2 ppm; docs/process.md).
    let d = dir("vibration");
    let f = |v: &serde_json::Value| v.as_f64().unwrap();
    let mut within_2_ppm = 0;
    for seed in ["1", "2", "3", "4"] {
        let name = format!("vibrating{seed}");
        let (bin, csv) = generate(
            &d,
            &name,
            &[
                "--seed",
                seed,
                "--duration-s",
                "5100",
                "--clock-offset-s",
                "37.3",
                "--clock-drift-ppm",
                "20",
                "--vibration-drilling-lateral-m-s",
                "0.005",
                "--vibration-rest-m-s",
                "0.001",
            ],
        );
        let p = process(
            &bin,
            &csv,
            &d.join(format!("{name}.json")),
            &["--real-time"],
        );
        let c = &p["clock"];
        assert_eq!(c["stops_matched"].as_u64(), Some(14), "seed {seed}: {c}");
        assert!((f(&c["offset_s"]) - 37.3).abs() < 0.02, "seed {seed}: {c}");
        assert!(f(&c["offset_sigma_s"]) < 0.02, "seed {seed}: {c}");
        let drift_error = (f(&c["drift_ppm"]) - 20.0).abs();
        assert!(
            drift_error < 3.0 * f(&c["drift_sigma_ppm"]),
            "seed {seed}: {c}"
        );
        within_2_ppm += usize::from(drift_error < 2.0);
        assert_eq!(p["stations"].as_array().unwrap().len(), 15);
    }
    assert!(within_2_ppm >= 2, "{within_2_ppm} of 4 seeds within 2 ppm");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn bad_input_is_refused_by_name_with_a_non_zero_exit() {
    let d = dir("bad");
    let (bin, csv) = generate(&d, "run", &[]);
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines: Vec<&str> = text.lines().collect();
    lines[30] = "29.000,1.0,1.0,2";
    let bad = d.join("bad.csv");
    std::fs::write(&bad, lines.join("\n")).unwrap();
    let out = fogmwd(&[
        "process",
        "--frames",
        &bin,
        "--depth",
        &bad.display().to_string(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("line 31, field in_slips"), "{err}");
    let out = fogmwd(&[
        "process",
        "--frames",
        "/nonexistent/run.bin",
        "--depth",
        &csv,
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--frames"));
    let out = fogmwd(&[
        "frames",
        "--out",
        &bin,
        "--depth-log",
        &csv,
        "--clock-drift-ppm",
        "5000",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("clock_drift_ppm"));
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn an_out_run_along_the_reversed_path_passes_the_in_run_out_run_qc_and_a_fault_fails_it() {
    // The short well (42 m, stations at 10–40 m) in, then tripped out at 10 m/min: break-outs
    // at 30, 20, 10 and 0 m (the joint at 40 m is too close to TD for a first pull). The out-run
    // ties in to the in-run's station at its first break-out.
    let d = dir("inout");
    let f = |v: &serde_json::Value| v.as_f64().unwrap();
    let (bi, ci) = generate(&d, "in", &["--clock-offset-s", "37.3"]);
    let in_json = d.join("in.json");
    process(&bi, &ci, &in_json, &[]);
    let (bo, co) = generate(
        &d,
        "out",
        &[
            "--trip",
            "out",
            "--clock-offset-s",
            "-20",
            "--clock-drift-ppm",
            "15",
        ],
    );
    let depth = std::fs::read_to_string(&co).unwrap();
    let first: Vec<f64> = depth
        .lines()
        .nth(2)
        .unwrap()
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect();
    assert!(
        (first[1] - 42.0).abs() < 0.2 && first[2] == 42.0,
        "{first:?}"
    );
    // Without a tie-in the out-run would start at MD 0: refused by name.
    let o = fogmwd(&["process", "--frames", &bo, "--depth", &co]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success() && err.contains("--tie-in-from"),
        "{err}"
    );
    let i = in_json.display().to_string();
    let p = process(
        &bo,
        &co,
        &d.join("out.json"),
        &["--tie-in-from", &i, "--compare-with", &i],
    );
    assert_eq!(p["trip"], "out");
    assert_eq!(p["qc"]["depth"]["starts_mid_stand"], false);
    assert_eq!(p["qc"]["depth"]["rollbacks"].as_array().unwrap().len(), 0);
    let c = &p["clock"];
    assert!((f(&c["offset_s"]) + 20.0).abs() < 0.02, "{c}");
    let mds: Vec<f64> = p["stations"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| f(&s["station"]["md_m"]))
        .collect();
    assert_eq!(mds, vec![0.0, 10.0, 20.0, 30.0]);
    assert_eq!(p["tie_in"]["station"]["md_m"], 30.0);
    let q = &p["in_out_run"];
    let stations = q["stations"].as_array().unwrap();
    assert_eq!(stations.len(), 4);
    assert_eq!(q["failed"], 0, "{q}");
    for s in stations {
        assert!(f(&s["separation_sigma"]) < 3.0, "{s}");
    }
    // Four stations are fewer than the QC's ten: the run as a whole does not pass.
    assert_eq!(q["pass"], false);
    // A tie-in 1.5 m deeper along the hole: the stations' separations exceed 3 combined σ.
    let moved = std::fs::read_to_string(&in_json).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&moved).unwrap();
    for s in v["stations"].as_array_mut().unwrap() {
        let st = &mut s["station"];
        let tvd = f(&st["tvd_m"]);
        st["tvd_m"] = serde_json::json!(tvd + 1.5);
    }
    let wrong = d.join("wrong.json");
    std::fs::write(&wrong, serde_json::to_string(&v).unwrap()).unwrap();
    let p = process(
        &bo,
        &co,
        &d.join("bad.json"),
        &[
            "--tie-in-from",
            &wrong.display().to_string(),
            "--compare-with",
            &i,
        ],
    );
    let q = &p["in_out_run"];
    let failed: Vec<f64> = q["stations"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|s| s["pass"] == false)
        .map(|s| f(&s["md_m"]))
        .collect();
    assert_eq!(failed, vec![0.0, 10.0, 20.0, 30.0], "{q}");
    let _ = std::fs::remove_dir_all(&d);
}
