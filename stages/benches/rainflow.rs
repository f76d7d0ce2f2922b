//! Four-point rainflow counting with cycle indices on a 10-million-sample random walk, streamed in
//! blocks of 65 536 samples, on one thread, and the turning-point search alone (figures in
//! docs/performance.md).

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use ptolife_stages::fatigue::rainflow::{RainflowCounter, TurningPoints};
use ptolife_stages::fatigue::vocabulary::{RainflowMethod, ResiduePolicy};
use std::hint::black_box;

/// A Gaussian-free random walk from xorshift: steps uniform in [−1, 1).
fn random_walk(n: usize) -> Vec<f64> {
    let mut s: u64 = 0x9E37_79B9_7F4A_7C15;
    let mut x = 0.0;
    (0..n)
        .map(|_| {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            x += (s >> 11) as f64 / (1u64 << 52) as f64 - 1.0;
            x
        })
        .collect()
}

fn four_point_10m(c: &mut Criterion) {
    let signal = random_walk(10_000_000);
    let mut group = c.benchmark_group("rainflow");
    group
        .sample_size(10)
        .throughput(Throughput::Elements(signal.len() as u64));
    group.bench_function("four_point_random_walk_10M", |b| {
        b.iter(|| {
            // A recorder that keeps a total, as a damage sum does: nothing grows with the signal.
            let mut total_range = 0.0;
            let mut record = |c: ptolife_stages::fatigue::rainflow::RainflowCycle| {
                total_range += c.range * c.count
            };
            let mut counter = RainflowCounter::new(RainflowMethod::FourPoint, 0.0);
            for block in signal.chunks(65_536) {
                counter.push(block, &mut record);
            }
            let residue = counter.finish(ResiduePolicy::Half, &mut record);
            black_box((total_range, residue.len()))
        })
    });
    // The kernel's two parts apart: the turning points alone, whose count is all that is kept.
    group.bench_function("turning_points_random_walk_10M", |b| {
        b.iter(|| {
            let mut found = 0u64;
            let mut finder = TurningPoints::new(0.0);
            for block in signal.chunks(65_536) {
                finder.push(block, &mut |_| found += 1);
            }
            black_box((found, finder.finish()))
        })
    });
    group.finish();
}

criterion_group!(benches, four_point_10m);
criterion_main!(benches);
