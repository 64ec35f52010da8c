//! The range check every key shares.

use std::fmt;

use crate::quantity::{Unit, Written};

/// A key whose value is out of range: the key's full path and what was expected.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct KeyError {
    /// The key, e.g. `genesis.porosity`.
    pub key: String,
    /// What was expected and what was found.
    pub message: String,
}

impl KeyError {
    /// An error of `key`.
    pub fn new(key: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            key: key.into(),
            message: message.into(),
        }
    }
}

impl fmt::Display for KeyError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.key, self.message)
    }
}

impl std::error::Error for KeyError {}

/// One end of an interval: its value and whether it is included.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Bound {
    /// The end is excluded.
    Open(f64),
    /// The end is included.
    Closed(f64),
    /// No bound on this side.
    None,
}

/// Check that the value `v` of `key` is finite and inside (`lo`, `hi`); an open upper end
/// still gets the cap of the key's unit ([`Unit::of_key`], [`Unit::cap`]).
pub fn check(key: &str, v: impl Written, lo: Bound, hi: Bound) -> Result<(), KeyError> {
    let v = v.written();
    check_bounds(key, v, lo, hi)?;
    match (hi, Unit::of_key(key)) {
        (Bound::None, Some(unit)) if v > unit.cap() => Err(KeyError::new(
            key,
            format!(
                "expected a number ≤ {} (the largest this unit accepts), got {v}",
                unit.cap()
            ),
        )),
        _ => Ok(()),
    }
}

fn check_bounds(key: &str, v: f64, lo: Bound, hi: Bound) -> Result<(), KeyError> {
    let lo_ok = match lo {
        Bound::Open(a) => v > a,
        Bound::Closed(a) => v >= a,
        Bound::None => true,
    };
    let hi_ok = match hi {
        Bound::Open(b) => v < b,
        Bound::Closed(b) => v <= b,
        Bound::None => true,
    };
    if v.is_finite() && lo_ok && hi_ok {
        return Ok(());
    }
    let expected = match (lo, hi) {
        (Bound::Open(a), Bound::None) => format!("a number > {a}"),
        (Bound::Closed(a), Bound::None) => format!("a number ≥ {a}"),
        (Bound::None, Bound::None) => "a finite number".to_string(),
        (lo, hi) => {
            let (l, a) = match lo {
                Bound::Open(a) => ("(", a.to_string()),
                Bound::Closed(a) => ("[", a.to_string()),
                Bound::None => ("(", "−∞".to_string()),
            };
            let (r, b) = match hi {
                Bound::Open(b) => (")", b.to_string()),
                Bound::Closed(b) => ("]", b.to_string()),
                Bound::None => (")", "∞".to_string()),
            };
            format!("a number in {l}{a}, {b}{r}")
        }
    };
    Err(KeyError::new(key, format!("expected {expected}, got {v}")))
}

/// `v` > 0 (and finite, within its unit's cap).
pub fn positive(key: &str, v: impl Written) -> Result<(), KeyError> {
    check(key, v, Bound::Open(0.0), Bound::None)
}

/// `v` ≥ 0 (and finite, within its unit's cap).
pub fn non_negative(key: &str, v: impl Written) -> Result<(), KeyError> {
    check(key, v, Bound::Closed(0.0), Bound::None)
}

/// `v` ≤ the value `bound` of another key `bound_key` (e.g. a length at most the largest
/// particle diameter).
pub fn at_most_key(
    key: &str,
    v: impl Written,
    bound_key: &str,
    bound: impl Written,
) -> Result<(), KeyError> {
    let (v, bound) = (v.written(), bound.written());
    if v <= bound {
        return Ok(());
    }
    Err(KeyError::new(
        key,
        format!("expected at most {bound_key} = {bound}, got {v}"),
    ))
}

/// A whole number ≥ 1.
pub fn at_least_one(key: &str, v: u64) -> Result<(), KeyError> {
    if v >= 1 {
        Ok(())
    } else {
        Err(KeyError::new(key, "expected a whole number ≥ 1, got 0"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_name_the_key_the_interval_and_the_value() {
        let e = check("genesis.porosity", 1.0, Bound::Open(0.0), Bound::Open(1.0)).unwrap_err();
        assert_eq!(
            e.to_string(),
            "genesis.porosity: expected a number in (0, 1), got 1"
        );
        let e = positive("a.emod_gpa", 2e4).unwrap_err();
        assert!(e.message.contains("≤ 10000"), "{e}");
        assert!(non_negative("a.b", f64::NAN).is_err());
        assert!(non_negative("a.b", 0.0).is_ok());
        assert!(at_least_one("a.n", 0).is_err());
    }
}
