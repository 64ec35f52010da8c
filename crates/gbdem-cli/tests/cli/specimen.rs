//! Specimen genesis through the binary: the quick preset lands within tolerance, and the
//! specimen is bitwise reproducible for 1 and 2 threads.

use super::*;

fn make(dir: &Path, name: &str, extra: &[&str]) -> PathBuf {
    let out = dir.join(name);
    let mut args = vec![
        "specimen",
        "--quick",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let o = run(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    out
}

#[test]
fn quick_specimen_lands_within_tolerance_and_is_thread_independent() {
    let dir = temp_dir("specimen");
    let a = make(&dir, "t1", &["--threads", "1"]);
    let b = make(&dir, "t2", &["--threads", "2"]);
    let c = make(&dir, "seed2", &["--seed", "2"]);
    let s = json(&a.join("summary.json"));
    let n = s["particles"].as_u64().unwrap();
    assert!((4000..=5000).contains(&n), "about 4,500 particles, got {n}");
    let porosity = s["porosity"].as_f64().unwrap();
    assert!((0.33..=0.43).contains(&porosity), "porosity {porosity}");
    let z = s["coordination_number"].as_f64().unwrap();
    assert!((4.0..=7.0).contains(&z), "coordination {z}");
    let targets = [
        ("quartz", 0.384),
        ("feldspar", 0.165),
        ("clay", 0.419),
        ("other", 0.032),
    ];
    for (m, f) in targets {
        let got = s["mineral_fractions"][m].as_f64().unwrap();
        assert!((got - f).abs() <= 0.02, "{m}: {got} vs {f}");
        let other = json(&c.join("summary.json"))["mineral_fractions"][m]
            .as_f64()
            .unwrap();
        assert!((other - f).abs() <= 0.02, "seed 2, {m}: {other} vs {f}");
    }
    assert!(s["smooth_joints"].as_u64().unwrap() > 0 && s["parallel_bonds"].as_u64().unwrap() > 0);
    // same seed, 1 and 2 threads: bitwise the same specimen
    let fa = std::fs::read(a.join("specimen.gbdem")).unwrap();
    let fb = std::fs::read(b.join("specimen.gbdem")).unwrap();
    assert!(fa == fb, "specimen differs between 1 and 2 threads");
    // another seed: another specimen
    let fc = std::fs::read(c.join("specimen.gbdem")).unwrap();
    assert!(fa != fc);
    for f in ["specimen.vtu", "specimen.png", "material.toml"] {
        assert!(a.join(f).exists(), "{f} missing");
    }
}
