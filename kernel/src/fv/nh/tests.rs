use super::*;
extern crate std;
use crate::flow::G;
use crate::fv::{Bc, Frictionless, Grid, Hllc, Minmod, Model, Muscl, Scheme, Water};
use std::boxed::Box;

/// A kernel grid with the correction's storage.
type NhGrid<const NX: usize, const NY: usize> = Grid<f64, NX, NY, NhScratch<f64, NX, NY>>;

/// Solves the correction `nh` of the state `cells` over the bed `zb` with cells `spacing` (m)
/// between `bcs`; returns the relative residual and the grid holding the results.
fn solve<const NX: usize, const NY: usize>(
    nh: Boussinesq<f64>,
    cells: &[[Cell<f64>; NX]; NY],
    zb: &[[f64; NX]; NY],
    (dx, dy): (f64, f64),
    bcs: &Boundaries<f64>,
) -> (f64, Box<NhGrid<NX, NY>>) {
    let mut g: Box<NhGrid<NX, NY>> = Box::new(Grid::blank());
    g.reset(dx, dy, zb).unwrap();
    for (j, row) in cells.iter().enumerate() {
        for (i, c) in row.iter().enumerate() {
            g.set(i, j, *c).unwrap();
        }
    }
    let scheme = Scheme::new(Hllc, Muscl(Minmod), 0.45).unwrap();
    let m = Model::of(scheme, phys(), nh, bcs.clone());
    let r = m.solve_dispersion(&mut *g).unwrap();
    (r, g)
}

fn phys() -> Physics<f64, Water, Frictionless> {
    Physics::new(G, Water, Frictionless, 1e-6).unwrap()
}

/// A wavy state over a wavy bed along one axis: depth, momentum and bed at abscissa x.
fn wavy(x: f64) -> (f64, f64, f64) {
    let s = 2.0 * core::f64::consts::PI * x / 8.0;
    (
        1.0 + 0.1 * libm::cos(s),
        0.3 * libm::sin(s) + 0.1,
        0.05 * libm::cos(2.0 * s + 0.3),
    )
}

/// The side of [`oblique_over_a_bump`]'s grid.
const OBLIQUE: usize = 24;

/// An oblique wave over a Gaussian bump on a square grid of cells `d` (m) wide: the cross
/// terms couple the two components.
#[allow(clippy::type_complexity)] // two tables
fn oblique_over_a_bump(
    d: f64,
) -> (
    Box<[[Cell<f64>; OBLIQUE]; OBLIQUE]>,
    Box<[[f64; OBLIQUE]; OBLIQUE]>,
) {
    let mut cells = Box::new([[Cell::default(); OBLIQUE]; OBLIQUE]);
    let mut zb = Box::new([[0.0; OBLIQUE]; OBLIQUE]);
    for j in 0..OBLIQUE {
        for i in 0..OBLIQUE {
            let (x, y) = ((i as f64 + 0.5) * d, (j as f64 + 0.5) * d);
            let (h, q, _) = wavy(0.8 * x + 0.6 * y);
            let r2 = (x - 3.0).powi(2) + (y - 3.0).powi(2);
            zb[j][i] = 0.1 * libm::exp(-r2);
            cells[j][i] = Cell {
                h,
                hu: 0.8 * q,
                hv: 0.6 * q,
            };
        }
    }
    (cells, zb)
}

#[test]
fn x_and_y_lines_agree() {
    // The same 1-D problem along x (32 × 1) and along y (1 × 32): the x-sweep and the y-sweep
    // solve the same equations.
    const N: usize = 32;
    let (d, wide) = (0.25, 1e3);
    let mut cx = [[Cell::default(); N]; 1];
    let mut cy = [[Cell::default(); 1]; N];
    let (mut zx, mut zy) = ([[0.0; N]; 1], [[0.0; 1]; N]);
    for k in 0..N {
        let (h, q, b) = wavy((k as f64 + 0.5) * d);
        cx[0][k] = Cell { h, hu: q, hv: 0.0 };
        cy[k][0] = Cell { h, hu: 0.0, hv: q };
        zx[0][k] = b;
        zy[k][0] = b;
    }
    let bcs = Boundaries::all(Bc::Wall);
    let nh = Boussinesq::new(3.0).unwrap().with_sweeps(1).unwrap();
    let (rx, sx) = solve(nh, &cx, &zx, (d, wide), &bcs);
    let (ry, sy) = solve(nh, &cy, &zy, (wide, d), &bcs);
    let (sx, sy) = (sx.nh(), sy.nh());
    std::println!("residuals {rx:.1e} {ry:.1e}");
    assert!(rx < 1e-12 && ry < 1e-12);
    let mut scale = 0.0_f64;
    for k in 0..N {
        scale = scale.max(sx.correction(N, k, 0)[0].abs());
    }
    assert!(scale > 1e-3);
    for k in 0..N {
        let (a, b) = (sx.correction(N, k, 0), sy.correction(1, 0, k));
        assert!((a[0] - b[1]).abs() < 1e-12 * scale, "{k}: {a:?} {b:?}");
        assert!(a[1].abs() < 1e-12 * scale && b[0].abs() < 1e-12 * scale);
    }
}

#[test]
fn a_line_of_one_cell_is_its_diagonal() {
    // A grid one row high (16 × 1) and one column wide (1 × 16) between walls, stepped in 2-D
    // (`Model::with_line(false)`: a channel of one cell's width, not a line), with momentum
    // across the line: each line across it is one cell, whose equation for a_t is, with the
    // ghosts' a_t reversed and everything else mirrored, h a_t + (K/α) 4 h³ a_t/Δt² = h a_h,t
    // (every other term is a derivative across the cell, 0): D_t = a_h,t (1/(1 + 4 K h²/(α
    // Δt²)) − 1). Written out here from the model equations, against the solve's
    // (`Boussinesq::single`).
    const N: usize = 16;
    let (d, across, alpha) = (0.25, 0.5, 3.0);
    let mut cx = [[Cell::default(); N]; 1];
    let mut cy = [[Cell::default(); 1]; N];
    let (mut zx, mut zy) = ([[0.0; N]; 1], [[0.0; 1]; N]);
    for k in 0..N {
        let (h, q, b) = wavy((k as f64 + 0.5) * d);
        let t = 0.2 * q + 0.05 * k as f64;
        cx[0][k] = Cell { h, hu: q, hv: t };
        cy[k][0] = Cell { h, hu: t, hv: q };
        zx[0][k] = b;
        zy[k][0] = b;
    }
    let bcs = Boundaries::all(Bc::Wall);
    let nh = Boussinesq::new(alpha).unwrap();
    // A step, so that a_h is the hyperbolic rates' (u ∂_x v along the row is not 0); the
    // grid keeps its second stage's solve, whose residual it returns.
    fn stepped<const NX: usize, const NY: usize>(
        nh: Boussinesq<f64>,
        g: &mut NhGrid<NX, NY>,
        bcs: &Boundaries<f64>,
    ) -> f64 {
        let scheme = Scheme::new(Hllc, Muscl(Minmod), 0.45).unwrap();
        Model::of(scheme, phys(), nh, bcs.clone())
            .with_line(false)
            .step(g, 1e-3)
            .unwrap();
        g.nh().residual()
    }
    let (_, mut gx) = solve(nh, &cx, &zx, (d, across), &bcs);
    let (_, mut gy) = solve(nh, &cy, &zy, (across, d), &bcs);
    let (rx, ry) = (stepped(nh, &mut gx, &bcs), stepped(nh, &mut gy, &bcs));
    assert!(rx < 1e-12 && ry < 1e-12, "{rx} {ry}");
    let (sx, sy) = (gx.nh(), gy.nh());
    let mut most = 0.0_f64;
    for k in 0..N {
        // The transverse component: y of the row, x of the column.
        let (fx, fy) = (sx.field(k), sy.field(k));
        assert!(fx.is_on() && fy.is_on());
        // The solve's a_h and h are its stage's (the fields').
        for (f, got, h) in [
            (fx.ah[1], sx.correction(N, k, 0)[1], fx.depth()),
            (fy.ah[0], sy.correction(1, 0, k)[0], fy.depth()),
        ] {
            let want = f * (1.0 / (1.0 + 4.0 * h * h / (alpha * across * across)) - 1.0);
            assert!(
                (got - want).abs() <= 1e-13 * want.abs(),
                "{k}: {got} {want}"
            );
            most = most.max(want.abs());
        }
    }
    // The test is not of zeros: the correction across is of the order of a_h across.
    assert!(most > 1e-2, "{most}");
}

#[test]
fn on_a_line_nothing_disperses_across_it() {
    // A line (a row between walls south and north, a column between walls west and east,
    // stepped as a line) is a flow that does not vary across it. The model equations' momentum
    // across then has no dispersive term (each is a derivative across, or a product with the
    // bed's slope across, 0), and the momentum along the line and the depth do not involve
    // the velocity across it (every term with it carries a derivative across): D_t = 0 and
    // D_n the same with or without a velocity across (varying along the line, so that
    // a_h,t = −u ∂_n v is not 0), whatever the cells' width Δt across. The one-cell
    // channel's system (above) gives D_t = a_h,t (1/(1 + 4 K h²/(α Δt²)) − 1) through its
    // wall ghosts: a line does not solve it.
    const N: usize = 16;
    let d = 0.25;
    let bcs = Boundaries::all(Bc::Wall);
    let nh = Boussinesq::new(3.0).unwrap();
    // Row (16 × 1) and column (1 × 16) of the wavy state with velocity `v` (m/s) across, cells
    // `across` (m) wide; a step, so that a_h is the hyperbolic rates' (the grid keeps its
    // second stage's solve): (D_n, D_t) of each cell, the row's then the column's.
    let run = |v: f64, across: f64| {
        let mut cx = [[Cell::default(); N]; 1];
        let mut cy = [[Cell::default(); 1]; N];
        let (mut zx, mut zy) = ([[0.0; N]; 1], [[0.0; 1]; N]);
        for k in 0..N {
            let (h, q, b) = wavy((k as f64 + 0.5) * d);
            let t = h * v * (1.0 + 0.5 * libm::sin(0.4 * k as f64));
            cx[0][k] = Cell { h, hu: q, hv: t };
            cy[k][0] = Cell { h, hu: t, hv: q };
            zx[0][k] = b;
            zy[k][0] = b;
        }
        let scheme = Scheme::new(Hllc, Muscl(Minmod), 0.45).unwrap();
        let m = Model::of(scheme, phys(), nh, bcs.clone());
        let (_, mut gx) = solve(nh, &cx, &zx, (d, across), &bcs);
        let (_, mut gy) = solve(nh, &cy, &zy, (across, d), &bcs);
        m.step(&mut *gx, 1e-3).unwrap();
        m.step(&mut *gy, 1e-3).unwrap();
        let row = (0..N).map(|k| gx.nh().correction(N, k, 0));
        let col = (0..N).map(|k| {
            let [x, y] = gy.nh().correction(1, 0, k);
            [y, x]
        });
        row.chain(col).collect::<std::vec::Vec<_>>()
    };
    let still = run(0.0, 0.5);
    // Along the line the correction is the wave's own, not zero.
    assert!(still.iter().any(|c| c[0].abs() > 1e-3), "{still:?}");
    for (v, across) in [(0.0, 5.0), (0.2, 0.5), (0.2, 5.0)] {
        for (k, (got, want)) in run(v, across).iter().zip(&still).enumerate() {
            assert_eq!(got[1], 0.0, "D_t at {k}, v = {v}, across {across}");
            assert_eq!(got[0], want[0], "D_n at {k}, v = {v}, across {across}");
        }
    }
}

#[test]
fn line_sweeps_converge_in_2d() {
    // An oblique wave over a bump: the cross terms couple D_x and D_y.
    let d = 0.25;
    let (cells, zb) = oblique_over_a_bump(d);
    let bcs = Boundaries::all(Bc::Wall);
    let mut last = f64::INFINITY;
    for sweeps in [1, 2, 4, 8, 16, 32] {
        let nh = Boussinesq::new(3.0).unwrap().with_sweeps(sweeps).unwrap();
        let (r, _) = solve(nh, &cells, &zb, (d, d), &bcs);
        std::println!("{sweeps} sweeps: residual {r:.2e}");
        assert!(r < last);
        last = r;
    }
    assert!(last < 1e-6, "{last}");
}

#[test]
fn the_solved_acceleration_satisfies_the_model_equations() {
    // Independent of the line passes: in the interior, a = a_h + D from a converged solve
    // satisfies L(a) = h a_h + S_Q (module documentation) written out here from the
    // formulas, with centred differences and the compact ∂_n(h³ ∂_n a_n).
    const N: usize = OBLIQUE;
    let d = 0.25;
    let (cells, zb) = oblique_over_a_bump(d);
    let alpha = 3.0;
    let nh = Boussinesq::new(alpha).unwrap().with_sweeps(40).unwrap();
    let bcs = Boundaries::all(Bc::Wall);
    let (r, g) = solve(nh, &cells, &zb, (d, d), &bcs);
    let s = g.nh();
    assert!(r < 1e-12, "{r}");
    let h = |i: usize, j: usize| cells[j][i].h;
    let field = |i: usize, j: usize| s.field(j * N + i);
    let a = |i: usize, j: usize| {
        let (f, c) = (field(i, j), s.correction(N, i, j));
        [f.ah[0] + c[0], f.ah[1] + c[1]]
    };
    let gb = |i: usize, j: usize| {
        [
            (zb[j][i + 1] - zb[j][i - 1]) / (2.0 * d),
            (zb[j + 1][i] - zb[j - 1][i]) / (2.0 * d),
        ]
    };
    let (mut worst, mut scale) = (0.0_f64, 0.0_f64);
    for j in 3..N - 3 {
        for i in 3..N - 3 {
            // ∂_x a_x, ∂_y a_y, centred, at a cell.
            let dax = |i: usize, j: usize| (a(i + 1, j)[0] - a(i - 1, j)[0]) / (2.0 * d);
            let day = |i: usize, j: usize| (a(i, j + 1)[1] - a(i, j - 1)[1]) / (2.0 * d);
            let div = dax(i, j) + day(i, j);
            let s_b = |i: usize, j: usize| {
                let (g, v) = (gb(i, j), a(i, j));
                h(i, j).powi(2) * (g[0] * v[0] + g[1] * v[1])
            };
            let h3 = |i: usize, j: usize| h(i, j).powi(3);
            let (g, v, hc) = (gb(i, j), a(i, j), h(i, j));
            let f = field(i, j);
            // P_Q and p_Q, the parts of P and p_nh quadratic in u (module documentation).
            let pq = |i: usize, j: usize| {
                let u = |i: usize, j: usize| [cells[j][i].hu / h(i, j), cells[j][i].hv / h(i, j)];
                let [uc, vc] = u(i, j);
                let ddx = |k: usize| (u(i + 1, j)[k] - u(i - 1, j)[k]) / (2.0 * d);
                let ddy = |k: usize| (u(i, j + 1)[k] - u(i, j - 1)[k]) / (2.0 * d);
                let (ux, vx, uy, vy) = (ddx(0), ddx(1), ddy(0), ddy(1));
                let z = |i: usize, j: usize| zb[j][i];
                let bxx = (z(i + 1, j) - 2.0 * z(i, j) + z(i - 1, j)) / (d * d);
                let byy = (z(i, j + 1) - 2.0 * z(i, j) + z(i, j - 1)) / (d * d);
                let bxy = (z(i + 1, j + 1) - z(i + 1, j - 1) - z(i - 1, j + 1) + z(i - 1, j - 1))
                    / (4.0 * d * d);
                let q1 = (ux + vy).powi(2) + ux * ux + 2.0 * uy * vx + vy * vy;
                let q2 = uc * uc * bxx + 2.0 * uc * vc * bxy + vc * vc * byy;
                let hc = h(i, j);
                [
                    hc.powi(3) * q1 / alpha + hc * hc * q2 / 2.0,
                    hc * hc * q1 / 2.0 + hc * q2,
                ]
            };
            let compact_x = ((h3(i + 1, j) + h3(i, j)) / 2.0 * (a(i + 1, j)[0] - v[0])
                - (h3(i, j) + h3(i - 1, j)) / 2.0 * (v[0] - a(i - 1, j)[0]))
                / (d * d)
                + (h3(i + 1, j) * day(i + 1, j) - h3(i - 1, j) * day(i - 1, j)) / (2.0 * d);
            let compact_y = ((h3(i, j + 1) + h3(i, j)) / 2.0 * (a(i, j + 1)[1] - v[1])
                - (h3(i, j) + h3(i, j - 1)) / 2.0 * (v[1] - a(i, j - 1)[1]))
                / (d * d)
                + (h3(i, j + 1) * dax(i, j + 1) - h3(i, j - 1) * dax(i, j - 1)) / (2.0 * d);
            let gdot = g[0] * v[0] + g[1] * v[1];
            let lx = hc * v[0] - compact_x / alpha
                + 0.5 * (s_b(i + 1, j) - s_b(i - 1, j)) / (2.0 * d)
                - hc * hc / 2.0 * g[0] * div
                + hc * g[0] * gdot;
            let ly = hc * v[1] - compact_y / alpha
                + 0.5 * (s_b(i, j + 1) - s_b(i, j - 1)) / (2.0 * d)
                - hc * hc / 2.0 * g[1] * div
                + hc * g[1] * gdot;
            let rx =
                hc * f.ah[0] - (pq(i + 1, j)[0] - pq(i - 1, j)[0]) / (2.0 * d) - pq(i, j)[1] * g[0];
            let ry =
                hc * f.ah[1] - (pq(i, j + 1)[0] - pq(i, j - 1)[0]) / (2.0 * d) - pq(i, j)[1] * g[1];
            worst = worst.max((lx - rx).abs()).max((ly - ry).abs());
            scale = scale.max(rx.abs()).max(ry.abs());
        }
    }
    std::println!("model equations: {worst:.1e} against {scale:.1e}");
    assert!(scale > 1e-2);
    assert!(worst < 1e-10 * scale, "{worst} {scale}");
}

#[test]
fn dry_margins_are_hydrostatic() {
    const N: usize = 16;
    let mut cells = [[Cell::default(); N]; 1];
    for (k, c) in cells[0].iter_mut().enumerate() {
        if k < 10 {
            let (h, q, _) = wavy(k as f64 * 0.25);
            *c = Cell { h, hu: q, hv: 0.0 };
        }
    }
    let zb = [[0.0; N]; 1];
    let nh = Boussinesq::new(3.0).unwrap();
    let walls = Boundaries::all(Bc::Wall);
    let (_, g) = solve(nh, &cells, &zb, (0.25, 1e3), &walls);
    let s = g.nh();
    for k in 0..N {
        assert_eq!(s.is_on(k), k < 9, "{k}");
        if k >= 9 {
            assert_eq!(s.correction(N, k, 0), [0.0, 0.0]);
        }
    }
    assert!(s.correction(N, 4, 0)[0] != 0.0);
    // A shallower switch-off depth than the wave's trough switches the whole wave off.
    let nh = nh.with_switch_off(2.0, 1e3).unwrap();
    let (_, g) = solve(nh, &cells, &zb, (0.25, 1e3), &walls);
    let s = g.nh();
    assert!((0..N).all(|k| !s.is_on(k) && s.correction(N, k, 0) == [0.0, 0.0]));
    assert!(Boussinesq::new(3.0).unwrap().with_sweeps(0).is_err());
    assert!(
        Boussinesq::new(3.0)
            .unwrap()
            .with_sweeps(MAX_SWEEPS + 1)
            .is_err()
    );
    assert!(Boussinesq::new(f64::NAN).is_err());
}

#[test]
fn a_lake_at_rest_over_a_bump_stays_at_rest() {
    const NX: usize = 20;
    const NY: usize = 12;
    let mut zb = [[0.0; NX]; NY];
    for (j, row) in zb.iter_mut().enumerate() {
        for (i, z) in row.iter_mut().enumerate() {
            let (x, y) = (i as f64 - 9.5, j as f64 - 5.5);
            *z = 0.4 * libm::exp(-(x * x + y * y) / 8.0);
        }
    }
    let mut grid: Box<NhGrid<NX, NY>> = Box::new(Grid::blank());
    grid.reset(1.0, 1.0, &zb).unwrap();
    for (j, row) in zb.iter().enumerate() {
        for (i, z) in row.iter().enumerate() {
            grid.set(i, j, Cell::at_rest(1.0 - z)).unwrap();
        }
    }
    let scheme = Scheme::new(Hllc, Muscl(Minmod), 0.45).unwrap();
    let nh = Boussinesq::new(3.0).unwrap().with_sweeps(4).unwrap();
    let m = Model::of(scheme, phys(), nh, Boundaries::all(Bc::Wall))
        .with_dt_max(1.0)
        .unwrap();
    for _ in 0..50 {
        m.step(&mut *grid, 1.0).unwrap();
    }
    let mut worst = 0.0_f64;
    for (row, zr) in grid.cells().iter().zip(zb.iter()) {
        for (c, z) in row.iter().zip(zr.iter()) {
            worst = worst
                .max((c.h + z - 1.0).abs())
                .max(c.hu.abs())
                .max(c.hv.abs());
        }
    }
    std::println!("lake at rest after 50 steps: {worst:.1e}");
    assert!(worst < 1e-12, "{worst}");
}

#[test]
fn a_law_with_one_k_needs_no_k_per_cell() {
    use crate::fv::{ConstantK, Granular};
    // An oblique wave over a bump, ten steps under a constant K = 0.7: the scratch without K per
    // cell (the law's one K read instead) gives the bits of the scratch with it.
    const N: usize = OBLIQUE;
    type With = Grid<f64, N, N, NhScratch<f64, N, N>>;
    type Without = Grid<f64, N, N, NhScratch<f64, N, N, ()>>;
    let d = 0.25;
    let (cells, zb) = oblique_over_a_bump(d);
    let scheme = Scheme::new(Hllc, Muscl(Minmod), 0.45).unwrap();
    let nh = Boussinesq::new(3.0).unwrap();
    let phys = Physics::new(G, ConstantK::new(0.7).unwrap(), Frictionless, 1e-6).unwrap();
    let m = Model::of(scheme, phys, nh, Boundaries::all(Bc::Wall));
    let mut with: Box<With> = Box::new(Grid::blank());
    let mut without: Box<Without> = Box::new(Grid::blank());
    with.reset(d, d, &zb).unwrap();
    without.reset(d, d, &zb).unwrap();
    for (j, row) in cells.iter().enumerate() {
        for (i, c) in row.iter().enumerate() {
            with.set(i, j, *c).unwrap();
            without.set(i, j, *c).unwrap();
        }
    }
    for _ in 0..10 {
        m.step(&mut *with, 1.0).unwrap();
        m.step(&mut *without, 1.0).unwrap();
    }
    let bits = |c: &Cell<f64>| [c.h, c.hu, c.hv].map(f64::to_bits);
    let (a, b) = (with.cells().as_flattened(), without.cells().as_flattened());
    assert!(a.iter().zip(b).all(|(x, y)| bits(x) == bits(y)));
    let (na, nb) = (with.nh(), without.nh());
    let mut moved = 0.0_f64;
    for k in 0..N * N {
        let (i, j) = (k % N, k / N);
        let (ca, cb) = (na.correction(N, i, j), nb.correction(N, i, j));
        assert_eq!(ca.map(f64::to_bits), cb.map(f64::to_bits), "{i} {j}");
        assert_eq!(
            na.bed_pressure_nh(k).to_bits(),
            nb.bed_pressure_nh(k).to_bits()
        );
        moved = moved.max(ca[0].abs());
    }
    assert!(moved > 1e-3, "{moved}");
    // The granular switch varies K: without storage for it the step refuses, naming it, and
    // leaves the grid as it was.
    let rad = core::f64::consts::PI / 180.0;
    let granular = Granular::from_angles(35.0 * rad, 20.0 * rad).unwrap();
    let phys = Physics::new(G, granular, Frictionless, 1e-6).unwrap();
    let m = Model::of(scheme, phys, nh, Boundaries::all(Bc::Wall));
    let before = without.cells().as_flattened().to_vec();
    match m.step(&mut *without, 1.0) {
        Err(Error::Storage {
            what,
            needed,
            provided,
        }) => {
            assert!(what.contains("earth pressure"), "{what}");
            assert_eq!((needed, provided), (N * N, 0));
        }
        other => panic!("{other:?}"),
    }
    assert!(
        before
            .iter()
            .zip(without.cells().as_flattened())
            .all(|(x, y)| bits(x) == bits(y))
    );
    assert!(m.step(&mut *with, 1.0).is_ok());
}

#[test]
fn the_scratch_keeps_64_bytes_per_cell_and_56_under_one_k() {
    // The figures of `NhField`'s and `NhScratch`'s documentation, in f32: 28 and 20 bytes per
    // cell of fields (seven and five numbers: no byte of their own, which alignment would round
    // up to a number), rows of three numbers (the sub-diagonal made again at each sweep), 64
    // and 56 of scratch (each line's work buffer aside): the speed issue's 64 B.
    use core::mem::size_of;
    assert_eq!(size_of::<NhField<f32>>(), 7 * 4);
    assert_eq!(size_of::<NhField<f32, ()>>(), 5 * 4);
    let lines = 12 * (32 + 16) + 8;
    assert_eq!(size_of::<LineRow<f32>>(), 3 * 4);
    assert_eq!(size_of::<NhScratch<f32, 32, 16>>(), 64 * 32 * 16 + lines);
    assert_eq!(
        size_of::<NhScratch<f32, 32, 16, ()>>(),
        56 * 32 * 16 + lines
    );
}
