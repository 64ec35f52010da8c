//! Conversion of a validated material file into the SI types of the library crates:
//! [`ResolvedConfig`].
//!
//! Unit conversions: mm → m (× 10⁻³), MPa → Pa (× 10⁶), GPa → Pa (× 10⁹); degrees stay degrees
//! where the library takes degrees (`BondModel::fa_deg`, smooth-joint dilation), densities stay
//! kg/m³, speeds m/s.
//!
//! Derived values:
//!
//! * a mineral's linear friction μ defaults to tan(`pb_fa_deg`), the interface's to
//!   tan(`fa_deg`) (physics.md §15 ambiguity 2);
//! * the genesis contact modulus, stiffness ratio and density are the volume-fraction-weighted
//!   means Σ fᵢ xᵢ / Σ fᵢ of the minerals' `emod_gpa`, `kratio` and `density_kg_m3`; the genesis
//!   wall modulus is `platens.emod_gpa`;
//! * the platen speed is per platen: `loading.platen_speed_m_s` with `speed_applies_to =
//!   "each-platen"`, half of it with `"total"`;
//! * `lab.curve_csv` is resolved against the material file's folder, made absolute and read
//!   once to check it.

use std::path::{Path, PathBuf};

use gbdem_engine::{JointKinematics, LinearMaterial};
use gbdem_specimen::gbm::{
    BondModel, BoundariesBetween, BoundaryModel, FlatJointModel, FlatJointStructure, GbmModel,
    GrainSettings, ImportedGrains, InterfaceModel, IntraGrainModel, JointNormal,
    JointStiffnessRule, MineralModel, Scatter,
};
use gbdem_specimen::grains::{CrystalSpread, GrainSizing, Tessellation};
use gbdem_specimen::{EngineSettings, PackingParams, SizeDistribution, SpecimenError, Vessel};

use super::error::{ConfigError, InFile, Issue};
use super::schema::{
    BoundariesBetweenKind, BoundaryKind, CrystalSpreadKind, GrainSizingKind, GrainsSection,
    IntraBondKind, JointKinematicsKind, JointNormalKind, LabValues, LoadingSection, MaterialFile,
    ScatterKind, SizeDistributionKind, StiffnessRuleKind, TessellationKind,
};
pub use super::values::parse_color;
use super::values::vessel_from_spec;
use gbdem_output::plot::Rgb;
use gbdem_units::{Gpa, Mm};

/// A material file converted into the SI types of the library crates.
#[derive(Clone, Debug, PartialEq)]
pub struct ResolvedConfig {
    /// `name` of the file.
    pub name: String,
    /// `description` of the file.
    pub description: String,
    /// Where the file came from (path as given, or `<preset NAME>`).
    pub origin: PathBuf,
    /// Whether this is the `--quick` selection ([`ResolvedConfig::quick`]).
    pub quick: bool,
    /// The test specimen (m); the quick one after [`ResolvedConfig::quick`].
    pub vessel: Vessel,
    /// The `--quick` specimen (m).
    pub quick_vessel: Vessel,
    /// The Brazilian disc (m); the quick one after [`ResolvedConfig::quick`].
    pub brazilian_disc: Vessel,
    /// The `--quick` Brazilian disc (m).
    pub quick_brazilian_disc: Vessel,
    /// Packing genesis parameters.
    pub packing: PackingParams,
    /// The grain-based model.
    pub gbm: GbmModel,
    /// Ball–wall (platen and vessel wall) contact material.
    pub platen: LinearMaterial,
    /// Engine settings of the tests (`[engine]`).
    pub engine: EngineSettings,
    /// Loading of the tests (`[loading]`).
    pub loading: LoadingSection,
    /// The lab values (`[lab]`, in the units of their keys).
    pub targets: LabValues,
    /// `lab.curve_csv` as an absolute path, read once to check it.
    pub lab_curve: Option<PathBuf>,
    /// The paper's own simulated values, if the file has a `[paper]` table.
    pub paper: Option<LabValues>,
    /// Seed of the genesis and the grain structure.
    pub seed: u64,
    /// Plot colour of each mineral (index = mineral id); minerals without `color` take the
    /// house palette colour of their index.
    pub mineral_colors: Vec<Rgb>,
}

impl ResolvedConfig {
    /// The `--quick` selection: the same model with the specimen and the Brazilian disc
    /// replaced by their quick variants (`[specimen.quick]`, `specimen.brazilian.quick_*`).
    pub fn quick(&self) -> ResolvedConfig {
        let mut q = self.clone();
        q.vessel = q.quick_vessel;
        q.brazilian_disc = q.quick_brazilian_disc;
        q.quick = true;
        q
    }

    /// This configuration, or its quick selection when `quick` is true.
    pub fn select(&self, quick: bool) -> ResolvedConfig {
        if quick { self.quick() } else { self.clone() }
    }

    /// Mineral names, index = mineral id.
    pub fn mineral_names(&self) -> Vec<String> {
        self.gbm.minerals.iter().map(|m| m.name.clone()).collect()
    }
}

/// `lab.curve_csv` resolved against the folder of `origin` and made absolute; the file is read
/// once here, so that a missing or malformed curve is an input error before any run starts.
pub(crate) fn resolve_curve_path(origin: &Path, lab: &LabValues) -> Result<Option<PathBuf>, Issue> {
    let Some(c) = lab.curve_csv.as_deref() else {
        return Ok(None);
    };
    let path = absolute_from(origin, "lab.curve_csv", c)?;
    gbdem_output::table::read_xy(&path).map_err(|e| {
        Issue::new(
            "lab.curve_csv",
            format!("expected a readable two-column strain, stress CSV: {e}"),
        )
    })?;
    Ok(Some(path))
}

/// `grains.tessellation_file` as an absolute path (relative ones from the material file's
/// folder), if given.
pub(crate) fn resolve_tessellation_path(
    origin: &Path,
    grains: &GrainsSection,
) -> Result<Option<PathBuf>, Issue> {
    grains
        .tessellation_file
        .as_deref()
        .map(|f| absolute_from(origin, "grains.tessellation_file", f))
        .transpose()
}

/// `path` (the value of `key`) as an absolute path; a relative one is taken from the folder
/// of the material file `origin`.
fn absolute_from(origin: &Path, key: &str, path: &str) -> Result<PathBuf, Issue> {
    let p = Path::new(path);
    let joined = if p.is_absolute() {
        p.to_path_buf()
    } else {
        origin.parent().unwrap_or(Path::new("")).join(p)
    };
    std::path::absolute(&joined).map_err(|e| {
        Issue::new(
            key,
            format!("cannot make {} absolute: {e}", joined.display()),
        )
    })
}

impl MaterialFile {
    /// The cells of `grains.tessellation_file`, scaled and shifted into the specimen frame,
    /// and the group → mineral map of `grains.group_minerals`.
    fn imported_grains(&self, minerals: &[MineralModel]) -> Result<ImportedGrains, Issue> {
        let g = &self.grains;
        let key = "grains.tessellation_file";
        let path = resolve_tessellation_path(&self.origin, g)?.ok_or_else(|| {
            Issue::new(
                key,
                "missing: a Neper .tess or .tesr file is required with grains.tessellation = \"file\"",
            )
        })?;
        let scale = g.tessellation_scale_mm.unwrap_or(Mm(1.0));
        if !(scale.value().is_finite() && scale.value() > 0.0) {
            return Err(Issue::new(
                "grains.tessellation_scale_mm",
                format!("expected a length > 0 (mm per file unit), got {scale}"),
            ));
        }
        let offset = g.tessellation_offset_mm.unwrap_or([Mm(0.0); 3]);
        if offset.iter().any(|v| !v.value().is_finite()) {
            return Err(Issue::new(
                "grains.tessellation_offset_mm",
                format!("expected three finite lengths in mm, got {offset:?}"),
            ));
        }
        let bytes = crate::input::read_limited(&path, crate::input::MAX_DATA_BYTES)
            .map_err(|e| Issue::new(key, format!("cannot read {}: {e}", path.display())))?;
        // a raster's `**data *file NAME` is relative to the raster's folder
        let folder = path.parent().map(Path::to_path_buf).unwrap_or_default();
        let sibling = |name: &str| -> Result<Vec<u8>, String> {
            let p = folder.join(name);
            crate::input::read_limited(&p, crate::input::MAX_DATA_BYTES)
                .map_err(|e| format!("{}: {e}", p.display()))
        };
        let cells = crate::neper::parse_tessellation(
            &bytes,
            &path.display().to_string(),
            scale.m(),
            glam::DVec3::from_array(offset.map(Mm::m)),
            &sibling,
        )
        .map_err(|e| Issue::new(key, e.to_string()))?;
        let group_minerals = match &g.group_minerals {
            None => None,
            Some(names) => Some(
                names
                    .iter()
                    .map(|n| {
                        minerals
                            .iter()
                            .position(|m| &m.name == n)
                            .map(|i| i as u8)
                            .ok_or_else(|| {
                                let known: Vec<&str> =
                                    minerals.iter().map(|m| m.name.as_str()).collect();
                                Issue::new(
                                    "grains.group_minerals",
                                    format!(
                                        "expected names of [minerals.*] ({}), found `{n}`",
                                        known.join(", ")
                                    ),
                                )
                            })
                    })
                    .collect::<Result<Vec<u8>, Issue>>()?,
            ),
        };
        if let Some(map) = &group_minerals {
            // every cell needs a group the map names, checked now rather than after genesis
            if let Some(c) = cells
                .cells
                .iter()
                .find(|c| !c.group.is_some_and(|g| (1..=map.len() as u32).contains(&g)))
            {
                let found = c
                    .group
                    .map_or("no group (the file has no *group list)".into(), |g| {
                        format!("group {g}")
                    });
                return Err(Issue::new(
                    "grains.group_minerals",
                    format!(
                        "names {} minerals for groups 1..={}, but cell {} of {} has {found}",
                        map.len(),
                        map.len(),
                        c.id,
                        path.display()
                    ),
                ));
            }
        }
        Ok(ImportedGrains {
            cells,
            group_minerals,
        })
    }
}

fn specimen_issue(e: SpecimenError) -> Issue {
    match e {
        SpecimenError::Invalid { key, message } => Issue::new(key, message),
        other => Issue::new("", other.to_string()),
    }
}

impl MaterialFile {
    /// Validate the file and convert it into SI ([`ResolvedConfig`], full-size specimen).
    pub fn resolve(&self) -> Result<ResolvedConfig, ConfigError> {
        self.resolve_issue().map_err(|i| i.in_file(&self.origin))
    }

    /// [`MaterialFile::resolve`], then the `--quick` selection when `quick` is true.
    pub fn resolve_with(&self, quick: bool) -> Result<ResolvedConfig, ConfigError> {
        Ok(self.resolve()?.select(quick))
    }

    fn resolve_issue(&self) -> Result<ResolvedConfig, Issue> {
        super::validate::check(self)?;
        let s = &self.specimen;
        let vessel = vessel_from_spec("specimen", &s.vessel_spec())?;
        let quick_vessel = vessel_from_spec("specimen.quick", &s.quick)?;
        let b = &s.brazilian;
        let brazilian_disc = Vessel::Disc {
            diameter: b.diameter_mm.m(),
            thickness: b.thickness_mm.m(),
        };
        let quick_brazilian_disc = Vessel::Disc {
            diameter: b.quick_diameter_mm.m(),
            thickness: b.quick_thickness_mm.m(),
        };

        // minerals
        let minerals: Vec<MineralModel> = self
            .minerals
            .iter()
            .map(|(name, m)| MineralModel {
                name: name.clone(),
                fraction: m.fraction,
                crystal_size: m.crystal_size_mm.m(),
                crystal_size_half_range: m.crystal_size_half_range_mm.m(),
                crystal_size_spread: match self.grains.crystal_size_spread {
                    CrystalSpreadKind::HalfRange => CrystalSpread::UniformHalfRange,
                    CrystalSpreadKind::Std => CrystalSpread::NormalStd,
                },
                density: m.density_kg_m3,
                linear: LinearMaterial::new(
                    m.emod_gpa.pa(),
                    m.kratio,
                    m.fric.unwrap_or_else(|| m.pb_fa_deg.rad().tan()),
                ),
                bond: BondModel {
                    emod: m.pb_emod_gpa.pa(),
                    kratio: m.pb_kratio,
                    rmul: m.pb_rmul,
                    mcf: m.pb_mcf,
                    ten: m.pb_ten_mpa.pa(),
                    coh: m.pb_coh_mpa.pa(),
                    fa_deg: m.pb_fa_deg.value(),
                },
                flat_joint: Some(FlatJointModel {
                    emod: m
                        .fj_emod_gpa
                        .unwrap_or(Gpa(m.emod_gpa.value() + m.pb_emod_gpa.value()))
                        .pa(),
                    kratio: m.fj_kratio.unwrap_or(m.pb_kratio),
                    rmul: m.fj_rmul.unwrap_or(m.pb_rmul),
                    ten: m.fj_ten_mpa.unwrap_or(m.pb_ten_mpa).pa(),
                    coh: m.fj_coh_mpa.unwrap_or(m.pb_coh_mpa).pa(),
                    fa_deg: m.fj_fa_deg.unwrap_or(m.pb_fa_deg).value(),
                    fric: m
                        .fj_fric
                        .or(m.fric)
                        .unwrap_or_else(|| m.pb_fa_deg.rad().tan()),
                }),
            })
            .collect();
        let fsum: f64 = minerals.iter().map(|m| m.fraction).sum();
        let mean = |x: &dyn Fn(&MineralModel) -> f64| {
            minerals.iter().map(|m| m.fraction * x(m)).sum::<f64>() / fsum
        };

        let i = &self.interface;
        let fric = i.fric.unwrap_or_else(|| i.fa_deg.rad().tan());
        let bond = BondModel {
            emod: i.pb_emod_gpa.pa(),
            kratio: i.pb_kratio,
            rmul: i.rmul,
            mcf: i.mcf,
            ten: i.ten_mpa.pa(),
            coh: i.coh_mpa.pa(),
            fa_deg: i.fa_deg.value(),
        };
        let interface = InterfaceModel {
            boundary: match self.grains.boundary {
                BoundaryKind::SmoothJoint => BoundaryModel::SmoothJoint,
                BoundaryKind::ParallelBond => BoundaryModel::ParallelBond,
                BoundaryKind::FlatJoint => BoundaryModel::FlatJoint,
            },
            linear: LinearMaterial::new(i.emod_gpa.pa(), i.kratio, fric),
            bond,
            joint_fric: fric,
            // the bond's strengths, with the modulus of the linear spring and bond it replaces
            flat_joint: Some(FlatJointModel {
                emod: Gpa(i.emod_gpa.value() + i.pb_emod_gpa.value()).pa(),
                ..FlatJointModel::from_bond(&bond, fric)
            }),
            joint_dilation_deg: i.dilation_deg.value(),
            joint_stiffness: match i.sj_stiffness_rule {
                StiffnessRuleKind::SumOfModuli => JointStiffnessRule::SumOfModuli,
                StiffnessRuleKind::BondModulus => JointStiffnessRule::BondModulus,
            },
            joint_normal: match i.joint_normal {
                JointNormalKind::Facet => JointNormal::Facet,
                JointNormalKind::Contact => JointNormal::Contact,
                JointNormalKind::Global => JointNormal::from_dip(
                    i.joint_dip_deg.unwrap_or_default().rad(),
                    i.joint_dip_direction_deg.unwrap_or_default().rad(),
                ),
            },
            joint_kinematics: match i.joint_kinematics {
                JointKinematicsKind::ContactPoint => JointKinematics::ContactPoint,
                JointKinematicsKind::Translational => JointKinematics::Translational,
            },
        };
        let grains = GrainSettings {
            sizing: match self.grains.sizing {
                GrainSizingKind::CrystalSize => GrainSizing::CrystalSize,
                GrainSizingKind::Count => {
                    let n = self.grains.count.unwrap_or(0);
                    let n = usize::try_from(n).map_err(|_| {
                        Issue::new(
                            "grains.count",
                            format!("expected a smaller grain count, got {n}"),
                        )
                    })?;
                    GrainSizing::GrainCount(n)
                }
            },
            tessellation: match self.grains.tessellation {
                TessellationKind::Laguerre => Tessellation::Laguerre,
                TessellationKind::Voronoi => Tessellation::Voronoi,
                TessellationKind::File => Tessellation::Imported,
            },
            imported: match self.grains.tessellation {
                TessellationKind::File => Some(self.imported_grains(&minerals)?),
                _ => None,
            },
        };
        let sc = &self.scatter;
        let scatter = match sc.distribution {
            ScatterKind::None => Scatter::None,
            ScatterKind::Weibull => Scatter::Weibull {
                modulus: sc.weibull_modulus,
            },
            ScatterKind::Normal => Scatter::Normal { cov: sc.normal_cov },
        };

        let g = &self.genesis;
        let p = &self.particles;
        let packing = PackingParams {
            diameter_min: p.diameter_min_mm.m(),
            diameter_max: p.diameter_max_mm.m(),
            distribution: match p.size_distribution {
                SizeDistributionKind::UniformNumber => SizeDistribution::UniformByNumber,
                SizeDistributionKind::UniformVolume => SizeDistribution::UniformByVolume,
            },
            genesis: g.clone(),
            contact_emod: g
                .contact_emod_gpa
                .map_or_else(|| mean(&|m| m.linear.emod), |e| e.pa()),
            contact_kratio: g
                .contact_kratio
                .unwrap_or_else(|| mean(&|m| m.linear.kratio)),
            wall_emod: self.platens.emod_gpa.pa(),
            density: mean(&|m| m.density),
        };
        let intra = match self.grains.bond_model.unwrap_or_default() {
            IntraBondKind::ParallelBond => IntraGrainModel::ParallelBond,
            IntraBondKind::FlatJoint => IntraGrainModel::FlatJoint,
        };
        let gbm = GbmModel {
            minerals,
            interface,
            intra,
            boundaries_between: match self.grains.boundaries_between.unwrap_or_default() {
                BoundariesBetweenKind::Grains => BoundariesBetween::Grains,
                BoundariesBetweenKind::Minerals => BoundariesBetween::Minerals,
            },
            flat_joint_layout: (
                self.grains.fj_nr.unwrap_or(1),
                self.grains.fj_nal.unwrap_or(3),
            ),
            flat_joint_structure: FlatJointStructure {
                bonded_fraction: self.grains.fj_bonded_fraction.unwrap_or(1.0),
                gapped_fraction: self.grains.fj_gapped_fraction.unwrap_or(0.0),
                gap: self.grains.fj_gap_mm.unwrap_or(Mm(0.0)).m(),
            },
            grains,
            install_gap: g.install_gap_mm.m(),
            install_gap_ratio: g.install_gap_ratio,
            scatter,
            scatter_stiffness: sc.stiffness,
        };

        // the library's own checks as a backstop (they name the same keys)
        gbm.validate().map_err(specimen_issue)?;
        for v in [
            &vessel,
            &quick_vessel,
            &brazilian_disc,
            &quick_brazilian_disc,
        ] {
            packing.validate(v).map_err(specimen_issue)?;
        }

        let mineral_colors = self
            .minerals
            .iter()
            .enumerate()
            .map(|(k, (_, m))| {
                m.color
                    .as_deref()
                    .and_then(parse_color)
                    .unwrap_or_else(|| Rgb::palette(k))
            })
            .collect();

        Ok(ResolvedConfig {
            name: self.name.clone(),
            description: self.description.clone(),
            origin: self.origin.clone(),
            quick: false,
            vessel,
            quick_vessel,
            brazilian_disc,
            quick_brazilian_disc,
            packing,
            gbm,
            platen: LinearMaterial::new(
                self.platens.emod_gpa.pa(),
                self.platens.kratio,
                self.platens.fric,
            ),
            engine: self.engine,
            loading: self.loading.clone(),
            targets: self.lab.clone(),
            lab_curve: resolve_curve_path(&self.origin, &self.lab)?,
            paper: self.paper.clone(),
            seed: g.seed,
            mineral_colors,
        })
    }
}
