//! The six macroscopic properties of a rock that the lab tests measure (the paper's Table 1),
//! and the one table type that holds a value for each: the material file's `[lab]` and
//! `[paper]` tables.
//!
//! A value is kept in the unit of its key (MPa, GPa, degrees), exactly as written in the file:
//! it is compared with measured values in the same units and written back unchanged.

use gbdem_units::{Deg, Gpa, Mpa};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// A Table-1 property.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Property {
    /// Uniaxial compressive strength (MPa), `ucs_mpa` of the UCS runs.
    Ucs,
    /// Brazilian tensile strength (MPa), `tensile_strength_mpa` of the Brazilian runs.
    TensileStrength,
    /// Young's modulus, tangent at 50 % of the peak (GPa), `young_gpa` of the UCS runs.
    Young,
    /// Poisson's ratio (–), `poisson` of the UCS runs.
    Poisson,
    /// Cohesion (MPa) of the Mohr–Coulomb line through the triaxial peaks.
    Cohesion,
    /// Friction angle (degrees) of that line.
    FrictionAngle,
}

/// The lab test a property needs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Needs {
    /// UCS runs.
    Ucs,
    /// Brazilian runs.
    Brazilian,
    /// Triaxial runs at every confinement.
    Triaxial,
}

impl Property {
    /// All six, in Table-1 order.
    pub const ALL: [Property; 6] = [
        Property::Ucs,
        Property::TensileStrength,
        Property::Young,
        Property::Poisson,
        Property::Cohesion,
        Property::FrictionAngle,
    ];

    /// The key (as in the material file's `[lab]` table and in calibration targets).
    pub fn key(self) -> &'static str {
        match self {
            Property::Ucs => "ucs_mpa",
            Property::TensileStrength => "tensile_strength_mpa",
            Property::Young => "young_gpa",
            Property::Poisson => "poisson",
            Property::Cohesion => "cohesion_mpa",
            Property::FrictionAngle => "friction_angle_deg",
        }
    }

    /// The property from its key.
    pub fn from_key(key: &str) -> Option<Property> {
        Property::ALL.into_iter().find(|p| p.key() == key)
    }

    /// Table label with unit.
    pub fn label(self) -> &'static str {
        match self {
            Property::Ucs => "UCS (MPa)",
            Property::TensileStrength => "Tensile strength (MPa)",
            Property::Young => "Elastic modulus E (GPa)",
            Property::Poisson => "Poisson's ratio ν",
            Property::Cohesion => "Cohesion c (MPa)",
            Property::FrictionAngle => "Friction angle φ (°)",
        }
    }

    /// Which test measures it.
    pub fn needs(self) -> Needs {
        match self {
            Property::Ucs | Property::Young | Property::Poisson => Needs::Ucs,
            Property::TensileStrength => Needs::Brazilian,
            Property::Cohesion | Property::FrictionAngle => Needs::Triaxial,
        }
    }

    /// Decimals used in tables.
    pub fn decimals(self) -> usize {
        match self {
            Property::Poisson => 3,
            Property::FrictionAngle => 1,
            _ => 2,
        }
    }
}

/// A value for each of the six properties, in the units of their keys; every one optional.
/// The `[lab]` table (with `curve_csv`) and the `[paper]` table (without).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct LabValues {
    /// Uniaxial compressive strength (MPa).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ucs_mpa: Option<Mpa>,
    /// (Brazilian) tensile strength (MPa).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tensile_strength_mpa: Option<Mpa>,
    /// Young's modulus (GPa).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub young_gpa: Option<Gpa>,
    /// Poisson's ratio, in (−1, 0.5).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub poisson: Option<f64>,
    /// Mohr–Coulomb cohesion (MPa).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cohesion_mpa: Option<Mpa>,
    /// Mohr–Coulomb friction angle (degrees), in [0, 90).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub friction_angle_deg: Option<Deg>,
    /// Lab stress–strain curve, a two-column CSV (`[lab]` only); a relative path is relative
    /// to the folder of the material file.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub curve_csv: Option<String>,
}

impl LabValues {
    /// The value of `p`, in the unit of its key.
    pub fn get(&self, p: Property) -> Option<f64> {
        match p {
            Property::Ucs => self.ucs_mpa.map(|v| v.value()),
            Property::TensileStrength => self.tensile_strength_mpa.map(|v| v.value()),
            Property::Young => self.young_gpa.map(|v| v.value()),
            Property::Poisson => self.poisson,
            Property::Cohesion => self.cohesion_mpa.map(|v| v.value()),
            Property::FrictionAngle => self.friction_angle_deg.map(|v| v.value()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The table's keys are the properties' keys (one spelling of each), plus `curve_csv`.
    #[test]
    fn the_table_keys_are_the_property_keys() {
        let mut v = LabValues::default();
        for (k, p) in Property::ALL.into_iter().enumerate() {
            let text = format!("{} = {}", p.key(), k + 1);
            v = toml::from_str(&text).unwrap_or_else(|e| panic!("{text}: {e}"));
            assert_eq!(v.get(p), Some((k + 1) as f64), "{}", p.key());
            assert_eq!(Property::from_key(p.key()), Some(p));
        }
        assert_eq!(v.curve_csv, None);
        let schema = schemars::schema_for!(LabValues);
        let json = serde_json::to_value(&schema).unwrap();
        let keys: Vec<String> = json["properties"]
            .as_object()
            .unwrap()
            .keys()
            .cloned()
            .collect();
        let mut expected: Vec<String> = Property::ALL.iter().map(|p| p.key().to_string()).collect();
        expected.push("curve_csv".into());
        expected.sort();
        let mut keys = keys;
        keys.sort();
        assert_eq!(keys, expected);
    }
}
