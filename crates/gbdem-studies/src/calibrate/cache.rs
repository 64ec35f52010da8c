//! The evaluation cache of a calibration: every evaluated parameter vector with its measured
//! properties, keyed by the exact bits of the vector, so that a re-run of the (deterministic)
//! optimizer meets the same vectors in the same order and replays them without running
//! anything until it reaches the first vector it has not seen.
//!
//! Serialised as JSON (the file writing is the caller's): numbers appear both readable and as
//! the hexadecimal bits of the f64 (`"3ff0000000000000"`), and the bits are what is read back,
//! so a replay is exact. A fingerprint of the setup (material, seeds, specimen, parameters'
//! meaning) guards against replaying a different calibration's results.

use serde_json::{Value, json};

use crate::error::{Result, StudyError};
use crate::properties::{Measure, Measured, Property};

/// Format tag of the cache file.
pub const FORMAT: &str = "gbdem-calibration-cache";
/// Version of the cache format.
pub const VERSION: u64 = 1;

/// One cached evaluation.
#[derive(Clone, Debug, PartialEq)]
pub struct CacheEntry {
    /// Order in which the evaluation was first made.
    pub index: usize,
    /// The parameter values (physical units, as in the overrides).
    pub params: Vec<f64>,
    /// What was measured.
    pub measured: Measured,
}

/// The cache.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct EvalCache {
    /// Fingerprint of the setup the entries belong to.
    pub fingerprint: String,
    /// The entries, in evaluation order.
    pub entries: Vec<CacheEntry>,
}

/// The exact key of a parameter vector.
pub fn key_of(params: &[f64]) -> Vec<u64> {
    params.iter().map(|x| x.to_bits()).collect()
}

fn bits(x: f64) -> String {
    format!("{:016x}", x.to_bits())
}

fn from_bits(v: &Value) -> Option<f64> {
    u64::from_str_radix(v.as_str()?, 16)
        .ok()
        .map(f64::from_bits)
}

fn finite(x: f64) -> Value {
    if x.is_finite() { json!(x) } else { Value::Null }
}

impl EvalCache {
    /// An empty cache for a setup.
    pub fn new(fingerprint: impl Into<String>) -> Self {
        EvalCache {
            fingerprint: fingerprint.into(),
            entries: Vec::new(),
        }
    }

    /// The entry of exactly these parameter values.
    pub fn get(&self, params: &[f64]) -> Option<&CacheEntry> {
        let k = key_of(params);
        self.entries.iter().find(|e| key_of(&e.params) == k)
    }

    /// Add (or replace) the entry of `params`.
    pub fn insert(&mut self, params: &[f64], measured: Measured) {
        let k = key_of(params);
        if let Some(e) = self.entries.iter_mut().find(|e| key_of(&e.params) == k) {
            e.measured = measured;
            return;
        }
        self.entries.push(CacheEntry {
            index: self.entries.len(),
            params: params.to_vec(),
            measured,
        });
    }

    /// As JSON text.
    pub fn to_json(&self) -> String {
        let entries: Vec<Value> = self
            .entries
            .iter()
            .map(|e| {
                let props: Vec<Value> = e
                    .measured
                    .values
                    .iter()
                    .map(|(p, m)| {
                        json!({
                            "property": p.key(),
                            "value": finite(m.value),
                            "value_bits": bits(m.value),
                            "std_bits": bits(m.std),
                            "n": m.n,
                        })
                    })
                    .collect();
                json!({
                    "index": e.index,
                    "params": e.params.iter().map(|x| finite(*x)).collect::<Vec<_>>(),
                    "params_bits": e.params.iter().map(|x| bits(*x)).collect::<Vec<_>>(),
                    "properties": props,
                    "mohr_coulomb_r_squared": match &e.measured.mohr_coulomb {
                        None => Value::Null,
                        Some(Ok(r2)) => json!({"r_squared_bits": bits(*r2)}),
                        Some(Err(msg)) => json!({"error": msg}),
                    },
                })
            })
            .collect();
        let v = json!({
            "format": FORMAT,
            "version": VERSION,
            "fingerprint": self.fingerprint,
            "evaluations": entries,
        });
        serde_json::to_string_pretty(&v).unwrap_or_default() + "\n"
    }

    /// Read a cache back; `origin` names the file in errors.
    pub fn from_json(text: &str, origin: &str) -> Result<EvalCache> {
        let bad =
            |m: &str| StudyError::input(origin, "", format!("not a gbdem calibration cache: {m}"));
        let v: Value = serde_json::from_str(text).map_err(|e| bad(&e.to_string()))?;
        if v.get("format").and_then(Value::as_str) != Some(FORMAT) {
            return Err(bad("no format tag"));
        }
        if v.get("version").and_then(Value::as_u64) != Some(VERSION) {
            return Err(bad("unsupported version"));
        }
        let fingerprint = v
            .get("fingerprint")
            .and_then(Value::as_str)
            .ok_or_else(|| bad("no fingerprint"))?
            .to_string();
        let mut cache = EvalCache::new(fingerprint);
        for (i, e) in v
            .get("evaluations")
            .and_then(Value::as_array)
            .ok_or_else(|| bad("no evaluations"))?
            .iter()
            .enumerate()
        {
            let params: Option<Vec<f64>> = e
                .get("params_bits")
                .and_then(Value::as_array)
                .map(|a| a.iter().map(from_bits).collect())
                .unwrap_or(None);
            let params =
                params.ok_or_else(|| bad(&format!("evaluation {i} has no params_bits")))?;
            let mut measured = Measured::default();
            for p in e
                .get("properties")
                .and_then(Value::as_array)
                .map(Vec::as_slice)
                .unwrap_or(&[])
            {
                let prop = p
                    .get("property")
                    .and_then(Value::as_str)
                    .and_then(Property::from_key)
                    .ok_or_else(|| bad(&format!("evaluation {i}: unknown property")))?;
                let value = p.get("value_bits").and_then(from_bits).unwrap_or(f64::NAN);
                let std = p.get("std_bits").and_then(from_bits).unwrap_or(f64::NAN);
                let n = p.get("n").and_then(Value::as_u64).unwrap_or(0) as usize;
                measured.values.push((prop, Measure { value, std, n }));
            }
            measured.mohr_coulomb = match e.get("mohr_coulomb_r_squared") {
                Some(Value::Object(m)) => match (m.get("r_squared_bits"), m.get("error")) {
                    (Some(b), _) => from_bits(b).map(Ok),
                    (None, Some(err)) => Some(Err(err.as_str().unwrap_or_default().to_string())),
                    _ => None,
                },
                _ => None,
            };
            cache.entries.push(CacheEntry {
                index: e
                    .get("index")
                    .and_then(Value::as_u64)
                    .map_or(i, |x| x as usize),
                params,
                measured,
            });
        }
        Ok(cache)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_is_bit_exact() {
        let mut c = EvalCache::new("abc");
        let m = Measured {
            values: vec![
                (
                    Property::Ucs,
                    Measure {
                        value: 0.1 + 0.2,
                        std: f64::NAN,
                        n: 2,
                    },
                ),
                (
                    Property::Young,
                    Measure {
                        value: 1.0 / 3.0,
                        std: 1e-300,
                        n: 1,
                    },
                ),
            ],
            mohr_coulomb: Some(Ok(0.987654321)),
        };
        c.insert(&[1.0 / 7.0, 2.5], m.clone());
        let back = EvalCache::from_json(&c.to_json(), "x").unwrap();
        assert_eq!(back.fingerprint, "abc");
        let e = back.get(&[1.0 / 7.0, 2.5]).unwrap();
        assert_eq!(e.params[0].to_bits(), (1.0f64 / 7.0).to_bits());
        assert_eq!(
            e.measured.get(Property::Ucs).to_bits(),
            (0.1f64 + 0.2).to_bits()
        );
        assert!(e.measured.measure(Property::Ucs).unwrap().std.is_nan());
        assert_eq!(e.measured.mohr_coulomb, Some(Ok(0.987654321)));
        assert!(back.get(&[1.0 / 7.0, 2.5000000000000004]).is_none());
        assert!(EvalCache::from_json("{}", "x").is_err());
    }
}
