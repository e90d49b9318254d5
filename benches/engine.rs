//! `cargo bench`: one INS step, one covariance propagation, one measurement update, and one full
//! 5100 s M3 run (sensor model + INS + filter), and the trajectory generation on its own.
//! Real-time factor of a full run = 5100 s / its time.

use criterion::{criterion_group, criterion_main, Criterion};
use fogmwd::aiding::NonHolonomic;
use fogmwd::filter::model::{self, StateMat};
use fogmwd::filter::{kernels, Kalman, ProcessNoise};
use fogmwd::nav::Strapdown;
use fogmwd::scenario::{Trajectory, TrajectoryParams};
use fogmwd::sensor::{SensorErrorParams, SensorModel};
use fogmwd::simulation::{initial_state, run_method_on, Perturbations};
use fogmwd::survey::{FilterTuning, Method};
use std::hint::black_box;

fn benches(c: &mut Criterion) {
    let tr = Trajectory::new(TrajectoryParams::default()).unwrap();
    let init = initial_state(&tr.initial());
    let samples: Vec<_> = tr.epochs().take(1000).map(|e| e.imu).collect();
    let tuning = FilterTuning::default();

    c.bench_function("ins_step", |b| {
        let mut ins = Strapdown::new(init);
        let mut k = 0;
        b.iter(|| {
            ins.step(black_box(&samples[k % samples.len()]));
            k += 1;
        })
    });

    let f_n = init.attitude * samples[0].accel;
    let noise: ProcessNoise = tuning.process;
    c.bench_function("covariance_propagation", |b| {
        let mut kf = Kalman::new(tuning.initial_covariance(&init.position));
        b.iter(|| {
            let (phi, c_bn) = model::Transition::at(black_box(&init), &f_n, &noise, 0.1);
            let half = model::half_noise(&noise, &c_bn, 0.1);
            kf.predict_trapezoid(&phi, &half);
        })
    });

    // The prediction kernel against the nalgebra form it replaced (the same values;
    // `fogmwd::filter::kernels::reference`), on the same operands.
    let (phi, c_bn) = model::Transition::at(&init, &f_n, &noise, 0.1);
    let qd = model::discrete_noise(&phi, &noise, &c_bn, 0.1);
    let p0: StateMat = tuning.initial_covariance(&init.position);
    let mut group = c.benchmark_group("predict_blocks");
    group.bench_function("kernel", |b| {
        let mut p = p0;
        b.iter(|| kernels::predict_blocks(black_box(&mut p), &phi, &qd))
    });
    group.bench_function("reference", |b| {
        let mut p = p0;
        b.iter(|| kernels::reference::predict_blocks(black_box(&mut p), &phi, &qd))
    });
    group.finish();

    c.bench_function("nhc_update", |b| {
        let p0: StateMat = tuning.initial_covariance(&init.position);
        let obs = NonHolonomic { sigma_m_s: 5e-3 }.observe(&init);
        b.iter(|| {
            let mut kf = Kalman::new(p0);
            black_box(kf.update(black_box(&obs), 1e9));
        })
    });

    for (name, params) in [
        ("sensor_model_paper", SensorErrorParams::paper()),
        ("sensor_model_prototype", SensorErrorParams::prototype()),
    ] {
        c.bench_function(name, |b| {
            let mut model = SensorModel::new(params, 5).unwrap();
            let mut k = 0;
            b.iter(|| {
                let out = model.apply(black_box(&samples[k % samples.len()]));
                k += 1;
                out
            })
        });
    }

    // The full run: the trajectory is generated once (it is the scenario, not the unit under
    // test); each iteration runs the sensor model, the INS, the filter and the error evaluation.
    let epochs: Vec<_> = tr.epochs().collect();
    let mut group = c.benchmark_group("full_run");
    group.sample_size(10);
    group.bench_function("generate_standard_trajectory_5100s", |b| {
        b.iter(|| black_box(tr.epochs().fold(0.0, |s, e| s + e.imu.gyro.x)))
    });
    for method in [Method::Ins, Method::M3] {
        group.bench_function(
            format!("{}_5100s_sensor_model_ins_filter", method.name()),
            |b| {
                b.iter(|| {
                    let mut model = SensorModel::new(SensorErrorParams::paper(), 1).unwrap();
                    black_box(
                        run_method_on(
                            &tr,
                            epochs.iter().copied(),
                            method,
                            &tuning,
                            |s| model.apply(s),
                            &Perturbations::none(),
                            None,
                        )
                        .unwrap(),
                    )
                })
            },
        );
    }
    group.finish();
}

criterion_group!(engine, benches);
criterion_main!(engine);
