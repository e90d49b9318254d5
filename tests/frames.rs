//! Frames end to end: the standard trajectory with the prototype's noise, encoded as FPGA
//! frames, decoded and timing-checked, drives M3 as the samples themselves do (to the
//! frame's quantization); dropped frames are bridged and every frame is accounted for.

use fogmwd::evaluate::{NavError, RunMaxima};
use fogmwd::frame::{FrameEncoder, FrameScales, FrameStream, TimingLimits, Verdict};
use fogmwd::scenario::{Trajectory, TrajectoryParams};
use fogmwd::sensor::{SensorErrorParams, SensorModel};
use fogmwd::simulation::initial_state;
use fogmwd::survey::{DrillingInput, Engine, FilterTuning, Method};

fn run(drop_every: Option<usize>) -> (RunMaxima, RunMaxima, fogmwd::frame::TimingCounts, u64) {
    let tr = Trajectory::new(TrajectoryParams {
        duration_s: 700.0,
        ..Default::default()
    })
    .unwrap();
    let limits = TimingLimits::default();
    let mut enc = FrameEncoder::new(FrameScales::prototype(), &limits);
    let mut stream = FrameStream::new(FrameScales::prototype(), limits);
    let mut sensor = SensorModel::new(SensorErrorParams::paper(), 3).unwrap();
    let new_engine = || {
        Engine::new(
            initial_state(&tr.initial()),
            0.0,
            Method::M3,
            FilterTuning::default(),
            100.0,
        )
        .unwrap()
    };
    let (mut direct, mut framed) = (new_engine(), new_engine());
    let (mut m_direct, mut m_framed) = (RunMaxima::default(), RunMaxima::default());
    let mut dropped = 0;
    for (k, epoch) in tr.epochs().enumerate() {
        let t = &epoch.truth;
        let input = DrillingInput {
            drilling: t.moving,
            connection_md: t.connection.then_some(t.md),
            rop_m_s: None,
        };
        let reading = sensor.apply(&epoch.imu);
        let sol = direct.step(&reading, &input);
        m_direct.include(&NavError::between(&sol.nav, t), t);
        let bytes = enc.encode(&reading, &[25.0; 6]);
        if drop_every.is_some_and(|n| k % n == n / 2 && !t.connection) {
            dropped += 1;
            continue;
        }
        let (verdict, fs) = stream.push(&bytes);
        assert!(!matches!(verdict, Verdict::Rejected(_)), "{verdict:?}");
        let sol = framed.step(&fs.unwrap().sample, &input);
        m_framed.include(&NavError::between(&sol.nav, t), t);
    }
    (m_direct, m_framed, stream.checker.counts(), dropped)
}

#[test]
fn frames_drive_m3_like_the_samples_and_every_frame_is_accounted_for() {
    let (direct, framed, counts, _) = run(None);
    let (d, f) = (direct.after_first_connection, framed.after_first_connection);
    println!("direct {d:?}\nframed {f:?}\n{counts:?}");
    assert_eq!(counts.accepted, 70_000);
    assert!((d.horizontal_m - f.horizontal_m).abs() < 0.01 * d.horizontal_m.max(0.1));
    assert!((d.inclination_deg - f.inclination_deg).abs() < 1e-3);

    // One frame in 500 lost (not at a connection): bridged over the true interval.
    let (_, dropped, counts, lost) = run(Some(500));
    println!(
        "with drops {:?}\n{counts:?}",
        dropped.after_first_connection
    );
    assert!(lost > 100);
    assert_eq!(counts.repaired, lost);
    assert_eq!(counts.missing_frames, lost);
    assert_eq!(counts.received + lost, 70_000);
    assert_eq!(
        counts.received,
        counts.accepted + counts.repaired + counts.rejected
    );
    assert!(dropped.after_first_connection.horizontal_m < 2.0 * d.horizontal_m.max(0.5));
}
