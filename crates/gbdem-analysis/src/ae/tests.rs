//! Tests of the AE analysis: physics.md §14.3 A1–A3, the §14.2 magnitude of a single bond
//! break, and b-value recovery through the whole catalogue.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Exp};

use super::*;
use crate::bvalue::{BValueConfig, Completeness};
use crate::moment_tensor::SourceRegion;

/// Particle radius of the seed-like two-particle tests (m), physics.md §14.1.
const R: f64 = 0.72e-3;
/// Typical time step (s).
const DT: f64 = 1.7e-7;
/// Wave speeds used by the window tests (m/s).
const WAVES: WaveSpeeds = WaveSpeeds {
    p: 1800.0,
    s: 1000.0,
};
/// Linear normal and shear contact stiffness (N/m), §14.1 T1.
const KN: f64 = 1.2441e6;
const KS: f64 = 4.147e5;

/// A force change `force` (N) exerted by a source particle on a neighbour, at contact point
/// `point` (m).
#[derive(Clone, Copy)]
struct Change {
    point: [f64; 3],
    force: [f64; 3],
}

fn add(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

fn scale(a: [f64; 3], s: f64) -> [f64; 3] {
    a.map(|v| v * s)
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn unit(v: [f64; 3]) -> [f64; 3] {
    scale(v, 1.0 / dot(v, v).sqrt())
}

/// Trace samples of a set of force changes that grow in time by `profile` (one factor per
/// sample), stored as the recorder does: a_ij = Σ ΔF_i x_j, b_i = Σ ΔF_i, as f32.
fn trace_of(changes: &[Change], profile: &[f64]) -> Vec<TraceSample> {
    profile
        .iter()
        .map(|&s| {
            let mut a = [[0.0f64; 3]; 3];
            let mut b = [0.0f64; 3];
            for c in changes {
                for (i, row) in a.iter_mut().enumerate() {
                    for (j, v) in row.iter_mut().enumerate() {
                        *v += s * c.force[i] * c.point[j];
                    }
                    b[i] += s * c.force[i];
                }
            }
            let mut out = [0.0f32; 12];
            for i in 0..3 {
                for j in 0..3 {
                    out[3 * i + j] = a[i][j] as f32;
                }
                out[9 + i] = b[i] as f32;
            }
            out
        })
        .collect()
}

/// 31 samples (60 steps every 2): zero at the break, full release after one sample.
fn step_profile() -> Vec<f64> {
    (0..=30).map(|k| if k == 0 { 0.0 } else { 1.0 }).collect()
}

/// 31 samples: rise to 1 at sample 10, dip to 0.6 at 20, back to 1 at 30.
fn ramp_profile() -> Vec<f64> {
    (0..=30)
        .map(|k| {
            let k = k as f64;
            if k <= 10.0 {
                (std::f64::consts::PI * k / 20.0).sin().powi(2)
            } else {
                0.8 + 0.2 * (std::f64::consts::PI * (k - 10.0) / 10.0).cos()
            }
        })
        .collect()
}

/// Neighbour directions of the source particle on the +x side of a crack with normal x: the
/// front hemisphere and the lateral ring, the partner direction −x excluded.
fn neighbour_directions() -> Vec<[f64; 3]> {
    let raw: [[f64; 3]; 13] = [
        [1.0, 0.0, 0.0],
        [1.0, 1.0, 0.0],
        [1.0, -1.0, 0.0],
        [1.0, 0.0, 1.0],
        [1.0, 0.0, -1.0],
        [1.0, 1.0, 1.0],
        [1.0, 1.0, -1.0],
        [1.0, -1.0, 1.0],
        [1.0, -1.0, -1.0],
        [0.0, 1.0, 0.0],
        [0.0, -1.0, 0.0],
        [0.0, 0.0, 1.0],
        [0.0, 0.0, -1.0],
    ];
    raw.iter().map(|&v| unit(v)).collect()
}

/// Force changes around a broken bond at `x0` with normal x between particles at x0 ± R x
/// when they move by ±`delta` (m): each pushes each of its neighbours (direction d, contact
/// point x_p + R d) with k_n (δ·d) d + k_s (δ − (δ·d) d), the force *by* the source.
fn source_changes(x0: [f64; 3], delta: [f64; 3]) -> Vec<Change> {
    let mut out = Vec::new();
    for sign in [1.0, -1.0] {
        let xp = add(x0, [sign * R, 0.0, 0.0]);
        let dl = scale(delta, sign);
        for d in neighbour_directions() {
            let d = scale(d, sign);
            let dn = dot(dl, d);
            let normal = scale(d, KN * dn);
            let shear = scale(add(dl, scale(d, -dn)), KS);
            out.push(Change {
                point: add(xp, scale(d, R)),
                force: add(normal, shear),
            });
        }
    }
    out
}

fn crack(position: [f64; 3], step: u64, trace: &[TraceSample]) -> AeCrack<'_> {
    AeCrack {
        position,
        step,
        time: step as f64 * DT,
        length_scale: R,
        trace,
        sample_every: 2,
    }
}

fn mm(x: f64, y: f64, z: f64) -> [f64; 3] {
    [x * 1e-3, y * 1e-3, z * 1e-3]
}

fn single_event(c: AeCrack<'_>, preset: AePreset) -> AeEvent {
    let cat = ae_catalogue(&[c], &AeConfig::preset(preset), WAVES, DT).unwrap();
    assert_eq!(cat.events.len(), 1);
    cat.events[0].clone()
}

/// A1: an isolated tensile break inside a small cluster.
#[test]
fn a1_tensile_break_is_an_opening_crack() {
    let x0 = [0.012, -0.004, 0.031];
    let changes = source_changes(x0, [2e-6, 0.0, 0.0]);
    for profile in [step_profile(), ramp_profile()] {
        let trace = trace_of(&changes, &profile);
        for preset in AePreset::ALL {
            let ev = single_event(crack(x0, 1000, &trace), preset);
            let s = ev.source.expect("tensor");
            assert!(s.trace > 0.0, "{preset}: trace {}", s.trace);
            assert!((s.t + 1.0).abs() < 1e-4, "{preset}: T = {}", s.t);
            assert!(
                (1.0 / 3.0..=0.6).contains(&s.k),
                "{preset}: k = {} (eigenvalues {:?})",
                s.k,
                s.eigenvalues
            );
            assert_eq!(s.region, SourceRegion::TensileCrack);
            assert!(s.r_ratio > 30.0, "R = {}", s.r_ratio);
        }
    }
    // The sign trap (§12.1): the force *on* the source gives the opposite, implosive trace.
    let on_source: Vec<Change> = changes
        .iter()
        .map(|c| Change {
            point: c.point,
            force: scale(c.force, -1.0),
        })
        .collect();
    let trace = trace_of(&on_source, &step_profile());
    let ev = single_event(crack(x0, 1000, &trace), AePreset::Zhao2021);
    assert!(ev.source.unwrap().trace < 0.0);
}

/// A2: shear failure of a bond under compression (no opening) is a double couple; a little
/// dilation (less confinement) adds a positive volumetric part, so k and R fall as the
/// confinement rises.
#[test]
fn a2_shear_break_is_a_double_couple() {
    let x0 = [-0.003, 0.021, 0.048];
    let mut last: Option<(f64, f64)> = None;
    // opening in µm along the crack normal: confinement rising from left to right
    for opening in [0.4e-6, 0.2e-6, 0.1e-6, 0.0] {
        let changes = source_changes(x0, [opening, 2e-6, 0.0]);
        let trace = trace_of(&changes, &ramp_profile());
        let s = single_event(crack(x0, 500, &trace), AePreset::HazzardYoung)
            .source
            .unwrap();
        if opening == 0.0 {
            assert!(s.k.abs() < 1e-3, "k = {}", s.k);
            assert!(s.t.abs() < 1e-3, "T = {}", s.t);
            assert!(s.r_ratio.abs() < 0.1, "R = {}", s.r_ratio);
            assert_eq!(s.region, SourceRegion::DoubleCouple);
        } else {
            assert!(s.k > 0.0 && s.k < 0.3, "k = {}", s.k);
        }
        if let Some((k, r)) = last {
            assert!(
                s.k < k && s.r_ratio < r,
                "k {} -> {}, R {r} -> {}",
                k,
                s.k,
                s.r_ratio
            );
        }
        last = Some((s.k, s.r_ratio));
    }
}

/// §14.2: a single tensile bond break, F = 11.40 N released at lever ±R = 0.72 mm, gives
/// M_xx = 2FR = 0.0164 N·m, M0 = 0.0116 N·m and Mw ≈ −7.29, whatever the preset.
#[test]
fn single_tensile_bond_break_magnitude() {
    let f = 11.40;
    let x0 = [0.025, 0.025, 0.05];
    let changes = [
        Change {
            point: add(x0, [R, 0.0, 0.0]),
            force: [f, 0.0, 0.0],
        },
        Change {
            point: add(x0, [-R, 0.0, 0.0]),
            force: [-f, 0.0, 0.0],
        },
    ];
    let trace = trace_of(&changes, &step_profile());
    for preset in AePreset::ALL {
        let ev = single_event(crack(x0, 7, &trace), preset);
        let m = ev.tensor.unwrap().components();
        assert!((m[0][0] - 0.016416).abs() < 1e-7, "M_xx = {}", m[0][0]);
        let s = ev.source.unwrap();
        assert!((s.m0 - 0.0116).abs() < 1e-4, "M0 = {}", s.m0);
        assert!((s.mw + 7.29).abs() < 0.01, "Mw = {}", s.mw);
        assert!((s.t + 1.0).abs() < 1e-6 && (s.k - 1.0 / 3.0).abs() < 1e-6);
        assert_eq!(ev.peak_step, Some(9));
    }
    // the constant is configurable
    let cfg = AeConfig::default().with_mw_constant(6.07);
    let cat = ae_catalogue(&[crack(x0, 7, &trace)], &cfg, WAVES, DT).unwrap();
    assert!((cat.events[0].mw().unwrap() + 7.36).abs() < 0.01);
}

/// The tensor is taken at the largest M0 inside the event duration.
#[test]
fn tensor_peak_is_limited_by_the_duration() {
    let x0 = [0.0, 0.0, 0.0];
    let changes = source_changes(x0, [2e-6, 0.0, 0.0]);
    let trace = trace_of(&changes, &ramp_profile());
    let c = [crack(x0, 100, &trace)];
    let full = peak_moment_tensor(&c, &[0], x0, 100, 160).unwrap().unwrap();
    assert_eq!(full.step, 120); // sample 10 (the later equal maximum at 30 is not taken)
    let cut = peak_moment_tensor(&c, &[0], x0, 100, 108).unwrap().unwrap();
    assert_eq!(cut.step, 108);
    let ratio = (std::f64::consts::PI * 4.0 / 20.0).sin().powi(2);
    assert!((cut.m0 / full.m0 - ratio).abs() < 1e-6);
    // after its recorded window (steps 100..=160) a crack keeps its last sample: a second,
    // identical break at step 200 doubles the tensor
    let held = trace_of(&changes, &step_profile());
    let two = [crack(x0, 100, &held), crack(x0, 200, &held)];
    let one = peak_moment_tensor(&two, &[0], x0, 100, 300)
        .unwrap()
        .unwrap();
    let both = peak_moment_tensor(&two, &[0, 1], x0, 100, 300)
        .unwrap()
        .unwrap();
    assert_eq!((one.step, both.step), (102, 202));
    assert!((both.m0 / one.m0 - 2.0).abs() < 1e-6);
    // no traces, no tensor
    let empty = [crack(x0, 100, &[])];
    assert_eq!(
        peak_moment_tensor(&empty, &[0], x0, 100, 200).unwrap(),
        None
    );
    assert!(peak_moment_tensor(&empty, &[3], x0, 100, 200).is_err());
}

fn events_of(cracks: &[AeCrack<'_>], preset: AePreset) -> Vec<Cluster> {
    cluster_cracks(cracks, &Windows::preset(preset), WAVES, DT).unwrap()
}

fn assert_centroid(c: &Cluster, expect: [f64; 3]) {
    for (a, b) in c.centroid.iter().zip(expect) {
        assert!(
            (a - b).abs() < 1e-12,
            "centroid {:?}, expected {expect:?}",
            c.centroid
        );
    }
}

/// A3 with the Hazzard–Young windows: window = max distance + 2D, duration
/// ⌈r_src/(V_s Δt)⌉ after each crack, r_src = max distance + D (D = 1.44 mm).
#[test]
fn a3_hazzard_young_windows() {
    // alone: r_src = 1.44 mm, window 2.88 mm, duration ceil(1.44e-3/(1000·1.7e-7)) = 9 steps
    let cracks = [
        crack(mm(0.0, 0.0, 0.0), 100, &[]),
        crack(mm(2.5, 0.0, 0.0), 105, &[]), // inside both windows: joins
        crack(mm(1.25, 4.3, 0.0), 110, &[]), // 4.3 mm from the centroid > 4.13 mm
        crack(mm(4.5, 0.0, 0.0), 112, &[]), // 3.25 mm: only inside the grown window
    ];
    let ev = events_of(&cracks, AePreset::HazzardYoung);
    assert_eq!(ev.len(), 2);
    assert_eq!(ev[0].cracks, vec![0, 1, 3]);
    assert_eq!(ev[1].cracks, vec![2]);
    assert_centroid(&ev[0], mm(7.0 / 3.0, 0.0, 0.0));
    assert_eq!(ev[1].end_step, 110 + 9);

    // two breaks make one event at their mean; the end grows with the source:
    // after the join r_src = 1.25 + 1.44 mm -> ceil(15.8) = 16 steps after step 105
    let two = events_of(&cracks[..2], AePreset::HazzardYoung);
    assert_eq!(two.len(), 1);
    assert_centroid(&two[0], mm(1.25, 0.0, 0.0));
    assert_eq!(two[0].end_step, 121);
    assert!((two[0].source_radius() - 2.69e-3).abs() < 1e-12);

    // a crack at 2.88 mm joins a single crack, at 2.9 mm it does not
    let edge = [
        crack(mm(0.0, 0.0, 0.0), 100, &[]),
        crack(mm(0.0, 2.879, 0.0), 101, &[]),
    ];
    assert_eq!(events_of(&edge, AePreset::HazzardYoung).len(), 1);
    let out = [
        crack(mm(0.0, 0.0, 0.0), 100, &[]),
        crack(mm(0.0, 2.9, 0.0), 101, &[]),
    ];
    assert_eq!(events_of(&out, AePreset::HazzardYoung).len(), 2);

    // in time: the joined event is open until step 121 (exclusive)
    let mut late = cracks[..2].to_vec();
    late.push(crack(mm(1.25, 0.5, 0.0), 120, &[]));
    assert_eq!(events_of(&late, AePreset::HazzardYoung).len(), 1);
    late[2].step = 121;
    let split = events_of(&late, AePreset::HazzardYoung);
    assert_eq!(split.len(), 2);
    assert_eq!(split[1].cracks, vec![2]);
}

/// A3 with Zhao et al.'s windows: 6R = 4.32 mm, 30 steps after the latest crack.
#[test]
fn a3_zhao2021_windows() {
    let cracks = [
        crack(mm(0.0, 0.0, 0.0), 100, &[]),
        crack(mm(4.0, 0.0, 0.0), 125, &[]), // inside 6R and 30 steps: joins
        crack(mm(2.0, 4.5, 0.0), 126, &[]), // 4.5 mm from the centroid (2, 0, 0): new
        crack(mm(2.0, 0.0, 1.0), 154, &[]), // 29 steps after the latest crack: joins
        crack(mm(2.0, -1.0, 0.0), 185, &[]), // 31 steps after it: new
    ];
    let ev = events_of(&cracks, AePreset::Zhao2021);
    assert_eq!(ev.len(), 3);
    assert_eq!(ev[0].cracks, vec![0, 1, 3]);
    assert_eq!(ev[0].end_step, 184);
    assert_eq!(ev[1].cracks, vec![2]);
    assert_eq!(ev[2].cracks, vec![4]);
    let two = events_of(&cracks[..2], AePreset::Zhao2021);
    assert_eq!(two.len(), 1);
    assert_centroid(&two[0], mm(2.0, 0.0, 0.0));
    // the spatial window does not grow with the source
    let far = [
        crack(mm(0.0, 0.0, 0.0), 100, &[]),
        crack(mm(4.0, 0.0, 0.0), 101, &[]),
        crack(mm(6.4, 0.0, 0.0), 102, &[]), // 4.4 mm from (2, 0, 0)
    ];
    assert_eq!(events_of(&far, AePreset::Zhao2021).len(), 2);
}

/// A3 with the YADE windows: 5D = 7.2 mm, ⌊7.2 mm/(V_p Δt)⌋ = 23 steps from the first crack.
#[test]
fn a3_yade_windows() {
    let cracks = [
        crack(mm(0.0, 0.0, 0.0), 100, &[]),
        crack(mm(7.0, 0.0, 0.0), 122, &[]), // inside 5D, 22 steps: joins
        crack(mm(3.5, 7.5, 0.0), 122, &[]), // 7.5 mm from the centroid (3.5, 0, 0): new
        crack(mm(3.5, 0.0, 0.0), 123, &[]), // 23 steps after the first crack: new
    ];
    let ev = events_of(&cracks, AePreset::Yade);
    assert_eq!(ev.len(), 3);
    assert_eq!(ev[0].cracks, vec![0, 1]);
    assert_centroid(&ev[0], mm(3.5, 0.0, 0.0));
    assert_eq!(ev[0].end_step, 123); // joining does not extend
    assert_eq!(ev[1].cracks, vec![2]);
    assert_eq!(ev[2].cracks, vec![3]);
}

/// Overrides replace the preset's windows; the order of the input does not matter beyond
/// the documented tie-break.
#[test]
fn overrides_and_determinism() {
    let cracks: Vec<AeCrack<'_>> = (0..40)
        .map(|i| {
            let f = i as f64;
            crack(
                mm((f * 0.7).sin() * 3.0, (f * 1.3).cos() * 3.0, f * 0.25),
                100 + (i as u64 * 7) % 50,
                &[],
            )
        })
        .collect();
    let cfg = AeConfig {
        spatial: Some(SpatialWindow::Distance { metres: 2e-3 }),
        duration: Some(DurationRule::Steps {
            steps: 5,
            extend_on_join: false,
        }),
        ..AeConfig::preset(AePreset::Yade)
    };
    assert_eq!(
        cfg.windows().spatial,
        SpatialWindow::Distance { metres: 2e-3 }
    );
    let a = ae_catalogue(&cracks, &cfg, WAVES, DT).unwrap();
    let b = ae_catalogue(&cracks, &cfg, WAVES, DT).unwrap();
    assert_eq!(a, b);
    assert_eq!(a.crack_event.len(), 40);
    let total: usize = a.events.iter().map(AeEvent::crack_count).sum();
    assert_eq!(total, 40);
    // reversed input: the same events, as sets of positions
    let rev: Vec<AeCrack<'_>> = cracks.iter().rev().copied().collect();
    let r = ae_catalogue(&rev, &cfg, WAVES, DT).unwrap();
    assert_eq!(a.events.len(), r.events.len());
    for (ea, er) in a.events.iter().zip(&r.events) {
        let mut pa: Vec<usize> = ea.cracks.clone();
        let mut pr: Vec<usize> = er.cracks.iter().map(|&i| 39 - i).collect();
        pa.sort_unstable();
        pr.sort_unstable();
        assert_eq!(pa, pr);
    }
    // without traces every event is undefined and there is no b-value
    assert_eq!(a.regions.undefined, a.events.len());
    assert_eq!(a.regions.total(), a.events.len());
    assert!(a.b_value.is_none() && a.b_value_note.is_some());
    // the Steps rule needs no wave speeds
    let no_waves = WaveSpeeds { p: 0.0, s: 0.0 };
    assert!(ae_catalogue(&cracks, &cfg, no_waves, 0.0).is_ok());
    assert!(ae_catalogue(&cracks, &AeConfig::default(), no_waves, DT).is_err());
}

/// Bad input gives errors, not panics.
#[test]
fn bad_input_is_rejected() {
    let ok = crack(mm(0.0, 0.0, 0.0), 1, &[]);
    let cfg = AeConfig::default();
    let mut bad = ok;
    bad.position[1] = f64::NAN;
    assert!(ae_catalogue(&[bad], &cfg, WAVES, DT).is_err());
    let mut bad = ok;
    bad.length_scale = 0.0;
    assert!(ae_catalogue(&[bad], &cfg, WAVES, DT).is_err());
    let mut bad = ok;
    bad.sample_every = 0;
    assert!(ae_catalogue(&[bad], &cfg, WAVES, DT).is_err());
    let nan_trace = [[f32::NAN; 12]];
    assert!(ae_catalogue(&[crack(mm(0.0, 0.0, 0.0), 1, &nan_trace)], &cfg, WAVES, DT).is_err());
    assert!(ae_catalogue(&[ok], &cfg, WAVES, -1.0).is_err());
    let neg = AeConfig {
        spatial: Some(SpatialWindow::Radii { radii: -1.0 }),
        ..cfg
    };
    assert!(ae_catalogue(&[ok], &neg, WAVES, DT).is_err());
    let empty = ae_catalogue(&[], &cfg, WAVES, DT).unwrap();
    assert!(empty.events.is_empty() && empty.b_value.is_none());
    assert!(WaveSpeeds::from_elastic(1e9, 0.5, 2000.0).is_err());
    assert!(WaveSpeeds::from_elastic(-1.0, 0.2, 2000.0).is_err());
    assert!("nonsense".parse::<AePreset>().is_err());
}

#[test]
fn presets_and_wave_speeds() {
    for p in AePreset::ALL {
        assert_eq!(p.name().parse::<AePreset>().unwrap(), p);
        Windows::preset(p).validate().unwrap();
    }
    assert_eq!(
        "Hazzard_Young".parse::<AePreset>().unwrap(),
        AePreset::HazzardYoung
    );
    assert_eq!(AeConfig::default().preset, AePreset::HazzardYoung);
    // ν = 0.25: V_p = √3 V_s; E = 2.5 GPa, ρ = 2500 kg/m³ -> V_s = √(2.5e9/(2·2500·1.25))
    let w = WaveSpeeds::from_elastic(2.5e9, 0.25, 2500.0).unwrap();
    assert!((w.s - 632.455_532_033_675_9).abs() < 1e-9, "V_s = {}", w.s);
    assert!((w.p / w.s - 3.0_f64.sqrt()).abs() < 1e-12);
    // ν = 0: V_p = √(E/ρ), V_s = √(E/(2ρ))
    let w = WaveSpeeds::from_elastic(1e9, 0.0, 1000.0).unwrap();
    assert!((w.p - 1000.0).abs() < 1e-9 && (w.s - 1000.0 / 2.0_f64.sqrt()).abs() < 1e-9);
    assert_eq!(AePreset::Zhao2021.to_string(), "zhao2021");
}

/// b-value recovery through the whole catalogue: isolated dipole sources whose Mw follow a
/// Gutenberg–Richter law with b = 1.2 above Mw −8.
#[test]
fn catalogue_b_value_recovers_synthetic_b() {
    let b_true = 1.2;
    let m_min = -8.0;
    let mut rng = ChaCha8Rng::seed_from_u64(20250101);
    let n = 4000;
    let x0 = [0.01, 0.02, 0.03];
    let exp = Exp::new(b_true * std::f64::consts::LN_10).unwrap();
    let traces: Vec<Vec<TraceSample>> = (0..n)
        .map(|_| {
            let mw = m_min + exp.sample(&mut rng);
            let m0 = 10f64.powf(1.5 * (mw + 6.0));
            // dipole M_xx = 2FR, M0 = M_xx/√2
            let f = m0 * 2.0_f64.sqrt() / (2.0 * R);
            let changes = [
                Change {
                    point: add(x0, [R, 0.0, 0.0]),
                    force: [f, 0.0, 0.0],
                },
                Change {
                    point: add(x0, [-R, 0.0, 0.0]),
                    force: [-f, 0.0, 0.0],
                },
            ];
            trace_of(&changes, &step_profile())
        })
        .collect();
    let cracks: Vec<AeCrack<'_>> = traces
        .iter()
        .enumerate()
        .map(|(i, t)| crack(x0, 1000 * i as u64, t))
        .collect();
    let cfg = AeConfig {
        b_value: BValueConfig {
            completeness: Completeness::Fixed(m_min),
            ..BValueConfig::default()
        },
        ..AeConfig::default()
    };
    let cat = ae_catalogue(&cracks, &cfg, WAVES, DT).unwrap();
    assert_eq!(cat.events.len(), n);
    assert_eq!(cat.regions.tensile_crack, n);
    let b = cat.b_value.unwrap();
    assert!((b.b - b_true).abs() < 0.05, "b = {}", b.b);
    assert_eq!(cat.events_between(None, 999), 1);
    assert_eq!(cat.events_between(Some(999), 3000), 3);
    assert_eq!(cat.events_between(Some(1000), 2999), 1);
}
