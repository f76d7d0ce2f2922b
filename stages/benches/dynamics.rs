//! The driveline dynamics alone, on one thread: the `shao2022` 17-DOF network in group 6 of the
//! 1000 position at its operating point, driven by three firing harmonics against a constant load,
//! integrated on the pipeline's fine grid (30 kHz, two RK4 steps per sample) for 0.5 s, every
//! fine sample recorded: the kernel of a single case's run (docs/performance.md). Also one
//! evaluation of the accelerations alone, at the static state.

use criterion::{criterion_group, criterion_main, Criterion};
use ptolife_stages::dynamics::mesh_stiffness::fractional_part;
use ptolife_stages::dynamics::model::{DrivelineModel, Inputs, OperatingPoint};
use ptolife_stages::dynamics::shao2022::Position;
use ptolife_stages::dynamics::shao2022::Shao2022Parameters;
use ptolife_stages::dynamics::simulate::{Excitation, Governor, SimulationSettings, Simulator};
use ptolife_stages::dynamics::speed::rpm_to_rad_per_s;
use std::hint::black_box;
use std::sync::Arc;

/// 1460 N·m at the PTO; the engine's firing orders 3, 6 and 9 at 0.8, 0.25 and 0.08 of the mean,
/// tabulated over one period of order 3 and interpolated linearly, as the pipeline's excitation
/// does (a sine per harmonic and stage would cost more than the accelerations).
struct FiringAgainstConstantLoad {
    engine_nm: f64,
    load_nm: f64,
    pulses: Vec<f64>,
}

impl FiringAgainstConstantLoad {
    const POINTS: usize = 1536;

    fn group6() -> Self {
        let period = std::f64::consts::TAU / 3.0;
        Self {
            engine_nm: 1460.0 / RATIO,
            load_nm: 1460.0,
            pulses: (0..=Self::POINTS)
                .map(|i| {
                    let a = period * i as f64 / Self::POINTS as f64;
                    1.0 + 0.8 * (3.0 * a).sin() + 0.25 * (6.0 * a).sin() + 0.08 * (9.0 * a).sin()
                })
                .collect(),
        }
    }
}

impl Excitation for FiringAgainstConstantLoad {
    fn engine_torque_nm(&self, _time_s: f64, angle_rad: f64) -> f64 {
        let u = fractional_part(angle_rad * 3.0 / std::f64::consts::TAU) * Self::POINTS as f64;
        let i = (u as usize).min(Self::POINTS - 1);
        let w = u - i as f64;
        self.engine_nm * (self.pulses[i] + w * (self.pulses[i + 1] - self.pulses[i]))
    }
    fn load_torque_nm(&self, _time_s: f64, _angle_rad: f64) -> f64 {
        self.load_nm
    }
    fn mean_engine_torque_nm(&self) -> f64 {
        self.engine_nm
    }
    fn mean_load_torque_nm(&self) -> f64 {
        self.load_nm
    }
}

const RATIO: f64 = 41.0 / 22.0;
const SIMULATED_S: f64 = 0.5;

fn model() -> Arc<DrivelineModel> {
    let driveline = Shao2022Parameters::default().full(Position::Pto1000);
    let point = OperatingPoint {
        engine_speed_rad_per_s: rpm_to_rad_per_s(1000.0 * RATIO),
        engine_torque_nm: 1460.0 / RATIO,
        load_torque_nm: 1460.0,
    };
    let model = DrivelineModel::new(driveline).expect("the preset is valid");
    Arc::new(model.at_operating_point(&point).expect("a static state"))
}

fn dynamics(c: &mut Criterion) {
    let model = model();
    let mut group = c.benchmark_group("dynamics");
    group.sample_size(10);
    group.bench_function("shao2022_17dof_0.5s_at_30khz", |b| {
        b.iter(|| {
            let settings = SimulationSettings {
                duration_s: SIMULATED_S,
                warmup_s: 0.0,
                sample_rate_hz: 30_000.0,
                steps_per_sample: 2,
                margin_samples: 0,
                ..Default::default()
            };
            let mut simulator = Simulator::new(
                "pto1000-g06",
                model.clone(),
                FiringAgainstConstantLoad::group6(),
                Governor::default(),
                rpm_to_rad_per_s(1000.0 * RATIO),
                settings,
            )
            .expect("valid settings");
            let mut last = 0.0;
            while let Some(block) = simulator.next_block(3000).expect("no divergence") {
                last += block.columns[0][block.len() - 1];
            }
            black_box(last)
        })
    });
    let n = model.dof_count();
    let speed = rpm_to_rad_per_s(1000.0 * RATIO);
    let v = model.nominal_velocities(speed).expect("valid");
    let mut acc = vec![0.0; n];
    let inputs = Inputs {
        engine_torque_nm: 1460.0 / RATIO,
        load_torque_nm: 1460.0,
        mesh_lead_s: 0.0,
    };
    // At the static state every loaded mesh is in contact, as it is through a run: away from it
    // (teeth apart) a mesh's evaluation skips its pairs and measures a path the run rarely takes.
    let q = model
        .static_displacements(&v, inputs)
        .expect("a static state");
    assert!((0..n).any(|i| q[i] != 0.0));
    group.sample_size(30);
    group.bench_function("accelerations_17dof", |b| {
        b.iter(|| {
            model.accelerations(black_box(&q), &v, inputs, &mut acc, None);
            black_box(acc[3])
        })
    });
    group.finish();
}

criterion_group!(benches, dynamics);
criterion_main!(benches);
