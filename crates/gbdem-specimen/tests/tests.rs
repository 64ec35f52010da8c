//! Specimen assembly tests: joint normals are the Laguerre facet normals, scatter is
//! reproducible and independent of the thread count, and the inter-grain option works.

use gbdem_engine::LinearMaterial;
use gbdem_specimen::gbm::{
    BondModel, BoundariesBetween, BoundaryModel, FlatJointModel, FlatJointStructure, GbmModel,
    GrainSettings, InterfaceModel, IntraGrainModel, JointNormal, JointStiffnessRule, MineralModel,
    Scatter,
};
use gbdem_specimen::grains::{GrainSizing, Tessellation};
use gbdem_specimen::{
    EngineSettings, GenesisParams, PackingParams, Specimen, Vessel, make_specimen,
};

fn model(scatter: Scatter, boundary: BoundaryModel) -> GbmModel {
    let mineral = |name: &str, fraction: f64, size_mm: f64, emod_gpa: f64, ten: f64| MineralModel {
        name: name.into(),
        fraction,
        crystal_size: size_mm * 1e-3,
        crystal_size_half_range: 1e-3,
        crystal_size_spread: Default::default(),
        density: 2650.0,
        linear: LinearMaterial::new(emod_gpa * 1e9, 3.0, 0.4),
        bond: BondModel {
            emod: emod_gpa * 1e9,
            kratio: 3.0,
            rmul: 1.0,
            mcf: 1.0,
            ten: ten * 1e6,
            coh: 0.7 * ten * 1e6,
            fa_deg: 20.0,
        },
        flat_joint: None,
    };
    GbmModel {
        minerals: vec![
            mineral("hard", 0.5, 2.5, 1.0, 16.0),
            mineral("soft", 0.5, 2.0, 1.1, 7.0),
        ],
        interface: InterfaceModel {
            boundary,
            linear: LinearMaterial::new(1.5e9, 3.0, 0.65),
            bond: BondModel {
                emod: 1.5e9,
                kratio: 3.0,
                rmul: 1.0,
                mcf: 1.0,
                ten: 3.8e6,
                coh: 3.5e6,
                fa_deg: 33.0,
            },
            joint_fric: 0.65,
            flat_joint: None,
            joint_dilation_deg: 0.0,
            joint_stiffness: JointStiffnessRule::SumOfModuli,
            joint_normal: JointNormal::Facet,
            joint_kinematics: gbdem_engine::JointKinematics::ContactPoint,
        },
        intra: IntraGrainModel::ParallelBond,
        boundaries_between: BoundariesBetween::Grains,
        flat_joint_layout: (1, 3),
        flat_joint_structure: FlatJointStructure::default(),
        grains: GrainSettings {
            sizing: GrainSizing::CrystalSize,
            tessellation: Tessellation::Laguerre,
            imported: None,
        },
        install_gap: 0.0,
        install_gap_ratio: 0.0,
        scatter,
        scatter_stiffness: true,
    }
}

fn specimen(m: &GbmModel, threads: usize) -> Specimen {
    let vessel = Vessel::Prism {
        width: 9e-3,
        depth: 9e-3,
        height: 9e-3,
    };
    let packing = PackingParams {
        genesis: GenesisParams {
            max_phase_steps: 800,
            ..GenesisParams::default()
        },
        ..PackingParams::default()
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        make_specimen(
            &vessel,
            &packing,
            m,
            LinearMaterial::new(1.5e9, 1.0, 0.0),
            &EngineSettings::default(),
            7,
        )
        .unwrap()
    })
}

#[test]
fn joints_carry_the_facet_normal_and_bonds_sit_inside_grains() {
    let s = specimen(&model(Scatter::None, BoundaryModel::SmoothJoint), 2);
    assert!(s.gbm.smooth_joints > 0 && s.gbm.parallel_bonds > 0);
    let p = &s.world.particles;
    for j in &s.world.contacts.joints {
        let (gi, gj) = (p.grain[j.i as usize], p.grain[j.j as usize]);
        assert_ne!(gi, gj, "a joint must join two grains");
        // the Laguerre facet normal: exactly the seed-to-seed direction, from particle 1's grain
        // to particle 2's
        let d = s.grains.seeds[gj as usize] - s.grains.seeds[gi as usize];
        let expected = d / d.length();
        assert_eq!(j.state.normal, expected);
    }
    for b in &s.world.contacts.bonds {
        assert_eq!(
            p.grain[b.i as usize], p.grain[b.j as usize],
            "a parallel bond must lie inside one grain"
        );
        let m = p.mineral[b.i as usize] as usize;
        let expected = if m == 0 { 16e6 } else { 7e6 };
        assert!(
            (b.params.ten - expected).abs() < 1e-6,
            "bond strength of mineral {m}"
        );
    }
    assert_eq!(
        s.gbm.parallel_bonds + s.gbm.smooth_joints,
        s.gbm.intra_bonds + s.gbm.boundary_bonds
    );
}

#[test]
fn interface_bond_option_puts_parallel_bonds_on_grain_boundaries() {
    let s = specimen(&model(Scatter::None, BoundaryModel::ParallelBond), 1);
    assert_eq!(s.gbm.smooth_joints, 0);
    let p = &s.world.particles;
    let boundary = s
        .world
        .contacts
        .bonds
        .iter()
        .filter(|b| p.grain[b.i as usize] != p.grain[b.j as usize]);
    let mut n = 0;
    for b in boundary {
        assert!((b.params.ten - 3.8e6).abs() < 1e-6);
        n += 1;
    }
    assert_eq!(n, s.gbm.boundary_bonds);
}

/// With boundaries only between minerals, the same packing and grains get the same bonded
/// contacts, but a contact between two grains of one mineral carries that mineral's parallel
/// bond instead of a smooth joint, and the grains it joins are one grain of the map: every
/// joint joins two minerals, every bond lies inside one (fused) grain of one mineral.
#[test]
fn boundaries_between_minerals_bond_and_fuse_grains_of_one_mineral() {
    let base = model(Scatter::None, BoundaryModel::SmoothJoint);
    let by_grain = specimen(&base, 1);
    let mut fused = specimen(
        &GbmModel {
            boundaries_between: BoundariesBetween::Minerals,
            ..base
        },
        1,
    );
    let (a, b) = (&by_grain.gbm, &fused.gbm);
    assert_eq!(
        a.intra_bonds + a.boundary_bonds,
        b.intra_bonds + b.boundary_bonds
    );
    // the joints kept are exactly the grain-grain joints between two minerals
    let p = &by_grain.world.particles;
    let cross: usize = by_grain
        .world
        .contacts
        .joints
        .iter()
        .filter(|j| p.mineral[j.i as usize] != p.mineral[j.j as usize])
        .count();
    assert!(
        cross > 0 && cross < a.smooth_joints,
        "{cross} of {}",
        a.smooth_joints
    );
    assert_eq!(b.smooth_joints, cross);
    assert_eq!(b.boundary_bonds, cross);
    assert_eq!(b.parallel_bonds, a.parallel_bonds + a.smooth_joints - cross);

    let (q, map) = (&fused.world.particles, &fused.grains);
    assert_eq!(q.grain, map.particle_grain, "world and grain map agree");
    for j in &fused.world.contacts.joints {
        assert_ne!(q.mineral[j.i as usize], q.mineral[j.j as usize]);
        assert_ne!(q.grain[j.i as usize], q.grain[j.j as usize]);
    }
    for bond in &fused.world.contacts.bonds {
        let (i, j) = (bond.i as usize, bond.j as usize);
        assert_eq!(q.grain[i], q.grain[j], "a bond lies inside one fused grain");
        let expected = if q.mineral[i] == 0 { 16e6 } else { 7e6 };
        assert!(
            (bond.params.ten - expected).abs() < 1e-6,
            "the mineral's bond"
        );
    }
    let before = by_grain.grains.grain_mineral.len();
    let after = map.grain_mineral.len();
    assert!(after < before, "{after} fused grains of {before}");
    assert_eq!(map.seeds.len(), after);
    for (i, &g) in map.particle_grain.iter().enumerate() {
        assert_eq!(map.grain_mineral[g as usize], q.mineral[i]);
    }
    fused.check_loaded().unwrap();
}

/// Flat joints inside grains (each mineral's parameters) and on grain boundaries (the
/// interface's): no parallel bond or smooth joint is left, every flat joint has the layout's
/// elements, all bonded, and the strengths follow the grain pairing.
#[test]
fn flat_joint_options_put_flat_joints_inside_grains_and_on_boundaries() {
    let mut m = model(Scatter::None, BoundaryModel::FlatJoint);
    m.intra = IntraGrainModel::FlatJoint;
    m.flat_joint_layout = (2, 4);
    for mineral in &mut m.minerals {
        mineral.flat_joint = Some(FlatJointModel::from_bond(&mineral.bond, 0.4));
    }
    m.interface.flat_joint = Some(FlatJointModel::from_bond(&m.interface.bond, 0.65));
    let s = specimen(&m, 1);
    assert_eq!((s.gbm.parallel_bonds, s.gbm.smooth_joints), (0, 0));
    assert_eq!(s.gbm.flat_joints, s.gbm.intra_bonds + s.gbm.boundary_bonds);
    assert!(s.gbm.intra_bonds > 0 && s.gbm.boundary_bonds > 0);
    let c = &s.world.contacts;
    assert_eq!(c.flat_joints.len(), s.gbm.flat_joints);
    assert_eq!(c.flat_elements_installed, 8 * s.gbm.flat_joints);
    let p = &s.world.particles;
    for f in &c.flat_joints {
        assert_eq!((f.params.nr, f.params.nal), (2, 4));
        assert_eq!(f.state.bonded_elements(), 8);
        let (gi, gj) = (p.grain[f.i as usize], p.grain[f.j as usize]);
        let expected = if gi != gj {
            3.8e6
        } else if p.mineral[f.i as usize] == 0 {
            16e6
        } else {
            7e6
        };
        assert!((f.params.ten - expected).abs() < 1e-6);
    }
}

/// A flat-jointed material with φB = 0.6, φG = 0.15 (gap 2 µm): the bonded, gapped and slit
/// counts are within 4 binomial standard deviations of 0.6, 0.15 and 0.25 of the joints, a
/// bonded joint has all its elements bonded, the others none, and the counts are the same for
/// 1 and 2 threads.
#[test]
fn flat_jointed_material_has_its_bonded_gapped_and_slit_fractions() {
    let mut m = model(Scatter::None, BoundaryModel::FlatJoint);
    m.intra = IntraGrainModel::FlatJoint;
    for mineral in &mut m.minerals {
        mineral.flat_joint = Some(FlatJointModel::from_bond(&mineral.bond, 0.4));
    }
    m.interface.flat_joint = Some(FlatJointModel::from_bond(&m.interface.bond, 0.65));
    m.flat_joint_structure = FlatJointStructure {
        bonded_fraction: 0.6,
        gapped_fraction: 0.15,
        gap: 2e-6,
    };
    let s = specimen(&m, 1);
    let c = &s.world.contacts;
    let n = c.flat_joints.len();
    assert!(n > 500, "{n} flat joints");
    let bonded = c
        .flat_joints
        .iter()
        .filter(|f| f.installed_bonded == 3)
        .count();
    assert!(
        c.flat_joints
            .iter()
            .all(|f| f.installed_bonded == 3 || f.installed_bonded == 0)
    );
    let (gapped, slit) = (s.gbm.flat_joints_gapped, s.gbm.flat_joints_slit);
    assert_eq!(bonded + gapped + slit, n);
    for (count, p, what) in [
        (bonded, 0.6, "bonded"),
        (gapped, 0.15, "gapped"),
        (slit, 0.25, "slit"),
    ] {
        let (mean, sd) = (n as f64 * p, (n as f64 * p * (1.0 - p)).sqrt());
        assert!(
            (count as f64 - mean).abs() < 4.0 * sd,
            "{what}: {count} of {n}, expected {mean:.0} ± {sd:.0}"
        );
    }
    assert_eq!(c.flat_elements_installed, 3 * bonded);
    // each joint's type and state, bit for bit, for 2 threads
    let t = specimen(&m, 2);
    let states = |s: &Specimen| -> Vec<(u32, u32, u16, u64, u64)> {
        s.world
            .contacts
            .flat_joints
            .iter()
            .map(|f| {
                let st = &f.state;
                (
                    f.i,
                    f.j,
                    f.installed_bonded,
                    st.gap.to_bits(),
                    st.gap0.to_bits(),
                )
            })
            .collect()
    };
    assert_eq!(
        states(&s),
        states(&t),
        "flat joints differ between 1 and 2 threads"
    );
    assert_eq!(
        (t.gbm.flat_joints_gapped, t.gbm.flat_joints_slit),
        (gapped, slit)
    );
}

#[test]
fn weibull_scatter_is_reproducible_and_thread_independent() {
    let m = model(
        Scatter::Weibull { modulus: 4.0 },
        BoundaryModel::SmoothJoint,
    );
    let a = specimen(&m, 1);
    let b = specimen(&m, 2);
    let strengths = |s: &Specimen| -> Vec<u64> {
        s.world
            .contacts
            .bonds
            .iter()
            .flat_map(|b| [b.params.ten.to_bits(), b.params.kn.to_bits()])
            .collect()
    };
    assert_eq!(
        strengths(&a),
        strengths(&b),
        "scatter differs between 1 and 2 threads"
    );
    // the factors have mean 1 and a spread
    let p = &a.world.particles;
    let factors: Vec<f64> = a
        .world
        .contacts
        .bonds
        .iter()
        .map(|b| {
            b.params.ten
                / if p.mineral[b.i as usize] == 0 {
                    16e6
                } else {
                    7e6
                }
        })
        .collect();
    let n = factors.len() as f64;
    let mean = factors.iter().sum::<f64>() / n;
    let sd = (factors.iter().map(|f| (f - mean).powi(2)).sum::<f64>() / n).sqrt();
    assert!(n > 50.0);
    assert!(
        (mean - 1.0).abs() < 4.0 * 0.28 / n.sqrt() + 0.02,
        "mean factor {mean}"
    );
    // Weibull modulus 4: coefficient of variation ≈ 0.28
    assert!((sd - 0.28).abs() < 0.08, "spread {sd}");
    let c = specimen(&model(Scatter::None, BoundaryModel::SmoothJoint), 1);
    assert!(
        c.world
            .contacts
            .bonds
            .iter()
            .all(|b| b.params.ten == 16e6 || b.params.ten == 7e6)
    );
}

/// A 12 mm cube of the preset's particles (about 600).
fn cube() -> Vessel {
    Vessel::Prism {
        width: 12e-3,
        depth: 12e-3,
        height: 12e-3,
    }
}

/// Genesis stops on its criteria, not on its budget: the wall stresses, recomputed here from
/// the wall forces over the cube faces, average σ₀ = 0.1 MPa within the 5 % tolerance; PFC's
/// average mechanical ratio of the returned world is below the limit 8·10⁻³; the floaters
/// reported are the particles with fewer than 3 contacts; the bulk region lies 2 largest
/// diameters in. A budget too small for the stress installation is reported, not hidden.
#[test]
fn genesis_converges_on_stress_and_ratio_and_reports_a_spent_budget() {
    let vessel = cube();
    let params = PackingParams::default();
    let (world, rep) = gbdem_specimen::make_packing(&vessel, &params, 3).unwrap();
    assert!(rep.converged, "{rep:?}");
    let face = 12e-3 * 12e-3;
    let mean = world
        .walls
        .iter()
        .map(|w| w.normal_force_sum / face)
        .sum::<f64>()
        / 6.0;
    assert!(
        (mean - 0.1e6).abs() <= 0.05 * 0.1e6,
        "mean wall stress {mean} Pa"
    );
    assert!((rep.locked_in_stress - mean).abs() <= 1e-9 * mean);
    let ratio = world.mechanical_ratio();
    assert!(ratio < params.genesis.equilibrium_ratio, "ratio {ratio}");
    assert_eq!(ratio, rep.mechanical_ratio);
    let floaters = world.contact_counts().iter().filter(|&&c| c < 3).count();
    assert_eq!(floaters, rep.floaters);
    let bulk = rep.bulk.expect("a 12 mm cube has a bulk 3.84 mm in");
    assert!((bulk.margin - 2.0 * params.diameter_max).abs() < 1e-15);
    // a jammed frictionless packing: Z about 6, porosity about 0.36
    assert!((5.3..=6.5).contains(&bulk.coordination), "{bulk:?}");
    assert!((0.32..=0.40).contains(&bulk.porosity), "{bulk:?}");
    // every phase is in the step count
    assert_eq!(rep.steps, rep.phase_steps.iter().map(|p| p.1).sum::<u64>());
    assert!(rep.steps < params.genesis.max_phase_steps);

    let tight = PackingParams {
        genesis: GenesisParams {
            max_phase_steps: 100,
            floater_rounds: 0,
            ..GenesisParams::default()
        },
        ..PackingParams::default()
    };
    let (_, rep) = gbdem_specimen::make_packing(&vessel, &tight, 3).unwrap();
    assert!(!rep.converged, "100 steps cannot install the stress");
    assert_eq!(rep.phase_steps[1], ("isotropic stress".to_string(), 100));
}

/// Without an isotropic stress the genesis is one solve to the ratio limit after the
/// expansion: no grain scaling (radius scale exactly 1).
#[test]
fn genesis_without_stress_solves_to_equilibrium_only() {
    let params = PackingParams {
        genesis: GenesisParams {
            isotropic_stress_mpa: gbdem_units::Mpa(0.0),
            floater_rounds: 0,
            ..GenesisParams::default()
        },
        ..PackingParams::default()
    };
    let (world, rep) = gbdem_specimen::make_packing(&cube(), &params, 3).unwrap();
    assert!(rep.converged, "{rep:?}");
    assert_eq!(rep.radius_scale, 1.0);
    assert!(world.mechanical_ratio() < params.genesis.equilibrium_ratio);
}

/// `joint_normal = "global"` (PFC's smooth-joint default): every joint gets the one normal of
/// its dip and dip direction, turned to point from particle 1 to particle 2. Dip 30°, dip
/// direction 90° is the plane whose normal is (sin 30°, 0, cos 30°).
#[test]
fn global_joint_normal_is_the_dip_normal_turned_from_particle_1_to_2() {
    let n = match JointNormal::from_dip(0.0, 0.0) {
        JointNormal::Global(n) => n,
        _ => unreachable!(),
    };
    assert_eq!(n, gbdem_engine::Vec3::Z);
    let JointNormal::Global(n) = JointNormal::from_dip(30f64.to_radians(), 90f64.to_radians())
    else {
        unreachable!()
    };
    assert!((n - gbdem_engine::Vec3::new(0.5, 0.0, 0.75f64.sqrt())).length() < 1e-15);
    let mut m = model(Scatter::None, BoundaryModel::SmoothJoint);
    m.interface.joint_normal = JointNormal::Global(n);
    let s = specimen(&m, 2);
    assert!(s.gbm.smooth_joints > 0);
    let p = &s.world.particles;
    for j in &s.world.contacts.joints {
        let branch = p.pos[j.j as usize] - p.pos[j.i as usize];
        let expected = if n.dot(branch) < 0.0 { -n } else { n };
        assert_eq!(j.state.normal, expected);
    }
}

/// `install_gap_ratio` r cements exactly the contacts whose gap is at most r × the smaller
/// radius of the pair: counted here from the packing itself.
#[test]
fn installation_gap_as_a_ratio_cements_pairs_within_it() {
    let mut m = model(Scatter::None, BoundaryModel::SmoothJoint);
    m.install_gap_ratio = 0.1;
    let s = specimen(&m, 2);
    let base = specimen(&model(Scatter::None, BoundaryModel::SmoothJoint), 2);
    let p = &s.world.particles;
    let mut expected = 0;
    for i in 0..p.len() {
        for j in i + 1..p.len() {
            let gap = (p.pos[j] - p.pos[i]).length() - p.radius[i] - p.radius[j];
            if gap <= 0.1 * p.radius[i].min(p.radius[j]) {
                expected += 1;
            }
        }
    }
    let cemented = s.gbm.parallel_bonds + s.gbm.smooth_joints;
    assert_eq!(cemented, expected);
    assert!(cemented > base.gbm.parallel_bonds + base.gbm.smooth_joints);
}
