//! Criterion benches of the engine's hot stages: the grid and pair build, the force pass, and
//! a full step, on a polydisperse lattice (radius ratio 2) whose neighbours mostly touch.
//! `cargo bench -p gbdem-engine`; the end-to-end figure is `gbdem bench`.

use criterion::{Criterion, criterion_group, criterion_main};
use gbdem_engine::detection::neighbors::ball_pairs;
use gbdem_engine::{Aabb, LinearMaterial, MaterialTable, ParticleSet, StepParams, Vec3, World};

/// n³ particles on a cubic lattice of spacing 1.44 mm with radii 0.48–0.96 mm.
fn lattice(n: usize) -> World {
    let mut p = ParticleSet::new();
    let mut s = 12345u64;
    let mut next = || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    let h = 1.44e-3;
    for ix in 0..n {
        for iy in 0..n {
            for iz in 0..n {
                let x = Vec3::new(ix as f64, iy as f64, iz as f64) * h;
                p.push(x, 0.48e-3 + 0.48e-3 * next(), 2650.0, 0);
            }
        }
    }
    let mats = MaterialTable::new(vec![LinearMaterial::new(1.1e9, 3.0, 0.5)]);
    let params = StepParams {
        skin: 2.4e-5,
        ..StepParams::default()
    };
    let domain = Aabb::new(Vec3::splat(-0.1), Vec3::splat(0.2));
    let mut w = World::new(p, mats, Vec::new(), params, domain, 1);
    w.prepare().unwrap();
    w
}

fn benches(c: &mut Criterion) {
    let mut w = lattice(22); // 10,648 particles
    let mut g = c.benchmark_group("engine-10k");
    g.sample_size(20);
    g.bench_function("grid+pairs", |b| {
        b.iter(|| ball_pairs(&w.particles.pos, &w.particles.radius, w.params.skin).len())
    });
    g.bench_function("force pass", |b| b.iter(|| w.compute_forces()));
    g.bench_function("step", |b| b.iter(|| w.step().unwrap()));
    g.finish();
}

criterion_group!(engine, benches);
criterion_main!(engine);
