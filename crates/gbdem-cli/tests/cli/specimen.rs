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
    assert_eq!(s["tessellation"], "laguerre");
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

/// A material file in `dir` that cuts the quick specimen with the 4 × 4 × 8 box grid of
/// `tests/data/box-grid-4x4x8.tess` (5 mm cells, shifted onto the 20 × 40 mm cylinder),
/// with `extra` lines added to `[grains]`.
fn tess_material(dir: &Path, extra: &str) -> PathBuf {
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/box-grid-4x4x8.tess");
    std::fs::copy(&data, dir.join("grid.tess")).unwrap();
    let preset = String::from_utf8(run(&["preset", "mudstone"]).stdout).unwrap();
    let grains = format!(
        "tessellation = \"file\"\ntessellation_file = \"grid.tess\"\n\
         tessellation_scale_mm = 5.0\ntessellation_offset_mm = [-10.0, -10.0, 0.0]\n{extra}"
    );
    let text = preset.replacen("tessellation = \"laguerre\"\n", &grains, 1);
    assert_ne!(
        text, preset,
        "the preset's [grains] has tessellation = \"laguerre\""
    );
    let path = dir.join("rock.toml");
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn a_neper_tessellation_file_cuts_the_grains() {
    let dir = temp_dir("neper");
    // cells in groups 1, 2, 3 in turn → clay, quartz, feldspar
    let material = tess_material(
        &dir,
        "group_minerals = [\"clay\", \"quartz\", \"feldspar\"]\n",
    );
    let out = make(&dir, "grid", &["--config", material.to_str().unwrap()]);
    let s = json(&out.join("summary.json"));
    // every 5 mm box that the cylinder (r = 10 mm) reaches holds particles: the 4 corner
    // columns of a 4 × 4 grid are cut by the circle but still hold centres
    assert_eq!(s["grains"].as_u64(), Some(128), "{s}");
    assert_eq!(s["tessellation"], "file");
    assert_eq!(s["tessellation_cells"].as_u64(), Some(128));
    assert!(
        s["tessellation_file"]
            .as_str()
            .unwrap()
            .ends_with("grid.tess")
    );
    let g = &s["grains_per_mineral"];
    assert_eq!(g["clay"].as_u64(), Some(43));
    assert_eq!(g["quartz"].as_u64(), Some(43));
    assert_eq!(g["feldspar"].as_u64(), Some(42));
    assert_eq!(g["other"].as_u64(), Some(0));
    assert!(s["smooth_joints"].as_u64().unwrap() > 0);

    // without a group map the minerals follow the volume fractions
    let material = tess_material(&dir, "");
    let out = make(&dir, "fractions", &["--config", material.to_str().unwrap()]);
    let s = json(&out.join("summary.json"));
    for (m, f) in [("quartz", 0.384), ("feldspar", 0.165), ("clay", 0.419)] {
        let got = s["mineral_fractions"][m].as_f64().unwrap();
        assert!((got - f).abs() < 0.02, "{m}: {got} vs {f}");
    }

    // `gbdem check` says which specimens the file covers (the 20 × 20 × 40 mm grid: the
    // quick ones only)
    let o = run(&["check", material.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(
        text.contains("128 cells; covers: specimen no, quick specimen yes, Brazilian disc no, quick Brazilian disc yes"),
        "{text}"
    );

    // a tessellation that does not cover the specimen: exit 2 before any genesis, both
    // boxes named, no folder
    let material = tess_material(&dir, "");
    let text = std::fs::read_to_string(&material)
        .unwrap()
        .replace("[-10.0, -10.0, 0.0]", "[0.0, 0.0, 0.0]");
    std::fs::write(&material, text).unwrap();
    let o = run(&[
        "specimen",
        "--quick",
        "--quiet",
        "--config",
        material.to_str().unwrap(),
        "--out",
        dir.join("outside").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("does not cover the specimen"),
        "{}",
        stderr(&o)
    );
    assert!(stderr(&o).contains("grid.tess"), "{}", stderr(&o));
    assert!(!dir.join("outside").exists());
}
