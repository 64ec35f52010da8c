//! State of a flat joint: the elements' bond states and shear forces, the surface gap and
//! bend rotation, how a joint starts, and the record the contact state keeps per joint.

use super::geometry::Layout;
use super::params::{FlatJointParams, check_layout};
use crate::math::Vec3;
use serde::{Deserialize, Serialize};

/// Bond state of one element.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum ElementBond {
    /// Bonded (PFC `fj_state` 3).
    Bonded,
    /// Never bonded (installed unbonded).
    Unbonded,
    /// Broken in tension.
    BrokenTension,
    /// Broken in shear.
    BrokenShear,
}

/// State of one element.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FlatElement {
    /// Shear force on particle 2 (N), in the contact plane.
    pub shear: Vec3,
    /// Bond state.
    pub bond: ElementBond,
}

/// Persistent state of one flat joint.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FlatJointState {
    /// Unit in-plane reference axis s of the element layout; turns with the interface.
    pub axis: Vec3,
    /// Contact gap g0 at which the faces are stress-free (m); set at installation so the joint
    /// starts from the contact's current normal force.
    pub gap0: f64,
    /// Surface gap gs = g − g0 of the last update (m, opening positive).
    pub gap: f64,
    /// Relative bend rotation θb of particle 2 against particle 1 (rad, in the contact plane).
    pub bend: Vec3,
    /// Elements, ring-major (element e is ring e / N_α, sector e % N_α).
    pub elements: Vec<FlatElement>,
}

/// A unit vector perpendicular to `n` chosen from `n` alone (deterministic).
pub(super) fn perpendicular(n: Vec3) -> Vec3 {
    let a = if n.x.abs() <= n.y.abs() && n.x.abs() <= n.z.abs() {
        Vec3::X
    } else if n.y.abs() <= n.z.abs() {
        Vec3::Y
    } else {
        Vec3::Z
    };
    n.cross(a).normalize()
}

/// How a new flat joint starts: its initial microstructural type (PFC `fj_mtype`; the bonded,
/// gapped and slit contacts of a flat-jointed material, Potyondy 2012).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum FlatJointInit {
    /// Every element bonded; the joint starts from the contact's current force.
    Bonded,
    /// No element bonded and the faces touching: a frictional, no-tension interface from the
    /// start, starting from the contact's current force.
    Slit,
    /// No element bonded and the faces apart by this initial surface gap g_i (m, finite, > 0):
    /// the joint carries nothing until the gap closes (the contact's force at installation is
    /// dropped).
    Gapped(f64),
}

impl FlatJointState {
    /// A new joint at a contact with unit normal `n`, gap `gap` (m) and current contact force
    /// `force` on particle 2 (N), of type `init`. A bonded or slit joint starts from that force
    /// (normal part through g0, shear part spread over the elements by area), so installation
    /// does not jolt the packing; a gapped joint starts with surface gap gs = its gap and no
    /// force.
    pub fn install(
        p: &FlatJointParams,
        n: Vec3,
        gap: f64,
        force: Vec3,
        init: FlatJointInit,
    ) -> Self {
        let kna = p.kn * p.area();
        let (gap0, shear) = match init {
            FlatJointInit::Gapped(surface_gap) => (gap - surface_gap, Vec3::ZERO),
            FlatJointInit::Bonded | FlatJointInit::Slit => {
                let compression = force.dot(n).max(0.0);
                let gap0 = if kna > 0.0 {
                    gap + compression / kna
                } else {
                    gap
                };
                (gap0, force - n * force.dot(n))
            }
        };
        let bond = match init {
            FlatJointInit::Bonded => ElementBond::Bonded,
            FlatJointInit::Slit | FlatJointInit::Gapped(_) => ElementBond::Unbonded,
        };
        let total = p.area();
        let layout = Layout::new(p);
        let elements = (0..p.elements())
            .map(|e| FlatElement {
                shear: shear * (layout.element(e).area / total),
                bond,
            })
            .collect();
        Self {
            axis: perpendicular(n),
            gap0,
            gap: gap - gap0,
            bend: Vec3::ZERO,
            elements,
        }
    }

    /// Number of bonded elements.
    pub fn bonded_elements(&self) -> usize {
        self.elements
            .iter()
            .filter(|e| e.bond == ElementBond::Bonded)
            .count()
    }
}

/// A flat-joint record.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FlatJoint {
    /// Lower particle index.
    pub i: u32,
    /// Higher particle index.
    pub j: u32,
    /// Fixed properties.
    pub params: FlatJointParams,
    /// Gaps, bend rotation and elements.
    pub state: FlatJointState,
    /// Elements bonded at installation (for damage ratios).
    pub installed_bonded: u16,
    /// Set once every element is unbonded and the faces have separated: the pair went back to
    /// a linear contact and the record is kept only for the crack statistics.
    pub retired: bool,
}

/// Checks a joint before installation: its layout ([`check_layout`]) and, for a gapped
/// joint, a finite initial surface gap > 0.
pub fn check_install(p: &FlatJointParams, init: FlatJointInit) -> Result<(), String> {
    check_layout(p.nr, p.nal)?;
    if let FlatJointInit::Gapped(gap) = init
        && !(gap.is_finite() && gap > 0.0)
    {
        return Err(format!(
            "expected a finite initial surface gap > 0 for a gapped joint, got {gap} m"
        ));
    }
    Ok(())
}
