//! Acoustic-emission source traces, recorded while a test runs (physics.md §12.1).
//!
//! For every crack, the contacts on the surface of its two particles (every neighbour-list
//! pair that joins one of them to a third particle) are its *source contacts*. From the step of
//! the break on, every `sample_every` steps for `window_steps` steps, the recorder sums over the
//! source contacts the change of the force that the source particle exerts on its neighbour,
//! ΔF = F(t) − F(t₀), in two forms:
//!
//! * `a[i][j] = Σ ΔF_i x_c,j` (N·m), x_c the contact point, and
//! * `b[i] = Σ ΔF_i` (N),
//!
//! so that the moment tensor of any event made of these cracks, about any centroid x_e, follows
//! afterwards as M_ij = Σ_cracks (a_ij − b_i x_e,j) (Hazzard & Young's contact-force-change
//! method). With the force exerted *by* the source, a tensile break has a positive trace. This
//! lets `gbdem analyze` re-cluster events with other windows without re-running the test.

use gbdem_engine::{Vec3, World};
use serde::{Deserialize, Serialize};

/// One recorded sample: the 9 components of a (row-major) then the 3 of b.
pub type TraceSample = [f32; 12];

/// The trace of one crack.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CrackTrace {
    /// Index of the crack in the run's crack list.
    pub crack: u32,
    /// Step of the break.
    pub step0: u64,
    /// Samples at step0 + k·sample_every, k = 0, 1, …
    pub samples: Vec<TraceSample>,
}

/// A trace still being recorded.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct Active {
    trace: usize,
    /// (source particle, neighbour) of each source contact.
    contacts: Vec<(u32, u32)>,
    /// Force exerted by the source on the neighbour at the break (N).
    f0: Vec<Vec3>,
}

/// Records the source traces of all cracks of a run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AeRecorder {
    /// Steps recorded after each break.
    pub window_steps: u64,
    /// Steps between samples.
    pub sample_every: u64,
    /// Finished and running traces, in crack order.
    pub traces: Vec<CrackTrace>,
    active: Vec<Active>,
}

impl Default for AeRecorder {
    fn default() -> Self {
        Self::new(60, 2)
    }
}

/// Force that `source` exerts on `other` through their pair in the last force pass (N), or
/// zero when the pair is not in the neighbour list.
fn force_by(world: &World, source: u32, other: u32) -> Vec3 {
    match world.contacts.find_pair(source, other) {
        Some(k) => {
            let f = world.contacts.pairs.force[k];
            if source < other { f } else { -f }
        }
        None => Vec3::ZERO,
    }
}

/// Contact point of the pair (m): midpoint of the overlap (or gap) along the centre line.
fn contact_point(world: &World, a: u32, b: u32) -> Vec3 {
    let p = &world.particles;
    let (xa, xb) = (p.pos[a as usize], p.pos[b as usize]);
    let (ra, rb) = (p.radius[a as usize], p.radius[b as usize]);
    let d = xb - xa;
    let dist = d.length();
    if dist == 0.0 {
        return xa;
    }
    let gap = dist - ra - rb;
    xa + d * ((ra + 0.5 * gap) / dist)
}

impl AeRecorder {
    /// A recorder with the given window and sampling interval (steps).
    pub fn new(window_steps: u64, sample_every: u64) -> Self {
        Self {
            window_steps,
            sample_every: sample_every.max(1),
            traces: Vec::new(),
            active: Vec::new(),
        }
    }

    /// Check a recorder read from a checkpoint: traces in crack order naming existing cracks,
    /// and running traces that name existing traces and particles.
    pub fn check_loaded(&self, particles: usize, cracks: usize) -> Result<(), String> {
        if let Some(t) = self.traces.iter().find(|t| t.crack as usize >= cracks) {
            return Err(format!(
                "an AE trace belongs to crack {} of {cracks}",
                t.crack
            ));
        }
        if self.traces.windows(2).any(|w| w[0].crack >= w[1].crack) {
            return Err("the AE traces are out of crack order".into());
        }
        for a in &self.active {
            let bad_particle = a
                .contacts
                .iter()
                .any(|&(p, q)| p as usize >= particles || q as usize >= particles);
            if a.trace >= self.traces.len() || bad_particle || a.f0.len() != a.contacts.len() {
                return Err(format!(
                    "a running AE trace ({}) names a trace or particle that does not exist",
                    a.trace
                ));
            }
        }
        Ok(())
    }

    /// Start the trace of crack `crack` between particles `p1`, `p2` (call in the step of the
    /// break, after the force pass).
    pub fn start(&mut self, world: &World, crack: u32, p1: u32, p2: u32) {
        let mut contacts = Vec::new();
        for (src, other) in [(p1, p2), (p2, p1)] {
            world.for_each_pair_of(src as usize, |_, q, _| {
                if q as u32 != other {
                    contacts.push((src, q as u32));
                }
            });
        }
        let f0 = contacts
            .iter()
            .map(|&(s, q)| force_by(world, s, q))
            .collect();
        // at the break ΔF = 0 by definition: the first sample is zero
        self.traces.push(CrackTrace {
            crack,
            step0: world.step_count(),
            samples: vec![[0.0; 12]],
        });
        let trace = self.traces.len() - 1;
        self.active.push(Active {
            trace,
            contacts,
            f0,
        });
    }

    /// Take the samples that are due at the world's current step (call once per step, before
    /// starting the traces of that step's new cracks) and retire finished traces.
    pub fn sample(&mut self, world: &World) {
        if self.active.is_empty() {
            return;
        }
        let step = world.step_count();
        let (every, window) = (self.sample_every, self.window_steps);
        let traces = &mut self.traces;
        self.active.retain(|act| {
            let t = &mut traces[act.trace];
            let since = step - t.step0;
            if since > 0 && since.is_multiple_of(every) {
                let mut a = [[0.0f64; 3]; 3];
                let mut b = [0.0f64; 3];
                for (&(s, q), f0) in act.contacts.iter().zip(&act.f0) {
                    let df = force_by(world, s, q) - *f0;
                    let xc = contact_point(world, s, q);
                    for i in 0..3 {
                        b[i] += df[i];
                        for j in 0..3 {
                            a[i][j] += df[i] * xc[j];
                        }
                    }
                }
                let mut sample = [0.0f32; 12];
                for i in 0..3 {
                    for j in 0..3 {
                        sample[3 * i + j] = a[i][j] as f32;
                    }
                    sample[9 + i] = b[i] as f32;
                }
                t.samples.push(sample);
            }
            since < window
        });
    }
}
