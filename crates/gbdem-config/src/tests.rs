//! Tests of the material-file layer: the preset, validation messages, overrides, `--quick` and
//! the round trip through `to_toml_string`.

use std::path::Path;

use gbdem_engine::LinearMaterial;
use gbdem_specimen::Vessel;
use gbdem_specimen::gbm::{BoundaryModel, Scatter};
use gbdem_specimen::grains::GrainSizing;
use toml::{Table, Value};

use super::*;
use gbdem_output::plot::Rgb;
use gbdem_output::testutil::TempDir;

const FILE: &str = "mudstone.toml";

fn table() -> Table {
    parse_table(preset("mudstone").unwrap(), Path::new(FILE)).unwrap()
}

/// The preset with `overrides` applied, read as `mudstone.toml`.
fn with(overrides: &[&str]) -> Result<MaterialFile, ConfigError> {
    MaterialFile::from_str_with_overrides(preset("mudstone").unwrap(), FILE, overrides)
}

/// The error of the preset with `overrides`; checks that it names the file and `key`.
fn error(overrides: &[&str], key: &str) -> ConfigError {
    let e = with(overrides).expect_err("expected a validation error");
    assert_eq!(e.file, Path::new(FILE), "{e}");
    assert_eq!(e.key, key, "{e}");
    let shown = e.to_string();
    assert!(shown.starts_with(&format!("{FILE}: {key}: ")), "{shown}");
    e
}

fn sub<'a>(t: &'a mut Table, path: &[&str]) -> &'a mut Table {
    let mut t = t;
    for p in path {
        t = t.get_mut(*p).unwrap().as_table_mut().unwrap();
    }
    t
}

fn mineral<'a>(r: &'a ResolvedConfig, name: &str) -> &'a gbdem_specimen::gbm::MineralModel {
    r.gbm.minerals.iter().find(|m| m.name == name).unwrap()
}

// ---------------------------------------------------------------- the preset

#[test]
fn preset_parses_validates_and_converts() {
    let f = MaterialFile::preset("mudstone").unwrap();
    assert_eq!(f.origin, Path::new("<preset mudstone>"));
    let r = f.resolve().unwrap();
    assert_eq!(r.name, "mudstone");
    assert!(!r.quick);
    assert_eq!(r.mineral_names(), ["quartz", "feldspar", "clay", "other"]);
    assert_eq!(
        r.vessel,
        Vessel::Cylinder {
            diameter: 50.0 * 1e-3,
            height: 100.0 * 1e-3
        }
    );

    let q = mineral(&r, "quartz");
    assert_eq!(q.bond.ten, 16e6);
    assert_eq!(q.bond.coh, 11e6);
    assert_eq!(q.bond.fa_deg, 23.0);
    assert_eq!(q.bond.rmul, 1.0);
    assert_eq!(q.bond.mcf, 1.0);
    assert_eq!(q.density, 2650.0);
    assert_eq!(q.fraction, 0.384);
    assert_eq!(q.crystal_size, 1.896 * 1e-3);
    assert_eq!(q.crystal_size_half_range, 1e-3);
    assert_eq!(q.linear.kratio, 5.7);
    assert_eq!(q.linear.fric, 23f64.to_radians().tan());
    assert!((q.linear.emod - 0.8e9).abs() < 1e-3);
    assert_eq!(mineral(&r, "clay").bond.ten, 7e6);
    assert_eq!(mineral(&r, "other").bond.coh, 4e6);

    let i = &r.gbm.interface;
    assert_eq!(i.boundary, BoundaryModel::SmoothJoint);
    assert_eq!(i.joint_fric, 33f64.to_radians().tan());
    assert_eq!(i.linear.fric, 33f64.to_radians().tan());
    assert_eq!(i.bond.ten, 3.8e6);
    assert_eq!(i.bond.coh, 3.5e6);
    assert_eq!(i.bond.emod, 1.5e9);
    assert_eq!(i.linear.emod, 1.5e9);
    assert_eq!(i.bond.kratio, 3.0);
    assert_eq!(i.joint_dilation_deg, 0.0);
    assert_eq!(r.gbm.scatter, Scatter::None);
    assert_eq!(r.gbm.grains.sizing, GrainSizing::CrystalSize);
    assert_eq!(r.gbm.install_gap, 0.0);

    assert_eq!(r.platen, LinearMaterial::new(1.5e9, 1.0, 0.0));
    assert_eq!(r.packing.diameter_min, 0.96 * 1e-3);
    assert_eq!(r.packing.diameter_max, 1.92 * 1e-3);
    assert_eq!(r.packing.genesis.isotropic_stress_mpa.pa(), 0.1 * 1e6);
    assert_eq!(r.packing.wall_emod, 1.5e9);
    let w = [0.384, 0.165, 0.419, 0.032];
    let emod = [0.8e9, 0.9e9, 1.1e9, 1.3e9];
    let mean: f64 = w.iter().zip(emod).map(|(w, e)| w * e).sum::<f64>() / w.iter().sum::<f64>();
    assert!((r.packing.contact_emod - mean).abs() < 1.0);
    let rho: f64 = w
        .iter()
        .zip([2650.0, 2600.0, 2850.0, 2850.0])
        .map(|(w, d)| w * d)
        .sum::<f64>();
    assert!((r.packing.density - rho).abs() < 1e-9);

    assert_eq!((r.engine.damping, r.engine.timestep_safety), (0.7, 0.8));
    assert_eq!(r.engine.skin_mm.m(), 0.03 * 1e-3);
    assert_eq!(r.loading.platen_speed(), 0.05);
    assert_eq!(r.loading.confinements_mpa(), [1.0, 2.0, 4.0]);
    assert_eq!(r.loading.history_interval_steps, 200);
    assert_eq!(r.loading.relax_steps, 2000);
    assert_eq!(r.seed, 1);

    assert_eq!(r.targets.ucs_mpa.map(|v| v.value()), Some(10.14));
    assert_eq!(
        r.targets.tensile_strength_mpa.map(|v| v.value()),
        Some(0.29)
    );
    assert_eq!(r.targets.young_gpa.map(|v| v.value()), Some(2.56));
    assert_eq!(r.targets.poisson, Some(0.271));
    assert_eq!(r.targets.friction_angle_deg.map(|v| v.value()), Some(25.0));
    assert_eq!(r.lab_curve, None);
    let paper = r.paper.as_ref().unwrap();
    assert_eq!(paper.ucs_mpa.map(|v| v.value()), Some(9.91));
    assert_eq!(paper.cohesion_mpa.map(|v| v.value()), Some(1.42));
    assert_eq!(paper.friction_angle_deg.map(|v| v.value()), Some(23.0));
    assert_eq!(
        r.mineral_colors,
        [Rgb::RED, Rgb::PURPLE, Rgb::YELLOW, Rgb::BLACK]
    );
}

#[test]
fn preset_lookup() {
    assert!(preset("mudstone").unwrap().contains("[minerals.quartz]"));
    assert!(preset("granite").is_none());
    assert_eq!(preset_names(), ["mudstone", "mudstone-lab"]);
    let e = MaterialFile::preset("granite").unwrap_err();
    assert_eq!(
        e.to_string(),
        "<preset granite>: no built-in preset named \"granite\" (available: mudstone, mudstone-lab)"
    );
}

/// The calibrated preset changes contact micro-parameters and model choices only: the
/// specimens, particle sizes, mineral fractions, crystal sizes, densities, the genesis (so the
/// packing is the same), the loading and the lab targets are the paper's.
#[test]
fn the_calibrated_preset_keeps_the_papers_geometry() {
    let paper = MaterialFile::preset("mudstone").unwrap().resolve().unwrap();
    let lab = MaterialFile::preset("mudstone-lab")
        .unwrap()
        .resolve()
        .unwrap();
    assert_eq!(lab.name, "mudstone-lab");
    assert_eq!(
        (
            lab.vessel,
            lab.quick_vessel,
            lab.brazilian_disc,
            lab.quick_brazilian_disc
        ),
        (
            paper.vessel,
            paper.quick_vessel,
            paper.brazilian_disc,
            paper.quick_brazilian_disc
        )
    );
    // mudstone-lab pins the genesis contact modulus and ratio (`gbdem calibrate` scales the
    // minerals' moduli) at the values that mudstone's mineral means give: the same packing
    let pinned = |mut p: gbdem_specimen::PackingParams| {
        assert!(p.contact_emod > 0.0 && p.contact_kratio > 0.0);
        p.genesis.contact_emod_gpa = None;
        p.genesis.contact_kratio = None;
        p
    };
    assert_eq!(pinned(lab.packing.clone()), pinned(paper.packing.clone()));
    assert_eq!(lab.loading, paper.loading);
    assert_eq!(lab.targets, paper.targets);
    assert_eq!(lab.seed, paper.seed);
    assert_eq!(lab.gbm.minerals.len(), paper.gbm.minerals.len());
    for (l, p) in lab.gbm.minerals.iter().zip(&paper.gbm.minerals) {
        assert_eq!(l.name, p.name);
        assert_eq!(l.fraction, p.fraction);
        assert_eq!(l.crystal_size, p.crystal_size);
        assert_eq!(l.crystal_size_half_range, p.crystal_size_half_range);
        assert_eq!(l.crystal_size_spread, p.crystal_size_spread);
        assert_eq!(l.density, p.density);
    }
    // the model choice it was calibrated with: PFC's default joint plane, dip 0
    assert_eq!(
        lab.gbm.interface.joint_normal,
        gbdem_specimen::gbm::JointNormal::Global(gbdem_engine::Vec3::new(0.0, 0.0, 1.0))
    );
}

#[test]
fn preset_comments_every_ambiguity() {
    let text = preset("mudstone").unwrap();
    for n in 1..=7 {
        assert!(
            text.contains(&format!("§15-{n}")),
            "ambiguity {n} is not commented"
        );
    }
}

#[test]
fn quick_is_the_small_cylinder() {
    let r = MaterialFile::preset("mudstone").unwrap().resolve().unwrap();
    let q = r.quick();
    assert!(q.quick);
    assert_eq!(
        q.vessel,
        Vessel::Cylinder {
            diameter: 20.0 * 1e-3,
            height: 40.0 * 1e-3
        }
    );
    assert_eq!(
        q.brazilian_disc,
        Vessel::Disc {
            diameter: 20.0 * 1e-3,
            thickness: 10.0 * 1e-3
        }
    );
    assert_eq!(
        r.brazilian_disc,
        Vessel::Disc {
            diameter: 50.0 * 1e-3,
            thickness: 25.0 * 1e-3
        }
    );
    // the model is unchanged
    assert_eq!(q.gbm, r.gbm);
    assert_eq!(q.packing, r.packing);
    assert_eq!(q.quick(), q);
    assert_eq!(r.select(false), r);
}

#[test]
fn quick_defaults_without_the_table() {
    let mut t = table();
    sub(&mut t, &["specimen"]).remove("quick");
    sub(&mut t, &["specimen"]).remove("brazilian");
    let r = MaterialFile::from_table(t, FILE)
        .unwrap()
        .resolve_with(true)
        .unwrap();
    assert_eq!(
        r.vessel,
        Vessel::Cylinder {
            diameter: 20.0 * 1e-3,
            height: 40.0 * 1e-3
        }
    );
    assert_eq!(
        r.brazilian_disc,
        Vessel::Disc {
            diameter: 20.0 * 1e-3,
            thickness: 10.0 * 1e-3
        }
    );
}

#[test]
fn minimal_file_gets_the_defaults() {
    let text = r#"
        name = "tiny"
        [specimen]
        shape = "prism"
        width_mm = 10
        depth_mm = 12
        height_mm = 20
        [particles]
        diameter_min_mm = 1
        diameter_max_mm = 2
        [minerals.zeta]
        fraction = 0.25
        crystal_size_mm = 3
        crystal_size_half_range_mm = 0
        density_kg_m3 = 2000
        emod_gpa = 1
        kratio = 2
        pb_emod_gpa = 1
        pb_kratio = 2
        pb_ten_mpa = 5
        pb_coh_mpa = 5
        pb_fa_deg = 30
        [minerals.alpha]
        fraction = 0.75
        crystal_size_mm = 3
        crystal_size_half_range_mm = 0
        density_kg_m3 = 3000
        emod_gpa = 2
        kratio = 2
        fric = 0.1
        pb_emod_gpa = 1
        pb_kratio = 2
        pb_ten_mpa = 5
        pb_coh_mpa = 5
        pb_fa_deg = 30
        [interface]
        emod_gpa = 1
        pb_emod_gpa = 1
        kratio = 2
        pb_kratio = 2
        ten_mpa = 1
        coh_mpa = 1
        fa_deg = 20
    "#;
    let r = MaterialFile::from_str(text, "dir/tiny.toml")
        .unwrap()
        .resolve()
        .unwrap();
    // file order, not alphabetical order
    assert_eq!(r.mineral_names(), ["zeta", "alpha"]);
    assert_eq!(
        r.vessel,
        Vessel::Prism {
            width: 10.0 * 1e-3,
            depth: 12.0 * 1e-3,
            height: 20.0 * 1e-3
        }
    );
    assert_eq!(
        r.quick_vessel,
        Vessel::Cylinder {
            diameter: 20.0 * 1e-3,
            height: 40.0 * 1e-3
        }
    );
    assert_eq!(r.packing.genesis.porosity, 0.35);
    assert_eq!(r.packing.genesis.expansion_stages, 30);
    assert_eq!(r.packing.density, 0.25 * 2000.0 + 0.75 * 3000.0);
    assert_eq!(r.packing.contact_emod, 0.25 * 1e9 + 0.75 * 2e9);
    assert_eq!(r.gbm.minerals[0].linear.fric, 30f64.to_radians().tan());
    assert_eq!(r.gbm.minerals[1].linear.fric, 0.1);
    assert_eq!(r.gbm.interface.joint_fric, 20f64.to_radians().tan());
    assert_eq!(r.gbm.interface.bond.rmul, 1.0);
    assert_eq!(r.platen, LinearMaterial::new(1.5e9, 1.0, 0.0));
    assert_eq!(r.loading.confinements_mpa(), [1.0, 2.0, 4.0]);
    assert_eq!(r.mineral_colors, [Rgb::palette(0), Rgb::palette(1)]);
    assert_eq!(r.paper, None);
    assert_eq!(r.targets, LabValues::default());
}

// ---------------------------------------------------------------- type and key errors

#[test]
fn wrong_type_names_the_key_and_file() {
    let e = error(
        &["minerals.clay.pb_ten_mpa=\"seven\""],
        "minerals.clay.pb_ten_mpa",
    );
    assert_eq!(
        e.to_string(),
        "mudstone.toml: minerals.clay.pb_ten_mpa: expected a number, found a string (from --set minerals.clay.pb_ten_mpa=\"seven\")"
    );
    // the same through a file on disk, with no override
    let dir = TempDir::new();
    let path = dir.path().join(FILE);
    let text = preset("mudstone")
        .unwrap()
        .replace("pb_ten_mpa = 7.0", "pb_ten_mpa = \"7\"");
    std::fs::write(&path, text).unwrap();
    let e = MaterialFile::load(&path).unwrap_err();
    assert_eq!(
        e.to_string(),
        format!(
            "{}: minerals.clay.pb_ten_mpa: expected a number, found a string",
            path.display()
        )
    );
}

#[test]
fn other_wrong_types() {
    let e = error(&["genesis.seed=1.5"], "genesis.seed");
    assert!(
        e.message
            .contains("expected a whole number ≥ 0, found the number 1.5"),
        "{e}"
    );
    let e = error(&["genesis.seed=-3"], "genesis.seed");
    assert!(
        e.message
            .contains("expected a whole number ≥ 0, found the whole number -3"),
        "{e}"
    );
    let e = error(&["scatter.stiffness=1"], "scatter.stiffness");
    assert!(e.message.contains("expected true or false"), "{e}");
    let e = error(
        &["particles.diameter_max_mm=true"],
        "particles.diameter_max_mm",
    );
    assert!(
        e.message
            .contains("expected a number, found the boolean true"),
        "{e}"
    );
    let e = error(&["loading.confinement_mpa=3"], "loading.confinement_mpa");
    assert!(e.message.contains("expected an array"), "{e}");
    let e = error(
        &["loading.confinement_mpa=[1, \"x\"]"],
        "loading.confinement_mpa[1]",
    );
    assert!(
        e.message.contains("expected a number, found a string"),
        "{e}"
    );
    let e = error(&["name=3"], "name");
    assert!(e.message.contains("expected a string"), "{e}");
    let e = error(&["interface=3"], "interface");
    assert!(e.message.contains("expected a table"), "{e}");
}

#[test]
fn unknown_variant_lists_the_choices() {
    let e = error(&["specimen.shape=sphere"], "specimen.shape");
    assert!(
        e.message
            .starts_with("expected one of \"cylinder\", \"prism\", \"disc\", found \"sphere\""),
        "{e}"
    );
    let e = error(&["grains.boundary=glue"], "grains.boundary");
    assert!(
        e.message.contains("\"smooth-joint\", \"parallel-bond\""),
        "{e}"
    );
}

#[test]
fn unknown_key_is_rejected_with_its_path() {
    let e = error(&["minerals.clay.pb_ten_mp=3"], "minerals.clay.pb_ten_mp");
    assert!(
        e.message
            .starts_with("unknown key (did you mean `pb_ten_mpa`?)"),
        "{e}"
    );
    assert!(
        e.message.contains("(from --set minerals.clay.pb_ten_mp=3)"),
        "{e}"
    );
    let e = error(&["genesis.porocity=0.4"], "genesis.porocity");
    assert!(e.message.contains("did you mean `porosity`"), "{e}");
    let e = error(&["specimen.quick.colour=1"], "specimen.quick.colour");
    assert!(e.message.contains("unknown key"), "{e}");
}

#[test]
fn unknown_section_is_rejected() {
    let e = error(&["materials.x=1"], "materials");
    assert!(e.message.contains("unknown key"), "{e}");
    assert!(e.message.contains("minerals"), "{e}");
    let mut t = table();
    t.insert("extra".into(), Value::Table(Table::new()));
    let e = MaterialFile::from_table(t, FILE).unwrap_err();
    assert_eq!(e.key, "extra");
}

#[test]
fn missing_key_is_named() {
    let mut t = table();
    sub(&mut t, &["particles"]).remove("diameter_min_mm");
    let e = MaterialFile::from_table(t, FILE).unwrap_err();
    assert_eq!(
        e.to_string(),
        "mudstone.toml: particles.diameter_min_mm: missing: this key is required"
    );
    let mut t = table();
    sub(&mut t, &["minerals", "feldspar"]).remove("pb_coh_mpa");
    let e = MaterialFile::from_table(t, FILE).unwrap_err();
    assert_eq!(e.key, "minerals.feldspar.pb_coh_mpa");
    let mut t = table();
    t.remove("interface");
    assert_eq!(
        MaterialFile::from_table(t, FILE).unwrap_err().key,
        "interface"
    );
}

#[test]
fn syntax_error_names_the_line() {
    let text = "name = \"x\"\n[specimen\nshape = 1\n";
    let e = MaterialFile::from_str(text, FILE).unwrap_err();
    assert_eq!(e.key, "");
    assert!(
        e.to_string()
            .starts_with("mudstone.toml: TOML syntax error at line 2"),
        "{e}"
    );
}

#[test]
fn unreadable_file_is_named() {
    let dir = TempDir::new();
    let path = dir.path().join("missing.toml");
    let e = MaterialFile::load(&path).unwrap_err();
    assert_eq!(e.file, path);
    assert!(
        e.to_string().contains("cannot read the material file"),
        "{e}"
    );
}

// ---------------------------------------------------------------- range checks

#[test]
fn fractions_must_sum_to_one() {
    let mut t = table();
    sub(&mut t, &["minerals", "clay"]).insert("fraction".into(), Value::Float(0.5));
    let e = MaterialFile::from_table(t, FILE).unwrap_err();
    assert_eq!(e.key, "minerals");
    assert!(e.message.contains("they sum to 1.0810"), "{e}");
    assert!(
        e.to_string()
            .starts_with("mudstone.toml: minerals: the mineral fractions must sum to 1"),
        "{e}"
    );
    // within the tolerance is fine
    let mut t = table();
    sub(&mut t, &["minerals", "clay"]).insert("fraction".into(), Value::Float(0.4195));
    MaterialFile::from_table(t, FILE).unwrap();
}

#[test]
fn non_positive_values_are_rejected() {
    for key in [
        "minerals.quartz.crystal_size_mm",
        "minerals.quartz.density_kg_m3",
        "minerals.feldspar.emod_gpa",
        "minerals.feldspar.kratio",
        "minerals.clay.pb_emod_gpa",
        "minerals.clay.pb_kratio",
        "minerals.other.pb_rmul",
        "interface.emod_gpa",
        "interface.pb_emod_gpa",
        "interface.kratio",
        "interface.pb_kratio",
        "particles.diameter_min_mm",
        "specimen.diameter_mm",
        "specimen.brazilian.thickness_mm",
        "platens.emod_gpa",
        "platens.kratio",
        "engine.skin_mm",
        "lab.ucs_mpa",
        "paper.young_gpa",
    ] {
        for v in ["0", "-1"] {
            let e = error(&[&format!("{key}={v}")], key);
            assert!(
                e.message.contains("expected a number > 0"),
                "{key}={v}: {e}"
            );
        }
    }
    let e = error(
        &["minerals.quartz.crystal_size_half_range_mm=-0.5"],
        "minerals.quartz.crystal_size_half_range_mm",
    );
    assert!(e.message.contains("expected a number ≥ 0, got -0.5"), "{e}");
    error(
        &["minerals.quartz.pb_ten_mpa=nan"],
        "minerals.quartz.pb_ten_mpa",
    );
    error(&["interface.ten_mpa=inf"], "interface.ten_mpa");
    // a value whose key names a unit is capped, so that it stays finite in SI
    let e = error(&["minerals.clay.emod_gpa=1e300"], "minerals.clay.emod_gpa");
    assert!(e.message.contains("expected a number ≤ 10000"), "{e}");
    error(&["interface.ten_mpa=2e6"], "interface.ten_mpa");
    error(
        &["loading.platen_speed_m_s=1e4"],
        "loading.platen_speed_m_s",
    );
    error(&["minerals.clay.fric=-0.1"], "minerals.clay.fric");
    error(&["minerals.clay.pb_fa_deg=90"], "minerals.clay.pb_fa_deg");
    error(&["lab.poisson=0.5"], "lab.poisson");
}

#[test]
fn min_diameter_above_max_is_rejected() {
    let e = error(
        &["particles.diameter_min_mm=2.0"],
        "particles.diameter_max_mm",
    );
    assert!(e.message.contains("≥ particles.diameter_min_mm = 2"), "{e}");
    with(&["particles.diameter_min_mm=1.92"]).unwrap();
}

#[test]
fn porosity_must_lie_in_the_open_unit_interval() {
    for v in ["0", "1", "1.5", "-0.1"] {
        let e = error(&[&format!("genesis.porosity={v}")], "genesis.porosity");
        assert!(e.message.contains("expected a number in (0, 1)"), "{e}");
    }
}

#[test]
fn vessel_too_small_is_rejected() {
    let e = error(&["specimen.diameter_mm=5"], "specimen.diameter_mm");
    assert!(e.message.contains("too small for the particles"), "{e}");
    assert!(
        e.message
            .contains("3 × particles.diameter_max_mm = 5.76 mm"),
        "{e}"
    );
    error(&["specimen.quick.height_mm=4"], "specimen.quick.height_mm");
    error(
        &["specimen.brazilian.quick_thickness_mm=5"],
        "specimen.brazilian.quick_thickness_mm",
    );
    // larger particles make the quick specimen too small
    error(
        &["particles.diameter_max_mm=7"],
        "specimen.quick.diameter_mm",
    );
    with(&["specimen.diameter_mm=5.77"]).unwrap();
    error(&["specimen.diameter_mm=5.75"], "specimen.diameter_mm");
}

#[test]
fn shape_dimensions_are_checked() {
    let e = error(&["specimen.shape=prism"], "specimen.diameter_mm");
    assert!(
        e.message.contains("not a dimension of shape \"prism\""),
        "{e}"
    );
    let mut t = table();
    let s = sub(&mut t, &["specimen"]);
    s.insert("shape".into(), Value::String("prism".into()));
    s.remove("diameter_mm");
    let e = MaterialFile::from_table(t, FILE).unwrap_err();
    assert_eq!(e.key, "specimen.width_mm");
    assert!(
        e.message
            .contains("missing: shape \"prism\" needs width_mm, depth_mm, height_mm"),
        "{e}"
    );
    let f =
        with(&["specimen.quick={shape = \"disc\", diameter_mm = 30, thickness_mm = 15}"]).unwrap();
    assert_eq!(
        f.resolve().unwrap().quick().vessel,
        Vessel::Disc {
            diameter: 30.0 * 1e-3,
            thickness: 15.0 * 1e-3
        }
    );
}

#[test]
fn loading_checks() {
    for v in ["0", "-0.05"] {
        let e = error(
            &[&format!("loading.platen_speed_m_s={v}")],
            "loading.platen_speed_m_s",
        );
        assert!(e.message.contains("expected a number > 0"), "{e}");
    }
    for v in ["0", "1", "1.2"] {
        let e = error(
            &[&format!("loading.post_peak_fraction={v}")],
            "loading.post_peak_fraction",
        );
        assert!(e.message.contains("expected a number in (0, 1)"), "{e}");
    }
    let e = error(&["loading.confinement_mpa=[]"], "loading.confinement_mpa");
    assert!(e.message.contains("at least one"), "{e}");
    let e = error(
        &["loading.confinement_mpa=[1, -2]"],
        "loading.confinement_mpa[1]",
    );
    assert!(e.message.contains("expected a number ≥ 0, got -2"), "{e}");
    with(&["loading.confinement_mpa=[0]"]).unwrap();
    error(
        &["loading.history_interval_steps=0"],
        "loading.history_interval_steps",
    );
    error(&["loading.servo_alpha=0"], "loading.servo_alpha");
    error(
        &["loading.triaxial_plateau_strain=-0.01"],
        "loading.triaxial_plateau_strain",
    );
    with(&["loading.triaxial_plateau_strain=0"]).unwrap();
    error(
        &["loading.triaxial_plateau_rise=0"],
        "loading.triaxial_plateau_rise",
    );
}

#[test]
fn readings_of_the_open_points_are_checked() {
    error(&["interface.joint_dip_deg=91"], "interface.joint_dip_deg");
    error(
        &["interface.joint_dip_direction_deg=360"],
        "interface.joint_dip_direction_deg",
    );
    let r = with(&[
        "interface.joint_normal=\"global\"",
        "interface.joint_dip_deg=90",
    ])
    .unwrap()
    .resolve()
    .unwrap();
    assert_eq!(
        r.gbm.interface.joint_normal,
        gbdem_specimen::gbm::JointNormal::from_dip(std::f64::consts::FRAC_PI_2, 0.0)
    );
    error(
        &["genesis.install_gap_ratio=1.5"],
        "genesis.install_gap_ratio",
    );
    let e = error(
        &[
            "genesis.install_gap_ratio=0.1",
            "genesis.install_gap_mm=0.1",
        ],
        "genesis.install_gap_ratio",
    );
    assert!(e.message.contains("not both"), "{e}");
    let r = with(&["grains.crystal_size_spread=\"std\""])
        .unwrap()
        .resolve()
        .unwrap();
    assert!(
        r.gbm
            .minerals
            .iter()
            .all(|m| m.crystal_size_spread == gbdem_specimen::grains::CrystalSpread::NormalStd)
    );
}

#[test]
fn other_checks() {
    let e = error(&["grains.sizing=count"], "grains.count");
    assert!(
        e.message
            .contains("required with grains.sizing = \"count\""),
        "{e}"
    );
    error(&["grains.sizing=count", "grains.count=0"], "grains.count");
    error(&["minerals.clay.color=mauve"], "minerals.clay.color");
    error(&["engine.damping=1"], "engine.damping");
    error(
        &["genesis.floater_growth_cap=0.9"],
        "genesis.floater_growth_cap",
    );
    error(&["name=\"  \""], "name");
    error(&["lab.curve_csv=\"\""], "lab.curve_csv");
    error(&["paper.curve_csv=\"x.csv\""], "paper.curve_csv");
}

// ---------------------------------------------------------------- overrides

#[test]
fn override_values() {
    assert_eq!(overrides::parse_value("16"), Value::Integer(16));
    assert_eq!(overrides::parse_value("1.5e6"), Value::Float(1.5e6));
    assert_eq!(overrides::parse_value("true"), Value::Boolean(true));
    assert_eq!(
        overrides::parse_value("prism"),
        Value::String("prism".into())
    );
    assert_eq!(
        overrides::parse_value("\"a b\""),
        Value::String("a b".into())
    );
    assert_eq!(
        overrides::parse_value("[1, 2.5]"),
        Value::Array(vec![Value::Integer(1), Value::Float(2.5)])
    );
    // a second key cannot be smuggled in
    assert_eq!(
        overrides::parse_value("1\nx = 2"),
        Value::String("1\nx = 2".into())
    );
    let o = Override::parse(" minerals.clay.pb_ten_mpa = 9 ").unwrap();
    assert_eq!(o.path, ["minerals", "clay", "pb_ten_mpa"]);
    assert_eq!(o.value, Value::Integer(9));
}

#[test]
fn override_number_string_bool_and_array() {
    let f = MaterialFile::preset("mudstone").unwrap();
    let g = f
        .with_overrides(&[
            "minerals.quartz.pb_ten_mpa=20",
            "specimen.shape=prism",
            "specimen.diameter_mm=[]",
        ])
        .unwrap_err();
    // an array is not a dimension
    assert_eq!(g.key, "specimen.diameter_mm");

    let mut t = f.to_table().unwrap();
    sub(&mut t, &["specimen"]).remove("diameter_mm");
    apply_overrides(
        &mut t,
        &[
            "minerals.quartz.pb_ten_mpa=20",
            "specimen.shape=prism",
            "specimen.width_mm=30",
            "specimen.depth_mm=40",
            "name=\"my rock\"",
            "scatter.distribution=weibull",
            "scatter.stiffness=true",
            "loading.confinement_mpa=[0.5, 3]",
            "loading.speed_applies_to=total",
            "grains.boundary=parallel-bond",
            "grains.sizing=count",
            "grains.count=500",
        ],
    )
    .unwrap();
    let r = MaterialFile::from_table(t, FILE)
        .unwrap()
        .resolve()
        .unwrap();
    assert_eq!(mineral(&r, "quartz").bond.ten, 20e6);
    assert_eq!(r.name, "my rock");
    assert_eq!(
        r.vessel,
        Vessel::Prism {
            width: 30.0 * 1e-3,
            depth: 40.0 * 1e-3,
            height: 100.0 * 1e-3
        }
    );
    assert_eq!(r.gbm.scatter, Scatter::Weibull { modulus: 6.0 });
    assert!(r.gbm.scatter_stiffness);
    assert_eq!(r.loading.confinements_mpa(), [0.5, 3.0]);
    assert_eq!(r.loading.platen_speed(), 0.025);
    assert_eq!(r.gbm.interface.boundary, BoundaryModel::ParallelBond);
    assert_eq!(r.gbm.grains.sizing, GrainSizing::GrainCount(500));
}

#[test]
fn override_pb_fa_moves_the_default_friction() {
    let r = with(&["minerals.clay.pb_fa_deg=20"])
        .unwrap()
        .resolve()
        .unwrap();
    assert_eq!(mineral(&r, "clay").linear.fric, 20f64.to_radians().tan());
    let r = with(&["minerals.clay.fric=0.3"])
        .unwrap()
        .resolve()
        .unwrap();
    assert_eq!(mineral(&r, "clay").linear.fric, 0.3);
}

#[test]
fn fraction_override_rescales_the_others() {
    let f = MaterialFile::preset("mudstone")
        .unwrap()
        .with_overrides(&["minerals.clay.fraction=0.5"])
        .unwrap();
    let r = f.resolve().unwrap();
    let frac = |n: &str| mineral(&r, n).fraction;
    assert_eq!(frac("clay"), 0.5);
    let sum: f64 = r.gbm.minerals.iter().map(|m| m.fraction).sum();
    assert!((sum - 1.0).abs() < 1e-12, "{sum}");
    // the others keep their mutual ratios
    assert!((frac("quartz") / frac("feldspar") - 0.384 / 0.165).abs() < 1e-12);
    assert!((frac("quartz") / frac("other") - 0.384 / 0.032).abs() < 1e-12);
    assert!((frac("quartz") - 0.384 * 0.5 / 0.581).abs() < 1e-12);
    // the order is unchanged
    assert_eq!(r.mineral_names(), ["quartz", "feldspar", "clay", "other"]);

    // an integer value works too, and the last of several fraction overrides holds exactly
    let r = with(&["minerals.quartz.fraction=0.2", "minerals.clay.fraction=0"]).unwrap_err();
    assert_eq!(r.key, "minerals.clay.fraction");
    let r = with(&["minerals.quartz.fraction=0.2", "minerals.clay.fraction=0.6"])
        .unwrap()
        .resolve()
        .unwrap();
    assert_eq!(mineral(&r, "clay").fraction, 0.6);
    let sum: f64 = r.gbm.minerals.iter().map(|m| m.fraction).sum();
    assert!((sum - 1.0).abs() < 1e-12, "{sum}");
}

#[test]
fn fraction_override_out_of_range() {
    let e = with(&["minerals.clay.fraction=1.5"]).unwrap_err();
    assert_eq!(e.file, Path::new(overrides::OVERRIDE_ORIGIN));
    assert_eq!(e.key, "minerals.clay.fraction");
    assert!(e.message.contains("expected a number in [0, 1]"), "{e}");
}

#[test]
fn malformed_overrides() {
    let e = with(&["genesis.porosity"]).unwrap_err();
    assert_eq!(
        e.to_string(),
        "--set: genesis.porosity: expected KEY.PATH=VALUE (no `=` found)"
    );
    let e = with(&["genesis..porosity=0.3"]).unwrap_err();
    assert_eq!(e.file, Path::new("--set"));
    let e = with(&["specimen.diameter_mm.inner=1"]).unwrap_err();
    assert_eq!(e.file, Path::new("--set"));
    assert!(
        e.message
            .contains("specimen.diameter_mm is a number, not a table"),
        "{e}"
    );
}

// ---------------------------------------------------------------- round trip and paths

#[test]
fn round_trip_through_to_toml_string() {
    let f = MaterialFile::preset("mudstone")
        .unwrap()
        .with_overrides(&[
            "minerals.clay.fraction=0.45",
            "minerals.quartz.fric=0.5",
            "grains.count=700",
        ])
        .unwrap();
    let text = f.to_toml_string().unwrap();
    let g = MaterialFile::from_str(&text, &f.origin).unwrap();
    assert_eq!(g, f);
    assert_eq!(g.resolve().unwrap(), f.resolve().unwrap());
    // the order of the minerals survives
    let q = text.find("[minerals.quartz]").unwrap();
    let c = text.find("[minerals.clay]").unwrap();
    let o = text.find("[minerals.other]").unwrap();
    assert!(q < c && c < o, "{text}");
    // a written file reads back from another folder too
    let dir = TempDir::new();
    let path = dir.path().join("material.toml");
    std::fs::write(&path, &text).unwrap();
    let h = MaterialFile::load(&path).unwrap();
    let (mut a, b) = (h.resolve().unwrap(), f.resolve().unwrap());
    a.origin = b.origin.clone();
    assert_eq!(a, b);
}

/// A key added with a default must not change the text written for files that do not set it:
/// run folders compare that text to know their case.
#[test]
fn joint_kinematics_is_written_only_when_set() {
    let f = MaterialFile::preset("mudstone").unwrap();
    let text = f.to_toml_string().unwrap();
    assert!(!text.contains("joint_kinematics"), "{text}");
    let t = f
        .with_overrides(&["interface.joint_kinematics=\"translational\""])
        .unwrap();
    let text = t.to_toml_string().unwrap();
    assert!(
        text.contains("joint_kinematics = \"translational\""),
        "{text}"
    );
    let back = MaterialFile::from_str(&text, &t.origin).unwrap();
    assert_eq!(
        back.resolve().unwrap().gbm.interface.joint_kinematics,
        gbdem_engine::JointKinematics::Translational
    );
}

#[test]
fn curve_csv_is_relative_to_the_file() {
    let dir = TempDir::new();
    let sub_dir = dir.path().join("rocks");
    std::fs::create_dir_all(&sub_dir).unwrap();
    let path = sub_dir.join(FILE);
    let text = preset("mudstone")
        .unwrap()
        .replace("[lab]\n", "[lab]\ncurve_csv = \"curves/ucs.csv\"\n");
    std::fs::write(&path, text).unwrap();
    // the curve is read while the file is checked: a missing one is an error on its key
    let e = MaterialFile::load(&path).unwrap_err().to_string();
    assert!(e.contains("lab.curve_csv") && e.contains("ucs.csv"), "{e}");
    std::fs::create_dir_all(sub_dir.join("curves")).unwrap();
    std::fs::write(
        sub_dir.join("curves/ucs.csv"),
        "strain,stress\n0,0\n0.01,5\n",
    )
    .unwrap();
    std::fs::write(sub_dir.join("curves/bad.csv"), "strain,stress\n0;0\n").unwrap();
    let f = MaterialFile::load(&path).unwrap();
    let e = f
        .with_overrides(&["lab.curve_csv=\"curves/bad.csv\""])
        .unwrap_err()
        .to_string();
    assert!(e.contains("lab.curve_csv") && e.contains("line 2"), "{e}");
    let r = f.resolve().unwrap();
    let expected = std::path::absolute(sub_dir.join("curves/ucs.csv")).unwrap();
    assert_eq!(r.lab_curve.as_deref(), Some(expected.as_path()));
    // the copy for a run folder points at the same file
    let run = dir.path().join("run");
    std::fs::create_dir_all(&run).unwrap();
    let copy = run.join("material.toml");
    std::fs::write(&copy, f.to_toml_string().unwrap()).unwrap();
    let r2 = MaterialFile::load(&copy).unwrap().resolve().unwrap();
    assert_eq!(r2.lab_curve, r.lab_curve);
}

#[test]
fn colours_parse() {
    assert_eq!(parse_color("Red"), Some(Rgb::RED));
    assert_eq!(parse_color("#0a0B0c"), Some(Rgb(10, 11, 12)));
    assert_eq!(parse_color("#0a0B0"), None);
    assert_eq!(parse_color("#ééé"), None);
    assert_eq!(parse_color("mauve"), None);
}

#[test]
fn overrides_can_repair_the_raw_file() {
    let text = preset("mudstone")
        .unwrap()
        .replace("diameter_min_mm = 0.96\n", "");
    let e = MaterialFile::from_str(text.as_str(), FILE).unwrap_err();
    assert_eq!(e.key, "particles.diameter_min_mm");
    let f = MaterialFile::from_str_with_overrides(
        text.as_str(),
        FILE,
        &["particles.diameter_min_mm=1.0"],
    )
    .unwrap();
    assert_eq!(f.particles.diameter_min_mm.value(), 1.0);
    let dir = TempDir::new();
    let path = dir.path().join(FILE);
    std::fs::write(&path, &text).unwrap();
    let f = MaterialFile::load_with_overrides(&path, &["particles.diameter_min_mm=1.0"]).unwrap();
    assert_eq!(f.origin, path);
}

#[test]
fn genesis_contact_modulus_defaults_to_the_mineral_mean_and_can_be_fixed() {
    let base = with(&[]).unwrap().resolve().unwrap();
    let fixed = with(&[
        "genesis.contact_emod_gpa=1.25",
        "genesis.contact_kratio=1.5",
        "minerals.quartz.emod_gpa=9",
    ])
    .unwrap()
    .resolve()
    .unwrap();
    assert_eq!(fixed.packing.contact_emod, 1.25e9);
    assert_eq!(fixed.packing.contact_kratio, 1.5);
    // without the key the genesis modulus follows the minerals'
    let moved = with(&["minerals.quartz.emod_gpa=9"])
        .unwrap()
        .resolve()
        .unwrap();
    assert!(moved.packing.contact_emod > base.packing.contact_emod);
    let e = error(&["genesis.contact_emod_gpa=-1"], "genesis.contact_emod_gpa");
    assert!(e.to_string().contains("-1"), "{e}");
    error(&["genesis.contact_kratio=0"], "genesis.contact_kratio");
}

// ---------------------------------------------------------------- imported tessellations

/// The preset as a file in `dir` with a 4 × 4 × 8 grid of 5 mm boxes (`grid.tess`, covering
/// the quick 20 × 40 mm cylinder after a −10 mm shift in x and y) and `lines` added to
/// `[grains]`.
fn with_tess(dir: &Path, lines: &str) -> Result<ResolvedConfig, ConfigError> {
    std::fs::write(
        dir.join("grid.tess"),
        crate::neper::tess::tests::box_grid_tess(4, 4, 8),
    )
    .unwrap();
    let mut t = table();
    let extra: Table = toml::from_str(lines).unwrap();
    sub(&mut t, &["grains"]).extend(extra);
    let path = dir.join("rock.toml");
    std::fs::write(&path, toml::to_string(&t).unwrap()).unwrap();
    MaterialFile::load(&path)?.resolve()
}

#[test]
fn a_tessellation_file_resolves_into_cells_relative_to_the_material_file() {
    let dir = TempDir::new();
    let r = with_tess(
        dir.path(),
        "tessellation = \"file\"\ntessellation_file = \"grid.tess\"\ntessellation_scale_mm = 5.0\n\
         tessellation_offset_mm = [-10.0, -10.0, 0.0]\ngroup_minerals = [\"clay\", \"quartz\", \"other\"]",
    )
    .unwrap();
    let g = &r.gbm.grains;
    assert_eq!(
        g.tessellation,
        gbdem_specimen::grains::Tessellation::Imported
    );
    let imp = g.imported.as_ref().unwrap();
    assert_eq!(imp.cells.cells.len(), 128);
    assert_eq!(imp.group_minerals.as_deref(), Some(&[2u8, 0, 3][..]));
    let (lo, hi) = imp.cells.bounds();
    assert!(
        (lo - glam::DVec3::new(-0.01, -0.01, 0.0)).length() < 1e-15,
        "{lo}"
    );
    assert!(
        (hi - glam::DVec3::new(0.01, 0.01, 0.04)).length() < 1e-15,
        "{hi}"
    );
    assert!(imp.cells.source.ends_with("grid.tess"));
    // the run folder's copy names the file absolutely, so it resolves from anywhere
    let text = MaterialFile::load(dir.path().join("rock.toml"))
        .unwrap()
        .to_toml_string()
        .unwrap();
    let again = MaterialFile::from_str(&text, "/elsewhere/material.toml").unwrap();
    assert_eq!(again.resolve().unwrap().gbm, r.gbm);
}

#[test]
fn tessellation_file_mistakes_name_the_key() {
    let dir = TempDir::new();
    let check = |lines: &str, key: &str, text: &str| {
        let e = with_tess(dir.path(), lines).unwrap_err();
        assert_eq!(e.key, key, "{e}");
        assert!(e.to_string().contains(text), "{e}");
    };
    check(
        "tessellation = \"file\"",
        "grains.tessellation_file",
        "required",
    );
    check(
        "tessellation = \"file\"\ntessellation_file = \"none.tess\"",
        "grains.tessellation_file",
        "cannot read",
    );
    check(
        "tessellation = \"file\"\ntessellation_file = \"rock.toml\"",
        "grains.tessellation_file",
        "line 1: expected a Neper tessellation",
    );
    check(
        "tessellation = \"file\"\ntessellation_file = \"grid.tess\"\ntessellation_scale_mm = 0.0",
        "grains.tessellation_scale_mm",
        "expected a length > 0",
    );
    check(
        "tessellation = \"file\"\ntessellation_file = \"grid.tess\"\ngroup_minerals = [\"mica\"]",
        "grains.group_minerals",
        "found `mica`",
    );
    // the grid's cells are in groups 1..=3: a map of two names fails before any genesis
    check(
        "tessellation = \"file\"\ntessellation_file = \"grid.tess\"\ngroup_minerals = [\"clay\", \"quartz\"]",
        "grains.group_minerals",
        "has group 3",
    );
}

#[test]
fn flat_joint_keys_resolve_with_their_defaults_and_are_checked() {
    use gbdem_specimen::gbm::IntraGrainModel;
    // absent keys: parallel bonds, nothing written to the material text
    let f = with(&[]).unwrap();
    assert!(!f.to_toml_string().unwrap().contains("fj_"));
    let r = f.resolve().unwrap();
    assert_eq!(r.gbm.intra, IntraGrainModel::ParallelBond);
    // flat joints inside grains: each fj_* defaults from the mineral's bonded contact
    let r = with(&[
        "grains.bond_model=\"flat-joint\"",
        "minerals.clay.fj_ten_mpa=9",
    ])
    .unwrap()
    .resolve()
    .unwrap();
    assert_eq!(r.gbm.intra, IntraGrainModel::FlatJoint);
    assert_eq!(r.gbm.flat_joint_layout, (1, 3));
    let clay = mineral(&r, "clay");
    let fj = clay.flat_joint.unwrap();
    assert_eq!(fj.emod, clay.linear.emod + clay.bond.emod);
    assert_eq!((fj.kratio, fj.rmul), (clay.bond.kratio, clay.bond.rmul));
    assert_eq!(
        (fj.ten, fj.coh, fj.fa_deg),
        (9e6, clay.bond.coh, clay.bond.fa_deg)
    );
    assert_eq!(fj.fric, clay.linear.fric);
    // flat joints on grain boundaries, with a layout
    let r = with(&[
        "grains.boundary=\"flat-joint\"",
        "grains.fj_nr=2",
        "grains.fj_nal=5",
    ])
    .unwrap()
    .resolve()
    .unwrap();
    assert_eq!(r.gbm.interface.boundary, BoundaryModel::FlatJoint);
    assert_eq!(r.gbm.flat_joint_layout, (2, 5));
    let i = &r.gbm.interface;
    assert_eq!(
        i.flat_joint.unwrap().emod,
        i.linear.emod + i.bond.emod,
        "interface flat-joint modulus"
    );
    // bad values name their key
    error(&["grains.fj_nr=0"], "grains.fj_nr");
    error(&["grains.fj_nal=17"], "grains.fj_nal");
    error(&["grains.fj_nr=8", "grains.fj_nal=9"], "grains.fj_nal");
    error(&["minerals.clay.fj_ten_mpa=-1"], "minerals.clay.fj_ten_mpa");
    error(
        &["minerals.quartz.fj_emod_gpa=0"],
        "minerals.quartz.fj_emod_gpa",
    );
    error(&["minerals.other.fj_fa_deg=90"], "minerals.other.fj_fa_deg");
    let e = with(&["grains.bond_model=\"flat\""]).expect_err("an unknown model");
    assert!(e.to_string().contains("flat-joint"), "{e}");
}

#[test]
fn boundaries_between_resolves_and_stays_out_of_the_material_text_at_its_default() {
    use gbdem_specimen::gbm::BoundariesBetween;
    let f = with(&[]).unwrap();
    assert!(!f.to_toml_string().unwrap().contains("boundaries_between"));
    assert_eq!(
        f.resolve().unwrap().gbm.boundaries_between,
        BoundariesBetween::Grains
    );
    let f = with(&["grains.boundaries_between=\"minerals\""]).unwrap();
    assert!(
        f.to_toml_string()
            .unwrap()
            .contains("boundaries_between = \"minerals\"")
    );
    assert_eq!(
        f.resolve().unwrap().gbm.boundaries_between,
        BoundariesBetween::Minerals
    );
    let e = with(&["grains.boundaries_between=\"mineral\""]).expect_err("an unknown value");
    let shown = e.to_string();
    assert!(
        shown.contains("grains.boundaries_between") && shown.contains("minerals"),
        "{shown}"
    );
}

#[test]
fn flat_jointed_material_fractions_resolve_and_are_checked() {
    use gbdem_specimen::gbm::FlatJointStructure;
    // absent: every flat joint bonded
    let r = with(&[]).unwrap().resolve().unwrap();
    assert_eq!(r.gbm.flat_joint_structure, FlatJointStructure::default());
    let r = with(&[
        "grains.bond_model=\"flat-joint\"",
        "grains.fj_bonded_fraction=0.7",
        "grains.fj_gapped_fraction=0.1",
        "grains.fj_gap_mm=0.002",
    ])
    .unwrap()
    .resolve()
    .unwrap();
    let m = r.gbm.flat_joint_structure;
    assert_eq!((m.bonded_fraction, m.gapped_fraction), (0.7, 0.1));
    assert!((m.gap - 2e-6).abs() < 1e-18);
    error(
        &["grains.fj_bonded_fraction=1.5"],
        "grains.fj_bonded_fraction",
    );
    error(
        &["grains.fj_gapped_fraction=-0.1"],
        "grains.fj_gapped_fraction",
    );
    error(
        &[
            "grains.fj_bonded_fraction=0.8",
            "grains.fj_gapped_fraction=0.3",
        ],
        "grains.fj_gapped_fraction",
    );
    error(
        &[
            "grains.fj_bonded_fraction=0.5",
            "grains.fj_gapped_fraction=0.2",
        ],
        "grains.fj_gap_mm",
    );
    error(&["grains.fj_gap_mm=-1"], "grains.fj_gap_mm");
    error(&["grains.fj_gap_mm=inf"], "grains.fj_gap_mm");
}

#[test]
fn brazilian_jaws_default_to_flat_and_stay_out_of_the_material_text() {
    use gbdem_specimen::BrazilianJaws;
    let f = with(&[]).unwrap();
    // absent keys leave the written file as before the keys existed (run folders match)
    assert!(!f.to_toml_string().unwrap().contains("brazilian_jaw"));
    assert_eq!(f.resolve().unwrap().loading.jaws(), BrazilianJaws::Flat);
    let curved = with(&["loading.brazilian_jaws=\"curved\""]).unwrap();
    assert_eq!(
        curved.resolve().unwrap().loading.jaws(),
        BrazilianJaws::Curved { radius_ratio: 1.5 }
    );
    assert!(
        curved
            .to_toml_string()
            .unwrap()
            .contains("brazilian_jaws = \"curved\"")
    );
    let wide = with(&[
        "loading.brazilian_jaws=\"curved\"",
        "loading.brazilian_jaw_radius_ratio=2.5",
    ])
    .unwrap();
    assert_eq!(
        wide.resolve().unwrap().loading.jaws(),
        BrazilianJaws::Curved { radius_ratio: 2.5 }
    );
    let e = error(
        &["loading.brazilian_jaw_radius_ratio=2"],
        "loading.brazilian_jaw_radius_ratio",
    );
    assert!(e.message.contains("only used with"), "{e}");
    let e = error(
        &[
            "loading.brazilian_jaws=\"curved\"",
            "loading.brazilian_jaw_radius_ratio=1",
        ],
        "loading.brazilian_jaw_radius_ratio",
    );
    assert!(e.message.contains("in (1, 100]"), "{e}");
    error(
        &["loading.brazilian_jaws=\"round\""],
        "loading.brazilian_jaws",
    );
}
