//! The key reference of the material file: every section and key with its type, default,
//! allowed values and meaning, taken from the schema's doc comments (through its JSON Schema,
//! [`schemars`]), so the reference cannot drift from the code.
//!
//! `gbdem keys` prints it; `docs/material_file.md` is [`reference_markdown`] (a test checks
//! that the committed page is current). Sections and keys follow the order of the built-in
//! `mudstone` preset (`gbdem preset mudstone`); keys the preset leaves out follow in
//! alphabetical order.

use serde_json::Value;

use super::MaterialFile;

/// One key of the material file.
#[derive(Clone, Debug, PartialEq)]
pub struct KeyDoc {
    /// Dotted key path (`minerals.<name>.pb_ten_mpa`; `<name>` stands for a mineral name).
    pub path: String,
    /// The TOML value type: `number`, `integer`, `string`, `boolean`, `list of numbers`, or
    /// `choice` for a string with fixed values ([`KeyDoc::choices`]).
    pub kind: String,
    /// For a string with fixed choices: each value and its meaning.
    pub choices: Vec<(String, String)>,
    /// Whether the file must give the key.
    pub required: bool,
    /// The default as TOML text, where the schema records a fixed one.
    pub default: Option<String>,
    /// What the key means (its doc comment; units, ranges and derived defaults included).
    pub description: String,
}

/// One `[section]` of the material file.
#[derive(Clone, Debug, PartialEq)]
pub struct SectionDoc {
    /// Dotted table path (`genesis`, `specimen.quick`, `minerals.<name>`); empty for the
    /// top-level keys.
    pub path: String,
    /// What the section holds.
    pub description: String,
    /// Whether the file must have the section.
    pub required: bool,
    /// Its keys.
    pub keys: Vec<KeyDoc>,
}

/// Every section of the material file with its keys.
pub fn material_reference() -> Vec<SectionDoc> {
    let root = serde_json::to_value(schemars::schema_for!(MaterialFile)).unwrap_or_default();
    let order = preset_order();
    let mut out = Vec::new();
    walk(&root, &root, "", "", true, &order, &mut out);
    out
}

/// Dotted paths (tables and keys) in the order of the `mudstone` preset, mineral names
/// replaced by `<name>`.
fn preset_order() -> Vec<String> {
    fn visit(t: &toml::Table, prefix: &str, out: &mut Vec<String>) {
        for (k, v) in t {
            let key = if prefix == "minerals" { "<name>" } else { k };
            let path = join(prefix, key);
            if !out.contains(&path) {
                out.push(path.clone());
            }
            if let toml::Value::Table(sub) = v {
                visit(sub, &path, out);
            }
        }
    }
    let mut out = Vec::new();
    if let Some(t) = super::preset("mudstone").and_then(|s| s.parse::<toml::Table>().ok()) {
        visit(&t, "", &mut out);
    }
    out
}

fn join(prefix: &str, key: &str) -> String {
    if prefix.is_empty() {
        key.to_string()
    } else {
        format!("{prefix}.{key}")
    }
}

/// The schema `s` with a `$ref` or a nullable `anyOf` resolved to its definition.
fn resolve<'a>(root: &'a Value, s: &'a Value) -> &'a Value {
    if let Some(r) = s.get("$ref").and_then(Value::as_str) {
        let name = r.trim_start_matches("#/$defs/");
        if let Some(d) = root.get("$defs").and_then(|d| d.get(name)) {
            return resolve(root, d);
        }
    }
    if let Some(alts) = s.get("anyOf").and_then(Value::as_array) {
        let real: Vec<&Value> = alts
            .iter()
            .filter(|a| a.get("type").and_then(Value::as_str) != Some("null"))
            .collect();
        if real.len() == 1 {
            return resolve(root, real[0]);
        }
    }
    s
}

fn is_table(s: &Value) -> bool {
    s.get("properties").is_some() || s.get("additionalProperties").is_some_and(Value::is_object)
}

fn text(s: &Value, key: &str) -> String {
    s.get(key)
        .and_then(Value::as_str)
        .unwrap_or_default()
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ")
}

/// A section doc without its leading "`[path]`: " (the page prints the path as the title).
fn strip_title(path: &str, description: &str) -> String {
    let d = description.trim();
    let d = d.strip_prefix(&format!("`[{path}]`:")).unwrap_or(d).trim();
    let mut c = d.chars();
    match c.next() {
        Some(f) => f.to_uppercase().chain(c).collect(),
        None => String::new(),
    }
}

fn walk(
    root: &Value,
    schema: &Value,
    path: &str,
    description: &str,
    required: bool,
    order: &[String],
    out: &mut Vec<SectionDoc>,
) {
    let s = resolve(root, schema);
    if let Some(item) = s.get("additionalProperties").filter(|v| v.is_object()) {
        // a table of named sub-tables ([minerals.<name>])
        let item_path = join(path, "<name>");
        let d = format!(
            "{description} {}",
            strip_title(&item_path, &text(resolve(root, item), "description"))
        );
        walk(root, item, &item_path, d.trim(), required, order, out);
        return;
    }
    let Some(props) = s.get("properties").and_then(Value::as_object) else {
        return;
    };
    let needed: Vec<&str> = s
        .get("required")
        .and_then(Value::as_array)
        .map(|a| a.iter().filter_map(Value::as_str).collect())
        .unwrap_or_default();
    let rank = |name: &str| {
        order
            .iter()
            .position(|p| *p == join(path, name))
            .unwrap_or(usize::MAX)
    };
    let mut names: Vec<&String> = props.keys().collect();
    names.sort_by(|a, b| rank(a).cmp(&rank(b)).then(a.cmp(b)));
    let mut section = SectionDoc {
        path: path.to_string(),
        description: strip_title(path, description),
        required,
        keys: Vec::new(),
    };
    let mut tables = Vec::new();
    for name in names {
        let p = &props[name];
        let key_required = needed.contains(&name.as_str());
        let body = resolve(root, p);
        if is_table(body) {
            tables.push((name, p, key_required));
            continue;
        }
        section
            .keys
            .push(key_doc(root, p, &join(path, name), key_required));
    }
    if !section.keys.is_empty() {
        out.push(section);
    }
    for (name, p, key_required) in tables {
        walk(
            root,
            p,
            &join(path, name),
            &text(p, "description"),
            key_required,
            order,
            out,
        );
    }
}

fn key_doc(root: &Value, p: &Value, path: &str, required: bool) -> KeyDoc {
    let body = resolve(root, p);
    let mut choices = Vec::new();
    if let Some(alts) = body.get("oneOf").and_then(Value::as_array) {
        for a in alts {
            if let Some(c) = a.get("const").and_then(Value::as_str) {
                // the variant docs start with the value itself: "`"laguerre"`: power diagram …"
                let d = text(a, "description");
                let d = d
                    .trim_start_matches(&format!("`\"{c}\"`:"))
                    .trim()
                    .to_string();
                choices.push((c.to_string(), d));
            }
        }
    }
    let kind = if !choices.is_empty() {
        "choice".to_string()
    } else {
        value_kind(root, body)
    };
    let mut description = text(p, "description");
    if description.is_empty() {
        description = text(body, "description");
    }
    KeyDoc {
        path: path.to_string(),
        kind,
        choices,
        required,
        default: p.get("default").map(toml_text),
        description,
    }
}

fn value_kind(root: &Value, s: &Value) -> String {
    let types: Vec<&str> = match s.get("type") {
        Some(Value::String(t)) => vec![t.as_str()],
        Some(Value::Array(a)) => a.iter().filter_map(Value::as_str).collect(),
        _ => Vec::new(),
    };
    match types.iter().find(|t| **t != "null") {
        Some(&"array") => {
            let item = s
                .get("items")
                .map(|i| value_kind(root, resolve(root, i)))
                .unwrap_or_default();
            format!("list of {item}s")
        }
        Some(t) => t.to_string(),
        None => "value".to_string(),
    }
}

/// A JSON default written as TOML.
fn toml_text(v: &Value) -> String {
    match v {
        Value::String(s) => format!("\"{s}\""),
        Value::Array(a) => format!(
            "[{}]",
            a.iter().map(toml_text).collect::<Vec<_>>().join(", ")
        ),
        other => other.to_string(),
    }
}

/// The reference for a terminal: one block per key, keys whose path contains `filter` only.
pub fn reference_text(filter: Option<&str>) -> String {
    let mut out = String::new();
    for s in material_reference() {
        for k in &s.keys {
            if filter.is_some_and(|f| !k.path.contains(f)) {
                continue;
            }
            let mut facts = vec![k.kind.clone()];
            if k.required {
                facts.push("required".into());
            }
            if let Some(d) = &k.default {
                facts.push(format!("default {d}"));
            }
            out.push_str(&format!("{}  ({})\n", k.path, facts.join(", ")));
            out.push_str(&format!("    {}\n", k.description));
            for (value, meaning) in &k.choices {
                out.push_str(&format!("    \"{value}\": {meaning}\n"));
            }
        }
    }
    out
}

fn cell(s: &str) -> String {
    s.replace('|', "\\|")
}

/// The reference as the Markdown page `docs/material_file.md`.
pub fn reference_markdown() -> String {
    let mut out = String::from(
        "# Material-file reference\n\n\
         <!-- generated by `gbdem keys --markdown > docs/material_file.md`; a test checks it is current -->\n\n\
         A material file is TOML; `gbdem preset mudstone` prints a complete one, `gbdem check FILE`\n\
         validates one, and `--set key.path=value` changes one key for a single command. Units are\n\
         in the key names (`_mm`, `_mpa`, `_gpa`, `_deg`, `_kg_m3`, `_m_s`); the engine converts to SI.\n\
         Unknown keys are errors. Sections and keys follow the order of the mudstone preset.\n\
         Every number must be finite; one whose key names a unit is at most 10⁴ GPa, 10⁶ MPa,\n\
         10⁵ mm or 10³ m/s.\n\
         \"physics.md\" is the project's physics reference, [docs/physics.md](physics.md) (formulas and the paper's open points, §15).\n\
         `gbdem keys [FILTER]` prints the same on the terminal.\n",
    );
    for s in material_reference() {
        let title = if s.path.is_empty() {
            "Top level".to_string()
        } else {
            format!("`[{}]`", s.path)
        };
        out.push_str(&format!("\n## {title}\n\n"));
        let mut intro = s.description.clone();
        if !s.path.is_empty() {
            intro.push_str(if s.required {
                " Required."
            } else {
                " Optional."
            });
        }
        if !intro.trim().is_empty() {
            out.push_str(&format!("{}\n\n", intro.trim()));
        }
        out.push_str("| key | type | default | meaning |\n|---|---|---|---|\n");
        for k in &s.keys {
            let name = k.path.rsplit('.').next().unwrap_or(&k.path);
            let default = match (&k.default, k.required) {
                (Some(d), _) => format!("`{}`", cell(d)),
                (None, true) => "required".into(),
                (None, false) => "optional".into(),
            };
            let mut meaning = cell(&k.description);
            if !k.choices.is_empty() {
                let list: Vec<String> = k
                    .choices
                    .iter()
                    .map(|(v, m)| format!("`\"{v}\"`: {}", cell(m.trim_end_matches('.'))))
                    .collect();
                meaning.push_str(&format!(" Values: {}", list.join("; ")));
            }
            out.push_str(&format!(
                "| `{name}` | {} | {default} | {meaning} |\n",
                k.kind
            ));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Leaf key paths of a TOML table, mineral names replaced by `<name>`.
    fn leaves(t: &toml::Table, prefix: &str, out: &mut Vec<String>) {
        for (k, v) in t {
            let key = if prefix == "minerals" { "<name>" } else { k };
            let path = join(prefix, key);
            match v {
                toml::Value::Table(sub) => leaves(sub, &path, out),
                _ => out.push(path),
            }
        }
    }

    #[test]
    fn every_key_of_the_preset_is_documented() {
        let keys: Vec<String> = material_reference()
            .iter()
            .flat_map(|s| s.keys.iter().map(|k| k.path.clone()))
            .collect();
        let text = super::super::preset("mudstone").unwrap();
        let mut preset = Vec::new();
        leaves(&text.parse::<toml::Table>().unwrap(), "", &mut preset);
        assert!(preset.len() > 60, "{} preset keys", preset.len());
        for p in &preset {
            assert!(
                keys.contains(p),
                "{p} is in the preset but not in the reference"
            );
        }
        // keys the preset leaves out are documented too
        for p in [
            "genesis.contact_emod_gpa",
            "minerals.<name>.fric",
            "grains.count",
        ] {
            assert!(keys.contains(&p.to_string()), "{p} missing");
        }
        // every documented key has a meaning and no key is listed twice
        let refs = material_reference();
        for k in refs.iter().flat_map(|s| &s.keys) {
            assert!(!k.description.is_empty(), "{} has no description", k.path);
        }
        let mut sorted = keys.clone();
        sorted.sort();
        sorted.dedup();
        assert_eq!(sorted.len(), keys.len());
    }

    /// One definition of each unit: a key's suffix (`_mm`, `_mpa`, `_gpa`, `_deg`) and the type
    /// that converts it ([`gbdem_units::Mm`], …) agree, both ways, in every table.
    #[test]
    fn every_unit_suffix_has_its_unit_type() {
        let root = serde_json::to_value(schemars::schema_for!(MaterialFile)).unwrap();
        let unit_of = |name: &str| {
            [
                ("_mm", "Mm"),
                ("_mpa", "Mpa"),
                ("_gpa", "Gpa"),
                ("_deg", "Deg"),
            ]
            .into_iter()
            .find(|(suffix, _)| name.ends_with(suffix))
            .map(|(_, t)| t)
        };
        // the definition a property refers to, through Option and lists
        fn target(p: &Value) -> Option<String> {
            if let Some(r) = p.get("$ref").and_then(Value::as_str) {
                return Some(r.trim_start_matches("#/$defs/").to_string());
            }
            if let Some(alts) = p.get("anyOf").and_then(Value::as_array) {
                return alts.iter().find_map(target);
            }
            p.get("items").and_then(target)
        }
        let mut checked = 0;
        let mut tables: Vec<&Value> = vec![&root];
        tables.extend(root["$defs"].as_object().unwrap().values());
        for t in tables {
            let Some(props) = t.get("properties").and_then(Value::as_object) else {
                continue;
            };
            for (name, p) in props {
                let found = target(p);
                let is_unit = |d: &str| ["Mm", "Mpa", "Gpa", "Deg"].contains(&d);
                match unit_of(name) {
                    Some(u) => {
                        assert_eq!(found.as_deref(), Some(u), "key `{name}`");
                        checked += 1;
                    }
                    None => assert!(
                        !found.as_deref().is_some_and(is_unit),
                        "key `{name}` has a unit type but no unit suffix"
                    ),
                }
            }
        }
        assert!(checked >= 40, "only {checked} unit keys found");
    }

    #[test]
    fn kinds_defaults_and_choices_come_from_the_schema() {
        let refs = material_reference();
        let key = |p: &str| {
            refs.iter()
                .flat_map(|s| &s.keys)
                .find(|k| k.path == p)
                .cloned()
                .unwrap_or_else(|| panic!("{p} missing"))
        };
        let porosity = key("genesis.porosity");
        assert_eq!(porosity.kind, "number");
        assert_eq!(porosity.default.as_deref(), Some("0.35"));
        assert!(!porosity.required);
        let ten = key("minerals.<name>.pb_ten_mpa");
        assert!(ten.required);
        assert_eq!(ten.default, None);
        assert_eq!(
            key("minerals.<name>.pb_rmul").default.as_deref(),
            Some("1.0")
        );
        let kin = key("interface.joint_kinematics");
        assert_eq!(kin.kind, "choice");
        assert!(
            kin.choices[1].1.starts_with("centre displacement only"),
            "{:?}",
            kin.choices
        );
        let values: Vec<&str> = kin.choices.iter().map(|(v, _)| v.as_str()).collect();
        assert_eq!(values, ["contact-point", "translational"]);
        // a default left out of written files is not recorded; the meaning states it
        assert_eq!(kin.default, None);
        assert!(kin.description.contains("(default)"));
        assert_eq!(
            key("interface.joint_normal").default.as_deref(),
            Some("\"facet\"")
        );
        let conf = key("loading.confinement_mpa");
        assert_eq!(conf.kind, "list of numbers");
        assert_eq!(conf.default.as_deref(), Some("[1.0, 2.0, 4.0]"));
        assert_eq!(key("scatter.stiffness").kind, "boolean");
        assert_eq!(key("genesis.seed").kind, "integer");
        // sections in preset order, sub-tables after their parent's keys
        let paths: Vec<&str> = refs.iter().map(|s| s.path.as_str()).collect();
        let at = |p: &str| paths.iter().position(|x| *x == p).unwrap();
        assert!(at("") < at("specimen"));
        assert!(at("specimen") < at("specimen.quick"));
        assert!(at("specimen.quick") < at("particles"));
        assert!(at("genesis") < at("minerals.<name>"));
        assert!(at("minerals.<name>") < at("interface"));
        // within a section: the preset's order
        let genesis = &refs[at("genesis")];
        assert_eq!(genesis.keys[0].path, "genesis.porosity");
    }

    #[test]
    fn the_docs_page_is_current() {
        let committed = include_str!("../../../docs/material_file.md");
        assert!(
            committed == reference_markdown(),
            "docs/material_file.md is out of date: run `cargo run --release -- keys --markdown > docs/material_file.md`"
        );
    }

    #[test]
    fn the_terminal_reference_filters_by_path() {
        let all = reference_text(None);
        let pb = reference_text(Some("pb_ten"));
        assert!(pb.contains("minerals.<name>.pb_ten_mpa  (number, required)"));
        assert!(!pb.contains("genesis.porosity"));
        assert!(all.len() > 10 * pb.len());
        assert!(reference_text(Some("no-such-key")).is_empty());
    }
}
