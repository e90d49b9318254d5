//! The text forms of a turntable program, as `fogmwd turntable --positions` and `--rates` take
//! them: static positions `I,A,T;I,A,T;…` in degrees (or `six-position`, or `none`), and
//! constant-rate steps `AXIS,RATE_DEG_S,DURATION_S[,I,A,T];…`.

use crate::error::{check_range, ParamError};
use crate::nav::angles::SurveyAngles;
use crate::scenario::turntable::{TurntableStep, SIX_POSITIONS_DEG};

/// Commanded angles (degrees) checked: inclination 0 to 180°, azimuth and toolface ±360°;
/// `what` names the source in the error.
pub fn commanded_angles(what: &str, v: &[f64]) -> Result<(f64, f64, f64), String> {
    let &[i, a, t] = v else {
        return Err(format!("{what}: accepted: I,A,T in degrees"));
    };
    let named = |e: ParamError| format!("{what}: {e}");
    check_range("inclination_deg", i, 0.0, 180.0, "deg").map_err(named)?;
    check_range("azimuth_deg", a, -360.0, 360.0, "deg").map_err(named)?;
    check_range("toolface_deg", t, -360.0, 360.0, "deg").map_err(named)?;
    Ok((i, a, t))
}

/// The static positions first, each for `dwell_s`, then the rate steps.
pub fn program_steps(
    positions: &[(f64, f64, f64)],
    dwell_s: f64,
    rates: Option<&str>,
) -> Result<Vec<TurntableStep>, String> {
    let mut steps: Vec<TurntableStep> = positions
        .iter()
        .map(|&(i, a, t)| TurntableStep::Static {
            angles: SurveyAngles::from_degrees(i, a, t),
            dwell_s,
        })
        .collect();
    if let Some(spec) = rates {
        steps.extend(parse_rate_steps(spec)?);
    }
    Ok(steps)
}

fn numbers(flag: &str, p: &str) -> Result<Vec<f64>, String> {
    p.split(',')
        .map(|x| x.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|e| format!("--{flag} `{p}`: {e}"))
}

pub fn parse_positions(spec: &str) -> Result<Vec<(f64, f64, f64)>, String> {
    match spec {
        "six-position" => Ok(SIX_POSITIONS_DEG.to_vec()),
        "none" => Ok(Vec::new()),
        _ => spec
            .split(';')
            .map(|p| commanded_angles(&format!("--positions `{p}`"), &numbers("positions", p)?))
            .collect(),
    }
}

/// `AXIS,RATE_DEG_S,DURATION_S[,I,A,T]` entries.
pub fn parse_rate_steps(spec: &str) -> Result<Vec<TurntableStep>, String> {
    spec.split(';')
        .map(|p| {
            let fields: Vec<&str> = p.split(',').map(str::trim).collect();
            let Some(axis) = fields
                .first()
                .and_then(|a| ["x", "y", "z"].iter().position(|x| x == a))
            else {
                return Err(format!(
                    "--rates `{p}`: axis accepted: x, y or z, then RATE_DEG_S,DURATION_S[,I,A,T]"
                ));
            };
            let v = numbers("rates", &fields[1..].join(","))?;
            let (rate, duration, start) = match v[..] {
                [r, d] => (r, d, (90.0, 0.0, 0.0)),
                [r, d, i, a, t] => (
                    r,
                    d,
                    commanded_angles(&format!("--rates `{p}`"), &[i, a, t])?,
                ),
                _ => {
                    return Err(format!(
                        "--rates `{p}`: accepted: AXIS,RATE_DEG_S,DURATION_S[,I,A,T]"
                    ))
                }
            };
            Ok(TurntableStep::Rate {
                start: SurveyAngles::from_degrees(start.0, start.1, start.2),
                axis,
                rate_deg_s: rate,
                duration_s: duration,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn positions_and_rates_read_back_and_bad_ones_are_refused_by_name() {
        assert_eq!(parse_positions("six-position").unwrap().len(), 6);
        assert!(parse_positions("none").unwrap().is_empty());
        assert_eq!(
            parse_positions("30,0,0; 60,90,45").unwrap(),
            vec![(30.0, 0.0, 0.0), (60.0, 90.0, 45.0)]
        );
        let e = parse_positions("190,0,0").unwrap_err();
        assert!(
            e.contains("--positions `190,0,0`") && e.contains("0 to 180"),
            "{e}"
        );
        let steps = program_steps(&[(90.0, 0.0, 0.0)], 10.0, Some("y,10,5;x,-5,4,90,0,0")).unwrap();
        assert_eq!(steps.len(), 3);
        assert!(matches!(
            steps[2],
            TurntableStep::Rate { axis: 0, rate_deg_s, duration_s, .. }
                if rate_deg_s == -5.0 && duration_s == 4.0
        ));
        for bad in ["w,1,2", "x,1", "x,1,2,3"] {
            assert!(
                parse_rate_steps(bad).unwrap_err().contains("--rates"),
                "{bad}"
            );
        }
    }
}
