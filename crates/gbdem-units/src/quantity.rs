//! The unit newtypes: a number as written under a unit-suffixed key, SI on use.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// The units of the unit-suffixed keys, with the cap each accepts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Unit {
    /// Millimetres (`_mm`).
    Mm,
    /// Megapascals (`_mpa`).
    Mpa,
    /// Gigapascals (`_gpa`).
    Gpa,
    /// Metres per second (`_m_s`).
    MetresPerSecond,
    /// Degrees (`_deg`), converted to radians on use.
    Deg,
}

impl Unit {
    /// The unit of a key, from the suffix of its name (`None` for a dimensionless key).
    pub fn of_key(key: &str) -> Option<Unit> {
        [
            ("_gpa", Unit::Gpa),
            ("_mpa", Unit::Mpa),
            ("_mm", Unit::Mm),
            ("_m_s", Unit::MetresPerSecond),
            ("_deg", Unit::Deg),
        ]
        .into_iter()
        .find(|(suffix, _)| key.ends_with(suffix))
        .map(|(_, u)| u)
    }

    /// The largest value a key in this unit accepts: 10⁴ GPa (diamond is about 10³), 10⁶ MPa,
    /// 10⁵ mm (100 m), 10³ m/s, 360°.
    pub fn cap(self) -> f64 {
        match self {
            Unit::Deg => 360.0,
            Unit::Gpa => 1.0e4,
            Unit::Mpa => 1.0e6,
            Unit::Mm => 1.0e5,
            Unit::MetresPerSecond => 1.0e3,
        }
    }

    /// The factor from this unit to SI (degrees: to radians, π/180; [`Deg::rad`] uses
    /// `f64::to_radians`).
    pub fn to_si(self) -> f64 {
        match self {
            Unit::Deg => std::f64::consts::PI / 180.0,
            Unit::Gpa => 1e9,
            Unit::Mpa => 1e6,
            Unit::Mm => 1e-3,
            Unit::MetresPerSecond => 1.0,
        }
    }
}

/// A number as written under a key: a plain `f64` or one of the unit newtypes. The range
/// checks take any of them.
pub trait Written: Copy {
    /// The number in the key's own unit.
    fn written(self) -> f64;
}

impl Written for f64 {
    fn written(self) -> f64 {
        self
    }
}

macro_rules! quantity {
    ($(#[$doc:meta])* $name:ident, $unit:expr, $si:ident, $si_doc:literal) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, Default, PartialEq, PartialOrd, Serialize, Deserialize, JsonSchema)]
        #[serde(transparent)]
        pub struct $name(pub f64);

        impl $name {
            /// The unit of this quantity's keys.
            pub const UNIT: Unit = $unit;

            #[doc = $si_doc]
            pub fn $si(self) -> f64 {
                self.0 * $unit.to_si()
            }

            /// The number as written under the key, in the key's unit.
            pub fn value(self) -> f64 {
                self.0
            }
        }

        impl Written for $name {
            fn written(self) -> f64 {
                self.0
            }
        }

        impl std::fmt::Display for $name {
            /// The number as written (without the unit, which the key names).
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                self.0.fmt(f)
            }
        }
    };
}

/// An angle written in degrees (a `_deg` key).
#[derive(
    Clone, Copy, Debug, Default, PartialEq, PartialOrd, Serialize, Deserialize, JsonSchema,
)]
#[serde(transparent)]
pub struct Deg(pub f64);

impl Deg {
    /// The unit of this quantity's keys.
    pub const UNIT: Unit = Unit::Deg;

    /// The angle in radians (`f64::to_radians`).
    pub fn rad(self) -> f64 {
        self.0.to_radians()
    }

    /// The angle in degrees, as written under the key.
    pub fn value(self) -> f64 {
        self.0
    }
}

impl Written for Deg {
    fn written(self) -> f64 {
        self.0
    }
}

impl std::fmt::Display for Deg {
    /// The number as written (without the unit, which the key names).
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.0.fmt(f)
    }
}

quantity!(
    /// A length written in millimetres (a `_mm` key).
    Mm,
    Unit::Mm,
    m,
    "The length in metres (× 10⁻³)."
);
quantity!(
    /// A stress or strength written in megapascals (a `_mpa` key).
    Mpa,
    Unit::Mpa,
    pa,
    "The stress in pascals (× 10⁶)."
);
quantity!(
    /// A modulus written in gigapascals (a `_gpa` key).
    Gpa,
    Unit::Gpa,
    pa,
    "The modulus in pascals (× 10⁹)."
);

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, Serialize, Deserialize, PartialEq)]
    struct Keys {
        stress_mpa: Mpa,
        length_mm: Mm,
        modulus_gpa: Gpa,
    }

    /// A quantity reads and writes the bare number, and converts with the factor of its unit.
    #[test]
    fn quantities_keep_the_written_number_and_convert_on_use() {
        let text = "stress_mpa = 0.1\nlength_mm = 0.96\nmodulus_gpa = 2.56\n";
        let k: Keys = toml::from_str(text).unwrap();
        assert_eq!(k.stress_mpa.pa(), 0.1 * 1e6);
        assert_eq!(k.length_mm.m(), 0.96 * 1e-3);
        assert_eq!(k.modulus_gpa.pa(), 2.56 * 1e9);
        // the reason the number is kept as written: SI and back is not always the identity
        assert_ne!(k.length_mm.m() * 1e3, 0.96);
        assert_ne!(k.stress_mpa.pa() * 1e-6, 0.1);
        assert_eq!(toml::to_string(&k).unwrap(), text);
        assert_eq!(Unit::of_key("emod_gpa"), Some(Unit::Gpa));
        assert_eq!(
            Unit::of_key("platen_speed_m_s"),
            Some(Unit::MetresPerSecond)
        );
        assert_eq!(Unit::of_key("porosity"), None);
    }

    /// The schema of a quantity is a plain number (the key reference shows `number`).
    #[test]
    fn a_quantity_is_a_number_in_the_schema() {
        let s = serde_json::to_value(schemars::schema_for!(Mpa)).unwrap();
        assert_eq!(s["type"], "number", "{s}");
    }
}
