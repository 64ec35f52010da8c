//! `--set key.path=value` overrides on the TOML table of a material file.
//!
//! * The key path is dotted (`minerals.clay.pb_ten_mpa`, `loading.confinement_mpa`); every
//!   segment is a bare TOML key (mineral names used with `--set` cannot contain dots).
//!   Missing intermediate tables are created; a path through a value that is not a table is an
//!   error. A key that is not in the schema is accepted here and rejected by the validation
//!   that follows, naming the key.
//! * The value is parsed as a TOML value: a number (`16`, `1.5e6`), a boolean, a quoted
//!   string, an array (`[1, 2, 4]`) or an inline table. Anything that does not parse (a bare
//!   word such as `prism` or `weibull`) is taken as a string.
//! * **Fraction rule:** setting `minerals.<name>.fraction = f` (with f in [0, 1]) rescales the
//!   fractions of all other minerals by one factor (1 − f)/Σ others, so the sum stays 1 and
//!   their mutual ratios are kept. Overrides apply in order, so after several fraction
//!   overrides the last one holds exactly and the earlier ones are rescaled by the later.

use toml::{Table, Value};

use super::error::ConfigError;

/// The `file` label of errors in an override string itself.
pub const OVERRIDE_ORIGIN: &str = "--set";

/// A `key.path=value` string split into its key segments and parsed value.
#[derive(Clone, Debug, PartialEq)]
pub struct Override {
    /// Key path segments, e.g. `["minerals", "clay", "fraction"]`.
    pub path: Vec<String>,
    /// The parsed value.
    pub value: Value,
}

impl Override {
    /// Parse `key.path=value`.
    pub fn parse(s: &str) -> Result<Override, ConfigError> {
        let Some((key, value)) = s.split_once('=') else {
            return Err(ConfigError::new(
                OVERRIDE_ORIGIN,
                s.trim(),
                "expected KEY.PATH=VALUE (no `=` found)",
            ));
        };
        let key = key.trim();
        let path: Vec<String> = key.split('.').map(|p| p.trim().to_string()).collect();
        if path.iter().any(|p| p.is_empty()) {
            return Err(ConfigError::new(
                OVERRIDE_ORIGIN,
                key,
                "expected a dotted key path such as minerals.clay.pb_ten_mpa (empty segment)",
            ));
        }
        Ok(Override {
            path,
            value: parse_value(value.trim()),
        })
    }

    /// The dotted key path.
    pub fn key(&self) -> String {
        self.path.join(".")
    }
}

/// A TOML value from an override's right-hand side; bare words become strings.
pub fn parse_value(s: &str) -> Value {
    match format!("v = {s}").parse::<Table>() {
        Ok(mut t) if t.len() == 1 => t
            .remove("v")
            .unwrap_or_else(|| Value::String(s.to_string())),
        _ => Value::String(s.to_string()),
    }
}

/// Apply `key.path=value` overrides, in order, to the TOML table of a material file (see the
/// module documentation for the value syntax and the fraction rule).
pub fn apply_overrides<S: AsRef<str>>(
    table: &mut Table,
    overrides: &[S],
) -> Result<(), ConfigError> {
    for s in overrides {
        let o = Override::parse(s.as_ref())?;
        apply_one(table, &o)?;
    }
    Ok(())
}

/// Apply one parsed override.
pub fn apply_one(table: &mut Table, o: &Override) -> Result<(), ConfigError> {
    let err = |msg: String| ConfigError::new(OVERRIDE_ORIGIN, o.key(), msg);
    let (last, parents) = o
        .path
        .split_last()
        .ok_or_else(|| err("empty key path".into()))?;
    let mut t: &mut Table = table;
    for (depth, seg) in parents.iter().enumerate() {
        let entry = t
            .entry(seg.clone())
            .or_insert_with(|| Value::Table(Table::new()));
        t = match entry {
            Value::Table(inner) => inner,
            other => {
                return Err(err(format!(
                    "{} is {}, not a table, so it has no key `{}`",
                    o.path[..=depth].join("."),
                    type_name(other),
                    o.path[depth + 1]
                )));
            }
        };
    }
    t.insert(last.clone(), o.value.clone());

    if o.path.len() == 3 && o.path[0] == "minerals" && o.path[2] == "fraction" {
        rescale_fractions(table, &o.path[1], &o.value).map_err(err)?;
    }
    Ok(())
}

fn number(v: &Value) -> Option<f64> {
    match v {
        Value::Float(x) => Some(*x),
        Value::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

/// Rescale the fractions of all minerals other than `name` so that the sum is 1.
fn rescale_fractions(table: &mut Table, name: &str, value: &Value) -> Result<(), String> {
    // a non-number is left for the validation to report as a type error
    let Some(f) = number(value) else {
        return Ok(());
    };
    if !(0.0..=1.0).contains(&f) {
        return Err(format!(
            "expected a number in [0, 1] (the other minerals are rescaled so that the fractions sum to 1), got {f}"
        ));
    }
    let Some(Value::Table(minerals)) = table.get_mut("minerals") else {
        return Ok(());
    };
    let others: f64 = minerals
        .iter()
        .filter(|(n, _)| n.as_str() != name)
        .filter_map(|(_, m)| {
            m.as_table()
                .and_then(|m| m.get("fraction"))
                .and_then(number)
        })
        .sum();
    if others <= 0.0 {
        return Ok(());
    }
    let factor = (1.0 - f) / others;
    for (n, m) in minerals.iter_mut() {
        if n.as_str() == name {
            continue;
        }
        if let Some(m) = m.as_table_mut()
            && let Some(old) = m.get("fraction").and_then(number)
        {
            m.insert("fraction".into(), Value::Float(old * factor));
        }
    }
    Ok(())
}

fn type_name(v: &Value) -> &'static str {
    match v {
        Value::String(_) => "a string",
        Value::Integer(_) => "a whole number",
        Value::Float(_) => "a number",
        Value::Boolean(_) => "a boolean",
        Value::Datetime(_) => "a date",
        Value::Array(_) => "an array",
        Value::Table(_) => "a table",
    }
}
