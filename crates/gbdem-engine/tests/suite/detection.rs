//! The neighbour list equals brute force, and contact history survives rebuilds.

use gbdem_engine::detection::neighbors::{ball_pairs, ball_pairs_brute_force, wall_pairs};
use gbdem_engine::{LinearMaterial, Vec3, Wall, WallShape};
use proptest::prelude::*;

fn cloud() -> impl Strategy<Value = (Vec<Vec3>, Vec<f64>, f64)> {
    (20usize..400, 0.0f64..0.3, any::<u64>()).prop_map(|(n, skin_frac, seed)| {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let side = (n as f64).cbrt() * 1.6e-3;
        let pos = (0..n)
            .map(|_| {
                Vec3::new(
                    rng.random_range(0.0..side),
                    rng.random_range(0.0..side),
                    rng.random_range(0.0..side),
                )
            })
            .collect();
        let radius = (0..n).map(|_| rng.random_range(0.48e-3..0.96e-3)).collect();
        (pos, radius, skin_frac * 0.48e-3)
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// The grid finds exactly the brute-force pairs (polydisperse, radius ratio 2).
    #[test]
    fn grid_pairs_equal_brute_force((pos, radius, skin) in cloud()) {
        let fast = ball_pairs(&pos, &radius, skin);
        let slow = ball_pairs_brute_force(&pos, &radius, skin);
        prop_assert_eq!(fast, slow);
    }

    /// Ball–wall candidates equal a direct check of every ball against every wall.
    #[test]
    fn wall_pairs_equal_brute_force((pos, radius, skin) in cloud()) {
        let m = LinearMaterial::new(1e9, 1.0, 0.0);
        let side = pos.iter().fold(0.0f64, |a, p| a.max(p.x).max(p.y).max(p.z));
        let walls = vec![
            Wall::new("floor", WallShape::Plane { point: Vec3::ZERO, normal: Vec3::Z }, m),
            Wall::new("cyl", WallShape::Cylinder {
                axis: Vec3::new(0.5 * side, 0.5 * side, 0.0),
                radius: 0.5 * side, z_min: -1.0, z_max: 1.0 }, m),
            Wall::new("plate", WallShape::Rectangle {
                center: Vec3::new(0.5 * side, 0.5 * side, side), normal: -Vec3::Z, u: Vec3::X,
                half_u: 0.3 * side, half_v: 0.3 * side }, m),
        ];
        let fast = wall_pairs(&pos, &radius, &walls, skin);
        let mut slow = Vec::new();
        for i in 0..pos.len() {
            for (w, wall) in walls.iter().enumerate() {
                let s = wall.shape;
                let gap = match s {
                    WallShape::Plane { point, normal } => (pos[i] - point).dot(normal) - radius[i],
                    WallShape::Cylinder { axis, radius: rc, .. } => {
                        let d = Vec3::new(pos[i].x - axis.x, pos[i].y - axis.y, 0.0).length();
                        rc - d - radius[i]
                    }
                    WallShape::Rectangle { center, normal, u, half_u, half_v } => {
                        let v = normal.cross(u);
                        let d = pos[i] - center;
                        let c = center + u * d.dot(u).clamp(-half_u, half_u) + v * d.dot(v).clamp(-half_v, half_v);
                        (pos[i] - c).length() - radius[i]
                    }
                };
                let behind = matches!(s, WallShape::Plane { .. }) && gap < -2.0 * radius[i];
                if gap < skin && !behind {
                    slow.push((i as u32, w as u16));
                }
            }
        }
        prop_assert_eq!(fast, slow);
    }
}

/// A rebuild keeps the stored shear force of a pair that stays in contact.
#[test]
fn contact_history_survives_rebuild() {
    let mut w = super::common::two_balls(-1e-6, 0.5, super::common::undamped(1e-8));
    w.particles.set_fixed_velocity(1, true);
    w.particles.set_fixed_velocity(0, true);
    w.particles.vel[1] = Vec3::new(0.0, 1e-3, 0.0);
    w.run(100).unwrap();
    let before = w.contacts.pairs.shear[0];
    assert!(before.length() > 0.0);
    let rebuilds = w.contacts.rebuilds;
    w.rebuild();
    assert_eq!(w.contacts.rebuilds, rebuilds + 1);
    assert_eq!(w.contacts.pairs.shear[0], before);
    w.step().unwrap();
    assert!(w.contacts.pairs.shear[0].length() > before.length());
}

/// Bonds are installed at every pair within the installation gap, even one wider than the
/// neighbour-list skin.
#[test]
fn installation_gap_wider_than_the_skin_is_honoured() {
    use gbdem_engine::BondSpec;
    use gbdem_engine::models::parallel_bond::BondParams;
    let mut params = super::common::undamped(1e-9);
    params.skin = 1e-5;
    let mut w = super::common::two_balls(5e-5, 0.5, params);
    w.prepare().unwrap();
    let spec = |_: &gbdem_engine::BondCandidate, _: &mut rand_chacha::ChaCha8Rng| {
        Some(BondSpec::Parallel(BondParams::from_deformability(
            1e9, 2.0, 1.0, 1e-3, 1e-3, 1e6, 1e6, 10.0, 1.0,
        )))
    };
    assert_eq!(
        w.install_bonds(4e-5, spec).unwrap().parallel_bonds,
        0,
        "gap 50 µm > 40 µm"
    );
    assert_eq!(
        w.install_bonds(6e-5, spec).unwrap().parallel_bonds,
        1,
        "gap 50 µm ≤ 60 µm"
    );
    assert_eq!(w.contacts.intact_bonds(), 1);
}
