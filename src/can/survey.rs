//! The survey and status messages the navigation computer sends at each connection (station):
//! `SURVEY`, `SURVEY_SIGMA`, `TEMPERATURES`, `STATUS`, `COUNTERS`, `BUS_STATUS`, and the
//! telemetry-quantised `UPHOLE_SURVEY` ([`super::telemetry`]).

use super::{id, message, raw_value, BitBudget, CanError, UpholeSurvey, TEMPERATURE_NAMES};
use crate::nav::angles::{angle_difference, wrap_2pi, wrap_pi, SurveyAngles};
use nalgebra::{Matrix3, Rotation3, Vector3};

/// Everything the navigation computer reports at a station.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SurveyReport {
    /// Station number (sent modulo 256; modulo 16 in `TEMPERATURES`).
    pub station: u64,
    pub inclination_deg: f64,
    pub azimuth_deg: f64,
    pub toolface_deg: f64,
    /// 1σ of inclination, azimuth, toolface (deg); beyond full scale sent as full scale.
    #[serde(default)]
    pub sigma_deg: [f64; 3],
    /// Instead of `sigma_deg`: the 1σ of the misalignment east, north, up (deg, as the FMU's
    /// `sigma.attitude`), turned into `sigma_deg` by [`angle_sigmas_deg`] (correlations unknown:
    /// taken as zero).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub misalignment_sigma_deg: Option<[f64; 3]>,
    /// Estimator: 0 INS, 1 M1, 2 M2, 3 M3, 4 M4.
    pub method: u8,
    pub temperatures_c: [f64; 6],
    /// OR of the frames' status bits since the last station.
    pub frame_status: u16,
    pub saturated_frames: u64,
    pub samples_rejected: u64,
    /// Frames received, repaired, rejected, missing (src/frame/timing.rs).
    pub frames: [u64; 4],
    /// Error frames, bus-off events, incomplete FPGA frames, out-of-order segments.
    pub bus: [u64; 4],
}

impl SurveyReport {
    /// The CAN frames of the station, in the order they are sent: `(id, data)`. Angles outside
    /// their range and values that are not finite are refused (naming the signal); 1σ, counters
    /// and temperatures beyond full scale are sent as full scale.
    pub fn encode(&self, budget: &BitBudget) -> Result<Vec<(u32, Vec<u8>)>, CanError> {
        let mut out = Vec::new();
        let station = (self.station % 256) as i64;
        let mut put =
            |msg_id: u32, values: Vec<(String, f64)>, saturate: bool| -> Result<(), CanError> {
                let m = message(msg_id)?;
                let raw = values
                    .iter()
                    .map(|(n, v)| {
                        let s = m.signal(n)?;
                        let r = if saturate {
                            s.raw_saturating(m.name, *v)?
                        } else {
                            s.raw_of(m.name, *v)?
                        };
                        Ok((s.name, r))
                    })
                    .collect::<Result<Vec<_>, CanError>>()?;
                out.push((msg_id, m.encode_raw(&raw)?));
                Ok(())
            };
        let st = ("Station".to_string(), station as f64);
        let (i, a, t) = self.angles_on_the_wire();
        put(
            id::SURVEY,
            vec![
                ("Inclination".into(), i),
                ("Azimuth".into(), a),
                ("Toolface".into(), t),
                st.clone(),
            ],
            false,
        )?;
        let [si, sa, stf] = match self.misalignment_sigma_deg {
            Some(m) => {
                let var = Vector3::from(m.map(|d| d.to_radians().powi(2)));
                let ang = SurveyAngles::from_degrees(i, a, t);
                angle_sigmas_deg(&ang, &Matrix3::from_diagonal(&var))
            }
            None => self.sigma_deg,
        };
        put(
            id::SURVEY_SIGMA,
            vec![
                ("InclinationSigma".into(), si),
                ("AzimuthSigma".into(), sa),
                ("ToolfaceSigma".into(), stf),
                ("Method".into(), self.method as f64),
                ("Reserved".into(), 0.0),
                st.clone(),
            ],
            true,
        )?;
        let mut temps: Vec<(String, f64)> = TEMPERATURE_NAMES
            .iter()
            .map(|n| n.to_string())
            .zip(self.temperatures_c)
            .collect();
        temps.push(("Station".into(), (self.station % 16) as f64));
        put(id::TEMPERATURES, temps, true)?;
        put(
            id::STATUS,
            vec![
                ("FrameStatus".into(), self.frame_status as f64),
                st.clone(),
                ("SaturatedFrames".into(), self.saturated_frames as f64),
                ("SamplesRejected".into(), self.samples_rejected as f64),
            ],
            true,
        )?;
        let f = self.frames.map(|v| v as f64);
        put(
            id::COUNTERS,
            vec![
                ("Received".into(), f[0]),
                ("Repaired".into(), f[1]),
                ("Rejected".into(), f[2]),
                ("Missing".into(), f[3]),
            ],
            true,
        )?;
        let b = self.bus.map(|v| v as f64);
        put(
            id::BUS_STATUS,
            vec![
                ("ErrorFrames".into(), b[0]),
                ("BusOffEvents".into(), b[1]),
                ("IncompleteFrames".into(), b[2]),
                ("OutOfOrder".into(), b[3]),
                st,
            ],
            true,
        )?;
        let up = UpholeSurvey::quantise(budget, i, a, t, self.station)?;
        out.push((id::UPHOLE_SURVEY, up.encode(budget)?));
        Ok(out)
    }

    /// The angles as the `SURVEY` message takes them: azimuth in `[0, 360)`, toolface in
    /// `(−180, 180]`; a value that is not finite stays so (and is refused).
    fn angles_on_the_wire(&self) -> (f64, f64, f64) {
        let a = wrap_2pi(self.azimuth_deg.to_radians()).to_degrees();
        let t = wrap_pi(self.toolface_deg.to_radians()).to_degrees();
        // 359.9999999 deg can round to 360.000 at 0.001 deg: that is 0.
        let a = if (a * 1000.0).round() >= 360_000.0 {
            0.0
        } else {
            a
        };
        (self.inclination_deg, a, t)
    }

    /// The station's values back from its `SURVEY` … `BUS_STATUS` frames (the uphole message is
    /// checked separately): angles to 0.001°, the rest to their signals' resolution.
    pub fn decode(frames: &[(u32, Vec<u8>)]) -> Result<SurveyReport, CanError> {
        let get = |msg_id: u32| -> Result<(super::Message, super::RawValues), CanError> {
            let m = message(msg_id)?;
            let data = frames
                .iter()
                .find(|(i, _)| *i == msg_id)
                .map(|(_, d)| d)
                .ok_or_else(|| CanError::MissingSignal {
                    message: m.name,
                    signal: "(the whole message)".into(),
                })?;
            let raw = m.decode_raw(data)?;
            Ok((m, raw))
        };
        let phys = |(m, raw): &(super::Message, super::RawValues), name: &str| -> f64 {
            m.signal(name)
                .expect("a signal of the set")
                .physical(raw_value(raw, name))
        };
        let s = get(id::SURVEY)?;
        let g = get(id::SURVEY_SIGMA)?;
        let t = get(id::TEMPERATURES)?;
        let st = get(id::STATUS)?;
        let c = get(id::COUNTERS)?;
        let b = get(id::BUS_STATUS)?;
        Ok(SurveyReport {
            station: raw_value(&s.1, "Station") as u64,
            inclination_deg: phys(&s, "Inclination"),
            azimuth_deg: phys(&s, "Azimuth"),
            toolface_deg: phys(&s, "Toolface"),
            sigma_deg: [
                phys(&g, "InclinationSigma"),
                phys(&g, "AzimuthSigma"),
                phys(&g, "ToolfaceSigma"),
            ],
            misalignment_sigma_deg: None,
            method: raw_value(&g.1, "Method") as u8,
            temperatures_c: std::array::from_fn(|k| phys(&t, TEMPERATURE_NAMES[k])),
            frame_status: raw_value(&st.1, "FrameStatus") as u16,
            saturated_frames: raw_value(&st.1, "SaturatedFrames") as u64,
            samples_rejected: raw_value(&st.1, "SamplesRejected") as u64,
            frames: ["Received", "Repaired", "Rejected", "Missing"]
                .map(|n| raw_value(&c.1, n) as u64),
            bus: [
                "ErrorFrames",
                "BusOffEvents",
                "IncompleteFrames",
                "OutOfOrder",
            ]
            .map(|n| raw_value(&b.1, n) as u64),
        })
    }
}

/// `∂(I, A, T)/∂φ`: the change of the survey angles with a small rotation `φ` of the body about
/// the east, north and up axes (rad/rad), by central differences of [`SurveyAngles::from_c_bn`].
/// Azimuth and toolface columns grow as `1/sin I` towards the vertical, where they are undefined.
pub fn angle_jacobian(angles: &SurveyAngles) -> Matrix3<f64> {
    const H: f64 = 1e-6;
    let c_bn = angles.c_bn();
    let mut j = Matrix3::zeros();
    for k in 0..3 {
        let turned = |h: f64| {
            let r = Rotation3::from_scaled_axis(Vector3::ith(k, h));
            SurveyAngles::from_c_bn(&(r.matrix() * c_bn), angles.azimuth)
        };
        let (p, m) = (turned(H), turned(-H));
        j[(0, k)] = (p.inclination - m.inclination) / (2.0 * H);
        j[(1, k)] = angle_difference(p.azimuth, m.azimuth) / (2.0 * H);
        j[(2, k)] = angle_difference(p.toolface, m.toolface) / (2.0 * H);
    }
    j
}

/// 1σ of inclination, azimuth and toolface (deg) from the covariance of the misalignment
/// (east, north, up; rad²): the diagonal of `J P Jᵀ` ([`angle_jacobian`]). At the vertical
/// azimuth and toolface are undefined and their 1σ is infinite.
pub fn angle_sigmas_deg(
    angles: &SurveyAngles,
    misalignment_covariance_rad2: &Matrix3<f64>,
) -> [f64; 3] {
    if angles.inclination.sin().abs() < 1e-6 {
        let i = misalignment_covariance_rad2[(0, 0)].max(misalignment_covariance_rad2[(1, 1)]);
        return [i.max(0.0).sqrt().to_degrees(), f64::INFINITY, f64::INFINITY];
    }
    let j = angle_jacobian(angles);
    let c = j * misalignment_covariance_rad2 * j.transpose();
    std::array::from_fn(|k| c[(k, k)].max(0.0).sqrt().to_degrees())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn report() -> SurveyReport {
        SurveyReport {
            station: 300,
            inclination_deg: 47.123_4,
            azimuth_deg: -10.0,
            toolface_deg: 190.0,
            sigma_deg: [0.0123, 0.456, 100.0],
            misalignment_sigma_deg: None,
            method: 3,
            temperatures_c: [25.0, 25.25, -40.0, 175.0, 300.0, 80.6],
            frame_status: 0x0A,
            saturated_frames: 12,
            samples_rejected: 2_000_000,
            frames: [70_000, 3, 2, 5],
            bus: [1, 2, 3, 4],
        }
    }

    #[test]
    fn a_station_round_trips_to_the_resolution_of_its_signals() {
        let r = report();
        let frames = r.encode(&BitBudget::default()).unwrap();
        assert_eq!(frames.len(), 7);
        let b = SurveyReport::decode(&frames).unwrap();
        assert_eq!(b.station, 300 % 256);
        assert!(
            (b.inclination_deg - 47.123).abs() < 1e-9,
            "{}",
            b.inclination_deg
        );
        assert!((b.azimuth_deg - 350.0).abs() < 1e-9);
        assert!((b.toolface_deg - -170.0).abs() < 1e-9, "{}", b.toolface_deg);
        assert!((b.sigma_deg[0] - 0.0123).abs() < 1e-9 && (b.sigma_deg[1] - 0.456).abs() < 1e-9);
        assert!(
            (b.sigma_deg[2] - 65.535).abs() < 1e-9,
            "saturates: {}",
            b.sigma_deg[2]
        );
        assert_eq!(b.temperatures_c[..4], [25.0, 25.25, -40.0, 175.0]);
        assert_eq!(b.temperatures_c[4], 205.75);
        assert_eq!((b.samples_rejected, b.frames[0]), ((1 << 20) - 1, 65_535));
        assert_eq!(
            (b.frame_status, b.saturated_frames, b.bus, b.method),
            (0x0A, 12, [1, 2, 3, 4], 3)
        );
    }

    #[test]
    fn an_angle_out_of_range_or_not_finite_is_refused_by_name() {
        let mut r = report();
        r.inclination_deg = 180.5;
        let e = r.encode(&BitBudget::default()).unwrap_err().to_string();
        assert!(
            e.contains("SURVEY.Inclination: value 180.5 (accepted: finite, 0 to 180)"),
            "{e}"
        );
        let mut r = report();
        r.sigma_deg[1] = f64::NAN;
        let e = r.encode(&BitBudget::default()).unwrap_err().to_string();
        assert!(e.contains("SURVEY_SIGMA.AzimuthSigma: value NaN"), "{e}");
    }

    #[test]
    fn the_angle_sigmas_follow_the_misalignment_geometry() {
        // Horizontal hole heading north (I 90, A 0, T 0): the tool axis is north, x_b east,
        // z_b up. A tilt about east moves the inclination one for one; a turn about up the
        // azimuth one for one; a roll about north (the tool axis) the toolface.
        let ang = SurveyAngles::from_degrees(90.0, 0.0, 0.0);
        let j = angle_jacobian(&ang);
        let rows = Matrix3::new(1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 1.0, 0.0);
        assert!((j.abs() - rows).abs().max() < 1e-6, "{j}");
        let s = angle_sigmas_deg(
            &ang,
            &Matrix3::from_diagonal(&Vector3::new(1e-6, 4e-6, 9e-6)),
        );
        let d = 1e-3f64.to_degrees();
        assert!(
            (s[0] - d).abs() < 1e-8
                && (s[1] - 3.0 * d).abs() < 1e-8
                && (s[2] - 2.0 * d).abs() < 1e-8,
            "{s:?}"
        );
        // Towards the vertical an up-axis error leaves the inclination and grows the azimuth as 1/sin I.
        let steep = SurveyAngles::from_degrees(5.0, 30.0, 10.0);
        let s = angle_sigmas_deg(
            &steep,
            &Matrix3::from_diagonal(&Vector3::new(1e-14, 1e-14, 1e-6)),
        );
        assert!(
            s[0] < 1e-5 && (s[1] - 1e-3f64.to_degrees()).abs() < 1e-4,
            "{s:?}"
        );
        let tilted = angle_sigmas_deg(
            &steep,
            &Matrix3::from_diagonal(&Vector3::new(1e-6, 1e-6, 0.0)),
        );
        // A tilt across the hole turns its horizontal projection by cot I times the tilt.
        let cot = 1e-3f64.to_degrees() / 5f64.to_radians().tan();
        assert!(
            (tilted[0] - 1e-3f64.to_degrees()).abs() < 1e-6 && (tilted[1] - cot).abs() < 1e-4 * cot,
            "{tilted:?}"
        );
        let vertical = angle_sigmas_deg(
            &SurveyAngles::from_degrees(0.0, 0.0, 0.0),
            &Matrix3::identity(),
        );
        assert!(vertical[1].is_infinite());
    }
}
