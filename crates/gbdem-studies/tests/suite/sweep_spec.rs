//! Sweep specifications: parsing, validation errors that name the key, case expansion (grid,
//! zip, seeds, stable folder names), and the clay-fraction rule (the other minerals are
//! rescaled so the fractions sum to 1).

use std::path::PathBuf;

use gbdem_studies::files::load_material;
use gbdem_studies::spec::{Combine, MaterialRef, SweepSpec, TestSpec};

fn parse(text: &str) -> gbdem_studies::Result<SweepSpec> {
    SweepSpec::from_str(text, "/studies/sweep.toml")
}

#[test]
fn the_example_file_parses() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/sweep_clay.toml"
    );
    let spec = gbdem_studies::files::read_sweep_spec(std::path::Path::new(path)).unwrap();
    assert_eq!(spec.name, "clay");
    assert_eq!(spec.cases().len(), 15);
    assert_eq!(spec.fit.columns.len(), 3);
}

#[test]
fn a_grid_expands_first_parameter_slowest_with_seeds() {
    let spec = parse(
        r#"
name = "g"
material = "rock.toml"
test = "triaxial"
confinement_mpa = 2.0
seeds = [7, 3]
set = ["loading.relax_steps=100"]
[[parameter]]
key = "minerals.clay.fraction"
values = [0.2, 0.4]
[[parameter]]
key = "grains.count"
values = [100, 200, 300]
label = "grains"
[fit]
degree = 1
columns = ["peak_sigma1_mpa"]
against = "grains.count"
"#,
    )
    .unwrap();
    assert_eq!(
        spec.material,
        MaterialRef::File(PathBuf::from("/studies/rock.toml"))
    );
    assert_eq!(
        spec.test,
        TestSpec::Triaxial {
            confinement_mpa: 2.0
        }
    );
    assert_eq!(spec.combine, Combine::Grid);
    assert_eq!(spec.fit.against, 1);
    let points = spec.points();
    assert_eq!(points.len(), 6);
    assert_eq!(
        points[0].folder,
        "minerals.clay.fraction=0.2,grains.count=100"
    );
    assert_eq!(
        points[2].folder,
        "minerals.clay.fraction=0.2,grains.count=300"
    );
    assert_eq!(
        points[3].folder,
        "minerals.clay.fraction=0.4,grains.count=100"
    );
    assert_eq!(points[4].x, vec![0.4, 200.0]);
    let cases = spec.cases();
    assert_eq!(cases.len(), 12);
    assert_eq!(cases[1].seed, 3);
    assert_eq!(
        cases[1].id,
        "minerals.clay.fraction=0.2,grains.count=100/seed3"
    );
    assert_eq!(
        cases[1].folder,
        PathBuf::from("cases/minerals.clay.fraction=0.2,grains.count=100/seed3")
    );
    assert_eq!(
        cases[1].overrides,
        vec![
            "loading.relax_steps=100",
            "minerals.clay.fraction=0.2",
            "grains.count=100"
        ]
    );
    // ids are unique and stable
    let again = spec.cases();
    assert_eq!(cases, again);
    let mut ids: Vec<&String> = cases.iter().map(|c| &c.id).collect();
    ids.dedup();
    assert_eq!(ids.len(), 12);
}

#[test]
fn zip_pairs_values_and_names_keep_types_apart() {
    let spec = parse(
        r#"
combine = "zip"
seeds = 1
[[parameter]]
key = "a.x"
values = [1, 1.0, "count"]
x = [10, 20, 30]
[[parameter]]
key = "a.y"
values = [true, false, true]
"#,
    )
    .unwrap();
    let p = spec.points();
    assert_eq!(p.len(), 3);
    assert_eq!(p[0].folder, "a.x=1,a.y=true");
    assert_eq!(p[1].folder, "a.x=1.0,a.y=false");
    assert_eq!(p[2].folder, "a.x=count,a.y=true");
    assert_eq!(p[2].x[0], 30.0);
    assert!(p[2].x[1].is_nan());
    assert_eq!(spec.cases()[2].overrides, vec!["a.x=\"count\"", "a.y=true"]);
    assert_eq!(spec.seeds, vec![1]);
    assert_eq!(spec.test, TestSpec::Ucs);
    assert_eq!(spec.fit.columns, vec!["ucs_mpa"]);
}

#[test]
fn long_names_are_cut_with_a_hash() {
    let values: Vec<String> = (0..3)
        .map(|i| format!("\"{}{i}\"", "v".repeat(150)))
        .collect();
    let spec = parse(&format!(
        "[[parameter]]\nkey = \"k\"\nvalues = [{}]\n",
        values.join(", ")
    ))
    .unwrap();
    let p = spec.points();
    assert!(p.iter().all(|p| p.folder.len() <= 120));
    assert_ne!(p[0].folder, p[1].folder);
}

#[test]
fn errors_name_the_file_and_key() {
    let err = |t: &str| parse(t).unwrap_err().to_string();
    let e = err("[[parameter]]\nkey = \"a.b\"\nvalues = []\n");
    assert_eq!(
        e,
        "/studies/sweep.toml: parameter[0].values: the list is empty"
    );
    let e = err("[[parameter]]\nkey = \"minerals.clay.fraction\"\nvalues = [0.5, 1.5]\n");
    assert!(
        e.contains("parameter[0].values[1]") && e.contains("[0, 1]"),
        "{e}"
    );
    let e = err("test = \"shear\"\n[[parameter]]\nkey = \"a\"\nvalues = [1]\n");
    assert!(e.contains(": test: unknown test"), "{e}");
    let e = err("test = \"triaxial\"\n[[parameter]]\nkey = \"a\"\nvalues = [1]\n");
    assert!(e.contains("confinement_mpa"), "{e}");
    let e = err("seeds = [1, 1]\n[[parameter]]\nkey = \"a\"\nvalues = [1]\n");
    assert!(e.contains("seeds: seed 1 is listed twice"), "{e}");
    let e = err("bogus = 1\n[[parameter]]\nkey = \"a\"\nvalues = [1]\n");
    assert!(e.contains("bogus"), "{e}");
    let e = err("[[parameter]]\nkey = \"a\"\nvalues = [1]\nlabel = 3\n");
    assert!(e.contains("parameter[0].label"), "{e}");
    let e = err(
        "combine = \"zip\"\n[[parameter]]\nkey = \"a\"\nvalues = [1, 2]\n[[parameter]]\nkey = \"b\"\nvalues = [1]\n",
    );
    assert!(
        e.contains("parameter[1].values") && e.contains("one length"),
        "{e}"
    );
    let e = err("[[parameter]]\nkey = \"a\"\nvalues = [1]\n[fit]\nagainst = \"z\"\n");
    assert!(e.contains("fit.against"), "{e}");
    let e = err("set = [\"nokey\"]\n[[parameter]]\nkey = \"a\"\nvalues = [1]\n");
    assert!(e.contains("set[0]"), "{e}");
    let e = err("name = \"x\"\n");
    assert!(e.contains(": parameter: no swept parameter"), "{e}");
    let e = err("[[parameter]]\nkey = \"a\"\nvalues = [1, 2]\nx = [1]\n");
    assert!(e.contains("parameter[0].x"), "{e}");
    let e = err("[[parameter\n");
    assert!(e.contains("TOML syntax error at line 1"), "{e}");
    // the name becomes the default output folder, so it may not climb out of `runs/`
    for bad in ["../../tmp/x", "/abs", ".hidden", ""] {
        let e = err(&format!(
            "name = {bad:?}\n[[parameter]]\nkey = \"a\"\nvalues = [1]\n"
        ));
        assert!(e.contains(": name: expected a name"), "{bad}: {e}");
    }
    // values that differ only in replaced characters would share a case folder
    let e = err("[[parameter]]\nkey = \"a\"\nvalues = [\"x y\", \"x_y\"]\n");
    assert!(
        e.contains(": parameter: points 0 and 1 both get the case folder \"a=x_y\""),
        "{e}"
    );
    let e = err("[[parameter]]\nkey = \"a\"\nvalues = [\"Quartz\", \"quartz\"]\n");
    assert!(e.contains("points 0 and 1 both get the case folder"), "{e}");
    parse("name = \"clay sweep, v2\"\n[[parameter]]\nkey = \"a\"\nvalues = [1]\n").unwrap();
}

#[test]
fn clay_fraction_values_keep_fractions_summing_to_one() {
    let spec = gbdem_studies::reproduce::clay_sweep(
        MaterialRef::Preset("mudstone".into()),
        Vec::new(),
        gbdem_studies::reproduce::Scale::Quick,
        vec![1],
    );
    let base = load_material(&MaterialRef::Preset("mudstone".into()), &[] as &[&str]).unwrap();
    let ratio = |m: &gbdem_config::MaterialFile, a: &str, b: &str| {
        let f = |n: &str| m.minerals.iter().find(|(k, _)| k == n).unwrap().1.fraction;
        f(a) / f(b)
    };
    for case in spec.cases() {
        let m = load_material(&spec.material, &case.overrides).unwrap();
        let sum: f64 = m.minerals.iter().map(|(_, x)| x.fraction).sum();
        assert!(
            (sum - 1.0).abs() < 1e-12,
            "{}: fractions sum to {sum}",
            case.id
        );
        let clay = m
            .minerals
            .iter()
            .find(|(k, _)| k == "clay")
            .unwrap()
            .1
            .fraction;
        let want = gbdem_studies::parse::toml_number(&spec.points()[case.point].settings[0].value)
            .unwrap();
        assert_eq!(clay, want);
        // the other minerals keep their mutual ratios
        assert!(
            (ratio(&m, "quartz", "feldspar") - ratio(&base, "quartz", "feldspar")).abs() < 1e-12
        );
        assert!((ratio(&m, "quartz", "other") - ratio(&base, "quartz", "other")).abs() < 1e-12);
    }
}
