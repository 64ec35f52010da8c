//! `[genesis]`: the settings of the packing genesis, read straight from the material file's
//! keys (one definition: this type is the schema, the check and the parameters).

use gbdem_units::{
    Bound, Gpa, KeyError, Mm, Mpa, at_least_one, at_most_key, check, non_negative, positive,
};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// `[genesis]`: the packing genesis (physics.md §7). The genesis contact modulus and stiffness
/// ratio are `contact_emod_gpa` and `contact_kratio` when given, else the volume-fraction-
/// weighted means over the minerals; the density is that mean; the wall modulus is
/// `platens.emod_gpa`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct GenesisParams {
    /// Cloud porosity: the drawn balls fill (1 − n) of the vessel at full radii (overlaps
    /// ignored), in (0, 1); default 0.35 (PFC's material genesis). The grain scaling then sets
    /// the final porosity.
    pub porosity: f64,
    /// Radius factor at placement, in (0, 1]; default 0.6.
    pub initial_radius_factor: f64,
    /// Radius-expansion stages; default 30.
    pub expansion_stages: usize,
    /// Steps cycled after each expansion stage; default 40.
    pub steps_per_stage: u64,
    /// PFC's average mechanical ratio below which a solve counts as in equilibrium; default
    /// 0.008 (PFC's material genesis).
    pub equilibrium_ratio: f64,
    /// Safety net: the most steps of one stress installation; a genesis that needs more is
    /// reported with `genesis.converged = false` and a warning; default 20000.
    pub max_phase_steps: u64,
    /// Isotropic (locked-in) stress installed by grain scaling with the vessel walls fixed
    /// (MPa); default 0.1.
    pub isotropic_stress_mpa: Mpa,
    /// Relative tolerance on the mean wall stress; default 0.05.
    pub stress_tolerance: f64,
    /// Contacts a particle needs not to be a floater; default 3.
    pub min_contacts: u32,
    /// Largest number of floater rounds after the stress installation (floaters also grow
    /// between the grain scalings); default 10.
    pub floater_rounds: usize,
    /// Largest total radius growth factor of a floater, ≥ 1; default 1.25.
    pub floater_growth_cap: f64,
    /// Local damping during genesis, in [0, 1); default 0.7.
    pub damping: f64,
    /// Contacts with a gap up to this are cemented (mm), at most `particles.diameter_max_mm`; default 0.
    pub install_gap_mm: Mm,
    /// Contacts with a gap up to this ratio × the smaller radius of the pair are cemented
    /// (the installation gap read as a ratio; PFC's flat-jointed material uses one), in
    /// [0, 1]; only one of `install_gap_mm` and this may be non-zero; default 0.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub install_gap_ratio: f64,
    /// Linear contact modulus during genesis (GPa); default: the volume-fraction-weighted
    /// mean of the minerals' `emod_gpa`. Fixing it keeps the packing the same while the
    /// minerals' moduli change (`gbdem calibrate` does so).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub contact_emod_gpa: Option<Gpa>,
    /// Normal-to-shear stiffness ratio during genesis; default: the volume-fraction-weighted
    /// mean of the minerals' `kratio`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub contact_kratio: Option<f64>,
    /// Seed of every random choice of the genesis and the grain structure; default 1.
    pub seed: u64,
}

impl Default for GenesisParams {
    fn default() -> Self {
        Self {
            porosity: 0.35,
            initial_radius_factor: 0.6,
            expansion_stages: 30,
            steps_per_stage: 40,
            equilibrium_ratio: 0.008,
            max_phase_steps: 20000,
            isotropic_stress_mpa: Mpa(0.1),
            stress_tolerance: 0.05,
            min_contacts: 3,
            floater_rounds: 10,
            floater_growth_cap: 1.25,
            damping: 0.7,
            install_gap_mm: Mm(0.0),
            install_gap_ratio: 0.0,
            contact_emod_gpa: None,
            contact_kratio: None,
            seed: 1,
        }
    }
}

impl GenesisParams {
    /// Check every key; `diameter_max_mm` is `particles.diameter_max_mm`, the bound of the
    /// installation gap.
    pub fn validate(&self, diameter_max_mm: f64) -> Result<(), KeyError> {
        check(
            "genesis.porosity",
            self.porosity,
            Bound::Open(0.0),
            Bound::Open(1.0),
        )?;
        check(
            "genesis.initial_radius_factor",
            self.initial_radius_factor,
            Bound::Open(0.0),
            Bound::Closed(1.0),
        )?;
        at_least_one("genesis.expansion_stages", self.expansion_stages as u64)?;
        at_least_one("genesis.max_phase_steps", self.max_phase_steps)?;
        positive("genesis.equilibrium_ratio", self.equilibrium_ratio)?;
        non_negative(
            "genesis.isotropic_stress_mpa",
            self.isotropic_stress_mpa.value(),
        )?;
        positive("genesis.stress_tolerance", self.stress_tolerance)?;
        check(
            "genesis.floater_growth_cap",
            self.floater_growth_cap,
            Bound::Closed(1.0),
            Bound::None,
        )?;
        check(
            "genesis.damping",
            self.damping,
            Bound::Closed(0.0),
            Bound::Open(1.0),
        )?;
        let gap = self.install_gap_mm.value();
        non_negative("genesis.install_gap_mm", gap)?;
        at_most_key(
            "genesis.install_gap_mm",
            gap,
            "particles.diameter_max_mm",
            diameter_max_mm,
        )?;
        check(
            "genesis.install_gap_ratio",
            self.install_gap_ratio,
            Bound::Closed(0.0),
            Bound::Closed(1.0),
        )?;
        if self.install_gap_ratio > 0.0 && gap > 0.0 {
            return Err(KeyError::new(
                "genesis.install_gap_ratio",
                "give the installation gap either as genesis.install_gap_mm or as \
                 genesis.install_gap_ratio, not both",
            ));
        }
        at_least_one("genesis.steps_per_stage", self.steps_per_stage)?;
        if let Some(e) = self.contact_emod_gpa {
            positive("genesis.contact_emod_gpa", e.value())?;
        }
        if let Some(k) = self.contact_kratio {
            positive("genesis.contact_kratio", k)?;
        }
        Ok(())
    }
}

/// Whether a number is exactly zero (serde: leave default-zero keys out of written files).
fn is_zero(v: &f64) -> bool {
    *v == 0.0
}
