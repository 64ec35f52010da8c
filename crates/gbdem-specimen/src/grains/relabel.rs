//! Deterministic greedy relabelling of grains so that the mineral volume
//! fractions, measured by particle volume, meet their targets.
//!
//! This file exists because the seeds only hit the targets in expectation, by
//! seed volume. Once particles are assigned, the particle volume of each
//! mineral scatters around its target. Whole grains are moved between minerals,
//! from the most over target to the most under target, until the goal is met.
//! See `GrainConfig::fraction_goal` for the exact rule. The grain geometry
//! (which particles form a grain) never changes; only labels do.

/// Sorted (volume, grain) list of one mineral's grains.
type Pool = Vec<(f64, u32)>;

fn key_cmp(a: &(f64, u32), b: &(f64, u32)) -> std::cmp::Ordering {
    a.0.total_cmp(&b.0).then(a.1.cmp(&b.1))
}

/// Position in `pool` (sorted by [`key_cmp`]) of the entry whose volume is
/// closest to `target` (ties: lower grain id), or `None` if the pool is empty.
fn best_fit(pool: &Pool, target: f64) -> Option<usize> {
    if pool.is_empty() {
        return None;
    }
    // First index with volume > target.
    let above = pool.partition_point(|e| e.0 <= target);
    let mut best: Option<usize> = None;
    let mut consider = |i: usize| {
        let better = match best {
            None => true,
            Some(b) => {
                let db = (pool[b].0 - target).abs();
                let di = (pool[i].0 - target).abs();
                di < db || (di == db && pool[i].1 < pool[b].1)
            }
        };
        if better {
            best = Some(i);
        }
    };
    if above < pool.len() {
        // Lowest grain id among the smallest volume above the target.
        consider(above);
    }
    if above > 0 {
        // Lowest grain id among the largest volume at or below the target.
        let v = pool[above - 1].0;
        let first = pool.partition_point(|e| e.0 < v);
        consider(first);
    }
    best
}

/// Relabels grains in place. `grain_volume[g]` is the particle volume of grain g (m³),
/// `grain_mineral[g]` its mineral, and `targets` are normalised fractions.
/// Stops when every |achieved − target| ≤ `goal`. Returns the number of moves.
pub(crate) fn balance(
    grain_volume: &[f64],
    grain_mineral: &mut [u8],
    targets: &[f64],
    goal: f64,
) -> usize {
    let n_min = targets.len();
    let total: f64 = grain_volume.iter().sum();
    if total <= 0.0 || n_min < 2 {
        return 0;
    }
    let mut pools: Vec<Pool> = vec![Vec::new(); n_min];
    let mut have = vec![0.0f64; n_min];
    for (g, (&v, &m)) in grain_volume.iter().zip(grain_mineral.iter()).enumerate() {
        have[m as usize] += v;
        if v > 0.0 {
            pools[m as usize].push((v, g as u32));
        }
    }
    for p in &mut pools {
        p.sort_by(key_cmp);
    }
    let mut err: Vec<f64> = have
        .iter()
        .zip(targets)
        .map(|(&h, &t)| h - t * total)
        .collect();

    let cap = 4 * grain_volume.len() + 64;
    let mut moves = 0;
    let mut pairs: Vec<(usize, usize)> = Vec::with_capacity(n_min * n_min);
    while moves < cap {
        if err.iter().all(|e| e.abs() <= goal * total) {
            break;
        }
        pairs.clear();
        for o in 0..n_min {
            for u in 0..n_min {
                if err[o] > 0.0 && err[u] < 0.0 {
                    pairs.push((o, u));
                }
            }
        }
        // Largest gap first; ties by lower (o, u). Stable sort keeps index order.
        pairs.sort_by(|a, b| (err[b.0] - err[b.1]).total_cmp(&(err[a.0] - err[a.1])));
        let mut moved = false;
        for &(o, u) in &pairs {
            let gap = err[o] - err[u];
            let Some(i) = best_fit(&pools[o], 0.5 * gap) else {
                continue;
            };
            let (v, g) = pools[o][i];
            if v < gap {
                pools[o].remove(i);
                let at = pools[u].partition_point(|e| key_cmp(e, &(v, g)).is_lt());
                pools[u].insert(at, (v, g));
                err[o] -= v;
                err[u] += v;
                grain_mineral[g as usize] = u as u8;
                moves += 1;
                moved = true;
                break;
            }
        }
        if !moved {
            break;
        }
    }
    moves
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fractions(vol: &[f64], min: &[u8], n: usize) -> Vec<f64> {
        let total: f64 = vol.iter().sum();
        let mut f = vec![0.0; n];
        for (&v, &m) in vol.iter().zip(min) {
            f[m as usize] += v / total;
        }
        f
    }

    #[test]
    fn best_fit_picks_closest_then_lowest_id() {
        let pool = vec![(1.0, 5), (2.0, 3), (2.0, 4), (4.0, 0), (4.0, 1)];
        assert_eq!(best_fit(&pool, 2.1), Some(1));
        // 2.0 (grain 3) and 4.0 (grain 0) are equally close: grain 0 wins.
        assert_eq!(best_fit(&pool, 3.0), Some(3));
        assert_eq!(best_fit(&pool, 3.9), Some(3));
        assert_eq!(best_fit(&pool, 0.0), Some(0));
        assert_eq!(best_fit(&pool, 9.0), Some(3));
        assert_eq!(best_fit(&Vec::new(), 1.0), None);
    }

    #[test]
    fn balances_to_goal_and_is_deterministic() {
        // 1000 grains with volumes 1..=3 (arbitrary units), all in mineral 0.
        let vol: Vec<f64> = (0..1000)
            .map(|i| 1.0 + ((i * 7919) % 1000) as f64 / 500.0)
            .collect();
        let targets = [0.384, 0.165, 0.419, 0.032];
        let mut min = vec![0u8; vol.len()];
        let moves = balance(&vol, &mut min, &targets, 0.002);
        assert!(moves > 0);
        let f = fractions(&vol, &min, 4);
        for (a, t) in f.iter().zip(targets) {
            assert!((a - t).abs() <= 0.002, "{f:?}");
        }
        let mut again = vec![0u8; vol.len()];
        balance(&vol, &mut again, &targets, 0.002);
        assert_eq!(min, again);
    }

    #[test]
    fn already_balanced_is_untouched() {
        let vol = vec![1.0; 10];
        let mut min = vec![0, 0, 0, 0, 0, 1, 1, 1, 1, 1];
        let before = min.clone();
        assert_eq!(balance(&vol, &mut min, &[0.5, 0.5], 0.0), 0);
        assert_eq!(min, before);
    }

    #[test]
    fn coarse_grains_stop_without_cycling() {
        // Two equal grains cannot give 0.3 / 0.7; the best is 0.5 / 0.5.
        let vol = vec![1.0, 1.0];
        let mut min = vec![0, 0];
        balance(&vol, &mut min, &[0.3, 0.7], 0.0);
        let f = fractions(&vol, &min, 2);
        assert_eq!(f, vec![0.5, 0.5]);
    }
}
