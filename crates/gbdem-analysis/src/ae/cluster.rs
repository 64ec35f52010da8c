//! Space–time clustering of cracks into AE events (physics.md §12.4).
//!
//! Cracks are processed in step order (ties by input index), so the result does not depend
//! on the order of the input slice beyond that tie-break. For each crack at step s:
//!
//! 1. events that have ended (end ≤ s) are retired for good (an event's end only moves while
//!    it is active, so a retired event never reopens);
//! 2. among the still active events (s < end), those whose spatial window contains the crack
//!    (‖x − x_e‖ ≤ window radius, evaluated with the event as it is before the crack joins)
//!    are candidates; the crack joins the one with the nearest centroid (ties: lowest id);
//! 3. otherwise the crack opens a new event with start = s.
//!
//! Joining updates the centroid (the plain mean of the crack positions), the mean particle
//! radius R̄, the largest crack distance from the centroid, and the end step by the duration
//! rule. Events never merge with each other.
//!
//! Zhao et al. also require one of the crack's particles to be tagged with the event (a
//! particle of an earlier crack or a neighbour of one); the plain-data input here has no
//! particle neighbourhoods, so only their distance and time rules are applied.

use serde::{Deserialize, Serialize};

use super::config::{DurationRule, WaveSpeeds, Windows};
use crate::error::{AnalysisError, Result};

/// One recorded trace sample of a crack: the 9 components of a_ij = Σ ΔF_i x_c,j (N·m,
/// row-major) followed by the 3 of b_i = Σ ΔF_i (N), summed over the crack's source contacts;
/// ΔF is the change, since the break, of the force the source particles exert on their
/// neighbours, x_c the contact point (m, absolute).
pub type TraceSample = [f32; 12];

/// A crack as the AE analysis sees it (plain data, SI units).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AeCrack<'a> {
    /// Crack location (m): the contact point of the broken bond.
    pub position: [f64; 3],
    /// Step of the break; the trace's sample k belongs to step `step + k·sample_every`.
    pub step: u64,
    /// Simulated time of the break (s).
    pub time: f64,
    /// Length scale R: the mean radius of the crack's two particles (m, > 0).
    pub length_scale: f64,
    /// Trace samples, the first at the break (usually zero); may be empty (then the crack
    /// adds nothing to the moment tensor).
    pub trace: &'a [TraceSample],
    /// Steps between trace samples (≥ 1).
    pub sample_every: u64,
}

impl AeCrack<'_> {
    /// Checks position, time, length scale and sampling interval.
    pub fn validate(&self, index: usize) -> Result<()> {
        for &value in self.position.iter().chain([&self.time]) {
            if !value.is_finite() {
                return Err(AnalysisError::NonFinite {
                    what: "AE crack position or time",
                    index,
                    value,
                });
            }
        }
        if !(self.length_scale.is_finite() && self.length_scale > 0.0) {
            return Err(AnalysisError::InvalidInput(format!(
                "AE crack {index}: length scale {} m must be finite and > 0",
                self.length_scale
            )));
        }
        if self.sample_every == 0 {
            return Err(AnalysisError::InvalidInput(format!(
                "AE crack {index}: the trace sample interval must be at least 1 step"
            )));
        }
        Ok(())
    }

    /// Step of the last trace sample (the break step for an empty trace).
    pub fn last_sample_step(&self) -> u64 {
        let k = self.trace.len().saturating_sub(1) as u64;
        self.step
            .saturating_add(k.saturating_mul(self.sample_every))
    }
}

/// A group of cracks, before its moment tensor is computed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Cluster {
    /// Input indices of its cracks, in the order they joined (step order).
    pub cracks: Vec<usize>,
    /// Centroid x_e (m): mean of the crack positions.
    pub centroid: [f64; 3],
    /// Step of the first crack.
    pub start_step: u64,
    /// Time of the first crack (s).
    pub start_time: f64,
    /// Step at which the event ended: it accepted cracks of steps < `end_step`.
    pub end_step: u64,
    /// Mean particle radius R̄ of its cracks (m).
    pub mean_radius: f64,
    /// Largest distance of a crack from the centroid (m).
    pub max_distance: f64,
}

impl Cluster {
    /// Source radius r_src = max‖x_c − x_e‖ + D̄ (m): the cracks plus their particles.
    pub fn source_radius(&self) -> f64 {
        self.max_distance + 2.0 * self.mean_radius
    }
}

/// Running state of an event during clustering.
struct Building {
    cluster: Cluster,
    sum_position: [f64; 3],
    sum_radius: f64,
}

impl Building {
    fn new(index: usize, c: &AeCrack<'_>, end_step: u64) -> Self {
        Self {
            cluster: Cluster {
                cracks: vec![index],
                centroid: c.position,
                start_step: c.step,
                start_time: c.time,
                end_step,
                mean_radius: c.length_scale,
                max_distance: 0.0,
            },
            sum_position: c.position,
            sum_radius: c.length_scale,
        }
    }

    fn add(&mut self, index: usize, c: &AeCrack<'_>, cracks: &[AeCrack<'_>]) {
        self.cluster.cracks.push(index);
        let n = self.cluster.cracks.len() as f64;
        for (s, x) in self.sum_position.iter_mut().zip(c.position) {
            *s += x;
        }
        self.sum_radius += c.length_scale;
        self.cluster.centroid = self.sum_position.map(|s| s / n);
        self.cluster.mean_radius = self.sum_radius / n;
        let centroid = self.cluster.centroid;
        self.cluster.max_distance = self
            .cluster
            .cracks
            .iter()
            .map(|&i| distance(cracks[i].position, centroid))
            .fold(0.0, f64::max);
    }
}

/// Euclidean distance (m).
pub(crate) fn distance(a: [f64; 3], b: [f64; 3]) -> f64 {
    let d = [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt()
}

/// Converts a duration in seconds to whole steps: ⌈t/Δt⌉ or ⌊t/Δt⌋, at least 1, saturating.
fn to_steps(seconds: f64, timestep: f64, round_up: bool) -> u64 {
    let x = seconds / timestep;
    let x = if round_up { x.ceil() } else { x.floor() };
    // `as` saturates for large values and maps NaN to 0 (both inputs were validated).
    (x as u64).max(1)
}

/// Checks that the wave speeds and the time step are usable when `rule` needs them.
fn check_clock(rule: &DurationRule, waves: WaveSpeeds, timestep: f64) -> Result<()> {
    if rule.needs_waves() {
        waves.validate()?;
        if !(timestep.is_finite() && timestep > 0.0) {
            return Err(AnalysisError::InvalidParameter {
                name: "timestep",
                value: timestep,
                reason: "the time step must be finite and > 0 s",
            });
        }
    }
    Ok(())
}

/// Duration (steps) of a new event opened by a crack of length scale `radius` (m).
fn initial_duration(rule: &DurationRule, radius: f64, waves: WaveSpeeds, timestep: f64) -> u64 {
    match *rule {
        DurationRule::ShearWave { factor } => {
            to_steps(factor * 2.0 * radius / waves.s, timestep, true)
        }
        DurationRule::Steps { steps, .. } => steps.max(1),
        DurationRule::PWave { diameters } => {
            to_steps(diameters * 2.0 * radius / waves.p, timestep, false)
        }
    }
}

/// New end step of `event` after a crack of step `step` joined it.
fn extended_end(
    rule: &DurationRule,
    event: &Cluster,
    step: u64,
    waves: WaveSpeeds,
    timestep: f64,
) -> u64 {
    match *rule {
        DurationRule::ShearWave { factor } => {
            let d = to_steps(factor * event.source_radius() / waves.s, timestep, true);
            event.end_step.max(step.saturating_add(d))
        }
        DurationRule::Steps {
            steps,
            extend_on_join: true,
        } => event.end_step.max(step.saturating_add(steps.max(1))),
        DurationRule::Steps {
            extend_on_join: false,
            ..
        }
        | DurationRule::PWave { .. } => event.end_step,
    }
}

/// Groups `cracks` into events with `windows` (see the module documentation for the rule).
///
/// `waves` (m/s) and `timestep` (s) are used only by the wave-based duration rules and only
/// validated then. Returns the events in the order they were opened (by start step, ties by
/// crack index); every crack belongs to exactly one event.
pub fn cluster_cracks(
    cracks: &[AeCrack<'_>],
    windows: &Windows,
    waves: WaveSpeeds,
    timestep: f64,
) -> Result<Vec<Cluster>> {
    windows.validate()?;
    check_clock(&windows.duration, waves, timestep)?;
    for (i, c) in cracks.iter().enumerate() {
        c.validate(i)?;
    }
    let mut order: Vec<usize> = (0..cracks.len()).collect();
    order.sort_by_key(|&i| (cracks[i].step, i));

    let mut events: Vec<Building> = Vec::new();
    let mut active: Vec<usize> = Vec::new();
    for i in order {
        let c = &cracks[i];
        active.retain(|&e| events[e].cluster.end_step > c.step);
        let mut best: Option<(f64, usize)> = None;
        for &e in &active {
            let ev = &events[e].cluster;
            let d = distance(c.position, ev.centroid);
            let window = windows.spatial.radius(ev.max_distance, ev.mean_radius);
            // `active` is in id order, so strict `<` keeps the lowest id on ties
            if d <= window && best.is_none_or(|(bd, _)| d < bd) {
                best = Some((d, e));
            }
        }
        match best {
            Some((_, e)) => {
                let ev = &mut events[e];
                ev.add(i, c, cracks);
                ev.cluster.end_step =
                    extended_end(&windows.duration, &ev.cluster, c.step, waves, timestep);
            }
            None => {
                let d = initial_duration(&windows.duration, c.length_scale, waves, timestep);
                events.push(Building::new(i, c, c.step.saturating_add(d)));
                active.push(events.len() - 1);
            }
        }
    }
    Ok(events.into_iter().map(|b| b.cluster).collect())
}
