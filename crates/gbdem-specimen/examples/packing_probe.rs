//! Development probe: make (or load) a bench packing and time steps.
//! `cargo run --release --example packing_probe -- N [steps]`; caches the packing in /tmp.
use gbdem_specimen::bench::{BenchModel, bench_world};

fn main() {
    let n: usize = std::env::args().nth(1).map(|s| s.parse().unwrap()).unwrap_or(10_000);
    let steps: u64 = std::env::args().nth(2).map(|s| s.parse().unwrap()).unwrap_or(500);
    let model = match std::env::args().nth(3).as_deref() {
        Some("bonded") => BenchModel::Bonded,
        Some("joints") => BenchModel::BondedWithJoints(0.5),
        _ => BenchModel::Linear,
    };
    let path = format!("/tmp/gbdem-probe-{n}-{}.bin", model.name());
    let mut world: gbdem_engine::World = match std::fs::read(&path) {
        Ok(b) => postcard::from_bytes(&b).unwrap(),
        Err(_) => {
            let t = std::time::Instant::now();
            let w = bench_world(n, model, 1).unwrap();
            eprintln!("genesis {:.1} s", t.elapsed().as_secs_f64());
            std::fs::write(&path, postcard::to_stdvec(&w).unwrap()).unwrap();
            w
        }
    };
    world.run(50).unwrap();
    let t = std::time::Instant::now();
    world.run(steps).unwrap();
    let s = t.elapsed().as_secs_f64();
    let c = world.active_contacts();
    println!(
        "particles {} pairs {} contacts {} {:.3} ms/step {:.3e} contact-steps/s rebuilds {}",
        world.particles.len(),
        world.contacts.pairs.len(),
        c,
        s * 1e3 / steps as f64,
        c as f64 * steps as f64 / s,
        world.contacts.rebuilds
    );
}
