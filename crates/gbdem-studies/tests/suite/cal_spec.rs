//! The calibration example resolves against the mudstone preset: patterns expand to every
//! mineral, scale parameters carry the base values, `"lab"` targets read the `[lab]` table.

use gbdem_studies::calibrate::{CalSpec, ParamKind, Space, fingerprint};
use gbdem_studies::files::{load_material, read_cal_spec};
use gbdem_studies::properties::{Needs, Property};

#[test]
fn the_example_calibration_resolves_against_the_preset() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/calibrate_quick.toml"
    );
    let spec = read_cal_spec(std::path::Path::new(path)).unwrap();
    let base = load_material(&spec.material, &spec.set).unwrap();
    let p = spec.resolve(&base.to_table().unwrap()).unwrap();
    assert_eq!(p.parameters.len(), 2);
    let ParamKind::Scale(keys) = &p.parameters[0].kind else {
        panic!("a scale parameter")
    };
    assert_eq!(keys.len(), 10);
    assert_eq!(keys[0], ("minerals.quartz.emod_gpa".to_string(), 0.8));
    assert!(keys.contains(&("interface.pb_emod_gpa".to_string(), 1.5)));
    assert_eq!(p.parameters[1].space, Space::Log);
    assert_eq!(p.targets[0].property, Property::Ucs);
    assert_eq!(p.targets[0].value, 10.14);
    assert_eq!(p.targets[1].value, 2.56);
    assert_eq!(p.needs(), vec![Needs::Ucs]);
    // at the start every scaled key keeps its base value
    let o = p.overrides(&p.start());
    assert!(
        o.contains(&"minerals.clay.pb_ten_mpa=7.0".to_string()),
        "{o:?}"
    );
    assert!(o.contains(&"specimen.quick.diameter_mm=12".to_string()));
    let o = p.overrides(&[2.0, 0.5]);
    assert!(
        o.contains(&"minerals.quartz.emod_gpa=1.6".to_string()),
        "{o:?}"
    );
    assert!(o.contains(&"interface.ten_mpa=1.9".to_string()), "{o:?}");
    // every override set gives a valid material
    load_material(&spec.material, &p.overrides(&[8.0, 8.0])).unwrap();
    // the fingerprint ignores targets and bounds but not seeds
    let fp = fingerprint(&p, "m");
    let mut q = p.clone();
    q.targets.pop();
    q.parameters[0].max = 4.0;
    assert_eq!(fingerprint(&q, "m"), fp);
    q.seeds.push(2);
    assert_ne!(fingerprint(&q, "m"), fp);
    assert_ne!(fingerprint(&p, "other material"), fp);
}

#[test]
fn lab_targets_need_the_lab_table_and_triaxial_targets_need_confinements() {
    let base: toml::Table =
        "[m]\na = 1.0\n[lab]\ncohesion_mpa = 1.5\n[loading]\nconfinement_mpa = [1.0, 2.0]\n"
            .parse()
            .unwrap();
    let spec = CalSpec::from_str(
        "[[parameter]]\nkey = \"m.a\"\nmin = 0.5\nmax = 2.0\n[targets]\ncohesion_mpa = { value = \"lab\", weight = 3 }\n",
        "c.toml",
    )
    .unwrap();
    let p = spec.resolve(&base).unwrap();
    assert_eq!(p.targets[0].value, 1.5);
    assert_eq!(p.targets[0].weight, 3.0);
    assert_eq!(p.confinements_mpa, vec![1.0, 2.0]);
    assert_eq!(p.needs(), vec![Needs::Triaxial]);
    assert_eq!(p.parameters[0].start, 1.0);
}
