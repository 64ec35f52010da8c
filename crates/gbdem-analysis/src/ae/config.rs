//! Clustering windows, the three presets and the wave speeds they use.
//!
//! An AE event is a group of cracks close in space and time (physics.md §12.4). Two rules
//! decide membership, both configurable:
//!
//! * the **spatial window** ([`SpatialWindow`]): how far from the event centroid x_e a new
//!   crack may lie and still join the event;
//! * the **duration** ([`DurationRule`]): until which step an event accepts cracks (and over
//!   which steps its moment tensor is searched for the largest M0).
//!
//! Length scales: every crack carries R, the mean radius of its two particles (m). For an
//! event, R̄ is the mean of R over its cracks and D̄ = 2R̄ the mean particle diameter.
//!
//! | preset | spatial window | duration |
//! |---|---|---|
//! | [`AePreset::HazzardYoung`] (default) | max_c‖x_c − x_e‖ + 2D̄ (grows with the source) | ⌈r_src/(V_s Δt)⌉ steps after each crack, r_src = max_c‖x_c − x_e‖ + D̄ |
//! | [`AePreset::Zhao2021`] | 6R̄ | 30 steps after the latest crack |
//! | [`AePreset::Yade`] | 5D̄ | ⌊5D̄/(V_p Δt)⌋ steps after the first crack |
//!
//! Every duration is at least one step.

use serde::{Deserialize, Serialize};

use crate::bvalue::BValueConfig;
use crate::error::{AnalysisError, Result};
use crate::moment_tensor::SourceConfig;

/// The named clustering presets of physics.md §12.4.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
pub enum AePreset {
    /// Hazzard & Young (2002, 2004) style (default): a spatial window that grows with the
    /// source and a duration from the shear-wave travel time across the source, extended
    /// whenever a crack joins. Serialised as `"hazzard-young"`.
    #[default]
    #[serde(rename = "hazzard-young")]
    HazzardYoung,
    /// Zhao et al. (2021): within 6 mean particle radii of the event centroid; the event
    /// stays open for 30 steps after its latest crack (their FISH code resets the event clock,
    /// `renew_time`, whenever a crack joins). Serialised as `"zhao2021"`.
    #[serde(rename = "zhao2021")]
    Zhao2021,
    /// YADE JCFpm (Caulk 2018): within 5 mean particle diameters; the event lasts
    /// ⌊5D̄/(V_p Δt)⌋ steps from its first crack. Serialised as `"yade"`.
    #[serde(rename = "yade")]
    Yade,
}

impl AePreset {
    /// All presets, in documentation order.
    pub const ALL: [AePreset; 3] = [AePreset::HazzardYoung, AePreset::Zhao2021, AePreset::Yade];

    /// The preset's name as used in files and on the command line: `hazzard-young`,
    /// `zhao2021` or `yade`.
    pub fn name(self) -> &'static str {
        match self {
            AePreset::HazzardYoung => "hazzard-young",
            AePreset::Zhao2021 => "zhao2021",
            AePreset::Yade => "yade",
        }
    }

    /// The preset's spatial window.
    pub fn spatial(self) -> SpatialWindow {
        match self {
            AePreset::HazzardYoung => SpatialWindow::GrowingSource { diameters: 2.0 },
            AePreset::Zhao2021 => SpatialWindow::Radii { radii: 6.0 },
            AePreset::Yade => SpatialWindow::Diameters { diameters: 5.0 },
        }
    }

    /// The preset's duration rule.
    pub fn duration(self) -> DurationRule {
        match self {
            AePreset::HazzardYoung => DurationRule::ShearWave { factor: 1.0 },
            AePreset::Zhao2021 => DurationRule::Steps {
                steps: 30,
                extend_on_join: true,
            },
            AePreset::Yade => DurationRule::PWave { diameters: 5.0 },
        }
    }
}

impl std::fmt::Display for AePreset {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for AePreset {
    type Err = AnalysisError;

    /// Parses `hazzard-young`, `zhao2021` or `yade` (case-insensitive; `_` may replace `-`).
    fn from_str(s: &str) -> Result<Self> {
        let key = s.trim().to_ascii_lowercase().replace('_', "-");
        AePreset::ALL
            .into_iter()
            .find(|p| p.name() == key)
            .ok_or_else(|| {
                AnalysisError::InvalidInput(format!(
                    "unknown AE preset \"{s}\" (expected hazzard-young, zhao2021 or yade)"
                ))
            })
    }
}

/// How far from the event centroid x_e (m) a new crack at x may lie to join the event.
///
/// R̄ is the mean particle radius of the event's cracks (m), D̄ = 2R̄.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SpatialWindow {
    /// ‖x − x_e‖ ≤ max_c‖x_c − x_e‖ + `diameters`·D̄: the window is the source region (the
    /// event's cracks) widened by `diameters` particle diameters, so it grows with the source
    /// (Hazzard & Young; the preset uses 2, i.e. the source radius r_src plus one more
    /// particle diameter).
    GrowingSource {
        /// Margin in mean particle diameters (≥ 0).
        diameters: f64,
    },
    /// ‖x − x_e‖ ≤ `radii`·R̄ (Zhao et al. 2021 use 6).
    Radii {
        /// Window radius in mean particle radii (> 0).
        radii: f64,
    },
    /// ‖x − x_e‖ ≤ `diameters`·D̄ (YADE uses 5).
    Diameters {
        /// Window radius in mean particle diameters (> 0).
        diameters: f64,
    },
    /// ‖x − x_e‖ ≤ `metres`, a fixed distance.
    Distance {
        /// Window radius (m, > 0).
        metres: f64,
    },
}

impl SpatialWindow {
    /// Checks that the factor is finite and positive (≥ 0 for the growing source).
    pub fn validate(&self) -> Result<()> {
        let (name, value, min_ok) = match *self {
            SpatialWindow::GrowingSource { diameters } => {
                ("diameters", diameters, diameters >= 0.0)
            }
            SpatialWindow::Radii { radii } => ("radii", radii, radii > 0.0),
            SpatialWindow::Diameters { diameters } => ("diameters", diameters, diameters > 0.0),
            SpatialWindow::Distance { metres } => ("metres", metres, metres > 0.0),
        };
        if value.is_finite() && min_ok {
            Ok(())
        } else {
            Err(AnalysisError::InvalidParameter {
                name,
                value,
                reason: "spatial window factor must be finite and positive",
            })
        }
    }

    /// The window radius (m) for an event whose cracks lie at most `max_distance` (m) from
    /// its centroid and have mean particle radius `mean_radius` (m).
    pub fn radius(&self, max_distance: f64, mean_radius: f64) -> f64 {
        match *self {
            SpatialWindow::GrowingSource { diameters } => {
                max_distance + diameters * 2.0 * mean_radius
            }
            SpatialWindow::Radii { radii } => radii * mean_radius,
            SpatialWindow::Diameters { diameters } => diameters * 2.0 * mean_radius,
            SpatialWindow::Distance { metres } => metres,
        }
    }

    /// A one-line description, e.g. `"6 R (mean particle radii) from the centroid"`.
    pub fn describe(&self) -> String {
        match *self {
            SpatialWindow::GrowingSource { diameters } => format!(
                "max crack distance from the centroid + {diameters} D (mean particle diameters)"
            ),
            SpatialWindow::Radii { radii } => {
                format!("{radii} R (mean particle radii) from the centroid")
            }
            SpatialWindow::Diameters { diameters } => {
                format!("{diameters} D (mean particle diameters) from the centroid")
            }
            SpatialWindow::Distance { metres } => format!("{metres} m from the centroid"),
        }
    }
}

/// Until which step an event accepts cracks. An event that ends at step `end` accepts a crack
/// of step s < `end`; its moment tensor is searched over its steps `start ..= end`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DurationRule {
    /// t_d = `factor`·r_src/V_s, r_src = max_c‖x_c − x_e‖ + D̄ the source radius (m, the
    /// cracks plus their particles), as ⌈t_d/Δt⌉ steps counted from each crack that joins
    /// (re-evaluated with the grown source): end = max(end, s + ⌈t_d/Δt⌉). Hazzard & Young;
    /// the preset uses factor 1.
    ShearWave {
        /// Multiplier of the travel time (> 0; 2 would be the time to cross the source
        /// diameter).
        factor: f64,
    },
    /// A fixed number of steps, counted from the latest crack (`extend_on_join`, as in
    /// Zhao et al.'s code) or from the first one.
    Steps {
        /// Duration in steps (≥ 1).
        steps: u64,
        /// Whether each joining crack restarts the clock.
        extend_on_join: bool,
    },
    /// ⌊`diameters`·D̄/(V_p Δt)⌋ steps from the first crack, D̄ of that crack (YADE; the
    /// preset uses 5).
    PWave {
        /// Travel distance in mean particle diameters (> 0).
        diameters: f64,
    },
}

impl DurationRule {
    /// Checks the factor (finite and > 0) or the step count (≥ 1).
    pub fn validate(&self) -> Result<()> {
        let (name, value, ok) = match *self {
            DurationRule::ShearWave { factor } => ("factor", factor, factor > 0.0),
            DurationRule::Steps { steps, .. } => ("steps", steps as f64, steps >= 1),
            DurationRule::PWave { diameters } => ("diameters", diameters, diameters > 0.0),
        };
        if value.is_finite() && ok {
            Ok(())
        } else {
            Err(AnalysisError::InvalidParameter {
                name,
                value,
                reason: "duration must be finite and positive (at least 1 step)",
            })
        }
    }

    /// Whether the rule needs the shear- or P-wave speed and the time step.
    pub fn needs_waves(&self) -> bool {
        !matches!(self, DurationRule::Steps { .. })
    }

    /// A one-line description, e.g. `"30 steps after the latest crack"`.
    pub fn describe(&self) -> String {
        match *self {
            DurationRule::ShearWave { factor } => {
                format!("{factor} r_src / V_s after each crack (r_src = max crack distance + D)")
            }
            DurationRule::Steps {
                steps,
                extend_on_join: true,
            } => format!("{steps} steps after the latest crack"),
            DurationRule::Steps {
                steps,
                extend_on_join: false,
            } => format!("{steps} steps after the first crack"),
            DurationRule::PWave { diameters } => {
                format!("floor({diameters} D / (V_p dt)) steps after the first crack")
            }
        }
    }
}

/// P- and S-wave speeds of the specimen (m/s), used by the duration rules.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WaveSpeeds {
    /// P-wave speed V_p (m/s).
    pub p: f64,
    /// S-wave speed V_s (m/s).
    pub s: f64,
}

impl WaveSpeeds {
    /// Wave speeds of an isotropic elastic solid with Young's modulus `young` (Pa), Poisson's
    /// ratio `poisson` and bulk density `density` (kg/m³):
    /// V_p = √(E(1−ν)/(ρ(1+ν)(1−2ν))), V_s = √(E/(2ρ(1+ν))).
    /// Fails unless E > 0, ρ > 0 and −1 < ν < 0.5.
    pub fn from_elastic(young: f64, poisson: f64, density: f64) -> Result<Self> {
        if !(young.is_finite() && young > 0.0) {
            return Err(AnalysisError::InvalidParameter {
                name: "young",
                value: young,
                reason: "Young's modulus must be finite and > 0 Pa",
            });
        }
        if !(density.is_finite() && density > 0.0) {
            return Err(AnalysisError::InvalidParameter {
                name: "density",
                value: density,
                reason: "density must be finite and > 0 kg/m³",
            });
        }
        if !(poisson.is_finite() && poisson > -1.0 && poisson < 0.5) {
            return Err(AnalysisError::InvalidParameter {
                name: "poisson",
                value: poisson,
                reason: "Poisson's ratio must lie in (-1, 0.5)",
            });
        }
        let p =
            (young * (1.0 - poisson) / (density * (1.0 + poisson) * (1.0 - 2.0 * poisson))).sqrt();
        let s = (young / (2.0 * density * (1.0 + poisson))).sqrt();
        Ok(Self { p, s })
    }

    /// Checks that both speeds are finite and positive.
    pub fn validate(&self) -> Result<()> {
        for (name, value) in [("v_p", self.p), ("v_s", self.s)] {
            if !(value.is_finite() && value > 0.0) {
                return Err(AnalysisError::InvalidParameter {
                    name,
                    value,
                    reason: "wave speed must be finite and > 0 m/s",
                });
            }
        }
        Ok(())
    }
}

/// The windows actually used for clustering (a preset's, or overrides).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Windows {
    /// Spatial window.
    pub spatial: SpatialWindow,
    /// Duration rule.
    pub duration: DurationRule,
}

impl Windows {
    /// The windows of `preset`.
    pub fn preset(preset: AePreset) -> Self {
        Self {
            spatial: preset.spatial(),
            duration: preset.duration(),
        }
    }

    /// Checks both rules.
    pub fn validate(&self) -> Result<()> {
        self.spatial.validate()?;
        self.duration.validate()
    }
}

/// Settings of the AE analysis: clustering preset with optional overrides, source-type
/// settings (Mw constant, T–k regions) and the b-value estimator.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct AeConfig {
    /// Clustering preset (default Hazzard–Young).
    pub preset: AePreset,
    /// Replaces the preset's spatial window when set.
    pub spatial: Option<SpatialWindow>,
    /// Replaces the preset's duration rule when set.
    pub duration: Option<DurationRule>,
    /// Mw constant (default 6.0) and T–k region thresholds.
    pub source: SourceConfig,
    /// Gutenberg–Richter b-value settings. Default: continuous magnitudes, Mc by maximum
    /// curvature + 0.2, histogram bins 0.1, at least 2 events.
    pub b_value: BValueConfig,
}

impl Default for AeConfig {
    fn default() -> Self {
        Self::preset(AePreset::default())
    }
}

impl AeConfig {
    /// The settings of `preset` with default source and b-value settings.
    pub fn preset(preset: AePreset) -> Self {
        Self {
            preset,
            spatial: None,
            duration: None,
            source: SourceConfig::default(),
            b_value: BValueConfig::default(),
        }
    }

    /// The windows used: the overrides where set, else the preset's.
    pub fn windows(&self) -> Windows {
        Windows {
            spatial: self.spatial.unwrap_or_else(|| self.preset.spatial()),
            duration: self.duration.unwrap_or_else(|| self.preset.duration()),
        }
    }

    /// Sets the Mw constant c in Mw = (2/3)log10(M0) − c.
    pub fn with_mw_constant(mut self, constant: f64) -> Self {
        self.source.mw_constant = constant;
        self
    }
}
