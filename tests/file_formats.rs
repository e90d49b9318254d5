//! The readers of the files the project reads refuse what its writers and computations cannot
//! carry: each test here was a file accepted before (a written file its own loader refused,
//! NaN rows with exit code 0, a 309-digit position), now refused with the line and the range.

use std::path::PathBuf;
use std::process::Command;

const PSINS_HEADER: &str = "% PSINS-format SIMU log file.
0.0 0.0 -90.6 0.0 0.0 0.0
34.246 108.910 380.0 0.0 10.0 9.7936
0.1 0.1 0.1 10.0 10.0 10.0
";

/// A PSINS log with `site` and `scale` header rows (None: the defaults above) and 200 rows.
fn psins(name: &str, site: Option<&str>, scale: Option<&str>, count: &str) -> PathBuf {
    let mut lines: Vec<String> = PSINS_HEADER.lines().map(String::from).collect();
    if let Some(s) = site {
        lines[2] = s.into();
    }
    if let Some(s) = scale {
        lines[3] = s.into();
    }
    for k in 0..200 {
        lines.push(format!("{count} {k} -3 {count} 7 {}", k % 5));
    }
    let dir = std::env::temp_dir().join(format!("fogmwd-file-formats-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, lines.join("\n") + "\n").unwrap();
    path
}

/// Runs the CLI; (exit code, stdout, stderr).
fn fogmwd(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_fogmwd"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn refused(args: &[&str], says: &[&str]) {
    let (code, stdout, stderr) = fogmwd(args);
    assert_ne!(code, 0, "accepted: {stdout}");
    for s in says {
        assert!(stderr.contains(s), "{stderr:?} does not say {s:?}");
    }
    assert!(
        !stdout.contains("NaN") && !stdout.contains("inf"),
        "{stdout}"
    );
}

#[test]
fn a_psins_header_whose_products_overflow_is_refused() {
    // Finite scale factors and counts whose product is not: every decoded reading was inf.
    let p = psins(
        "overflow.imu",
        None,
        Some("1e300 0.1 0.1 10.0 10.0 10.0"),
        "1e10",
    );
    let out = p.with_extension("txt");
    let (i, o) = (p.to_str().unwrap(), out.to_str().unwrap());
    refused(
        &["convert-psins", "--input", i, "--out", o],
        &["line 5: decoded reading", "column 2", "-1000 to 1000 rad/s"],
    );
    refused(&["allan", "--format", "psins", "--input", i], &["line 5"]);
}

#[test]
fn a_psins_interval_too_short_for_the_recorded_format_is_refused() {
    let site = "34.246 108.910 380.0 0.0 1e-300 9.7936";
    let p = psins("interval.imu", Some(site), None, "5");
    let out = p.with_extension("txt");
    refused(
        &[
            "convert-psins",
            "--input",
            p.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
        &["sampling interval 1e-300 ms (accepted: 0.01 to 10000 ms)"],
    );
}

#[test]
fn large_finite_psins_readings_give_no_nan_allan_rows() {
    // Readings near f64::MAX / 1e3: finite, but their Allan variances overflowed to NaN and inf.
    let p = psins(
        "huge.imu",
        None,
        Some("1e300 1e300 1e300 1e300 1e300 1e300"),
        "1e3",
    );
    refused(
        &["allan", "--format", "psins", "--input", p.to_str().unwrap()],
        &["decoded reading"],
    );
}

#[test]
fn what_convert_psins_writes_its_loader_reads() {
    let p = psins("good.imu", None, None, "5");
    let out = p.with_extension("txt");
    let (i, o) = (p.to_str().unwrap(), out.to_str().unwrap());
    let (code, _, stderr) = fogmwd(&["convert-psins", "--input", i, "--out", o]);
    assert_eq!(code, 0, "{stderr}");
    let (code, stdout, stderr) = fogmwd(&["allan", "--input", o, "--json"]);
    assert_eq!(code, 0, "{stderr}");
    assert!(!stdout.contains("NaN") && !stdout.contains("inf"));
}

#[test]
fn a_measured_depth_beyond_any_well_is_refused() {
    let dir = std::env::temp_dir().join(format!("fogmwd-file-formats-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("deep.csv");
    std::fs::write(
        &csv,
        "md_m,inclination_deg,azimuth_deg\n0,0,0\n1.7e308,10,20\n",
    )
    .unwrap();
    refused(
        &["wellpath", "--input", csv.to_str().unwrap()],
        &["stations[1].md_m", "0 to 100000 m"],
    );
}
