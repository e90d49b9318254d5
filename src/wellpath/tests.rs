use super::*;
use std::f64::consts::PI;

/// The station (at `md`) whose hole direction is the unit vector `t` in (N, E, TVD).
fn station_from_tangent(md: f64, t: Vector3<f64>) -> Station {
    let inclination = t.x.hypot(t.y).atan2(t.z);
    let azimuth = wrap_2pi(t.y.atan2(t.x));
    Station::new(md, inclination, azimuth)
}

fn distance(a: Displacement, b: Displacement) -> f64 {
    (a - b).length()
}

/// A circular arc of `radius` through the origin with unit tangent `t0` there, curving towards
/// the unit normal `n` (`n ⊥ t0`): `p(s) = R sin(s/R) t0 + R (1 − cos(s/R)) n`.
struct Arc {
    t0: Vector3<f64>,
    n: Vector3<f64>,
    radius: f64,
}

impl Arc {
    /// Starts at inclination `inc0`, azimuth `azi0` (rad), and turns in the plane tilted by
    /// `tilt` from the vertical plane (0: pure build, π/2: pure horizontal turn).
    fn new(inc0: f64, azi0: f64, tilt: f64, radius: f64) -> Self {
        let t0 = Station::new(0.0, inc0, azi0).tangent();
        let build = Vector3::new(
            inc0.cos() * azi0.cos(),
            inc0.cos() * azi0.sin(),
            -inc0.sin(),
        );
        let turn = Vector3::new(-azi0.sin(), azi0.cos(), 0.0);
        Arc {
            t0,
            n: build * tilt.cos() + turn * tilt.sin(),
            radius,
        }
    }

    fn position(&self, s: f64) -> Displacement {
        let phi = s / self.radius;
        Displacement::from_vector(
            self.t0 * (self.radius * phi.sin()) + self.n * (self.radius * (1.0 - phi.cos())),
        )
    }

    fn station(&self, s: f64) -> Station {
        let phi = s / self.radius;
        station_from_tangent(1000.0 + s, self.t0 * phi.cos() + self.n * phi.sin())
    }

    /// |method − exact| over the course `[s, s + len]`.
    fn course_error(&self, method: Method, s: f64, len: f64) -> f64 {
        let exact = self.position(s + len) - self.position(s);
        let computed = displacement(method, &self.station(s), &self.station(s + len));
        distance(computed, exact)
    }
}

/// A helix with inclination linear in MD; azimuth linear in the horizontal length `S`
/// (`per_md == false`: the cylindrical helix of CAAM) or in MD (`per_md == true`).
struct Helix {
    inc0: f64,
    azi0: f64,
    build: f64,
    turn: f64,
    per_md: bool,
}

impl Helix {
    fn angles(&self, m: f64) -> (f64, f64) {
        let inc = self.inc0 + self.build * m;
        let azi = if self.per_md {
            self.azi0 + self.turn * m
        } else {
            // S(m) = ∫ sin I dm = (cos I0 − cos I(m)) / build.
            self.azi0 + self.turn * (self.inc0.cos() - inc.cos()) / self.build
        };
        (inc, azi)
    }

    fn station(&self, m: f64) -> Station {
        let (inc, azi) = self.angles(m);
        Station::new(500.0 + m, inc, wrap_2pi(azi))
    }

    /// `∫ t dm` over `[a, b]` by composite 5-point Gauss–Legendre (error far below 1e-15 m).
    fn exact(&self, a: f64, b: f64) -> Displacement {
        const X: [f64; 5] = [
            -0.906_179_845_938_664,
            -0.538_469_310_105_683,
            0.0,
            0.538_469_310_105_683,
            0.906_179_845_938_664,
        ];
        const W: [f64; 5] = [
            0.236_926_885_056_189,
            0.478_628_670_499_366,
            0.568_888_888_888_889,
            0.478_628_670_499_366,
            0.236_926_885_056_189,
        ];
        let panels = 64;
        let h = (b - a) / panels as f64;
        let mut sum = Vector3::zeros();
        for p in 0..panels {
            let mid = a + (p as f64 + 0.5) * h;
            for (x, w) in X.iter().zip(W) {
                let (inc, azi) = self.angles(mid + 0.5 * h * x);
                sum += Station::new(0.0, inc, azi).tangent() * (0.5 * h * w);
            }
        }
        Displacement::from_vector(sum)
    }

    fn course_error(&self, method: Method, a: f64, len: f64) -> f64 {
        let computed = displacement(method, &self.station(a), &self.station(a + len));
        distance(computed, self.exact(a, a + len))
    }
}

#[test]
fn mcm_is_exact_on_a_circular_arc_in_a_vertical_plane() {
    let arc = Arc::new(20f64.to_radians(), 180f64.to_radians(), 0.0, 200.0);
    let mut worst: f64 = 0.0;
    for k in 0..20 {
        let s = 10.0 * k as f64;
        worst = worst.max(arc.course_error(Method::Mcm, s, 10.0));
        worst = worst.max(arc.course_error(Method::Mcm, s, 60.0));
    }
    assert!(worst < 1e-12, "MCM error on a vertical arc: {worst:e} m");
}

#[test]
fn mcm_is_exact_on_a_circular_arc_in_a_tilted_plane_across_north() {
    // Starts at azimuth 350° and turns right through north; tilt 60° from the vertical plane.
    let arc = Arc::new(
        40f64.to_radians(),
        350f64.to_radians(),
        60f64.to_radians(),
        150.0,
    );
    let stations: Vec<Station> = (0..=40).map(|k| arc.station(7.5 * k as f64)).collect();
    let listing = survey_listing(Method::Mcm, &stations).unwrap();
    let mut worst: f64 = 0.0;
    for (k, p) in listing.iter().enumerate() {
        let exact = arc.position(7.5 * k as f64);
        let got = Displacement {
            north: p.north,
            east: p.east,
            tvd: p.tvd,
        };
        worst = worst.max(distance(got, exact));
    }
    // 300 m of arc (two full quarter turns) cumulated over 40 courses.
    assert!(
        worst < 1e-9,
        "MCM cumulative error on a tilted arc: {worst:e} m"
    );
    // The turn really crossed north.
    assert!(stations.first().unwrap().azimuth > PI && stations[10].azimuth < PI);
}

#[test]
fn approximate_methods_converge_to_the_arc_at_third_order() {
    // Fixed curvature 1/150 m⁻¹ (11.5°/30 m): halving ΔMD divides an O(ΔMD·DL²) = O(ΔMD³)
    // error by 8.
    let arc = Arc::new(
        40f64.to_radians(),
        350f64.to_radians(),
        60f64.to_radians(),
        150.0,
    );
    for method in [Method::Aam, Method::Btm, Method::Caam, Method::Csm] {
        let e30 = arc.course_error(method, 5.0, 30.0);
        let e15 = arc.course_error(method, 5.0, 15.0);
        let e7 = arc.course_error(method, 5.0, 7.5);
        let (r1, r2) = (e30 / e15, e15 / e7);
        assert!(
            (6.0..10.0).contains(&r1) && (7.0..9.0).contains(&r2),
            "{method}: errors {e30:e}, {e15:e}, {e7:e} m; ratios {r1}, {r2}"
        );
    }
}

#[test]
fn btm_and_csm_errors_match_their_leading_terms() {
    // On an arc BTM falls short of the chord by ΔMD·DL²/12 and CSM overshoots it by ΔMD·DL²/24
    // (to next order); the distance below is unsigned.
    let arc = Arc::new(30f64.to_radians(), 45f64.to_radians(), 1.0, 300.0);
    let len = 10.0;
    let dl = len / arc.radius;
    for (method, lead) in [(Method::Btm, 12.0), (Method::Csm, 24.0)] {
        let predicted = len * dl * dl / lead;
        let e = arc.course_error(method, 0.0, len);
        assert!(
            (e / predicted - 1.0).abs() < 1e-3,
            "{method}: {e:e} vs {predicted:e} m"
        );
    }
}

#[test]
fn caam_is_fourth_order_on_a_vertical_plane_arc() {
    // A vertical-plane arc is a cylindrical helix with no turn: CAAM's error is ΔMD·ΔI⁴/1920.
    let arc = Arc::new(20f64.to_radians(), 180f64.to_radians(), 0.0, 150.0);
    let e30 = arc.course_error(Method::Caam, 5.0, 30.0);
    let e15 = arc.course_error(Method::Caam, 5.0, 15.0);
    let ratio = e30 / e15;
    assert!((28.0..36.0).contains(&ratio), "{e30:e}, {e15:e}: {ratio}");
    let dl: f64 = 30.0 / 150.0;
    let predicted = 30.0 * dl.powi(4) / 1920.0;
    assert!(
        (e30 / predicted - 1.0).abs() < 0.01,
        "{e30:e} vs {predicted:e}"
    );
    assert!(e30 < arc.course_error(Method::Aam, 5.0, 30.0) / 100.0);
}

#[test]
fn caam_is_fourth_order_on_the_cylindrical_helix_and_beats_aam() {
    // Build 3°/30 m, turn 8° per 30 m of horizontal length, from inclination 35°, azimuth 355°.
    let helix = Helix {
        inc0: 35f64.to_radians(),
        azi0: 355f64.to_radians(),
        build: 0.1f64.to_radians(),
        turn: (8.0 / 30.0f64).to_radians(),
        per_md: false,
    };
    let e30 = helix.course_error(Method::Caam, 20.0, 30.0);
    let e15 = helix.course_error(Method::Caam, 20.0, 15.0);
    let ratio = e30 / e15;
    assert!(
        (28.0..36.0).contains(&ratio),
        "CAAM {e30:e}, {e15:e}: {ratio}"
    );
    for len in [30.0, 15.0] {
        let caam = helix.course_error(Method::Caam, 20.0, len);
        let aam = helix.course_error(Method::Aam, 20.0, len);
        let mcm = helix.course_error(Method::Mcm, 20.0, len);
        assert!(
            caam < aam / 50.0 && caam < mcm,
            "ΔMD {len}: CAAM {caam:e}, AAM {aam:e}, MCM {mcm:e} m"
        );
    }
}

#[test]
fn on_a_helix_turning_per_md_caam_is_no_better_than_second_order() {
    // Azimuth linear in MD is not CAAM's model: the cross term ΔI·ΔA cos Ī sin Ā / 12 of the
    // exact integral is missing, so its error is O(ΔMD·Δ²) like AAM's (ratio ≈ 8 per halving).
    let helix = Helix {
        inc0: 35f64.to_radians(),
        azi0: 355f64.to_radians(),
        build: 0.1f64.to_radians(),
        turn: (8.0 / 30.0f64).to_radians(),
        per_md: true,
    };
    let e30 = helix.course_error(Method::Caam, 20.0, 30.0);
    let e15 = helix.course_error(Method::Caam, 20.0, 15.0);
    let ratio = e30 / e15;
    assert!(
        (6.0..10.0).contains(&ratio),
        "CAAM {e30:e}, {e15:e}: {ratio}"
    );
}

#[test]
fn all_methods_agree_on_a_straight_course() {
    let from = Station::from_degrees(100.0, 37.0, 123.0);
    let to = Station::from_degrees(130.0, 37.0, 123.0);
    let exact = Displacement::from_vector(from.tangent() * 30.0);
    for method in Method::ALL {
        let d = displacement(method, &from, &to);
        assert!(distance(d, exact) < 1e-12, "{method}: {d:?}");
    }
}

#[test]
fn vertical_straight_hole_gives_pure_tvd() {
    let stations = [
        Station::from_degrees(0.0, 0.0, 0.0),
        Station::from_degrees(12.5, 0.0, 0.0),
        Station::from_degrees(40.0, 0.0, 0.0),
    ];
    for method in Method::ALL {
        let listing = survey_listing(method, &stations).unwrap();
        let last = listing.last().unwrap();
        assert_eq!(
            (last.north, last.east, last.tvd),
            (0.0, 0.0, 40.0),
            "{method}"
        );
        assert!(listing.iter().all(|p| p.dls_deg_per_30m == 0.0));
    }
}

#[test]
fn ratio_factor_tends_to_one_smoothly_at_tiny_dogleg() {
    assert_eq!(ratio_factor(0.0), 1.0);
    assert_eq!(ratio_factor(1e-300), 1.0);
    assert_eq!(ratio_factor(1e-9), 1.0);
    // Series and closed form agree at the switch-over, and the closed form is exact elsewhere.
    let below = ratio_factor(RATIO_FACTOR_SERIES_BELOW * (1.0 - 1e-12));
    let closed = 2.0 / RATIO_FACTOR_SERIES_BELOW * (0.5 * RATIO_FACTOR_SERIES_BELOW).tan();
    assert!((below - closed).abs() < 4e-16, "{below} vs {closed}");
    let x: f64 = 1e-3;
    assert!((ratio_factor(x) - (1.0 + x * x / 12.0)).abs() < 1e-14);
    assert!((ratio_factor(PI / 2.0) - 4.0 / PI).abs() < 1e-15);
    // Monotone increasing across the switch-over.
    let mut last = 1.0;
    for k in 1..2000 {
        let rf = ratio_factor(k as f64 * 1e-5);
        assert!(rf >= last, "RF not monotone at {}", k as f64 * 1e-5);
        last = rf;
    }
}

#[test]
fn dogleg_is_robust_at_zero() {
    let a = Station::from_degrees(0.0, 45.0, 100.0);
    assert_eq!(dogleg(&a, &a), 0.0);
    let vertical = Station::from_degrees(0.0, 0.0, 0.0);
    assert_eq!(
        dogleg(&vertical, &Station::from_degrees(1.0, 0.0, 270.0)),
        0.0
    );
    // A change of 1e-9 rad in inclination: the arccos form returns 0 or ~2e-8 here.
    let b = Station::new(1.0, a.inclination + 1e-9, a.azimuth);
    let dl = dogleg(&a, &b);
    assert!((dl / 1e-9 - 1.0).abs() < 1e-6, "{dl:e}");
    // A pure azimuth change at inclination I: DL ≈ ΔA sin I.
    let c = Station::new(1.0, a.inclination, a.azimuth + 1e-8);
    let dl = dogleg(&a, &c);
    let expected = 1e-8 * a.inclination.sin();
    assert!((dl / expected - 1.0).abs() < 1e-6, "{dl:e} vs {expected:e}");
}

#[test]
fn dogleg_matches_the_arccos_formula_of_eq8_away_from_zero() {
    let pairs = [
        ((10.0, 20.0), (25.0, 80.0)),
        ((90.0, 359.0), (85.0, 2.0)),
        ((170.0, 0.0), (10.0, 180.0)),
        ((0.0, 0.0), (180.0, 0.0)),
    ];
    for ((i1, a1), (i2, a2)) in pairs {
        let s1 = Station::from_degrees(0.0, i1, a1);
        let s2 = Station::from_degrees(1.0, i2, a2);
        let (i1, a1, i2, a2) = (s1.inclination, s1.azimuth, s2.inclination, s2.azimuth);
        let arccos = ((i2 - i1).cos() - i1.sin() * i2.sin() * (1.0 - (a2 - a1).cos()))
            .clamp(-1.0, 1.0)
            .acos();
        let dl = dogleg(&s1, &s2);
        assert!((dl - arccos).abs() < 1e-7, "{dl} vs {arccos}");
    }
}

#[test]
fn average_azimuth_is_taken_across_north() {
    let from = Station::from_degrees(0.0, 30.0, 350.0);
    let to = Station::from_degrees(10.0, 30.0, 10.0);
    for method in [Method::Aam, Method::Caam] {
        let d = displacement(method, &from, &to);
        // Mean azimuth 0°: due north, no east component.
        assert!(d.north > 4.9 && d.east.abs() < 1e-12, "{method}: {d:?}");
    }
}

#[test]
fn chord_step_half_turn_falls_back_to_btm_and_stays_finite() {
    let down = Station::from_degrees(0.0, 0.0, 0.0);
    let up = Station::from_degrees(10.0, 180.0, 0.0);
    let csm = displacement(Method::Csm, &down, &up);
    let btm = displacement(Method::Btm, &down, &up);
    assert_eq!(csm, btm);
    assert!(csm.length() < 1e-12);
}

#[test]
fn listing_starts_at_the_tie_in_and_reports_dogleg_severity_per_30_m() {
    let arc = Arc::new(
        20f64.to_radians(),
        90f64.to_radians(),
        0.3,
        171.887_338_539_246_9,
    );
    let stations: Vec<Station> = (0..5).map(|k| arc.station(9.0 * k as f64)).collect();
    let listing = survey_listing(Method::Mcm, &stations).unwrap();
    let first = listing[0];
    assert_eq!((first.north, first.east, first.tvd), (0.0, 0.0, 0.0));
    assert_eq!(first.dls_deg_per_30m, 0.0);
    assert_eq!(first.md, stations[0].md);
    // Curvature 1/R rad/m = 10°/30 m for R = 30·180/(10π).
    for p in &listing[1..] {
        assert!(
            (p.dls_deg_per_30m - 10.0).abs() < 1e-9,
            "{}",
            p.dls_deg_per_30m
        );
    }
}

#[test]
fn single_station_survey_is_its_own_tie_in() {
    let listing =
        survey_listing(Method::Csm, &[Station::from_degrees(250.0, 12.0, 300.0)]).unwrap();
    assert_eq!(listing.len(), 1);
    assert_eq!(
        (listing[0].north, listing[0].east, listing[0].tvd),
        (0.0, 0.0, 0.0)
    );
}

#[test]
fn bad_stations_are_rejected_naming_the_variable_and_range() {
    let good = |md| Station::from_degrees(md, 10.0, 20.0);
    let check = |stations: &[Station], name: &str, range: &str| {
        let e = survey_listing(Method::Mcm, stations).unwrap_err();
        assert_eq!(e.name, name);
        let text = e.to_string();
        assert!(text.contains(name) && text.contains(range), "{text}");
    };
    check(&[], "stations", "at least 1");
    check(
        &[good(0.0), good(10.0), good(20.0), good(15.0)],
        "stations[3].md_m",
        "greater than stations[2].md_m = 20 m",
    );
    check(
        &[good(0.0), good(0.0)],
        "stations[1].md_m",
        "strictly increasing",
    );
    check(&[good(f64::NAN)], "stations[0].md_m", "finite");
    check(
        &[good(0.0), Station::from_degrees(5.0, 180.5, 0.0)],
        "stations[1].inclination_deg",
        "0 to 180 deg",
    );
    check(
        &[Station::from_degrees(0.0, -0.1, 0.0)],
        "stations[0].inclination_deg",
        "0 to 180 deg",
    );
    check(
        &[good(0.0), Station::from_degrees(5.0, 10.0, 360.5)],
        "stations[1].azimuth_deg",
        "0 to 360 deg",
    );
    check(
        &[Station::new(0.0, 0.1, f64::INFINITY)],
        "stations[0].azimuth_deg",
        "finite",
    );
    // The closed ends of the ranges are accepted.
    let ends = [
        Station::from_degrees(0.0, 0.0, 0.0),
        Station::from_degrees(1.0, 180.0, 360.0),
    ];
    assert!(survey_listing(Method::Mcm, &ends).is_ok());
}

#[test]
fn method_parses_case_insensitively_and_names_itself() {
    for (text, method) in [
        ("aam", Method::Aam),
        ("BTM", Method::Btm),
        ("Caam", Method::Caam),
        ("mcm", Method::Mcm),
        ("CsM", Method::Csm),
    ] {
        assert_eq!(text.parse::<Method>().unwrap(), method);
        assert_eq!(method.name().parse::<Method>().unwrap(), method);
    }
    assert_eq!(Method::Mcm.name(), "MCM");
    assert_eq!(Method::Caam.to_string(), "CAAM");
    let e = "radius".parse::<Method>().unwrap_err();
    assert_eq!(e.name, "method");
    assert!(e.to_string().contains("aam, btm, caam, mcm, csm"));
}

#[test]
fn averaging_methods_ignore_the_azimuth_recorded_at_a_vertical_station() {
    // Kick-off from vertical (azimuth recorded as 0°) to 3° at 45°: the course lies in the
    // vertical plane at 45°, so north = east, and CAAM is within ΔMD·ΔI⁴/1920 of MCM.
    let from = Station::from_degrees(0.0, 0.0, 0.0);
    let to = Station::from_degrees(30.0, 3.0, 45.0);
    let mcm = displacement(Method::Mcm, &from, &to);
    for method in [Method::Aam, Method::Caam] {
        let d = displacement(method, &from, &to);
        assert!((d.north - d.east).abs() < 1e-15, "{method}: {d:?}");
        let back = displacement(method, &to, &Station::from_degrees(60.0, 0.0, 300.0));
        assert!(
            (back.north - back.east).abs() < 1e-15,
            "{method} back: {back:?}"
        );
    }
    let caam = displacement(Method::Caam, &from, &to);
    let bound = 30.0 * 3f64.to_radians().powi(4) / 1920.0 * 1.01;
    assert!(distance(caam, mcm) < bound, "{caam:?} vs {mcm:?}");
}
