//! Criterion benches of the force pass and the step per contact model, on the packings of
//! `gbdem bench` (a converged 10k-particle random packing in a cube): unbonded linear
//! contacts, every contact a parallel bond, the grain-based mix (85 % smooth joints, the rest
//! parallel bonds) and bonded flat joints with 1 × 3 elements.
//! `cargo bench -p gbdem-specimen --bench kernels`; the end-to-end figure is `gbdem bench`.

use criterion::{Criterion, criterion_group, criterion_main};
use gbdem_specimen::bench::{BenchModel, bench_world};

fn benches(c: &mut Criterion) {
    let models = [
        BenchModel::Linear,
        BenchModel::Bonded,
        BenchModel::BondedWithJoints(0.85),
        BenchModel::FlatJoints(1, 3),
    ];
    let mut g = c.benchmark_group("kernels-10k");
    g.sample_size(20);
    for model in models {
        let mut w = bench_world(10_000, model, 1).expect("the bench packing");
        w.prepare().expect("the bench world prepares");
        let name = model.name();
        g.bench_function(format!("{name}: force pass"), |b| {
            b.iter(|| w.compute_forces())
        });
        g.bench_function(format!("{name}: step"), |b| b.iter(|| w.step().unwrap()));
    }
    g.finish();
}

criterion_group!(kernels, benches);
criterion_main!(kernels);
