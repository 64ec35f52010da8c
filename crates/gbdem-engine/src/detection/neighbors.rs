//! Candidate pairs from the cell grid, and ball–wall candidates.

use rayon::prelude::*;

use crate::chunks::NEIGHBOUR_CHUNK as CHUNK;
use crate::detection::grid::CellGrid;
use crate::math::Vec3;
use crate::walls::Wall;

/// All pairs (i, j), i < j, with |xj − xi| < Ri + Rj + skin, sorted by (i, j).
pub fn ball_pairs(pos: &[Vec3], radius: &[f64], skin: f64) -> Vec<(u32, u32)> {
    let max_r = radius.iter().copied().fold(0.0, f64::max);
    let grid = CellGrid::build(pos, 2.0 * max_r + skin);
    let n = pos.len();
    let chunks: Vec<Vec<(u32, u32)>> = (0..n.div_ceil(CHUNK))
        .into_par_iter()
        .map(|c| {
            let mut out = Vec::new();
            let mut row: Vec<u32> = Vec::new();
            for i in c * CHUNK..((c + 1) * CHUNK).min(n) {
                row.clear();
                let xi = pos[i];
                let ri = radius[i];
                grid.for_each_near(xi, |j| {
                    let j_us = j as usize;
                    if j_us > i {
                        let reach = ri + radius[j_us] + skin;
                        if (pos[j_us] - xi).length_squared() < reach * reach {
                            row.push(j);
                        }
                    }
                });
                row.sort_unstable();
                out.extend(row.iter().map(|&j| (i as u32, j)));
            }
            out
        })
        .collect();
    let total = chunks.iter().map(Vec::len).sum();
    let mut pairs = Vec::with_capacity(total);
    for c in chunks {
        pairs.extend(c);
    }
    pairs
}

/// All ball–wall pairs (particle, wall) with a gap below `skin`, sorted by (particle, wall).
pub fn wall_pairs(pos: &[Vec3], radius: &[f64], walls: &[Wall], skin: f64) -> Vec<(u32, u16)> {
    let n = pos.len();
    let chunks: Vec<Vec<(u32, u16)>> = (0..n.div_ceil(CHUNK))
        .into_par_iter()
        .map(|c| {
            let mut out = Vec::new();
            for i in c * CHUNK..((c + 1) * CHUNK).min(n) {
                for (w, wall) in walls.iter().enumerate() {
                    if !wall.enabled {
                        continue;
                    }
                    if let Some(t) = wall.touch(pos[i], radius[i])
                        && t.gap < skin
                    {
                        out.push((i as u32, w as u16));
                    }
                }
            }
            out
        })
        .collect();
    chunks.into_iter().flatten().collect()
}

/// Brute-force reference of [`ball_pairs`] (O(n²)), for tests.
pub fn ball_pairs_brute_force(pos: &[Vec3], radius: &[f64], skin: f64) -> Vec<(u32, u32)> {
    let mut out = Vec::new();
    for i in 0..pos.len() {
        for j in i + 1..pos.len() {
            let reach = radius[i] + radius[j] + skin;
            if (pos[j] - pos[i]).length_squared() < reach * reach {
                out.push((i as u32, j as u32));
            }
        }
    }
    out
}
