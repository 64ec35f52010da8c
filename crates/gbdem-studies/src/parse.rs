//! Parsing of the study files (TOML) into serde structs, with errors that name the file, the
//! line of a syntax error, and the full key path of a wrong or unknown key. No I/O: the text
//! is handed in.

use std::path::Path;

use serde::de::DeserializeOwned;

use crate::error::{Result, StudyError};

/// Parse `text` (from `origin`, for messages) into `T`. Unknown keys and wrong types are input
/// errors naming the key path (`parameter[0].values: invalid type …`).
pub fn parse_toml<T: DeserializeOwned>(text: &str, origin: &Path) -> Result<T> {
    let table = gbdem_config::parse_table(text, origin)?;
    serde_path_to_error::deserialize(table).map_err(|e| {
        let path = e.path().to_string();
        let mut key = if path == "." { String::new() } else { path };
        let raw = e.inner().message().trim().to_string();
        // serde reports an unknown or missing field at its parent: put the field in the key
        for prefix in ["unknown field ", "missing field "] {
            if let Some(rest) = raw.strip_prefix(prefix)
                && let Some(field) = rest.split('`').nth(1)
                && !key.ends_with(field)
            {
                key = if key.is_empty() {
                    field.to_string()
                } else {
                    format!("{key}.{field}")
                };
            }
        }
        StudyError::input(origin, key, raw)
    })
}

/// A TOML value as it is written in a `key=value` override (strings quoted, numbers in their
/// shortest exact form).
pub fn toml_value_text(v: &toml::Value) -> String {
    match v {
        toml::Value::Float(x) => format_float(*x),
        other => other.to_string(),
    }
}

/// A float in TOML syntax with every digit needed to read it back exactly (`0.45`, `1.0`,
/// `1e-7`, `inf`, `nan`).
pub fn format_float(x: f64) -> String {
    if x.is_nan() {
        "nan".into()
    } else if x.is_infinite() {
        if x > 0.0 { "inf".into() } else { "-inf".into() }
    } else {
        format!("{x:?}")
    }
}

/// The number a TOML value holds (integers converted), if it is one.
pub fn toml_number(v: &toml::Value) -> Option<f64> {
    match v {
        toml::Value::Float(x) => Some(*x),
        toml::Value::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

/// The value at a dotted key path in a TOML table.
pub fn lookup<'a>(table: &'a toml::Table, key: &str) -> Option<&'a toml::Value> {
    let mut parts = key.split('.');
    let first = parts.next()?;
    let mut v = table.get(first)?;
    for p in parts {
        v = v.as_table()?.get(p)?;
    }
    Some(v)
}

/// Expand a key pattern whose segments may be `*` (any key of the table at that level) into
/// the matching key paths that exist in `table`, in the table's order.
pub fn expand_pattern(table: &toml::Table, pattern: &str) -> Vec<String> {
    fn walk(t: &toml::Table, segs: &[&str], prefix: &str, out: &mut Vec<String>) {
        let Some((first, rest)) = segs.split_first() else {
            return;
        };
        let join = |k: &str| {
            if prefix.is_empty() {
                k.to_string()
            } else {
                format!("{prefix}.{k}")
            }
        };
        let keys: Vec<&String> = if *first == "*" {
            t.keys().collect()
        } else {
            t.keys().filter(|k| k.as_str() == *first).collect()
        };
        for k in keys {
            let Some(v) = t.get(k.as_str()) else {
                continue;
            };
            if rest.is_empty() {
                out.push(join(k));
            } else if let Some(inner) = v.as_table() {
                walk(inner, rest, &join(k), out);
            }
        }
    }
    let segs: Vec<&str> = pattern.split('.').collect();
    let mut out = Vec::new();
    walk(table, &segs, "", &mut out);
    out
}

/// FNV-1a (64 bit) of some bytes: a stable hash for folder names and fingerprints (the
/// standard library's hasher is not promised to stay the same across Rust releases).
pub fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floats_keep_every_digit_and_stay_toml() {
        for x in [0.45, 1.0, 1e-7, 25000.0, 0.1 + 0.2] {
            let s = format_float(x);
            let v: toml::Table = format!("v = {s}").parse().unwrap();
            assert_eq!(v["v"].as_float(), Some(x), "{s}");
        }
    }

    #[test]
    fn patterns_expand_in_table_order() {
        let t: toml::Table = "[m.a]\nx = 1\n[m.b]\nx = 2\ny = 3\n[n]\nx = 4\n"
            .parse()
            .unwrap();
        assert_eq!(expand_pattern(&t, "m.*.x"), vec!["m.a.x", "m.b.x"]);
        assert_eq!(expand_pattern(&t, "m.*.y"), vec!["m.b.y"]);
        assert_eq!(expand_pattern(&t, "n.x"), vec!["n.x"]);
        assert!(expand_pattern(&t, "q.*").is_empty());
        assert_eq!(lookup(&t, "m.b.y").and_then(toml_number), Some(3.0));
    }

    #[test]
    fn fnv_is_stable() {
        assert_eq!(fnv1a(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a(b"a"), 0xaf63_dc4c_8601_ec8c);
    }
}
