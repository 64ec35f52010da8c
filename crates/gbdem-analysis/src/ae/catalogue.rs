//! The AE event catalogue: clustering, then per event the moment tensor at its largest M0 and
//! its source parameters, then counts per T–k region and the Gutenberg–Richter b-value.

use serde::{Deserialize, Serialize};

use super::cluster::{AeCrack, cluster_cracks};
use super::config::{AeConfig, AePreset, WaveSpeeds, Windows};
use super::tensor::peak_moment_tensor;
use crate::bvalue::{BValue, b_value};
use crate::error::{AnalysisError, Result};
use crate::moment_tensor::{MomentTensor, SourceParameters, SourceRegion};

/// One AE event.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AeEvent {
    /// Event id: 0, 1, … in the order the events opened (by start step, ties by crack index).
    pub id: usize,
    /// Input indices of its cracks, in step order.
    pub cracks: Vec<usize>,
    /// Centroid x_e (m): mean of its crack positions.
    pub centroid: [f64; 3],
    /// Step of its first crack.
    pub start_step: u64,
    /// Time of its first crack (s).
    pub start_time: f64,
    /// Step at which it ended (it accepted cracks of earlier steps).
    pub end_step: u64,
    /// Mean particle radius R̄ of its cracks (m).
    pub mean_radius: f64,
    /// Source radius r_src = max‖x_c − x_e‖ + 2R̄ (m).
    pub source_radius: f64,
    /// Step of the largest M0 (None without a tensor).
    pub peak_step: Option<u64>,
    /// Moment tensor at the largest M0 (N·m); None when the traces give a zero tensor (for
    /// example cracks recorded without traces).
    pub tensor: Option<MomentTensor>,
    /// Eigenvalues, M0, Mw, Hudson T, k, u, v, R ratio and region of `tensor`.
    pub source: Option<SourceParameters>,
}

impl AeEvent {
    /// Number of cracks.
    pub fn crack_count(&self) -> usize {
        self.cracks.len()
    }

    /// Moment magnitude, if the event has a tensor.
    pub fn mw(&self) -> Option<f64> {
        self.source.map(|s| s.mw)
    }

    /// T–k region, if the event has a tensor.
    pub fn region(&self) -> Option<SourceRegion> {
        self.source.map(|s| s.region)
    }
}

/// Number of events per region of the Hudson T–k plot.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct RegionCounts {
    /// Nearly isotropic expansion.
    pub explosion: usize,
    /// Tensile crack / +LVD side.
    pub tensile_crack: usize,
    /// Double couple (shear).
    pub double_couple: usize,
    /// CLVD (either sign).
    pub clvd: usize,
    /// Compressive crack / −LVD side.
    pub compressive_crack: usize,
    /// Nearly isotropic contraction.
    pub implosion: usize,
    /// Events without a tensor.
    pub undefined: usize,
}

impl RegionCounts {
    /// Counts one event of region `region` (None: no tensor).
    pub fn add(&mut self, region: Option<SourceRegion>) {
        let slot = match region {
            Some(SourceRegion::Explosion) => &mut self.explosion,
            Some(SourceRegion::TensileCrack) => &mut self.tensile_crack,
            Some(SourceRegion::DoubleCouple) => &mut self.double_couple,
            Some(SourceRegion::Clvd) => &mut self.clvd,
            Some(SourceRegion::CompressiveCrack) => &mut self.compressive_crack,
            Some(SourceRegion::Implosion) => &mut self.implosion,
            None => &mut self.undefined,
        };
        *slot += 1;
    }

    /// Count of one region.
    pub fn get(&self, region: SourceRegion) -> usize {
        match region {
            SourceRegion::Explosion => self.explosion,
            SourceRegion::TensileCrack => self.tensile_crack,
            SourceRegion::DoubleCouple => self.double_couple,
            SourceRegion::Clvd => self.clvd,
            SourceRegion::CompressiveCrack => self.compressive_crack,
            SourceRegion::Implosion => self.implosion,
        }
    }

    /// All events, including the undefined ones.
    pub fn total(&self) -> usize {
        self.explosion
            + self.tensile_crack
            + self.double_couple
            + self.clvd
            + self.compressive_crack
            + self.implosion
            + self.undefined
    }
}

/// The AE catalogue of a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AeCatalogue {
    /// Preset the windows came from.
    pub preset: AePreset,
    /// Windows used.
    pub windows: Windows,
    /// Events by id.
    pub events: Vec<AeEvent>,
    /// Event id of every input crack (index = crack index).
    pub crack_event: Vec<usize>,
    /// Events per T–k region.
    pub regions: RegionCounts,
    /// Gutenberg–Richter b-value of the event magnitudes, when it could be estimated.
    pub b_value: Option<BValue>,
    /// Why `b_value` is missing (too few events, …).
    pub b_value_note: Option<String>,
}

impl AeCatalogue {
    /// Mw of the events that have a tensor, in id order.
    pub fn magnitudes(&self) -> Vec<f64> {
        self.events.iter().filter_map(AeEvent::mw).collect()
    }

    /// Number of events that start at a step in `(after, up_to]` (`after = None`: from the
    /// beginning).
    pub fn events_between(&self, after: Option<u64>, up_to: u64) -> usize {
        self.events
            .iter()
            .filter(|e| e.start_step <= up_to && after.is_none_or(|a| e.start_step > a))
            .count()
    }
}

/// Builds the AE catalogue of `cracks`: clusters them with `config`'s windows (`waves` in m/s
/// and `timestep` in s are needed by the wave-based durations only), computes every event's
/// moment tensor at its largest M0 from the traces and its source parameters with
/// `config.source`, counts the events per T–k region and estimates the b-value of their Mw
/// with `config.b_value` (missing, with a note, when the estimator fails, e.g. for too few
/// events).
pub fn ae_catalogue(
    cracks: &[AeCrack<'_>],
    config: &AeConfig,
    waves: WaveSpeeds,
    timestep: f64,
) -> Result<AeCatalogue> {
    config.source.regions.validate()?;
    let windows = config.windows();
    let clusters = cluster_cracks(cracks, &windows, waves, timestep)?;
    let mut crack_event = vec![0usize; cracks.len()];
    let mut events = Vec::with_capacity(clusters.len());
    let mut regions = RegionCounts::default();
    for (id, cl) in clusters.into_iter().enumerate() {
        for &c in &cl.cracks {
            crack_event[c] = id;
        }
        let peak = peak_moment_tensor(cracks, &cl.cracks, cl.centroid, cl.start_step, cl.end_step)?;
        let (tensor, source) = match peak {
            Some(p) => {
                let tensor = MomentTensor::symmetrized(p.components)?;
                match tensor.source_parameters(&config.source) {
                    Ok(s) => (Some(tensor), Some(s)),
                    Err(AnalysisError::ZeroTensor) => (None, None),
                    Err(e) => return Err(e),
                }
            }
            None => (None, None),
        };
        regions.add(source.map(|s| s.region));
        events.push(AeEvent {
            id,
            source_radius: cl.source_radius(),
            cracks: cl.cracks,
            centroid: cl.centroid,
            start_step: cl.start_step,
            start_time: cl.start_time,
            end_step: cl.end_step,
            mean_radius: cl.mean_radius,
            peak_step: source.and(peak.map(|p| p.step)),
            tensor,
            source,
        });
    }
    let magnitudes: Vec<f64> = events.iter().filter_map(AeEvent::mw).collect();
    let (b_value, b_value_note) = if magnitudes.is_empty() {
        (None, Some("no event has a moment tensor".to_string()))
    } else {
        match b_value(&magnitudes, &config.b_value) {
            Ok(b) => (Some(b), None),
            Err(e) => (None, Some(e.to_string())),
        }
    };
    Ok(AeCatalogue {
        preset: config.preset,
        windows,
        events,
        crack_event,
        regions,
        b_value,
        b_value_note,
    })
}
