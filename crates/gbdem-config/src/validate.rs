//! Validation of a parsed material file, and the translation of serde's type and key errors
//! into messages that name the full key path and what was expected.
//!
//! Checks (the first failure is reported):
//!
//! * every number is finite, and one whose key names a unit is at most [`MAX_GPA`],
//!   [`MAX_MPA`], [`MAX_MM`] or [`MAX_M_S`];
//! * `name` is not empty;
//! * every specimen has exactly the dimension keys of its shape, each a finite number > 0, and
//!   is at least 3 × `particles.diameter_max_mm` in every dimension (also the quick specimen
//!   and both Brazilian discs);
//! * `particles`: diameters > 0, `diameter_min_mm` ≤ `diameter_max_mm`;
//! * `genesis`: porosity in (0, 1), radius factor in (0, 1], stages and step counts ≥ 1,
//!   ratios and tolerances > 0, stress ≥ 0, gap in [0, `particles.diameter_max_mm`], growth
//!   cap ≥ 1, damping in [0, 1);
//! * `grains.count` (at least the number of minerals, at most 10⁷) is given when `grains.sizing = "count"`; `grains.fj_nr` in 1..=8,
//!   `grains.fj_nal` in 1..=16, their product ≤ 64;
//! * `minerals`: at least one and at most 255, names not empty, fractions in (0, 1] summing to
//!   1 ± 0.001, every size, modulus, density and ratio > 0, half-range, strengths and friction
//!   ≥ 0, angles in [0, 90), moment factors in [0, 1], colours known;
//! * `interface`: likewise;
//! * `scatter`: Weibull modulus > 0, normal coefficient of variation ≥ 0;
//! * `platens`: modulus and ratio > 0, friction ≥ 0;
//! * `engine`: damping in [0, 1), time-step safety in (0, 1], skin in
//!   (0, `particles.diameter_max_mm`];
//! * `loading`: speed > 0, post-peak fraction and strain limit in (0, 1), at least one
//!   confinement, each ≥ 0 and all distinct, servo α in (0, 1], history interval ≥ 1;
//! * `lab` and `paper`: strengths and moduli > 0, cohesion ≥ 0, Poisson's ratio in (−1, 0.5),
//!   friction angle in [0, 90), `curve_csv` not empty.

use gbdem_units::{Bound, Written, at_least_one, check as check_range, non_negative, positive};

use crate::properties::Property;

use super::error::Issue;
use super::schema::{BrazilianJawsKind, GrainSizingKind, LabValues, MaterialFile, VesselSpec};
use super::values::{parse_color, vessel_from_spec};

/// Tolerance on the sum of the mineral fractions.
pub const FRACTION_SUM_TOLERANCE: f64 = 1e-3;

/// The smallest specimen dimension in ball diameters (`particles.diameter_max_mm`).
pub const MIN_SPECIMEN_DIAMETERS: f64 = 3.0;

fn angle(key: &str, v: impl Written) -> Result<(), Issue> {
    check_range(key, v, Bound::Closed(0.0), Bound::Open(90.0))
}

fn unit_closed(key: &str, v: f64) -> Result<(), Issue> {
    check_range(key, v, Bound::Closed(0.0), Bound::Closed(1.0))
}

/// Check one specimen: the dimension keys of its shape (through [`vessel_from_spec`]) and its
/// size against the largest ball diameter.
fn check_vessel(prefix: &str, spec: &VesselSpec, d_max_mm: f64) -> Result<(), Issue> {
    vessel_from_spec(prefix, spec)?;
    let dims = [
        ("diameter_mm", spec.diameter_mm),
        ("height_mm", spec.height_mm),
        ("width_mm", spec.width_mm),
        ("depth_mm", spec.depth_mm),
        ("thickness_mm", spec.thickness_mm),
    ];
    for (k, v) in dims {
        if let Some(v) = v {
            check_size(&format!("{prefix}.{k}"), v.value(), d_max_mm)?;
        }
    }
    Ok(())
}

fn check_size(key: &str, v_mm: f64, d_max_mm: f64) -> Result<(), Issue> {
    let need = MIN_SPECIMEN_DIAMETERS * d_max_mm;
    // compared in SI exactly as `PackingParams::validate` does, so both agree at the edge
    if v_mm * 1e-3 < MIN_SPECIMEN_DIAMETERS * (d_max_mm * 1e-3) {
        return Err(Issue::new(
            key,
            format!(
                "the specimen is too small for the particles: {v_mm} mm is less than \
                 {MIN_SPECIMEN_DIAMETERS} × particles.diameter_max_mm = {need} mm"
            ),
        ));
    }
    Ok(())
}

fn check_targets(prefix: &str, t: &LabValues) -> Result<(), Issue> {
    let key = |k: &str| format!("{prefix}.{k}");
    for p in [Property::Ucs, Property::TensileStrength, Property::Young] {
        let (k, v) = (p.key(), t.get(p));
        if let Some(v) = v {
            positive(&key(k), v)?;
        }
    }
    if let Some(v) = t.cohesion_mpa {
        non_negative(&key("cohesion_mpa"), v)?;
    }
    if let Some(v) = t.poisson {
        check_range(&key("poisson"), v, Bound::Open(-1.0), Bound::Open(0.5))?;
    }
    if let Some(v) = t.friction_angle_deg {
        angle(&key("friction_angle_deg"), v)?;
    }
    Ok(())
}

/// All checks of a parsed file; the first failure is returned.
pub(crate) fn check(f: &MaterialFile) -> Result<(), Issue> {
    if f.name.trim().is_empty() {
        return Err(Issue::new("name", "expected a non-empty string"));
    }

    // particles first: the specimen sizes are checked against them
    let p = &f.particles;
    positive("particles.diameter_min_mm", p.diameter_min_mm)?;
    positive("particles.diameter_max_mm", p.diameter_max_mm)?;
    if p.diameter_min_mm > p.diameter_max_mm {
        return Err(Issue::new(
            "particles.diameter_max_mm",
            format!(
                "expected a number ≥ particles.diameter_min_mm = {}, got {}",
                p.diameter_min_mm, p.diameter_max_mm
            ),
        ));
    }
    let d_max = p.diameter_max_mm.value();

    let s = &f.specimen;
    check_vessel("specimen", &s.vessel_spec(), d_max)?;
    check_vessel("specimen.quick", &s.quick, d_max)?;
    let b = &s.brazilian;
    for (k, v) in [
        ("diameter_mm", b.diameter_mm),
        ("thickness_mm", b.thickness_mm),
        ("quick_diameter_mm", b.quick_diameter_mm),
        ("quick_thickness_mm", b.quick_thickness_mm),
    ] {
        let key = format!("specimen.brazilian.{k}");
        positive(&key, v)?;
        check_size(&key, v.value(), d_max)?;
    }

    f.genesis.validate(d_max)?;

    if f.grains.sizing == GrainSizingKind::Count {
        match f.grains.count {
            None => {
                return Err(Issue::new(
                    "grains.count",
                    "missing: a grain count is required with grains.sizing = \"count\"",
                ));
            }
            Some(n) => {
                let max = gbdem_specimen::grains::MAX_SEEDS as u64;
                let minerals = f.minerals.len() as u64;
                if !(minerals.max(1)..=max).contains(&n) {
                    return Err(Issue::new(
                        "grains.count",
                        format!(
                            "expected a whole number in {}..={max} (at least one grain per \
                             mineral), got {n}",
                            minerals.max(1)
                        ),
                    ));
                }
            }
        }
    }

    let nr = f.grains.fj_nr.unwrap_or(1);
    let nal = f.grains.fj_nal.unwrap_or(3);
    if let Err(e) = gbdem_engine::models::flat_joint::check_layout(nr, nal) {
        // a bad ring count is the ring key's fault, anything else the sector key's
        let key = if (1..=gbdem_engine::models::flat_joint::MAX_RINGS).contains(&nr) {
            "grains.fj_nal"
        } else {
            "grains.fj_nr"
        };
        return Err(Issue::new(key, e));
    }

    check_minerals(f)?;

    let i = &f.interface;
    for (k, v) in [
        ("emod_gpa", i.emod_gpa.value()),
        ("pb_emod_gpa", i.pb_emod_gpa.value()),
        ("kratio", i.kratio),
        ("pb_kratio", i.pb_kratio),
        ("rmul", i.rmul),
    ] {
        positive(&format!("interface.{k}"), v)?;
    }
    non_negative("interface.ten_mpa", i.ten_mpa)?;
    non_negative("interface.coh_mpa", i.coh_mpa)?;
    angle("interface.fa_deg", i.fa_deg)?;
    angle("interface.dilation_deg", i.dilation_deg)?;
    unit_closed("interface.mcf", i.mcf)?;
    if let Some(v) = i.joint_dip_deg {
        check_range(
            "interface.joint_dip_deg",
            v,
            Bound::Closed(0.0),
            Bound::Closed(90.0),
        )?;
    }
    if let Some(v) = i.joint_dip_direction_deg {
        check_range(
            "interface.joint_dip_direction_deg",
            v,
            Bound::Closed(0.0),
            Bound::Open(360.0),
        )?;
    }
    if let Some(v) = i.fric {
        non_negative("interface.fric", v)?;
    }

    positive("scatter.weibull_modulus", f.scatter.weibull_modulus)?;
    non_negative("scatter.normal_cov", f.scatter.normal_cov)?;

    positive("platens.emod_gpa", f.platens.emod_gpa)?;
    positive("platens.kratio", f.platens.kratio)?;
    non_negative("platens.fric", f.platens.fric)?;

    f.engine.validate(d_max)?;

    let l = &f.loading;
    positive("loading.platen_speed_m_s", l.platen_speed_m_s)?;
    check_range(
        "loading.post_peak_fraction",
        l.post_peak_fraction,
        Bound::Open(0.0),
        Bound::Open(1.0),
    )?;
    check_range(
        "loading.max_axial_strain",
        l.max_axial_strain,
        Bound::Open(0.0),
        Bound::Open(1.0),
    )?;
    check_range(
        "loading.triaxial_plateau_strain",
        l.triaxial_plateau_strain,
        Bound::Closed(0.0),
        Bound::Open(1.0),
    )?;
    check_range(
        "loading.triaxial_plateau_rise",
        l.triaxial_plateau_rise,
        Bound::Open(0.0),
        Bound::Open(1.0),
    )?;
    if l.confinement_mpa.is_empty() {
        return Err(Issue::new(
            "loading.confinement_mpa",
            "expected at least one confining stress, got an empty array",
        ));
    }
    for (n, &c) in l.confinement_mpa.iter().enumerate() {
        non_negative(&format!("loading.confinement_mpa[{n}]"), c)?;
        if l.confinement_mpa[..n].contains(&c) {
            return Err(Issue::new(
                format!("loading.confinement_mpa[{n}]"),
                format!("expected distinct confining stresses, got {c} twice"),
            ));
        }
    }
    check_range(
        "loading.servo_alpha",
        l.servo_alpha,
        Bound::Open(0.0),
        Bound::Closed(1.0),
    )?;
    at_least_one("loading.history_interval_steps", l.history_interval_steps)?;
    if let Some(ratio) = l.brazilian_jaw_radius_ratio {
        if l.brazilian_jaws != BrazilianJawsKind::Curved {
            return Err(Issue::new(
                "loading.brazilian_jaw_radius_ratio",
                "only used with loading.brazilian_jaws = \"curved\"; set that too, or remove this key",
            ));
        }
        check_range(
            "loading.brazilian_jaw_radius_ratio",
            ratio,
            Bound::Open(1.0),
            Bound::Closed(100.0),
        )?;
    }

    let lab = &f.lab;
    check_targets("lab", lab)?;
    if let Some(c) = &lab.curve_csv
        && c.trim().is_empty()
    {
        return Err(Issue::new(
            "lab.curve_csv",
            "expected a file path, got an empty string",
        ));
    }
    if let Some(paper) = &f.paper {
        check_targets("paper", paper)?;
        if paper.curve_csv.is_some() {
            return Err(Issue::new(
                "paper.curve_csv",
                "not a key of [paper]: a stress–strain curve is given as lab.curve_csv",
            ));
        }
    }
    Ok(())
}

fn check_minerals(f: &MaterialFile) -> Result<(), Issue> {
    if f.minerals.is_empty() {
        return Err(Issue::new(
            "minerals",
            "expected at least one [minerals.<name>] table",
        ));
    }
    if f.minerals.len() > 255 {
        return Err(Issue::new(
            "minerals",
            format!("expected at most 255 minerals, got {}", f.minerals.len()),
        ));
    }
    for (name, m) in &f.minerals {
        if name.trim().is_empty() {
            return Err(Issue::new("minerals", "a mineral name must not be empty"));
        }
        let key = |k: &str| format!("minerals.{name}.{k}");
        check_range(
            &key("fraction"),
            m.fraction,
            Bound::Open(0.0),
            Bound::Closed(1.0),
        )?;
        for (k, v) in [
            ("crystal_size_mm", m.crystal_size_mm.value()),
            ("density_kg_m3", m.density_kg_m3),
            ("emod_gpa", m.emod_gpa.value()),
            ("kratio", m.kratio),
            ("pb_emod_gpa", m.pb_emod_gpa.value()),
            ("pb_kratio", m.pb_kratio),
            ("pb_rmul", m.pb_rmul),
        ] {
            positive(&key(k), v)?;
        }
        non_negative(
            &key("crystal_size_half_range_mm"),
            m.crystal_size_half_range_mm,
        )?;
        non_negative(&key("pb_ten_mpa"), m.pb_ten_mpa)?;
        non_negative(&key("pb_coh_mpa"), m.pb_coh_mpa)?;
        angle(&key("pb_fa_deg"), m.pb_fa_deg)?;
        unit_closed(&key("pb_mcf"), m.pb_mcf)?;
        if let Some(v) = m.fric {
            non_negative(&key("fric"), v)?;
        }
        for (k, v) in [
            ("fj_emod_gpa", m.fj_emod_gpa.map(|v| v.value())),
            ("fj_kratio", m.fj_kratio),
            ("fj_rmul", m.fj_rmul),
        ] {
            if let Some(v) = v {
                positive(&key(k), v)?;
            }
        }
        for (k, v) in [
            ("fj_ten_mpa", m.fj_ten_mpa.map(|v| v.value())),
            ("fj_coh_mpa", m.fj_coh_mpa.map(|v| v.value())),
            ("fj_fric", m.fj_fric),
        ] {
            if let Some(v) = v {
                non_negative(&key(k), v)?;
            }
        }
        if let Some(v) = m.fj_fa_deg {
            angle(&key("fj_fa_deg"), v)?;
        }
        if let Some(c) = &m.color
            && parse_color(c).is_none()
        {
            return Err(Issue::new(
                key("color"),
                format!(
                    "expected a colour name (red, purple, yellow, black, blue, orange, green, \
                     brown, grey, pink, olive, cyan, white) or \"#rrggbb\", got \"{c}\""
                ),
            ));
        }
    }
    let sum: f64 = f.minerals.iter().map(|(_, m)| m.fraction).sum();
    if (sum - 1.0).abs() > FRACTION_SUM_TOLERANCE {
        let terms: Vec<String> = f
            .minerals
            .iter()
            .map(|(n, m)| format!("{n} {}", m.fraction))
            .collect();
        return Err(Issue::new(
            "minerals",
            format!(
                "the mineral fractions must sum to 1 (± {FRACTION_SUM_TOLERANCE}), they sum to {sum:.4} ({})",
                terms.join(" + ")
            ),
        ));
    }
    Ok(())
}

/// Translate a serde error (with its path) into an [`Issue`] naming the full key path.
pub(crate) fn translate_serde_error(err: serde_path_to_error::Error<toml::de::Error>) -> Issue {
    let path = err.path().to_string();
    let mut key = if path == "." { String::new() } else { path };
    let raw = err.inner().message().to_string();
    let join = |key: &str, field: &str| {
        if key.is_empty() {
            field.to_string()
        } else if key == field || key.ends_with(&format!(".{field}")) {
            key.to_string()
        } else {
            format!("{key}.{field}")
        }
    };

    if let Some(rest) = raw.strip_prefix("unknown field ") {
        let (field, after) = split_ticked(rest);
        let allowed = ticked_list(after);
        key = join(&key, &field);
        let mut msg = if allowed.is_empty() {
            "unknown key: no keys are allowed here".to_string()
        } else {
            format!(
                "unknown key; the keys allowed here are: {}",
                allowed.join(", ")
            )
        };
        if let Some(best) = closest(&field, &allowed) {
            msg = format!(
                "unknown key (did you mean `{best}`?); the keys allowed here are: {}",
                allowed.join(", ")
            );
        }
        return Issue::new(key, msg);
    }
    if let Some(rest) = raw.strip_prefix("missing field ") {
        let (field, _) = split_ticked(rest);
        return Issue::new(join(&key, &field), "missing: this key is required");
    }
    if let Some(rest) = raw.strip_prefix("unknown variant ") {
        let (found, after) = split_ticked(rest);
        let allowed: Vec<String> = ticked_list(after)
            .into_iter()
            .map(|a| format!("\"{a}\""))
            .collect();
        return Issue::new(
            key,
            format!("expected one of {}, found \"{found}\"", allowed.join(", ")),
        );
    }
    for prefix in ["invalid type: ", "invalid value: "] {
        if let Some(rest) = raw.strip_prefix(prefix)
            && let Some((found, expected)) = rest.rsplit_once(", expected ")
        {
            return Issue::new(
                key,
                format!(
                    "expected {}, found {}",
                    describe_expected(expected),
                    describe_found(found)
                ),
            );
        }
    }
    Issue::new(key, raw)
}

/// `` `name`, rest `` → (name, rest).
fn split_ticked(s: &str) -> (String, &str) {
    let s = s.trim_start();
    if let Some(inner) = s.strip_prefix('`')
        && let Some(end) = inner.find('`')
    {
        return (inner[..end].to_string(), &inner[end + 1..]);
    }
    (s.to_string(), "")
}

/// Every `` `word` `` in `s`, in order.
fn ticked_list(s: &str) -> Vec<String> {
    s.split('`')
        .skip(1)
        .step_by(2)
        .map(str::to_string)
        .collect()
}

/// The allowed key closest to a misspelt one (edit distance ≤ 2, or a prefix relation).
fn closest(word: &str, allowed: &[String]) -> Option<String> {
    let mut best: Option<(usize, &String)> = None;
    for a in allowed {
        let d = if a.starts_with(word) || word.starts_with(a.as_str()) {
            1
        } else {
            edit_distance(word, a)
        };
        if d <= 2 && best.is_none_or(|(bd, _)| d < bd) {
            best = Some((d, a));
        }
    }
    best.map(|(_, a)| a.clone())
}

fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for i in 1..=a.len() {
        let mut cur = vec![i; b.len() + 1];
        for j in 1..=b.len() {
            let sub = prev[j - 1] + usize::from(a[i - 1] != b[j - 1]);
            cur[j] = sub.min(prev[j] + 1).min(cur[j - 1] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}

fn describe_expected(e: &str) -> String {
    match e.trim() {
        "f64" | "f32" => "a number".into(),
        "u64" | "u32" | "u16" | "u8" | "usize" => "a whole number ≥ 0".into(),
        "i64" | "i32" | "isize" => "a whole number".into(),
        "a boolean" | "bool" => "true or false".into(),
        "a string" | "string" => "a string".into(),
        "a sequence" => "an array".into(),
        "a map" => "a table".into(),
        other if other.starts_with("struct ") => "a table".into(),
        other if other.starts_with("enum ") || other.starts_with("variant ") => "a string".into(),
        other => other.to_string(),
    }
}

fn describe_found(u: &str) -> String {
    let u = u.trim();
    let value = || {
        u.split_once('`')
            .map(|(_, r)| r.trim_end_matches('`').to_string())
            .unwrap_or_default()
    };
    if u.starts_with("string") {
        "a string".into()
    } else if u.starts_with("integer") {
        format!("the whole number {}", value())
    } else if u.starts_with("floating point") {
        format!("the number {}", value())
    } else if u.starts_with("boolean") {
        format!("the boolean {}", value())
    } else if u.starts_with("sequence") {
        "an array".into()
    } else if u.starts_with("map") {
        "a table (or a date)".into()
    } else {
        u.to_string()
    }
}
