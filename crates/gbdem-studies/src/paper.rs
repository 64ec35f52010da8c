//! The numbers of the seed paper, Wang, Zhao, Liang, Lan & Lu (2025), "Deformation mechanism
//! of soft rock based on mineral crystal models", Scientific Reports — only what the
//! reproduction report compares against. Stresses in MPa, E in GPa, angles in degrees,
//! shares in per cent.

use crate::properties::Property;

/// Table 1, "Numerical simulation" column (the paper's PFC-GBM).
pub fn table1_simulation(p: Property) -> f64 {
    match p {
        Property::Ucs => 9.91,
        Property::TensileStrength => 0.34,
        Property::Young => 2.75,
        Property::Poisson => 0.283,
        Property::Cohesion => 1.42,
        Property::FrictionAngle => 23.0,
    }
}

/// Table 1, "Indoor test" column (the laboratory).
pub fn table1_lab(p: Property) -> f64 {
    match p {
        Property::Ucs => 10.14,
        Property::TensileStrength => 0.29,
        Property::Young => 2.56,
        Property::Poisson => 0.271,
        Property::Cohesion => 1.55,
        Property::FrictionAngle => 25.0,
    }
}

/// The paper's calibration criterion: each property within this fraction of the lab value.
pub const CALIBRATED_WITHIN: f64 = 0.15;

/// The clay fractions of the paper's sweep (its Fig. 7).
pub const CLAY_FRACTIONS: [f64; 5] = [0.15, 0.30, 0.45, 0.60, 0.75];

/// Peak strength at the lowest and highest clay fraction (MPa), from the abstract.
pub const CLAY_PEAK_ENDS_MPA: (f64, f64) = (11.95, 9.13);

/// Eq. (1) as printed: peak strength σ = 13.02 − 9.16 h + 5.17 h² (MPa, h = clay fraction).
pub const EQ1_PEAK: [f64; 3] = [13.02, -9.16, 5.17];
/// Eq. (2) as printed: damage stress σcd = 12.88 − 11.94 h + 5.26 h² (MPa).
pub const EQ2_DAMAGE: [f64; 3] = [12.88, -11.94, 5.26];
/// Eq. (3) as printed: crack-initiation stress σci = 2.18 − 5.74 h + 5.17 h² (MPa).
pub const EQ3_INITIATION: [f64; 3] = [2.18, -5.74, 5.17];
/// The paper's R² of Eqs. 1–3 ("exceeding 0.98").
pub const EQ_R_SQUARED_ABOVE: f64 = 0.98;

/// The grain (crystal) counts of the paper's size sweep, 50 × 100 mm specimen (Figs. 10–12).
pub const GRAIN_COUNTS: [u64; 6] = [25_000, 20_000, 15_000, 10_000, 5_000, 500];

/// UCS range over the grain-size sweep (MPa).
pub const GRAIN_UCS_RANGE_MPA: (f64, f64) = (9.91, 10.06);

/// The trend checks of a reproduction (issue-tracker acceptance of a calibrated model): the
/// UCS falls monotonically over the clay sweep by at least this fraction of its value at the
/// lowest clay fraction …
pub const CLAY_MIN_FALL: f64 = 0.10;
/// … and by more than this multiple of the seed scatter of the two ends (their standard
/// deviations combined in quadrature).
pub const CLAY_MIN_SCATTER_MULTIPLE: f64 = 2.0;
/// The UCS over the grain-count sweep stays within this spread, (max − min)/mean of the point
/// means (the paper's own spread is 1.5 %).
pub const GRAIN_UCS_MAX_SPREAD: f64 = 0.10;

/// Inter-grain share of cracks (%) at the largest crystals (500 grains) and at the smallest
/// (25,000 grains): "as the mineral crystal size decreases … intercrystalline cracks
/// increasing from 25.3 to 51.5 %". The paper gives only these two ends.
pub const GRAIN_INTER_SHARE_PCT: (f64, f64) = (25.3, 51.5);

/// Share of shear cracks after failure (%), mudstone at the paper's parameters.
pub const SHEAR_SHARE_PCT: f64 = 61.3;
/// Share of inter-grain (intercrystalline) cracks after failure (%).
pub const INTER_SHARE_PCT: f64 = 52.7;
