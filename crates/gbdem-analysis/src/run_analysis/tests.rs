//! Tests of [`analyze_run`] on small hand-built records, with expectations counted by hand.

use super::*;
use crate::ae::AePreset;
use crate::crack_stats::{CrackMode, HeightZone};
use CrackClass::{
    InterShear as Gbsc, InterTensile as Gbtc, IntraShear as Isc, IntraTensile as Itc,
};

const WAVES: WaveSpeeds = WaveSpeeds {
    p: 1800.0,
    s: 1000.0,
};
const DT: f64 = 1e-7;
/// Particle radius (m) of every crack's AE input.
const R: f64 = 0.5e-3;

/// Ten cracks in a 100 mm high specimen loaded along z, (height in m, class, mineral), at
/// heights in the middle of the five 20 mm zones:
///
/// | zone | heights | classes |
/// |---|---|---|
/// | top | 0.09 | ISC, GBTC, GBSC |
/// | upper-middle | 0.07 | ISC |
/// | middle | 0.05 | ITC, ISC, GBTC |
/// | lower-middle | 0.03 | ITC |
/// | bottom | 0.01 | ITC, ITC |
///
/// so ITC 4, ISC 3, GBTC 2, GBSC 1; intra-grain per mineral 3 (m0), 3 (m1), 1 (m2).
const CRACKS: [(f64, CrackClass, u8); 10] = [
    (0.01, Itc, 0),
    (0.01, Itc, 0),
    (0.03, Itc, 1),
    (0.05, Itc, 2),
    (0.05, Isc, 1),
    (0.07, Isc, 1),
    (0.09, Isc, 0),
    (0.09, Gbtc, 0),
    (0.05, Gbtc, 1),
    (0.09, Gbsc, 2),
];

/// Crack i breaks at step 1000·(i + 1), 10 mm apart sideways, without a trace: every crack
/// is its own AE event (the default window is 2 mm wide and lasts ⌈1 mm/(V_s Δt)⌉ = 10
/// steps), and no event has a moment tensor.
fn record(extent: Option<[f64; 2]>) -> RunRecord<'static> {
    let cracks: Vec<CrackPoint> = CRACKS
        .iter()
        .enumerate()
        .map(|(i, &(z, class, mineral))| CrackPoint {
            position: [0.01 * i as f64 - 0.045, 0.0, z],
            normal: [0.0, 0.0, 1.0],
            class,
            mineral,
            step: 1000 * (i as u64 + 1),
        })
        .collect();
    let ae_cracks = cracks
        .iter()
        .map(|c| AeCrack {
            position: c.position,
            step: c.step,
            time: c.step as f64 * DT,
            length_scale: R,
            trace: &[],
            sample_every: 1,
        })
        .collect();
    // rows at steps 0, 5000 and 20000: 0, 5 and 5 cracks in the intervals
    let history = [0u64, 5000, 20_000]
        .iter()
        .map(|&step| {
            let done = &CRACKS[..(step / 1000).min(10) as usize];
            let mut per = vec![0u64; 3];
            for &(_, class, m) in done {
                if class.location() == CrackLocation::Intra {
                    per[m as usize] += 1;
                }
            }
            HistoryPoint {
                step,
                axial_strain: step as f64 * 1e-7,
                axial_stress: step as f64 * 1e3,
                cracks: ClassCounts::from_classes(done.iter().map(|c| c.1)),
                cracks_per_mineral: per,
            }
        })
        .collect();
    RunRecord {
        history,
        cracks,
        ae_cracks,
        timestep: DT,
        axis: 2,
        extent,
        minerals: ["quartz", "feldspar", "clay"].map(String::from).to_vec(),
    }
}

#[test]
fn zone_counts_and_class_fractions_of_a_hand_built_run() {
    let a = analyze_run(&record(Some([0.0, 0.1])), &AeConfig::default(), WAVES).unwrap();
    let s = &a.summary;

    // classes: ITC 4, ISC 3, GBTC 2, GBSC 1 of 10
    let c = &s.cracks;
    assert_eq!(
        (
            c.total,
            c.intra_tensile,
            c.intra_shear,
            c.inter_tensile,
            c.inter_shear
        ),
        (10, 4, 3, 2, 1)
    );
    assert_eq!(
        (c.tensile, c.shear, c.intra_grain, c.inter_grain),
        (6, 4, 7, 3)
    );
    assert_eq!(c.intra_tensile_fraction, Some(4.0 / 10.0));
    assert_eq!(c.intra_shear_fraction, Some(3.0 / 10.0));
    assert_eq!(c.inter_tensile_fraction, Some(2.0 / 10.0));
    assert_eq!(c.inter_shear_fraction, Some(1.0 / 10.0));
    assert_eq!(c.shear_fraction, Some(4.0 / 10.0));
    assert_eq!(c.inter_grain_fraction, Some(3.0 / 10.0));

    // zones, top first: (ITC, ISC, GBTC, GBSC, total)
    let expected = [
        ("top", 80.0, 100.0, [0, 1, 1, 1], 3),
        ("upper-middle", 60.0, 80.0, [0, 1, 0, 0], 1),
        ("middle", 40.0, 60.0, [1, 1, 1, 0], 3),
        ("lower-middle", 20.0, 40.0, [1, 0, 0, 0], 1),
        ("bottom", 0.0, 20.0, [2, 0, 0, 0], 2),
    ];
    assert_eq!(s.height_zones.len(), 5);
    assert_eq!(a.zones.len(), 5);
    for ((z, raw), (name, lo, hi, k, total)) in s.height_zones.iter().zip(&a.zones).zip(expected) {
        assert_eq!(z.zone, name);
        assert_eq!(raw.zone.name(), name);
        assert!(
            (z.z_min_mm - lo).abs() < 1e-9 && (z.z_max_mm - hi).abs() < 1e-9,
            "{z:?}"
        );
        assert_eq!(
            [
                z.intra_tensile,
                z.intra_shear,
                z.inter_tensile,
                z.inter_shear
            ],
            k,
            "{name}"
        );
        assert_eq!(z.total, total, "{name}");
        assert_eq!(raw.counts.total(), total, "{name}");
    }
    assert_eq!(a.zones[0].zone, HeightZone::Top);
    assert_eq!(a.extent, Some([0.0, 0.1]));

    // per mineral: quartz 3, feldspar 3, clay 1, inter-grain 3
    let per: Vec<(&str, u64, Option<f64>)> = s
        .cracks_per_mineral
        .iter()
        .map(|m| (m.mineral.as_str(), m.cracks, m.fraction))
        .collect();
    assert_eq!(
        per,
        [
            ("quartz", 3, Some(3.0 / 10.0)),
            ("feldspar", 3, Some(3.0 / 10.0)),
            ("clay", 1, Some(1.0 / 10.0)),
            ("inter-grain", 3, Some(3.0 / 10.0)),
        ]
    );

    // orientation: all ten normals counted, in the polar cell
    assert_eq!(s.orientation.normals, 10);
    assert_eq!(a.orientation.total, 10);
    assert_eq!(s.orientation.cells, a.orientation.cells.len());
    assert_eq!(a.orientation.cells[0].count, 10);

    // AE: one event per crack, no tensors, 0 / 5 / 5 per history interval
    assert_eq!(s.ae.events, 10);
    assert_eq!(s.ae.events_with_tensor, 0);
    assert_eq!(s.ae.source_regions.undefined, 10);
    assert_eq!(s.ae.preset, "hazzard-young");
    assert_eq!((s.ae.wave_speed_p_m_s, s.ae.timestep_s), (1800.0, DT));
    assert_eq!(s.ae.mw_mean, None);
    assert_eq!(a.catalogue.crack_event, (0..10).collect::<Vec<_>>());
    assert_eq!(a.history_columns.ae_events, [0.0, 5.0, 5.0]);
    assert_eq!(a.history_columns.ae_events_cumulative, [0.0, 5.0, 10.0]);
    let [(n0, _), (n1, _)] = a.history_columns.extra();
    assert_eq!((n0, n1), ("ae_events", "ae_events_cumulative"));
}

#[test]
fn extent_from_the_cracks_and_along_other_axes() {
    // without an extent the zones span the crack heights 0.01 .. 0.09 (16 mm each)
    let a = analyze_run(&record(None), &AeConfig::default(), WAVES).unwrap();
    assert_eq!(a.extent, Some([0.01, 0.09]));
    let z = &a.summary.height_zones;
    assert!((z[0].z_max_mm - 90.0).abs() < 1e-9 && (z[4].z_min_mm - 10.0).abs() < 1e-9);
    // zone bounds 0.026, 0.042, 0.058, 0.074: 0.09 top, 0.07 upper-middle, 0.05 middle,
    // 0.03 lower-middle, 0.01 bottom, as with the specimen extent
    let totals: Vec<u64> = z.iter().map(|z| z.total).collect();
    assert_eq!(totals, [3, 1, 3, 1, 2]);

    // loading along x: the heights are the x positions −0.045 .. 0.045, one crack each
    // 10 mm, so two cracks per 18 mm zone
    let mut r = record(None);
    r.axis = 0;
    let a = analyze_run(&r, &AeConfig::default(), WAVES).unwrap();
    let totals: Vec<u64> = a.summary.height_zones.iter().map(|z| z.total).collect();
    assert_eq!(totals, [2, 2, 2, 2, 2]);

    // a single crack: a 1 mm band around its height, the crack in the middle zone
    let mut r = record(None);
    r.cracks.truncate(1);
    r.ae_cracks.truncate(1);
    let a = analyze_run(&r, &AeConfig::default(), WAVES).unwrap();
    let z = &a.summary.height_zones;
    assert!((z[0].z_max_mm - 10.5).abs() < 1e-9 && (z[4].z_min_mm - 9.5).abs() < 1e-9);
    assert_eq!(z[2].total, 1);
}

#[test]
fn empty_runs_presets_and_errors() {
    // no cracks, no history, no extent: no zones, no fractions
    let empty = RunRecord {
        timestep: DT,
        minerals: vec!["quartz".into()],
        ..RunRecord::default()
    };
    let a = analyze_run(&empty, &AeConfig::default(), WAVES).unwrap();
    assert!(a.summary.height_zones.is_empty() && a.zones.is_empty());
    assert_eq!(a.extent, None);
    assert_eq!(a.summary.ae.events, 0);
    assert_eq!(a.summary.cracks.total, 0);
    assert_eq!(a.summary.cracks.shear_fraction, None);
    assert_eq!(a.summary.cracks_per_mineral.len(), 2);
    assert_eq!(a.summary.cracks_per_mineral[0].fraction, None);

    // a mineral id without a name gets one
    let mut r = record(Some([0.0, 0.1]));
    r.minerals.truncate(2);
    let a = analyze_run(&r, &AeConfig::default(), WAVES).unwrap();
    assert_eq!(a.summary.cracks_per_mineral[2].mineral, "mineral2");

    // the preset changes only the AE part
    let base = analyze_run(&record(Some([0.0, 0.1])), &AeConfig::default(), WAVES).unwrap();
    for p in AePreset::ALL {
        let a = analyze_run(&record(Some([0.0, 0.1])), &AeConfig::preset(p), WAVES).unwrap();
        assert_eq!(a.summary.ae.preset, p.name());
        assert_eq!(a.summary.cracks, base.summary.cracks);
        assert_eq!(a.summary.height_zones, base.summary.height_zones);
        assert_eq!(
            a.summary.cracks_per_mineral,
            base.summary.cracks_per_mineral
        );
    }

    // bad wave speeds fail in the AE step, a bad extent in the zone step
    let e = analyze_run(
        &record(Some([0.0, 0.1])),
        &AeConfig::default(),
        WaveSpeeds { p: 0.0, s: 0.0 },
    )
    .unwrap_err();
    assert!(
        matches!(
            &e,
            AnalysisError::Run {
                step: RunStep::AeCatalogue,
                ..
            }
        ),
        "{e}"
    );
    assert!(e.to_string().starts_with("AE analysis failed: "), "{e}");
    let e = analyze_run(&record(Some([0.1, 0.0])), &AeConfig::default(), WAVES).unwrap_err();
    assert!(
        matches!(
            &e,
            AnalysisError::Run {
                step: RunStep::HeightZones,
                ..
            }
        ),
        "{e}"
    );
    assert!(e.to_string().starts_with("height zones failed: "), "{e}");

    // every crack needs its AE input
    let mut r = record(Some([0.0, 0.1]));
    r.ae_cracks.pop();
    let e = analyze_run(&r, &AeConfig::default(), WAVES).unwrap_err();
    assert!(matches!(e, AnalysisError::LengthMismatch { .. }), "{e}");
}

#[test]
fn crack_point_location_follows_its_class() {
    let c = CrackPoint {
        position: [0.0; 3],
        normal: [0.0, 0.0, 1.0],
        class: CrackClass::new(CrackLocation::Inter, CrackMode::Shear),
        mineral: 0,
        step: 0,
    };
    assert_eq!(c.location(), CrackLocation::Inter);
}
