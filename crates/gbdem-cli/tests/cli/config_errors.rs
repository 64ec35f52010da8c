//! Bad input gets a clear error naming the file and the key, and exit code 2 — before any
//! output folder is created.

use super::*;

/// Write the mudstone preset with one edit applied by `edit` and return its path.
fn edited_preset(dir: &Path, name: &str, edit: impl Fn(String) -> String) -> PathBuf {
    let out = run(&["preset", "mudstone"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, edit(text)).unwrap();
    path
}

fn expect_rejected(args: &[&str], must_contain: &[&str]) {
    let out = run(args);
    eprintln!("checking {args:?}");
    for s in must_contain {
        assert_rejected(&out, s);
    }
}

#[test]
fn preset_prints_a_valid_material_file() {
    let dir = temp_dir("preset");
    let path = edited_preset(&dir, "m.toml", |t| t);
    let out = run(&["check", path.to_str().unwrap()]);
    assert!(out.status.success(), "{}", stderr(&out));
}

/// An edit of the preset text.
type Edit = Box<dyn Fn(String) -> String>;

#[test]
fn validation_errors_name_the_key() {
    let dir = temp_dir("validation");
    let cases: Vec<(&str, Edit, Vec<&str>)> = vec![
        (
            "fractions.toml",
            Box::new(|t: String| t.replacen("fraction = 0.384", "fraction = 0.5", 1)),
            vec!["fraction", "sum"],
        ),
        (
            "dmin.toml",
            Box::new(|t: String| t.replace("diameter_min_mm = 0.96", "diameter_min_mm = 2.5")),
            vec!["diameter"],
        ),
        (
            "negative.toml",
            Box::new(|t: String| t.replacen("density_kg_m3 = 2650", "density_kg_m3 = -1", 1)),
            vec!["density_kg_m3"],
        ),
        (
            "modulus.toml",
            Box::new(|t: String| t.replacen("pb_emod_gpa = 0.8", "pb_emod_gpa = 0.0", 1)),
            vec!["pb_emod_gpa"],
        ),
        (
            "unknown.toml",
            Box::new(|t: String| t.replace("[particles]", "[particles]\ncolour = 3")),
            vec!["particles.colour"],
        ),
        (
            "type.toml",
            Box::new(|t: String| t.replacen("pb_ten_mpa = 16.0", "pb_ten_mpa = \"sixteen\"", 1)),
            vec!["pb_ten_mpa"],
        ),
        (
            "porosity.toml",
            Box::new(|t: String| t.replace("porosity = 0.35", "porosity = 1.2")),
            vec!["genesis.porosity"],
        ),
        (
            "small.toml",
            Box::new(|t: String| t.replace("diameter_mm = 20.0", "diameter_mm = 3.0")),
            vec!["specimen.quick.diameter_mm"],
        ),
        (
            "speed.toml",
            Box::new(|t: String| t.replace("platen_speed_m_s = 0.05", "platen_speed_m_s = -0.05")),
            vec!["loading.platen_speed_m_s"],
        ),
        (
            "huge_modulus.toml",
            Box::new(|t: String| t.replacen("emod_gpa = 1.1", "emod_gpa = 1e300", 1)),
            vec!["minerals.clay.emod_gpa", "10000"],
        ),
        (
            "skin.toml",
            Box::new(|t: String| t.replace("skin_mm = 0.03", "skin_mm = 1000.0")),
            vec!["engine.skin_mm", "diameter_max_mm"],
        ),
        (
            "gap.toml",
            Box::new(|t: String| t.replace("install_gap_mm = 0.0", "install_gap_mm = 50.0")),
            vec!["genesis.install_gap_mm", "diameter_max_mm"],
        ),
        (
            "stages.toml",
            Box::new(|t: String| t.replace("steps_per_stage = 40", "steps_per_stage = 0")),
            vec!["genesis.steps_per_stage"],
        ),
        (
            "confinements.toml",
            Box::new(|t: String| t.replace("[1.0, 2.0, 4.0]", "[1.0, 2.0, 1.0]")),
            vec!["loading.confinement_mpa[2]", "distinct"],
        ),
        (
            "grain_count.toml",
            Box::new(|t: String| {
                t.replace("sizing = \"crystal-size\"", "sizing = \"count\"\ncount = 2")
            }),
            vec!["grains.count", "4..="],
        ),
        (
            "tiny_particles.toml",
            Box::new(|t: String| {
                t.replace("diameter_min_mm = 0.96", "diameter_min_mm = 0.04")
                    .replace("diameter_max_mm = 1.92", "diameter_max_mm = 0.06")
            }),
            vec!["particles.diameter_min_mm", "20000000"],
        ),
        (
            "curve.toml",
            Box::new(|t: String| t.replace("[lab]", "[lab]\ncurve_csv = \"no-such-curve.csv\"")),
            vec!["lab.curve_csv", "no-such-curve.csv"],
        ),
    ];
    for (name, edit, needles) in cases {
        let path = edited_preset(&dir, name, edit);
        let mut needles = needles;
        needles.push(name);
        expect_rejected(&["check", path.to_str().unwrap()], &needles);
    }
}

#[test]
fn bad_flags_are_rejected_without_creating_the_output_folder() {
    let dir = temp_dir("flags");
    let out = dir.join("never");
    let o = out.to_str().unwrap();
    expect_rejected(
        &[
            "ucs",
            "--quick",
            "--set",
            "loading.platen_speed_m_s=-1",
            "--out",
            o,
        ],
        &["platen_speed_m_s", "--set"],
    );
    expect_rejected(
        &["triaxial", "--quick", "--confinement-mpa=-1", "--out", o],
        &["confinement"],
    );
    expect_rejected(
        &[
            "ucs",
            "--quick",
            "--set",
            "minerals.clay.nonsense=1",
            "--out",
            o,
        ],
        &["minerals.clay.nonsense"],
    );
    expect_rejected(
        &["reproduce", "--threads-per-case", "0", "--out", o],
        &["--threads-per-case"],
    );
    expect_rejected(
        &[
            "triaxial",
            "--quick",
            "--confinement-mpa",
            "inf",
            "--out",
            o,
        ],
        &["--confinement-mpa", "finite"],
    );
    expect_rejected(
        &[
            "triaxial",
            "--quick",
            "--confinement-mpa",
            "1,1",
            "--out",
            o,
        ],
        &["--confinement-mpa", "distinct"],
    );
    // a test on a specimen of the wrong shape is refused before genesis
    let prism = edited_preset(&dir, "prism.toml", |t| {
        t.replace(
            "[specimen.quick]\nshape = \"cylinder\"\ndiameter_mm = 20.0",
            "[specimen.quick]\nshape = \"prism\"\nwidth_mm = 20.0\ndepth_mm = 20.0",
        )
    });
    let prism = prism.to_str().unwrap();
    expect_rejected(
        &["triaxial", "--quick", "--config", prism, "--out", o],
        &["triaxial test needs a cylinder", "prism", "specimen.shape"],
    );
    // crystals far smaller than the particles would need > 10⁷ grain seeds: refused before
    // genesis (20 × 20 × 40 mm box at 0.05 mm crystals: about 2.4·10⁸ seeds)
    let tiny: Vec<String> = ["quartz", "feldspar", "clay", "other"]
        .iter()
        .flat_map(|m| {
            [
                "--set".to_string(),
                format!("minerals.{m}.crystal_size_mm=0.05"),
                "--set".to_string(),
                format!("minerals.{m}.crystal_size_half_range_mm=0"),
            ]
        })
        .collect();
    let mut args = vec!["specimen", "--quick"];
    args.extend(tiny.iter().map(String::as_str));
    args.extend(["--out", o]);
    expect_rejected(&args, &["grain seeds requested", "limit of 10000000"]);
    expect_rejected(
        &["reproduce", "--seeds", "100000", "--out", o],
        &["--seeds"],
    );
    let file = dir.join("a-file");
    std::fs::write(&file, "x").unwrap();
    expect_rejected(
        &["ucs", "--quick", "--out", file.to_str().unwrap()],
        &["expected a folder"],
    );
    expect_rejected(
        &["ucs", "--quick", "--threads", "100000", "--out", o],
        &["--threads"],
    );
    assert!(
        !out.exists(),
        "a rejected run must not leave an output folder"
    );
    // an unknown test is a usage error
    assert_eq!(run(&["frobnicate"]).status.code(), Some(2));
    // an empty confinement list
    assert_eq!(
        run(&["triaxial", "--quick", "--confinement-mpa", "", "--out", o])
            .status
            .code(),
        Some(2)
    );
}

#[test]
fn a_specimen_folder_from_an_incompatible_version_is_rejected() {
    let dir = temp_dir("badspec");
    let spec = dir.join("spec");
    std::fs::create_dir_all(&spec).unwrap();
    // a checkpoint with a future container version
    let mut bytes = b"GBDEMCKP".to_vec();
    bytes.extend_from_slice(&999u32.to_le_bytes());
    bytes.extend_from_slice(&[0u8; 64]);
    std::fs::write(spec.join("specimen.gbdem"), bytes).unwrap();
    let out = dir.join("out");
    expect_rejected(
        &[
            "ucs",
            "--quick",
            "--specimen",
            spec.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
        &["specimen.gbdem", "version"],
    );
    // and a folder without a specimen
    expect_rejected(
        &[
            "ucs",
            "--quick",
            "--specimen",
            dir.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
        &["no specimen"],
    );
}

/// A specimen file whose checksum holds but whose arrays do not fit together (as one written
/// by a build with another data layout would decode) is an input error naming the file and
/// the broken array, before any output folder is made. (Intact specimen files run in
/// `lab_runs.rs`.)
#[test]
fn a_specimen_whose_arrays_do_not_fit_together_is_rejected() {
    let dir = temp_dir("inconsistent-spec");
    let spec = dir.join("spec");
    quick_specimen(&spec);
    let file = spec.join("specimen.gbdem");
    let mut s: gbdem_specimen::Specimen =
        gbdem_output::checkpoint::load(&file, "specimen-v2").unwrap();
    s.world.particles.radius.pop();
    gbdem_output::checkpoint::save(&file, "specimen-v2", "gbdem test", &s).unwrap();
    let out = dir.join("out");
    expect_rejected(
        &[
            "ucs",
            "--quick",
            "--specimen",
            spec.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
        &[
            "specimen.gbdem: the saved state does not fit together",
            "particle array radius has",
            "written by gbdem test",
        ],
    );
    assert!(!out.exists(), "no output folder for a rejected specimen");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn keys_lists_the_material_keys_and_rejects_an_unknown_filter() {
    let out = run(&["keys", "genesis.install_gap_mm"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.starts_with("genesis.install_gap_mm  (number, default 0.0)\n"),
        "{text}"
    );
    assert_eq!(text.lines().count(), 2, "one key, one meaning line: {text}");
    // every key of every section of the Markdown page is also in the plain list
    let all = String::from_utf8(run(&["keys"]).stdout).unwrap();
    let md = String::from_utf8(run(&["keys", "--markdown"]).stdout).unwrap();
    let rows = md.lines().filter(|l| l.starts_with("| `")).count();
    let keys = all.lines().filter(|l| !l.starts_with(' ')).count();
    assert_eq!(rows, keys);
    assert!(keys > 80, "{keys} keys");
    expect_rejected(&["keys", "no_such_key"], &["no_such_key", "gbdem keys"]);
}
