//! Development probe: make (or load) a bench packing and time steps.
//! `cargo run --release --example packing_probe -- N [steps]`; caches the packing in /tmp.
use gbdem_specimen::bench::{BenchModel, bench_world};

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .map(|s| s.parse().unwrap())
        .unwrap_or(10_000);
    let steps: u64 = std::env::args()
        .nth(2)
        .map(|s| s.parse().unwrap())
        .unwrap_or(500);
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
    if let Some(skin) = std::env::var("SKIN")
        .ok()
        .and_then(|s| s.parse::<f64>().ok())
    {
        world.params.skin = skin;
        world.invalidate();
    }
    {
        let c = &world.contacts.pairs;
        let mut d: Vec<u32> = (0..c.len()).map(|k| c.j[k] - c.i[k]).collect();
        d.sort_unstable();
        let n = d.len();
        eprintln!(
            "|j-i| median {} p90 {} p99 {} max {}",
            d[n / 2],
            d[n * 9 / 10],
            d[n * 99 / 100],
            d[n - 1]
        );
    }
    let pool = rayon::ThreadPoolBuilder::new().build().unwrap();
    let s = pool.install(|| {
        world.run(50).unwrap();
        world.timings = Default::default();
        let t = std::time::Instant::now();
        world.run(steps).unwrap();
        t.elapsed().as_secs_f64()
    });
    let c = world.active_contacts();
    println!(
        "particles {} pairs {} wall pairs {} contacts {} {:.3} ms/step {:.3e} contact-steps/s rebuilds {}",
        world.particles.len(),
        world.contacts.pairs.len(),
        world.contacts.walls.len(),
        c,
        s * 1e3 / steps as f64,
        c as f64 * steps as f64 / s,
        world.contacts.rebuilds
    );
    for (name, sec) in world.timings.entries() {
        println!("  {name:10} {:.3} ms/step", sec * 1e3 / steps as f64);
    }
}
