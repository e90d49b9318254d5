//! The station listing as a WITSML 1.4.1.1 `trajectory` object: the format rig-site data stores
//! exchange surveys in (docs/process.md: written from the data model as published, without the
//! XSD at hand; the well and wellbore identifiers are placeholders a store maps to its own).

use fogmwd::listing::ListedStation;
use fogmwd::nav::earth::Position;

const NAMESPACE: &str = "http://www.witsml.org/schemas/1series";

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// One `<name uom="unit">value</name>` element, the value in Rust's shortest round-trip form.
fn measure(name: &str, uom: &str, value: f64) -> String {
    format!("<{name} uom=\"{uom}\">{value}</{name}>")
}

/// The `trajectorys` document with one `trajectory`: one `trajectoryStation` per listed station
/// (the first the tie-in point), MD, TVD, inclination, azimuth (true north), north and east
/// displacement from `origin`, dogleg severity, and the NEV covariance in `matrixCov`.
pub fn trajectory(rows: &[ListedStation], origin: &Position, method: &str, kind: &str) -> String {
    let mut o = String::new();
    o.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    o.push_str(&format!(
        "<trajectorys xmlns=\"{NAMESPACE}\" version=\"1.4.1.1\">\n"
    ));
    o.push_str(
        " <trajectory uidWell=\"fogmwd-well\" uidWellbore=\"fogmwd-wellbore\" uid=\"fogmwd-trajectory\">\n",
    );
    o.push_str("  <nameWell>FogMwd well</nameWell>\n");
    o.push_str("  <nameWellbore>FogMwd wellbore</nameWellbore>\n");
    o.push_str(&format!(
        "  <name>{}</name>\n",
        escape(&format!("FogMwd {method} {kind}"))
    ));
    o.push_str("  <objectGrowing>false</objectGrowing>\n");
    if let (Some(first), Some(last)) = (rows.first(), rows.last()) {
        o.push_str(&format!("  {}\n", measure("mdMn", "m", first.md_m)));
        o.push_str(&format!("  {}\n", measure("mdMx", "m", last.md_m)));
    }
    o.push_str(&format!(
        "  <serviceCompany>FogMwd {}</serviceCompany>\n",
        env!("CARGO_PKG_VERSION")
    ));
    o.push_str("  <definitive>true</definitive>\n");
    o.push_str("  <memory>true</memory>\n");
    o.push_str("  <finalTraj>true</finalTraj>\n");
    o.push_str("  <aziRef>true north</aziRef>\n");
    for (k, s) in rows.iter().enumerate() {
        let c = &s.covariance_nev_m2;
        o.push_str(&format!("  <trajectoryStation uid=\"stn-{}\">\n", k + 1));
        let kind = if k == 0 { "tie in point" } else { "gyro MWD" };
        o.push_str(&format!("   <typeTrajStation>{kind}</typeTrajStation>\n"));
        o.push_str("   <calcAlgorithm>minimum curvature</calcAlgorithm>\n");
        for (name, uom, value) in [
            ("md", "m", s.md_m),
            ("tvd", "m", s.tvd_m),
            ("incl", "dega", s.inclination_deg),
            ("azi", "dega", s.azimuth_deg),
            ("dispNs", "m", s.north_m),
            ("dispEw", "m", s.east_m),
            ("dls", "dega/30m", s.dls_deg_per_30m),
        ] {
            o.push_str(&format!("   {}\n", measure(name, uom, value)));
        }
        o.push_str("   <matrixCov>\n");
        for (name, value) in [
            ("varianceNN", c[0][0]),
            ("varianceNE", c[0][1]),
            ("varianceNVert", c[0][2]),
            ("varianceEE", c[1][1]),
            ("varianceEVert", c[1][2]),
            ("varianceVertVert", c[2][2]),
        ] {
            o.push_str(&format!("    {}\n", measure(name, "m2", value)));
        }
        o.push_str("   </matrixCov>\n");
        o.push_str("  </trajectoryStation>\n");
    }
    o.push_str("  <commonData>\n");
    o.push_str(&format!(
        "   <comments>{}</comments>\n",
        escape(&format!(
            "Displacements from the tie-in at {:.9} deg N, {:.9} deg E, {:.3} m above the WGS-84 \
             ellipsoid; covariances north/east/vertical (down), 1 sigma squared.",
            origin.latitude.to_degrees(),
            origin.longitude.to_degrees(),
            origin.height
        ))
    ));
    o.push_str("  </commonData>\n");
    o.push_str(" </trajectory>\n");
    o.push_str("</trajectorys>\n");
    o
}
