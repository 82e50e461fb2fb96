//! The parts of the 2-D step, each on its own: the validated constructors, the hydrograph, the
//! ghost cells of the boundaries, the Riemann solvers, the reconstructions, the friction and the
//! earth-pressure laws.
//!
//! The constructors are judged like every call of the kernel (`checks::judge`): an input outside
//! its documented range is an error naming it, a valid one never is. Every other property is an
//! invariant the documentation states, checked on random inputs against a bound derived here.

use crate::checks::{Known, inside, judge};
use crate::strategies::{any_f64, around};
use crate::{R, config};
use proptest::prelude::*;
use proptest::sample::select;
use talus_host::fv::HostGrid;
use talus_kernel::fv::{
    Basal, Bc, Boundaries, Boussinesq, Cell, ConstantK, Coulomb, EarthPressureLaw, Edge,
    Entraining, FirstOrder, FrictionLaw, Frictionless, Granular, Grid, Hll, Hllc, Hydrograph,
    LineCell, Minmod, Model, MuI, Muscl, Physics, Reconstruction, Riemann, Scheme, Side, Superbee,
    VanLeer, Voellmy, Water,
};
use talus_kernel::{Error, Real, limits};

// ---------------------------------------------------------------------------------------------
// Constructors

/// Every constructor of a model's parts names the input outside its documented range.
fn constructors_case<T: Real>(v: [f64; 6], sweeps: u32) -> R {
    let c = T::from_f64;
    let valid = |range: limits::Range, x: f64| range.contains(c(x));
    let one = |r: Result<(), Error>, bad: &[(bool, &'static str)]| {
        let mut known = Known::default();
        for &(b, name) in bad {
            known.bad_if(b, name);
        }
        judge(&r, &known)
    };
    one(
        Scheme::new(Hll, FirstOrder, c(v[0])).map(|_| ()),
        &[(!valid(limits::CFL, v[0]), "cfl")],
    )?;
    one(
        Physics::new(c(v[0]), Water, Frictionless, c(v[1])).map(|_| ()),
        &[
            (!valid(limits::G, v[0]), "g"),
            (!valid(limits::H_DRY, v[1]), "h_dry"),
        ],
    )?;
    one(
        Coulomb::new(c(v[2])).map(|_| ()),
        &[(!valid(limits::TAN_PHI, v[2]), "tan_phi_bed")],
    )?;
    one(
        ConstantK::new(c(v[3])).map(|_| ()),
        &[(!valid(limits::K, v[3]), "k")],
    )?;
    one(
        Boussinesq::new(c(v[4])).map(|_| ()),
        &[(!valid(limits::ALPHA, v[4]), "alpha")],
    )?;
    let b = Boussinesq::new(c(3.0)).unwrap();
    one(
        b.with_sweeps(sweeps).map(|_| ()),
        &[(!(1..=64).contains(&sweeps), "nh_sweeps")],
    )?;
    one(
        b.with_switch_off(c(v[1]), c(v[5])).map(|_| ()),
        &[
            (!valid(limits::DEPTH, v[1]), "nh_off_depth"),
            (!valid(limits::FROUDE, v[5]), "nh_off_froude"),
        ],
    )?;
    one(
        b.with_breaking(c(v[2]), c(v[5])).map(|_| ()),
        &[
            (!valid(limits::BREAK_SLOPE, v[2]), "nh_break_slope"),
            (!valid(limits::BREAK_FROUDE, v[5]), "nh_break_froude"),
        ],
    )?;
    let phys = Physics::new(c(9.81), Water, Frictionless, c(1e-6)).unwrap();
    let scheme = Scheme::new(Hll, FirstOrder, c(0.45)).unwrap();
    let model = Model::of(scheme, phys, b, Boundaries::all(Bc::Wall));
    one(
        model.clone().with_dt_max(c(v[5])).map(|_| ()),
        &[(!valid(limits::STEP, v[5]), "dt_max")],
    )?;
    // Granular: the angles of eq. (41), then K in its limits (which φ_int near π/2 can exceed).
    let (pi, pb) = (c(v[0]), c(v[1]));
    let r = Granular::from_angles(pi, pb).map(|_| ());
    let mut known = Known::default();
    if !inside(pi.to_f64(), 0.0, false, core::f64::consts::FRAC_PI_2, false) {
        known.bad("phi_int");
    } else if !(pb >= T::ZERO && pb <= pi) {
        known.bad("phi_bed");
    }
    known.maybe("k");
    judge(&r, &known)
}

/// `Grid::new` and `Grid::set` (and the host's `HostGrid::new` and `set`, the same checks) name
/// the bad input and, on an error, leave the grid as it was.
fn grid_case<T: Real>(dx: f64, dy: f64, z: f64, cell: [f64; 3], at: (usize, usize)) -> R {
    let c = T::from_f64;
    let zb = [[c(0.5), c(z)], [c(-1.0), c(2.0)], [c(0.0), c(0.0)]];
    let r = Grid::<T, 2, 3>::new(c(dx), c(dy), zb);
    let mut known = Known::default();
    known.bad_if(!limits::DX.contains(c(dx)), "dx");
    known.bad_if(!limits::DX.contains(c(dy)), "dy");
    known.bad_if(!limits::ELEVATION.contains(c(z)), "zb");
    judge(&r, &known)?;
    let host = HostGrid::new(2, 3, c(dx), c(dy), zb.iter().flatten().copied().collect());
    judge(&host, &known)?;
    let (Ok(mut g), Ok(mut h)) = (r, host) else {
        return Ok(());
    };
    let cell = Cell {
        h: c(cell[0]),
        hu: c(cell[1]),
        hv: c(cell[2]),
    };
    // Depth in its range; momenta giving velocities in theirs, none without a depth; (i, j)
    // inside the grid.
    let mut known = Known::default();
    if !limits::DEPTH.contains(cell.h) {
        known.bad("h");
    } else if cell.h > T::ZERO {
        known.bad_if(!limits::SPEED.contains(cell.hu / cell.h), "u");
        known.bad_if(!limits::SPEED.contains(cell.hv / cell.h), "v");
    } else if cell.hu != T::ZERO || cell.hv != T::ZERO {
        known.bad("hu");
    }
    known.bad_if(at.0 >= 2, "i");
    known.bad_if(at.1 >= 3, "j");
    let before = g.clone();
    let r = g.set(at.0, at.1, cell);
    judge(&r, &known)?;
    match r {
        Ok(()) => prop_assert_eq!(g.cells()[at.1][at.0], cell),
        Err(_) => prop_assert!(g == before, "a rejected cell changed the grid"),
    }
    let before = h.clone();
    let r = h.set(at.0, at.1, cell);
    judge(&r, &known)?;
    match r {
        Ok(()) => prop_assert_eq!(h.cells()[at.1 * 2 + at.0], cell),
        Err(_) => prop_assert!(h == before, "a rejected cell changed the host's grid"),
    }
    Ok(())
}

fn values() -> BoxedStrategy<[f64; 6]> {
    (
        around(0.0, 0.5),
        around(0.0, 1e-2),
        around(0.0, 100.0),
        around(1e-4, 1e4),
        around(1e-2, 1e2),
        around(0.0, 1e3),
    )
        .prop_map(|(a, b, c, d, e, f)| [a, b, c, d, e, f])
        .boxed()
}

fn cell_values() -> BoxedStrategy<[f64; 3]> {
    let momentum = prop_oneof![3 => -10.0..10.0f64, 1 => Just(0.0), 1 => any_f64()];
    (
        prop_oneof![3 => 0.0..5.0f64, 1 => Just(0.0), 1 => around(0.0, 1e4)],
        momentum.clone(),
        momentum,
    )
        .prop_map(|(h, hu, hv)| [h, hu, hv])
        .boxed()
}

proptest! {
    #![proptest_config(config(2000))]

    #[test]
    fn fv_constructors_name_what_is_invalid_f64(v in values(), sweeps in 0u32..70) {
        constructors_case::<f64>(v, sweeps)?;
    }

    #[test]
    fn fv_constructors_name_what_is_invalid_f32(v in values(), sweeps in 0u32..70) {
        constructors_case::<f32>(v, sweeps)?;
    }

    #[test]
    fn grid_cells_are_validated_f64(
        dx in around(1e-6, 1e6), dy in around(1e-6, 1e6), z in around(-1e6, 1e6),
        cell in cell_values(), at in (0usize..3, 0usize..4),
    ) {
        grid_case::<f64>(dx, dy, z, cell, at)?;
    }

    #[test]
    fn grid_cells_are_validated_f32(
        dx in around(1e-6, 1e6), dy in around(1e-6, 1e6), z in around(-1e6, 1e6),
        cell in cell_values(), at in (0usize..3, 0usize..4),
    ) {
        grid_case::<f32>(dx, dy, z, cell, at)?;
    }
}

// ---------------------------------------------------------------------------------------------
// The hydrograph and the ghost cells

/// `Hydrograph::new` takes 1 to 32 points (t, q, h) with increasing t in the time limits, q and
/// h in theirs and h > 0 where q > 0, and names the first bad one; `at` then holds the first
/// point before it and the last after it, passes through every point and interpolates linearly
/// between them: each value lies between the two points around it, and changes no faster than
/// the steepest segment (continuity).
fn hydrograph_case(points: &[[f64; 3]], ts: &[f64]) -> R {
    let r = Hydrograph::new(points);
    let mut known = Known {
        storage: points.is_empty() || points.len() > 32,
        ..Known::default()
    };
    for (k, &[t, q, h]) in points.iter().enumerate() {
        let increasing = k == 0 || t > points[k - 1][0];
        known.bad_if(!limits::TIME.contains(t) || !increasing, "hydrograph_t");
        known.bad_if(!limits::DISCHARGE.contains(q), "hydrograph_q");
        known.bad_if(
            !limits::DEPTH.contains(h) || (q > 0.0 && !(h > 0.0)),
            "hydrograph_h",
        );
    }
    judge(&r, &known)?;
    let Ok(hg) = r else {
        return Ok(());
    };
    let (first, last) = (points[0], points[points.len() - 1]);
    prop_assert_eq!(hg.at(first[0] - 1.0), (first[1], first[2]));
    prop_assert_eq!(hg.at(last[0] + 1.0), (last[1], last[2]));
    let ulps = |a: f64, b: f64| 4.0 * f64::EPSILON * a.abs().max(b.abs());
    for (k, p) in points.iter().enumerate() {
        let (q, h) = hg.at(p[0]);
        // a + s (b − a) rounds to a few ulps of the larger end of the segment.
        let before = points[k.saturating_sub(1)];
        prop_assert!(
            (q - p[1]).abs() <= ulps(before[1], p[1]) && (h - p[2]).abs() <= ulps(before[2], p[2]),
            "at({}) = ({q}, {h}), not the point {p:?}",
            p[0]
        );
    }
    let mut slope = (0.0f64, 0.0f64);
    for w in points.windows(2) {
        let dt = w[1][0] - w[0][0];
        slope.0 = slope.0.max((w[1][1] - w[0][1]).abs() / dt);
        slope.1 = slope.1.max((w[1][2] - w[0][2]).abs() / dt);
    }
    for &f in ts {
        // A time inside the span of the points.
        let t = first[0] + f * (last[0] - first[0]);
        let (q, h) = hg.at(t);
        let k = points.partition_point(|p| p[0] < t);
        let (a, b) = (points[k.saturating_sub(1)], points[k.min(points.len() - 1)]);
        let between =
            |v: f64, x: f64, y: f64| v >= x.min(y) - ulps(x, y) && v <= x.max(y) + ulps(x, y);
        prop_assert!(
            between(q, a[1], b[1]) && between(h, a[2], b[2]),
            "at({t}) = ({q}, {h}) outside the points {a:?}, {b:?}"
        );
        // Continuity: a small step in t moves the values by at most the steepest slope.
        let dt = 1e-3 * (last[0] - first[0]).max(1e-9);
        let (q2, h2) = hg.at(t + dt);
        let scale = 1e-12 * (1.0 + q.abs().max(h.abs()));
        prop_assert!(
            (q2 - q).abs() <= slope.0 * dt * (1.0 + 1e-9) + scale
                && (h2 - h).abs() <= slope.1 * dt * (1.0 + 1e-9) + scale,
            "at({t}) = ({q}, {h}), at(t + {dt:e}) = ({q2}, {h2}): slopes {slope:?}"
        );
    }
    Ok(())
}

fn hydrograph_points() -> BoxedStrategy<Vec<[f64; 3]>> {
    let point = prop_oneof![
        8 => (0.1..100.0f64, 0.0..20.0f64, 0.0..5.0f64),
        1 => (any_f64(), around(0.0, 1e4), around(0.0, 1e4)),
        1 => (Just(0.0), 0.1..1.0f64, Just(0.0)),
    ];
    (
        proptest::collection::vec(point, 0..36),
        -100.0..100.0f64,
        any::<bool>(),
    )
        .prop_map(|(steps, t0, ordered)| {
            // Times from t0 by the steps (increasing), or the steps as they are.
            let mut t = t0;
            steps
                .into_iter()
                .map(|(dt, q, h)| {
                    if ordered {
                        t += dt;
                        [t, q, h]
                    } else {
                        [dt, q, h]
                    }
                })
                .collect()
        })
        .boxed()
}

/// g K and the dry depth of the ghosts' characteristics (water).
const WAVES: (f64, f64) = (9.81, 1e-8);

fn line_cell() -> BoxedStrategy<LineCell<f64>> {
    (0.0..5.0f64, -10.0..10.0f64, -10.0..10.0f64, -5.0..5.0f64)
        .prop_map(|(h, qn, qt, z)| LineCell { h, qn, qt, z })
        .boxed()
}

/// The ghost cell beyond an edge (module documentation of `boundary`): a wall mirrors its cell's
/// depth and momenta on the bed it is given and reverses the normal momentum (free slip along it); an open edge copies the edge cell with
/// the bed it is given and keeps the normal momentum only where it leaves the domain; an inflow
/// is the hydrograph's discharge into the domain, with no momentum along the edge, at the
/// hydrograph's depth where that is supercritical and at the outgoing characteristic's else.
fn ghost_case(
    mirror: LineCell<f64>,
    edge_cell: LineCell<f64>,
    z_out: f64,
    t: f64,
    edge: Edge,
    hg: &Hydrograph<f64>,
) -> R {
    let wall = Boundaries::all(Bc::Wall).ghost(edge, mirror, edge_cell, z_out, t, WAVES);
    prop_assert_eq!(
        wall,
        LineCell {
            qn: -mirror.qn,
            z: z_out,
            ..mirror
        }
    );
    let open = Boundaries::all(Bc::Open).ghost(edge, mirror, edge_cell, z_out, t, WAVES);
    // The outward normal is −n at the west and south edges, +n at the east and north edges.
    let outward = match edge {
        Edge::West | Edge::South => -1.0,
        Edge::East | Edge::North => 1.0,
    };
    prop_assert_eq!(
        (open.h, open.qt, open.z),
        (edge_cell.h, edge_cell.qt, z_out)
    );
    prop_assert!(
        open.qn * outward >= 0.0,
        "open ghost {open:?} draws mass in at {edge:?}"
    );
    prop_assert!(
        open.qn == edge_cell.qn || (open.qn == 0.0 && edge_cell.qn * outward <= 0.0),
        "open ghost {open:?} from {edge_cell:?}"
    );
    let bcs = Boundaries {
        west: Bc::Inflow(hg.clone()),
        east: Bc::Inflow(hg.clone()),
        south: Bc::Inflow(hg.clone()),
        north: Bc::Inflow(hg.clone()),
    };
    prop_assert_eq!(bcs.on(edge), &Bc::Inflow(hg.clone()));
    let inflow = bcs.ghost(edge, mirror, edge_cell, z_out, t, WAVES);
    let (q, h) = hg.at(t);
    prop_assert_eq!((inflow.qn, inflow.qt, inflow.z), (-outward * q, 0.0, z_out));
    // The given depth where (q, h) is supercritical or the edge cell dry; else the depth that
    // keeps the edge cell's outgoing invariant u − 2c (inward frame), or the critical depth.
    let (gk, hd) = WAVES;
    if q * q > gk * h * h * h || edge_cell.h <= hd {
        prop_assert_eq!(inflow.h, h);
    } else {
        let u = -outward * edge_cell.qn / edge_cell.h;
        let r = u - 2.0 * (gk * edge_cell.h).sqrt();
        let hc = (q * q / gk).cbrt();
        let f = q / inflow.h - 2.0 * (gk * inflow.h).sqrt() - r;
        if q == 0.0 {
            // No discharge: 2c = −r, or a dry ghost where the edge cell flows in faster.
            let c = (-r / 2.0).max(0.0);
            prop_assert!((inflow.h - c * c / gk).abs() <= 1e-12 * (1.0 + inflow.h));
            return Ok(());
        }
        prop_assert!(
            // The kernel's cube root may differ from std's in the last bit.
            inflow.h >= hc * (1.0 - 1e-14)
                && (f.abs() <= 1e-9 * (1.0 + r.abs())
                    || ((inflow.h - hc).abs() <= 1e-14 * hc && f <= 1e-12 * (1.0 + r.abs()))),
            "inflow ghost {inflow:?} from {edge_cell:?} at q = {q}"
        );
    }
    Ok(())
}

proptest! {
    #![proptest_config(config(2000))]

    #[test]
    fn hydrographs_hold_and_interpolate_their_points(
        points in hydrograph_points(),
        ts in proptest::collection::vec(0.0..=1.0f64, 0..6),
    ) {
        hydrograph_case(&points, &ts)?;
    }

    #[test]
    fn ghost_cells_follow_their_boundary(
        mirror in line_cell(),
        edge_cell in line_cell(),
        z_out in -5.0..5.0f64,
        t in -10.0..50.0f64,
        side in select(vec![Edge::West, Edge::East, Edge::South, Edge::North]),
        q in (0.0..5.0f64, 0.1..3.0f64, 0.0..5.0f64, 0.1..3.0f64),
    ) {
        let hg = Hydrograph::new(&[[0.0, q.0, q.1], [20.0, q.2, q.3]]).unwrap();
        ghost_case(mirror, edge_cell, z_out, t, side, &hg)?;
    }
}

// ---------------------------------------------------------------------------------------------
// Riemann solvers, reconstructions, friction, earth pressure

fn side() -> BoxedStrategy<Side<f64>> {
    (
        prop_oneof![1 => Just(0.0), 5 => 0.0..10.0f64, 1 => 1e-9..1e-3f64],
        -10.0..10.0f64,
        -10.0..10.0f64,
        0.1..5.0f64,
    )
        .prop_map(|(h, u, v, k)| Side { h, u, v, k })
        .boxed()
}

/// A solver's flux is consistent (a uniform state has its physical flux, and its fastest wave
/// u ± c), nothing flows between two dry sides, and it is symmetric under reflection (the flux
/// of the mirrored problem is the mirrored flux).
fn riemann_case<S: Riemann<f64>>(s: S, l: &Side<f64>, r: &Side<f64>, g: f64) -> R {
    let name = s.name();
    let (f, speed) = s.flux(l, l, g);
    let (exact, _) = l.flux_and_state(g);
    let scale = 16.0 * f64::EPSILON * (1.0 + exact.iter().fold(0.0f64, |m, x| m.max(x.abs())));
    for k in 0..3 {
        prop_assert!(
            (f[k] - exact[k]).abs() <= scale,
            "{name}: F(U, U) = {f:?}, F(U) = {exact:?} for {l:?}"
        );
    }
    if l.h > 0.0 {
        let fastest = l.u.abs() + l.celerity(g);
        prop_assert!(
            (speed - fastest).abs() <= 4.0 * f64::EPSILON * fastest,
            "{name}: speed {speed} for {l:?}, |u| + c = {fastest}"
        );
    }
    let dry = Side { h: 0.0, ..*l };
    prop_assert_eq!(s.flux(&dry, &Side { h: 0.0, ..*r }, g), ([0.0; 3], 0.0));
    let mirror = |x: &Side<f64>| Side { u: -x.u, ..*x };
    let (a, sa) = s.flux(l, r, g);
    let (b, sb) = s.flux(&mirror(r), &mirror(l), g);
    let scale =
        64.0 * f64::EPSILON * (1.0 + a.iter().chain(&b).fold(0.0f64, |m, x| m.max(x.abs())));
    prop_assert!(
        (a[0] + b[0]).abs() <= scale
            && (a[1] - b[1]).abs() <= scale
            && (a[2] + b[2]).abs() <= scale,
        "{name}: F({l:?}, {r:?}) = {a:?}, mirrored {b:?}"
    );
    prop_assert!(
        (sa - sb).abs() <= 16.0 * f64::EPSILON * sa.max(1.0),
        "{name}: speeds {sa} {sb}"
    );
    Ok(())
}

/// Every reconstruction is TVD (module documentation of `reconstruct`): the value at each face
/// lies between the averages of the two cells of that face, an extremum gets no slope, and the
/// first order gives the cell's own value.
fn recon_case<Rc: Reconstruction<f64>>(rc: Rc, a: f64, b: f64, c: f64) -> R {
    let (w, e) = rc.faces(a, b, c);
    let tol = 4.0 * f64::EPSILON * a.abs().max(b.abs()).max(c.abs());
    let between = |v: f64, x: f64, y: f64| v >= x.min(y) - tol && v <= x.max(y) + tol;
    prop_assert!(
        between(w, a, b) && between(e, b, c),
        "{}: faces({a}, {b}, {c}) = ({w}, {e})",
        rc.name()
    );
    if (b - a) * (c - b) <= 0.0 || rc.order() == 1 {
        prop_assert_eq!((w, e), (b, b), "{}", rc.name());
    }
    Ok(())
}

proptest! {
    #![proptest_config(config(3000))]

    #[test]
    fn riemann_fluxes_are_consistent_and_symmetric(
        l in side(), r in side(), g in prop_oneof![Just(9.81), 0.1..50.0f64],
    ) {
        riemann_case(Hll, &l, &r, g)?;
        riemann_case(Hllc, &l, &r, g)?;
    }

    #[test]
    fn reconstructions_are_tvd(
        abc in prop_oneof![
            3 => (-10.0..10.0f64, -10.0..10.0f64, -10.0..10.0f64),
            1 => (-1.0..1.0f64).prop_map(|x| (x, x, x + 1.0)),
            1 => (-1.0..1.0f64, 0.0..1.0f64).prop_map(|(x, d)| (x - d, x, x + d)),
        ],
    ) {
        let (a, b, c) = abc;
        recon_case(FirstOrder, a, b, c)?;
        recon_case(Muscl(Minmod), a, b, c)?;
        recon_case(Muscl(VanLeer), a, b, c)?;
        recon_case(Muscl(Superbee), a, b, c)?;
    }

    /// Coulomb friction as a threshold (module documentation of `physics`): the impulse
    /// tan φ g h Δt stops a smaller momentum exactly and otherwise shortens it by that much,
    /// never turning it; without friction the momentum is unchanged.
    #[test]
    fn coulomb_friction_stops_or_slows_without_turning(
        tan_phi in 0.0..2.0f64, mx in -20.0..20.0f64, my in -20.0..20.0f64,
        normal in prop_oneof![1 => Just(0.0), 1 => -5.0..0.0f64, 4 => 0.0..100.0f64],
        dt in 0.0..1.0f64,
    ) {
        let bed = Basal { h: 1.0, normal, g: 9.81 };
        let (rx, ry) = Coulomb::new(tan_phi).unwrap().apply(mx, my, &bed, dt);
        let impulse = tan_phi * normal.max(0.0) * dt;
        let m = mx.hypot(my);
        if m <= impulse {
            prop_assert_eq!((rx, ry), (0.0, 0.0));
        } else {
            let r = rx.hypot(ry);
            prop_assert!((r - (m - impulse)).abs() <= 8.0 * f64::EPSILON * m, "|{rx}, {ry}| = {r}, not {m} - {impulse}");
            // Parallel, the same way: the cross product vanishes, the dot product is positive.
            prop_assert!((rx * my - ry * mx).abs() <= 8.0 * f64::EPSILON * m * m, "turned: ({mx}, {my}) -> ({rx}, {ry})");
            prop_assert!(rx * mx + ry * my > 0.0 || r == 0.0, "reversed: ({mx}, {my}) -> ({rx}, {ry})");
        }
        prop_assert_eq!(FrictionLaw::<f64>::apply(&Frictionless, mx, my, &bed, dt), (mx, my));
    }

    /// Every rate-dependent law (Voellmy with a yield stress, μ(I), each entraining or not)
    /// never lengthens the momentum, never turns or reverses it, stops it exactly where its
    /// rate-free part alone would (the threshold), and stays finite for any depth, including 0.
    #[test]
    fn every_friction_law_slows_or_stops_without_turning(
        mu in 0.0..1.0f64, xi in 10.0..1e4f64, tau in prop_oneof![1 => Just(0.0), 2 => 0.0..50.0f64],
        mu1 in 0.0..0.6f64, dmu in 1e-3..0.6f64, beta in 0.01..1.0f64, l in 1e-4..10.0f64,
        mx in -50.0..50.0f64, my in -50.0..50.0f64,
        h in prop_oneof![1 => Just(0.0), 1 => 0.0..1e-6f64, 4 => 0.0..20.0f64],
        dt in 0.0..2.0f64,
    ) {
        let bed = Basal { h, normal: 9.81 * h, g: 9.81 };
        let v = Voellmy::new(mu, xi).unwrap().with_yield(tau).unwrap();
        let mi = MuI::new(mu1, mu1 + dmu, beta, l).unwrap();
        let m = mx.hypot(my);
        let laws: [(&str, (f64, f64), f64); 4] = [
            ("voellmy", v.apply(mx, my, &bed, dt), (mu * 9.81 * h + tau) * dt),
            ("mu-i", mi.apply(mx, my, &bed, dt), mi.mu_stop(h) * 9.81 * h * dt),
            ("voellmy entraining", Entraining::new(v, 0.01).unwrap().apply(mx, my, &bed, dt), (mu * 9.81 * h + tau) * dt),
            ("mu-i entraining", Entraining::new(mi, 0.5).unwrap().apply(mx, my, &bed, dt), mi.mu_stop(h) * 9.81 * h * dt),
        ];
        for (name, (rx, ry), threshold) in laws {
            let r = rx.hypot(ry);
            prop_assert!(rx.is_finite() && ry.is_finite(), "{name}: ({rx}, {ry})");
            prop_assert!(r <= m * (1.0 + 4.0 * f64::EPSILON), "{name}: |m| grew from {m} to {r}");
            prop_assert!((rx * my - ry * mx).abs() <= 8.0 * f64::EPSILON * m * m, "{name} turned: ({mx}, {my}) -> ({rx}, {ry})");
            prop_assert!(rx * mx + ry * my > 0.0 || r == 0.0, "{name} reversed: ({mx}, {my}) -> ({rx}, {ry})");
            if m <= threshold || h == 0.0 {
                prop_assert_eq!((rx, ry), (0.0, 0.0), "{}: not stopped", name);
            }
        }
    }

    /// The earth-pressure switch of eqs. (39), (41) stays between K_act and K_pas whatever the
    /// deformation and the speed, is K_act at rest, and never exceeds its k_max.
    #[test]
    fn granular_k_lies_between_active_and_passive(
        phi_int in 0.1..1.4f64, f in 0.0..1.0f64,
        du in prop_oneof![3 => -10.0..10.0f64, 1 => -1e-6..1e-6f64],
        speed2 in prop_oneof![1 => Just(0.0), 3 => 0.0..100.0f64],
    ) {
        let law = Granular::from_angles(phi_int, f * phi_int).unwrap();
        let ep = law.coefficients();
        let k = law.k(du, speed2);
        let tol = 8.0 * f64::EPSILON * ep.passive;
        prop_assert!(k >= ep.active - tol && k <= ep.passive + tol, "K = {k} outside [{}, {}]", ep.active, ep.passive);
        prop_assert!(k <= law.k_max() + tol);
        if speed2 == 0.0 {
            prop_assert_eq!(k, ep.active);
        }
        let water: f64 = EarthPressureLaw::<f64>::k(&Water, du, speed2);
        prop_assert_eq!(water, 1.0);
    }
}
