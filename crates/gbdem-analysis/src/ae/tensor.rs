//! Moment tensor of an event from the recorded crack traces (physics.md §12.1, Hazzard &
//! Young's contact-force-change method).
//!
//! Each crack c of an event carries a trace of a_ij(k) = Σ ΔF_i x_c,j and b_i(k) = Σ ΔF_i over
//! its source contacts, sampled at steps s_c + k·Δk (see [`TraceSample`]). About the event
//! centroid x_e the tensor at step t is
//!
//! M_ij(t) = Σ_c [a_c,ij(t) − b_c,i(t) x_e,j] = Σ_c Σ_contacts ΔF_i (x_c,j − x_e,j),
//!
//! where a crack contributes
//!
//! * nothing before its break (t < s_c),
//! * its latest sample at or before t (k = ⌊(t − s_c)/Δk⌋) inside its recorded window,
//! * its last sample after the window (its force changes are taken as settled).
//!
//! The tensor is evaluated at every step of `start ..= end` at which some crack of the event
//! has a sample (between those steps M does not change), and the one with the largest
//! Silver–Jordan M0 = √(Σm²/2) = ‖sym M‖_F/√2 is kept (the first on ties). So the search is
//! limited by both the event duration and the recorded windows: samples after `end` are never
//! used, and once every crack's window has ended the tensor stays at its last value.
//!
//! With the force exerted *by* the source on its neighbours, a tensile break has a positive
//! trace. Only the symmetric part (M + Mᵀ)/2 is kept.

use serde::{Deserialize, Serialize};

use super::cluster::{AeCrack, TraceSample};
use crate::error::{AnalysisError, Result};

/// The tensor of an event at its largest M0.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PeakTensor {
    /// Symmetric part of M_ij (N·m) at the peak.
    pub components: [[f64; 3]; 3],
    /// Step at which M0 was largest.
    pub step: u64,
    /// Silver–Jordan scalar moment at that step (N·m).
    pub m0: f64,
}

fn check_sample(sample: &TraceSample, crack: usize) -> Result<()> {
    match sample.iter().find(|v| !v.is_finite()) {
        Some(&v) => Err(AnalysisError::NonFinite {
            what: "AE trace sample of crack",
            index: crack,
            value: f64::from(v),
        }),
        None => Ok(()),
    }
}

/// The moment tensor at the largest M0 over steps `start ..= end` of the event made of
/// `members` (indices into `cracks`) with centroid `centroid` (m); see the module
/// documentation. Returns `None` when the tensor is zero at every evaluated step (no traces,
/// or traces of zeros). Fails on a non-finite sample or an out-of-range member index.
pub fn peak_moment_tensor(
    cracks: &[AeCrack<'_>],
    members: &[usize],
    centroid: [f64; 3],
    start: u64,
    end: u64,
) -> Result<Option<PeakTensor>> {
    // (step, member position, sample index) of every sample inside the search range
    let mut changes: Vec<(u64, usize, usize)> = Vec::new();
    for (m, &c) in members.iter().enumerate() {
        let crack = cracks.get(c).ok_or_else(|| {
            AnalysisError::InvalidInput(format!(
                "event member {c} is not a crack index (there are {} cracks)",
                cracks.len()
            ))
        })?;
        let every = crack.sample_every.max(1);
        for (k, sample) in crack.trace.iter().enumerate() {
            check_sample(sample, c)?;
            let Some(t) = (k as u64)
                .checked_mul(every)
                .and_then(|dt| crack.step.checked_add(dt))
            else {
                break;
            };
            if t > end {
                break;
            }
            if t >= start {
                changes.push((t, m, k));
            }
        }
    }
    changes.sort_unstable();

    let mut a = [[0.0f64; 3]; 3];
    let mut b = [0.0f64; 3];
    let mut best: Option<PeakTensor> = None;
    let mut best_norm2 = 0.0f64;
    let mut idx = 0;
    while idx < changes.len() {
        let t = changes[idx].0;
        while idx < changes.len() && changes[idx].0 == t {
            let (_, m, k) = changes[idx];
            let trace = cracks[members[m]].trace;
            let now = &trace[k];
            let before = if k > 0 { Some(&trace[k - 1]) } else { None };
            let delta = |n: usize| f64::from(now[n]) - before.map_or(0.0, |p| f64::from(p[n]));
            for (i, row) in a.iter_mut().enumerate() {
                for (j, v) in row.iter_mut().enumerate() {
                    *v += delta(3 * i + j);
                }
                b[i] += delta(9 + i);
            }
            idx += 1;
        }
        let mut sym = [[0.0f64; 3]; 3];
        let mut norm2 = 0.0;
        for i in 0..3 {
            for j in 0..3 {
                let mij = a[i][j] - b[i] * centroid[j];
                let mji = a[j][i] - b[j] * centroid[i];
                sym[i][j] = 0.5 * (mij + mji);
                norm2 += sym[i][j] * sym[i][j];
            }
        }
        if norm2.is_finite() && norm2 > best_norm2 {
            best_norm2 = norm2;
            best = Some(PeakTensor {
                components: sym,
                step: t,
                m0: (norm2 / 2.0).sqrt(),
            });
        }
    }
    Ok(best)
}
