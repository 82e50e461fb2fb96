//! What a hazard map states about a run, beyond its maxima: the area above stated thresholds of
//! peak depth, speed and impact pressure, and the run-out along the flow with its fall height
//! and travel angle.
//!
//! # Run-out, fall height, travel angle
//!
//! The travel angle α is Heim's *Fahrböschung*: tan α = H / L, with H the drop from the top of
//! the release (its highest cell, the *crown*) to the farthest point the flow reached (the
//! *tip*), and L the horizontal length of the path between them. On real terrain the flow
//! follows gullies, so L is measured along the flow, not as the crow flies: it is the shortest
//! path from the crown through the cells the flow reached (peak depth above the run-out
//! threshold), and the tip is the reached cell for which that path is longest. Paths move
//! between cell centres by the 8 neighbours and the 8 knight's moves (±1, ±2), a knight's move
//! only where both cells it passes are reached, each move costing its horizontal length. This
//! measures a straight path in any of 16 directions exactly, and any other straight path at
//! most 2.7 % long (the chord of a 26.6° sector; the 8-neighbour metric errs by up to 8.2 %).
//!
//! The release cells are those flowing at t = 0 (deeper than the run's flow depth,
//! [`super::flow_depth`]: arrival time 0). A tip on the grid's edge or beside a wall cell is
//! flagged: there the run-out may be cut short by the domain rather than by the flow.

use crate::io::maps::Plan;
use serde::Serialize;
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// The moves between cell centres: (di, dj) and, for a knight's move, the two cells it passes.
const MOVES: [(i64, i64); 16] = [
    (1, 0),
    (-1, 0),
    (0, 1),
    (0, -1),
    (1, 1),
    (1, -1),
    (-1, 1),
    (-1, -1),
    (2, 1),
    (2, -1),
    (-2, 1),
    (-2, -1),
    (1, 2),
    (1, -2),
    (-1, 2),
    (-1, -2),
];

/// The run-out of a run (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Runout {
    /// The peak depth above which a cell counts as reached (m).
    pub threshold_m: f64,
    /// Centre of the highest release cell: x, y, z_b (m).
    pub crown: [f64; 3],
    /// Centre of the reached cell farthest along the flow from the crown: x, y, z_b (m).
    pub tip: [f64; 3],
    /// Horizontal length of the path from the crown to the tip along the reached cells (m).
    pub length_m: f64,
    /// z_b(crown) − z_b(tip) (m).
    pub fall_height_m: f64,
    /// atan(fall height / length) (degrees); NaN when the length is 0.
    pub travel_angle_deg: f64,
    /// The tip lies on the grid's edge or beside a wall: the run-out may be the domain's.
    pub tip_beside_wall_or_edge: bool,
}

/// A heap entry ordered by smallest distance first.
#[derive(PartialEq)]
struct Entry(f64, usize);

impl Eq for Entry {}

impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Entry {
    fn cmp(&self, other: &Self) -> Ordering {
        other.0.total_cmp(&self.0).then(other.1.cmp(&self.1))
    }
}

/// The run-out from the crown (the highest of the `release` cells) through the cells whose
/// `peak_depth` exceeds `threshold` (m) or that are release cells; `None` when no cell was
/// released.
pub fn runout(
    plan: &Plan<'_>,
    peak_depth: &[f64],
    release: &[bool],
    threshold: f64,
) -> Option<Runout> {
    let n = plan.nx * plan.ny;
    let reached = |k: usize| {
        !plan.solid.get(k).copied().unwrap_or(true)
            && (release.get(k).copied().unwrap_or(false)
                || peak_depth.get(k).is_some_and(|&h| h > threshold))
    };
    let crown = (0..n)
        .filter(|&k| release.get(k).copied().unwrap_or(false) && reached(k))
        .max_by(|&a, &b| {
            let (za, zb) = (plan.zb[a], plan.zb[b]);
            za.total_cmp(&zb).then(b.cmp(&a))
        })?;
    let mut dist = vec![f64::INFINITY; n];
    let mut heap = BinaryHeap::new();
    dist[crown] = 0.0;
    heap.push(Entry(0.0, crown));
    let (nx, ny) = (plan.nx as i64, plan.ny as i64);
    let at = |i: i64, j: i64| -> Option<usize> {
        (0..nx).contains(&i).then_some(())?;
        (0..ny).contains(&j).then_some(())?;
        let k = (j * nx + i) as usize;
        reached(k).then_some(k)
    };
    while let Some(Entry(d, k)) = heap.pop() {
        if d > dist[k] {
            continue;
        }
        let (i, j) = ((k % plan.nx) as i64, (k / plan.nx) as i64);
        for (di, dj) in MOVES {
            let Some(to) = at(i + di, j + dj) else {
                continue;
            };
            // A knight's move passes the two cells between; both must be reached.
            if di.abs() + dj.abs() == 3 {
                let (si, sj) = (di.signum(), dj.signum());
                let (a, b) = if di.abs() == 2 {
                    ((i + si, j), (i + si, j + sj))
                } else {
                    ((i, j + sj), (i + si, j + sj))
                };
                if at(a.0, a.1).is_none() || at(b.0, b.1).is_none() {
                    continue;
                }
            }
            let nd = d + (di as f64 * plan.dx).hypot(dj as f64 * plan.dy);
            if nd < dist[to] {
                dist[to] = nd;
                heap.push(Entry(nd, to));
            }
        }
    }
    let tip = (0..n)
        .filter(|&k| dist[k].is_finite())
        .max_by(|&a, &b| dist[a].total_cmp(&dist[b]).then(b.cmp(&a)))?;
    let (c, t) = (plan.centre(crown), plan.centre(tip));
    let (length, drop) = (dist[tip], c[2] - t[2]);
    Some(Runout {
        threshold_m: threshold,
        crown: c,
        tip: t,
        length_m: length,
        fall_height_m: drop,
        travel_angle_deg: if length > 0.0 {
            drop.atan2(length).to_degrees()
        } else {
            f64::NAN
        },
        tip_beside_wall_or_edge: plan.beside_wall_or_edge(tip),
    })
}

/// One threshold and the area whose peak exceeded it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AreaAbove {
    /// The threshold, in the unit of its field.
    pub threshold: f64,
    /// Area of the cells whose peak exceeded it (m²), wall cells excluded.
    pub area_m2: f64,
}

/// For each threshold, the area of the cells (each `cell_area` m²) whose `peak` exceeds it.
pub fn areas_above(
    peak: &[f64],
    solid: &[bool],
    thresholds: &[f64],
    cell_area: f64,
) -> Vec<AreaAbove> {
    thresholds
        .iter()
        .map(|&threshold| AreaAbove {
            threshold,
            area_m2: peak
                .iter()
                .zip(solid)
                .filter(|&(&v, &wall)| !wall && v > threshold)
                .count() as f64
                * cell_area,
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plan<'a>(
        nx: usize,
        ny: usize,
        dx: f64,
        dy: f64,
        zb: &'a [f64],
        solid: &'a [bool],
    ) -> Plan<'a> {
        Plan {
            nx,
            ny,
            xll: 100.0,
            yll: 200.0,
            dx,
            dy,
            zb,
            solid,
        }
    }

    #[test]
    fn a_straight_strip_down_a_plane_gives_the_plane_s_angle() {
        // A plane falling 0.5 m per metre along x (26.57°), a strip of 1 row reached from the
        // release at columns 0-2 to column 30: L = 30 dx, H = 0.5 L, α = atan(0.5).
        let (nx, ny, dx) = (40, 3, 2.0);
        let zb: Vec<f64> = (0..nx * ny)
            .map(|k| 1000.0 - 0.5 * dx * (k % nx) as f64)
            .collect();
        let solid = vec![false; nx * ny];
        let mut peak = vec![0.0; nx * ny];
        let mut release = vec![false; nx * ny];
        for i in 0..=30 {
            peak[nx + i] = 1.0;
        }
        for i in 0..3 {
            release[nx + i] = true;
        }
        let r = runout(&plan(nx, ny, dx, dx, &zb, &solid), &peak, &release, 0.01).unwrap();
        assert_eq!(r.crown, [101.0, 203.0, 1000.0]);
        assert_eq!(r.tip[0], 100.0 + 30.5 * dx);
        assert_eq!(r.length_m, 30.0 * dx);
        assert_eq!(r.fall_height_m, 0.5 * 30.0 * dx);
        assert!((r.travel_angle_deg - 0.5f64.atan().to_degrees()).abs() < 1e-12);
        assert!(!r.tip_beside_wall_or_edge);
    }

    #[test]
    fn the_path_follows_a_bend_and_measures_straight_lines_in_sixteen_directions() {
        // An L-shaped corridor (east along row 0 to column 10, then north along column 10 to
        // row 10) on flat ground: the path turns the corner, cutting it by one diagonal move,
        // L = (18 + √2) dx, not the 14.1 dx of the straight line from the crown to the tip.
        let (nx, ny, dx) = (12, 12, 1.0);
        let zb = vec![0.0; nx * ny];
        let solid = vec![false; nx * ny];
        let mut peak = vec![0.0; nx * ny];
        peak[..=10].fill(1.0);
        for j in 0..=10 {
            peak[j * nx + 10] = 1.0;
        }
        let mut release = vec![false; nx * ny];
        release[0] = true;
        let r = runout(&plan(nx, ny, dx, dx, &zb, &solid), &peak, &release, 0.5).unwrap();
        assert_eq!((r.tip[0], r.tip[1]), (110.5, 210.5));
        assert!((r.length_m - (18.0 + 2f64.sqrt())).abs() < 1e-12);
        assert_eq!(r.fall_height_m, 0.0);
        // Everything reached, rectangular cells 1 m x 2 m: the farthest cell from the corner
        // (0, 0) is (11, 11), 11 m east and 22 m north, reached exactly by 11 diagonal moves.
        let peak = vec![1.0; nx * ny];
        let r = runout(&plan(nx, ny, 1.0, 2.0, &zb, &solid), &peak, &release, 0.5).unwrap();
        assert_eq!((r.tip[0], r.tip[1]), (111.5, 223.0));
        assert!((r.length_m - 11.0 * 5f64.sqrt()).abs() < 1e-12);
        assert!(r.tip_beside_wall_or_edge);
    }

    #[test]
    fn walls_are_not_crossed_and_knights_do_not_jump_them() {
        // A wall across the grid with one gap at the top: from the release on its west side the
        // path goes round through the gap.
        let (nx, ny) = (9, 5);
        let zb = vec![0.0; nx * ny];
        let mut solid = vec![false; nx * ny];
        for j in 0..4 {
            solid[j * nx + 4] = true;
        }
        let peak = vec![1.0; nx * ny];
        let mut release = vec![false; nx * ny];
        release[0] = true;
        let r = runout(&plan(nx, ny, 1.0, 1.0, &zb, &solid), &peak, &release, 0.5).unwrap();
        // Shortest route from (0, 0) to the farthest cell (8, 0): up to the gap at (4, 4) and
        // down again, 4 diagonal moves each way: 8 √2.
        assert_eq!((r.tip[0], r.tip[1]), (108.5, 200.5));
        assert!((r.length_m - 8.0 * 2f64.sqrt()).abs() < 1e-12);
        assert!(
            runout(
                &plan(nx, ny, 1.0, 1.0, &zb, &solid),
                &peak,
                &[false; 45],
                0.5
            )
            .is_none()
        );
    }

    #[test]
    fn areas_count_cells_strictly_above_each_threshold() {
        let peak = [0.05, 0.1, 0.2, 1.5, 3.0, 9.0];
        let solid = [false, false, false, false, false, true];
        let a = areas_above(&peak, &solid, &[0.1, 1.0, 2.0], 25.0);
        let areas: Vec<f64> = a.iter().map(|a| a.area_m2).collect();
        assert_eq!(areas, [75.0, 50.0, 25.0]);
    }
}
