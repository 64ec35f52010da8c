//! The law of the flat joint: the closed-form element integrals, one update of the interface
//! with its element breaks, its strain energy and the retirement test.

use super::geometry::{ElementGeometry, Layout};
use super::params::FlatJointParams;
use super::state::{ElementBond, FlatJointState, perpendicular};
use crate::events::BreakMode;
use crate::math::Vec3;
use crate::models::Kinematics;
use crate::models::linear::slip_dissipation;

/// One element that broke in an update.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ElementBreak {
    /// Element index.
    pub element: usize,
    /// Failure mode.
    pub mode: BreakMode,
    /// Element centroid relative to the contact point (m).
    pub offset: Vec3,
    /// Element area (m²).
    pub area: f64,
    /// Element normal force at the break (N, compression positive).
    pub normal_force: f64,
    /// Element shear force at the break (N, on particle 2).
    pub shear_force: Vec3,
    /// Strain energy the break released (J).
    pub energy: f64,
}

/// Result of one flat-joint update.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlatJointOutcome {
    /// Interface force on particle 2 (N), acting at the contact point.
    pub force: Vec3,
    /// Interface moment on particle 2 about the contact point (N·m).
    pub moment: Vec3,
    /// Energy dissipated by element slip this step (J).
    pub slip_energy: f64,
    /// Whether any part of the interface is pressed together or bonded (an active contact).
    pub active: bool,
}

/// Normal force (tension positive) and the in-plane moment components (about s, about t) of
/// the normal stresses σ = kn(gs + ws s + wt t) over the whole element (closed form).
#[inline(always)]
fn normal_linear(kn: f64, gs: f64, ws: f64, wt: f64, g: &ElementGeometry) -> (f64, f64, f64) {
    let [sx, sy] = g.first;
    let [iss, itt, ist] = g.second;
    let fn_ = kn * (gs * g.area + ws * sx + wt * sy);
    let int_s = kn * (gs * sx + ws * iss + wt * ist);
    let int_t = kn * (gs * sy + ws * ist + wt * itt);
    // moment on particle 2: −∫σ (p × n) dA = −∫σ t dA · s + ∫σ s dA · t
    (fn_, -int_t, int_s)
}

/// Normal strain energy ½kn∫g² dA of an element whose σ is linear over it (J).
#[inline(always)]
fn normal_energy_linear(kn: f64, gs: f64, ws: f64, wt: f64, g: &ElementGeometry) -> f64 {
    let [sx, sy] = g.first;
    let [iss, itt, ist] = g.second;
    0.5 * kn
        * (gs * gs * g.area
            + 2.0 * gs * (ws * sx + wt * sy)
            + ws * ws * iss
            + 2.0 * ws * wt * ist
            + wt * wt * itt)
}

/// Integrals over the compressed part (g < 0) of an element with g = gs + ws s + wt t:
/// (∫g dA, ∫g s dA, ∫g t dA, ∫g² dA), in closed form.
///
/// In polar coordinates g = gs + c(α) r with c = ws cos α + wt sin α = u cos(α − β). Along a
/// ray the compressed range of r is [r1, r2], empty, [r1, r*] (c > 0) or [r*, r2] (c < 0) with
/// r* = −gs/c. The angular range is cut where r* crosses r1 or r2, so each piece has one of
/// these forms; the radial antiderivatives at r* reduce to gs³/(6c²), −gs⁴/(12c³) and
/// gs⁴/(12c²), whose angular integrals are tan and sec² forms.
fn compressed_integrals(gs: f64, ws: f64, wt: f64, g: &ElementGeometry) -> [f64; 4] {
    let (r1, r2) = (g.r1, g.r2);
    let u = (ws * ws + wt * wt).sqrt();
    if u == 0.0 {
        // uniform gap: the element is wholly closed or wholly open
        return if gs < 0.0 {
            let [sx, sy] = g.first;
            [gs * g.area, gs * sx, gs * sy, gs * gs * g.area]
        } else {
            [0.0; 4]
        };
    }
    let beta = wt.atan2(ws);
    let mut cuts = [0.0f64; 6];
    let mut count = 0;
    cuts[count] = g.a1;
    count += 1;
    for r in [r1, r2] {
        if r <= 0.0 {
            continue;
        }
        let c = -gs / (u * r);
        if c.abs() < 1.0 {
            let half = c.acos();
            for a in [beta + half, beta - half] {
                let off = (a - g.a1).rem_euclid(std::f64::consts::TAU);
                if off > 0.0 && off < g.a2 - g.a1 {
                    cuts[count] = g.a1 + off;
                    count += 1;
                }
            }
        }
    }
    let cuts = &mut cuts[..count];
    cuts.sort_by(f64::total_cmp);
    let mut out = [0.0; 4];
    for (k, &lo) in cuts.iter().enumerate() {
        let hi = if k + 1 < cuts.len() {
            cuts[k + 1]
        } else {
            g.a2
        };
        if hi <= lo {
            continue;
        }
        let mid = 0.5 * (lo + hi);
        let c_mid = ws * mid.cos() + wt * mid.sin();
        // which radial range this piece has, and whether r* bounds it
        let (ra, rb, star) = if c_mid > 0.0 {
            let b = -gs / c_mid;
            if b >= r2 {
                (r1, r2, Star::None)
            } else if b > r1 {
                (r1, r2, Star::Upper)
            } else {
                continue;
            }
        } else if c_mid < 0.0 {
            let b = -gs / c_mid;
            if b <= r1 {
                (r1, r2, Star::None)
            } else if b < r2 {
                (r1, r2, Star::Lower)
            } else {
                continue;
            }
        } else if gs < 0.0 {
            (r1, r2, Star::None)
        } else {
            continue;
        };
        let piece = AngularPiece::new(lo, hi, ws, wt);
        // polynomial part: the antiderivatives at the fixed radial bound(s)
        let poly = |r: f64| -> [f64; 4] {
            let (r2_, r3, r4) = (r * r / 2.0, r.powi(3) / 3.0, r.powi(4) / 4.0);
            [
                gs * r2_ * piece.one + r3 * piece.c,
                gs * r3 * piece.cos + r4 * piece.c_cos,
                gs * r3 * piece.sin + r4 * piece.c_sin,
                gs * gs * r2_ * piece.one + 2.0 * gs * r3 * piece.c + r4 * piece.c2,
            ]
        };
        // singular part: the antiderivatives at r* = −gs/c
        let at_star = || -> [f64; 4] {
            let (tan_lo, tan_hi) = ((lo - beta).tan(), (hi - beta).tan());
            let (sec2_lo, sec2_hi) = (
                1.0 / (lo - beta).cos().powi(2),
                1.0 / (hi - beta).cos().powi(2),
            );
            let inv_c2 = (tan_hi - tan_lo) / (u * u);
            let (cb, sb) = (beta.cos(), beta.sin());
            let inv_c3_cos = (cb * (tan_hi - tan_lo) - sb * 0.5 * (sec2_hi - sec2_lo)) / u.powi(3);
            let inv_c3_sin = (sb * (tan_hi - tan_lo) + cb * 0.5 * (sec2_hi - sec2_lo)) / u.powi(3);
            let (g3, g4) = (gs.powi(3), gs.powi(4));
            [
                g3 / 6.0 * inv_c2,
                -g4 / 12.0 * inv_c3_cos,
                -g4 / 12.0 * inv_c3_sin,
                g4 / 12.0 * inv_c2,
            ]
        };
        // the antiderivatives at the lower and upper radial bounds of this piece
        let (a, b) = match star {
            Star::None => (poly(ra), poly(rb)),
            Star::Upper => (poly(ra), at_star()),
            Star::Lower => (at_star(), poly(rb)),
        };
        for q in 0..4 {
            out[q] += b[q] - a[q];
        }
    }
    out
}

/// Which radial bound of an angular piece is r* = −gs/c.
enum Star {
    None,
    Upper,
    Lower,
}

/// Angular integrals over [lo, hi] of 1, cos α, sin α, c, c cos α, c sin α and c² for
/// c = ws cos α + wt sin α.
struct AngularPiece {
    one: f64,
    cos: f64,
    sin: f64,
    c: f64,
    c_cos: f64,
    c_sin: f64,
    c2: f64,
}

impl AngularPiece {
    fn new(lo: f64, hi: f64, ws: f64, wt: f64) -> Self {
        let (s_lo, c_lo) = lo.sin_cos();
        let (s_hi, c_hi) = hi.sin_cos();
        let one = hi - lo;
        let cos = s_hi - s_lo;
        let sin = c_lo - c_hi;
        let s2 = (2.0 * hi).sin() - (2.0 * lo).sin();
        let cc = 0.5 * one + 0.25 * s2; // ∫cos²
        let ss = 0.5 * one - 0.25 * s2; // ∫sin²
        let sc = 0.5 * (s_hi * s_hi - s_lo * s_lo); // ∫sin cos
        Self {
            one,
            cos,
            sin,
            c: ws * cos + wt * sin,
            c_cos: ws * cc + wt * sc,
            c_sin: ws * sc + wt * ss,
            c2: ws * ws * cc + 2.0 * ws * wt * sc + wt * wt * ss,
        }
    }
}

/// Normal force and moment components for σ = kn min(gs + ws s + wt t, 0) (compression only).
fn normal_compression_only(
    kn: f64,
    gs: f64,
    ws: f64,
    wt: f64,
    g: &ElementGeometry,
) -> (f64, f64, f64) {
    let [f, int_s, int_t, _] = compressed_integrals(gs, ws, wt, g);
    (kn * f, -kn * int_t, kn * int_s)
}

/// Normal strain energy of σ = kn min(g, 0) over the element: ½kn∫min(g, 0)² dA (J).
fn normal_energy_compression_only(kn: f64, gs: f64, ws: f64, wt: f64, g: &ElementGeometry) -> f64 {
    0.5 * kn * compressed_integrals(gs, ws, wt, g)[3]
}

/// How the normal stresses of an unbonded element are integrated.
enum Contact {
    Open,
    Closed,
    Partial,
}

fn unbonded_contact(gs: f64, ws: f64, wt: f64, g: &ElementGeometry) -> Contact {
    let (lo, hi) = g.range_of_linear(ws, wt);
    if gs + lo >= 0.0 {
        Contact::Open
    } else if gs + hi <= 0.0 {
        Contact::Closed
    } else {
        Contact::Partial
    }
}

/// Normal force and moment components of an element in its current bond state.
#[inline(always)]
fn element_normal(
    p: &FlatJointParams,
    bonded: bool,
    gs: f64,
    ws: f64,
    wt: f64,
    g: &ElementGeometry,
) -> (f64, f64, f64) {
    if bonded {
        return normal_linear(p.kn, gs, ws, wt, g);
    }
    match unbonded_contact(gs, ws, wt, g) {
        Contact::Open => (0.0, 0.0, 0.0),
        Contact::Closed => normal_linear(p.kn, gs, ws, wt, g),
        Contact::Partial => normal_compression_only(p.kn, gs, ws, wt, g),
    }
}

/// Strain energy of an element (J): its normal part in its bond state plus ½|Fs|²/(ks Ae).
fn element_energy(
    p: &FlatJointParams,
    bonded: bool,
    gs: f64,
    ws: f64,
    wt: f64,
    g: &ElementGeometry,
    shear: Vec3,
) -> f64 {
    let normal = if bonded {
        normal_energy_linear(p.kn, gs, ws, wt, g)
    } else {
        match unbonded_contact(gs, ws, wt, g) {
            Contact::Open => 0.0,
            Contact::Closed => normal_energy_linear(p.kn, gs, ws, wt, g),
            Contact::Partial => normal_energy_compression_only(p.kn, gs, ws, wt, g),
        }
    };
    let ksa = p.ks * g.area;
    normal
        + if ksa > 0.0 {
            0.5 * shear.length_squared() / ksa
        } else {
            0.0
        }
}

/// The in-plane frame (s, t) of a joint with reference axis `axis` at normal `n`.
#[inline(always)]
fn frame(axis: Vec3, n: Vec3) -> (Vec3, Vec3) {
    (axis, n.cross(axis))
}

/// Gap-gradient components (ws, wt) of g(p) = gs + w·p with w = n × θb.
#[inline(always)]
fn gap_gradient(n: Vec3, bend: Vec3, s: Vec3, t: Vec3) -> (f64, f64) {
    let w = n.cross(bend);
    (w.dot(s), w.dot(t))
}

/// Advance a flat joint by one step and test its bonded elements for failure; every element
/// that breaks is passed to `on_break`.
#[inline]
pub fn update(
    k: &Kinematics,
    p: &FlatJointParams,
    st: &mut FlatJointState,
    mut on_break: impl FnMut(ElementBreak),
) -> FlatJointOutcome {
    let n = k.n;
    let carried = k.carry(st.axis);
    let len = carried.length();
    st.axis = if len > 0.5 {
        carried / len
    } else {
        perpendicular(n)
    };
    let dtt = k.dtheta.dot(n);
    st.bend = k.carry(st.bend) + (k.dtheta - n * dtt);
    st.gap = k.gap - st.gap0;
    let gs = st.gap;
    let (s_axis, t_axis) = frame(st.axis, n);
    let (ws, wt) = gap_gradient(n, st.bend, s_axis, t_axis);
    let dus = k.du_shear();
    let mut force = Vec3::ZERO;
    let mut moment = Vec3::ZERO;
    let mut slip_energy = 0.0;
    let mut active = false;
    let layout = Layout::new(p);
    for (e, el) in st.elements.iter_mut().enumerate() {
        let g = layout.element(e);
        let [cs, ct] = g.centroid();
        let pc = s_axis * cs + t_axis * ct;
        let ksa = p.ks * g.area;
        let old = if el.shear == Vec3::ZERO {
            Vec3::ZERO
        } else {
            k.carry(el.shear)
        };
        let du_e = dus + n.cross(pc) * dtt;
        let trial = old - du_e * ksa;
        let was_bonded = el.bond == ElementBond::Bonded;
        let mut bonded = was_bonded;
        let (mut fn_, mut ms, mut mt) = element_normal(p, bonded, gs, ws, wt, &g);
        let mut shear = trial;
        if bonded {
            let sigma = fn_ / g.area;
            let mode = if sigma >= p.ten {
                Some(BreakMode::Tensile)
            } else if trial.length() / g.area >= p.coh - sigma * p.tan_fa {
                Some(BreakMode::Shear)
            } else {
                None
            };
            if let Some(mode) = mode {
                let before = element_energy(p, true, gs, ws, wt, &g, trial);
                let normal_before = -fn_;
                el.bond = match mode {
                    BreakMode::Tensile => ElementBond::BrokenTension,
                    BreakMode::Shear => ElementBond::BrokenShear,
                };
                bonded = false;
                (fn_, ms, mt) = element_normal(p, false, gs, ws, wt, &g);
                shear = friction_limited(trial, p.fric * (-fn_).max(0.0));
                let after = element_energy(p, false, gs, ws, wt, &g, shear);
                on_break(ElementBreak {
                    element: e,
                    mode,
                    offset: pc,
                    area: g.area,
                    normal_force: normal_before,
                    shear_force: trial,
                    energy: (before - after).max(0.0),
                });
            }
        }
        if !was_bonded {
            // (an element that broke this step: its released energy already covers the drop
            // from the trial shear force to the friction limit)
            let limit = p.fric * (-fn_).max(0.0);
            if trial.length_squared() > limit * limit {
                shear = friction_limited(trial, limit);
                slip_energy += slip_dissipation(old, shear, du_e, ksa);
            }
        }
        el.shear = shear;
        active |= bonded || fn_ < 0.0;
        let fe = shear - n * fn_;
        force += fe;
        moment += s_axis * ms + t_axis * mt + pc.cross(shear);
    }
    FlatJointOutcome {
        force,
        moment,
        slip_energy,
        active,
    }
}

/// `trial` scaled down to length `limit` (zero when the limit is zero).
#[inline(always)]
fn friction_limited(trial: Vec3, limit: f64) -> Vec3 {
    let mag = trial.length();
    if mag > limit && mag > 0.0 {
        trial * (limit / mag)
    } else {
        trial
    }
}

/// Strain energy of a flat joint in its current state (J): normal energy of every element in
/// its bond state plus the shear-spring energies.
pub fn strain_energy(p: &FlatJointParams, st: &FlatJointState, n: Vec3) -> f64 {
    let (s_axis, t_axis) = frame(st.axis, n);
    let (ws, wt) = gap_gradient(n, st.bend, s_axis, t_axis);
    let layout = Layout::new(p);
    st.elements
        .iter()
        .enumerate()
        .map(|(e, el)| {
            element_energy(
                p,
                el.bond == ElementBond::Bonded,
                st.gap,
                ws,
                wt,
                &layout.element(e),
                el.shear,
            )
        })
        .sum()
}

/// Whether the joint can be retired to a plain linear contact: no element bonded, the whole
/// disc open (gs > R|θb|) and the particles apart (contact gap gs + g0 > 0), so the linear
/// contact that takes over carries nothing either and the retirement does not jolt.
pub fn is_spent(p: &FlatJointParams, st: &FlatJointState) -> bool {
    st.elements.iter().all(|e| e.bond != ElementBond::Bonded)
        && st.gap > p.radius * st.bend.length()
        && st.gap + st.gap0 > 0.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::flat_joint::*;

    fn params(nr: u8, nal: u8) -> FlatJointParams {
        FlatJointParams {
            kn: 2.0e12,
            ks: 1.0e12,
            radius: 1.0e-3,
            nr,
            nal,
            ten: 5.0e6,
            coh: 8.0e6,
            tan_fa: 0.5,
            fric: 0.6,
        }
    }

    /// The shared-trigonometry layout gives bitwise the geometry of each sector computed on
    /// its own, for every layout the limits allow.
    #[test]
    fn layout_elements_equal_the_sectors_bitwise() {
        for nr in 1..=MAX_RINGS {
            for nal in 1..=MAX_SECTORS {
                if check_layout(nr, nal).is_err() {
                    continue;
                }
                let p = params(nr, nal);
                let layout = Layout::new(&p);
                let (dr, da) = (p.radius / nr as f64, std::f64::consts::TAU / nal as f64);
                for e in 0..p.elements() {
                    let (ring, sector) = (e / nal as usize, e % nal as usize);
                    let direct = ElementGeometry::sector(
                        ring as f64 * dr,
                        (ring + 1) as f64 * dr,
                        sector as f64 * da,
                        (sector + 1) as f64 * da,
                    );
                    assert_eq!(layout.element(e), direct, "{nr}x{nal} element {e}");
                }
            }
        }
        assert!(check_layout(0, 3).is_err() && check_layout(1, 17).is_err());
        assert!(check_layout(8, 8).is_ok() && check_layout(8, 9).is_err());
    }

    #[test]
    fn element_areas_and_moments_sum_to_the_disc() {
        for (nr, nal) in [(1, 1), (1, 3), (2, 4), (3, 7)] {
            let p = params(nr, nal);
            let (mut a, mut sx, mut sy, mut iss, mut itt, mut ist) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
            for e in 0..p.elements() {
                let g = p.element(e);
                a += g.area;
                sx += g.first[0];
                sy += g.first[1];
                iss += g.second[0];
                itt += g.second[1];
                ist += g.second[2];
            }
            let i = p.inertia();
            assert!((a / p.area() - 1.0).abs() < 1e-12);
            assert!(sx.abs() < 1e-12 * p.radius.powi(3));
            assert!(sy.abs() < 1e-12 * p.radius.powi(3));
            assert!((iss / i - 1.0).abs() < 1e-12 && (itt / i - 1.0).abs() < 1e-12);
            assert!(ist.abs() < 1e-12 * i);
        }
    }

    #[test]
    fn compressed_integrals_match_the_closed_form_on_a_closed_element() {
        let p = params(2, 3);
        for e in 0..p.elements() {
            let g = p.element(e);
            let (ws, wt) = (-1.3e-3, 0.7e-3);
            let gs = -5.0e-6; // closed everywhere: |w| R < 2e-6
            let a = normal_linear(p.kn, gs, ws, wt, &g);
            let b = normal_compression_only(p.kn, gs, ws, wt, &g);
            for (x, y) in [(a.0, b.0), (a.1, b.1), (a.2, b.2)] {
                assert!((x - y).abs() <= 1e-9 * a.0.abs(), "{x} vs {y}");
            }
            let ea = normal_energy_linear(p.kn, gs, ws, wt, &g);
            let eb = normal_energy_compression_only(p.kn, gs, ws, wt, &g);
            assert!((ea - eb).abs() <= 1e-9 * ea);
        }
    }

    #[test]
    fn range_of_a_linear_field_matches_a_dense_scan() {
        let p = params(2, 5);
        for e in 0..p.elements() {
            let g = p.element(e);
            for (ws, wt) in [(1.0, 0.0), (-0.3, 0.8), (0.0, -1.0), (0.6, 0.6)] {
                let (lo, hi) = g.range_of_linear(ws, wt);
                let (mut slo, mut shi) = (f64::INFINITY, f64::NEG_INFINITY);
                for i in 0..=200 {
                    for j in 0..=200 {
                        let r = g.r1 + (g.r2 - g.r1) * i as f64 / 200.0;
                        let a = g.a1 + (g.a2 - g.a1) * j as f64 / 200.0;
                        let v = r * (ws * a.cos() + wt * a.sin());
                        slo = slo.min(v);
                        shi = shi.max(v);
                    }
                }
                assert!(lo <= slo + 1e-15 && lo >= slo - 1e-6 * p.radius);
                assert!(hi >= shi - 1e-15 && hi <= shi + 1e-6 * p.radius);
            }
        }
    }
}
