//! The friction laws through the host, on the canonical cases `voellmy-slide` and `mu-i-flow`,
//! against their closed forms (`talus_kernel::exact`): Voellmy's tanh law, μ(I)'s flow rule and
//! stopping depth; the kernel's fixed-size grid against the host's to the last bit with each
//! law; and the scene's keys checked by name.
#![allow(clippy::unwrap_used)]

use std::path::Path;
use talus_host::scene::{BcName, BcSpec, BoundarySpec, Material, Release, Scene, cases};
use talus_kernel::exact::{mu_i_froude, mu_i_h_stop, voellmy_speed};
use talus_kernel::flow::G;
use talus_tests::fv::{Cells, HostSim, assert_kernel_matches_host, lockstep, run_to};

const DEG: f64 = std::f64::consts::PI / 180.0;

fn scene(name: &str) -> Scene {
    cases::scene(name).unwrap()
}

/// The speed (m/s) at the scene's first probe every `probe_interval` up to `t_end`.
fn probe_history(sc: &Scene) -> Vec<(f64, f64)> {
    let mut sim = HostSim::from_scene(sc).unwrap();
    let (nx, _) = sim.size();
    let p = &sc.probes[0];
    let i = ((p.x - sc.grid.x0) / sc.grid.dx) as usize;
    let j = ((p.y - sc.grid.y0) / sc.grid.dy.unwrap_or(sc.grid.dx)) as usize;
    let mut out = Vec::new();
    let mut t = 0.0;
    while t < sc.run.t_end - 1e-9 {
        let next = t + sc.run.probe_interval;
        run_to(&mut sim, t, next, sc.run.dt_max, 10_000_000, |_, _, _| {}).unwrap();
        let c = sim.state()[j * nx + i];
        out.push((next, c.hu / c.h));
        t = next;
    }
    out
}

#[test]
fn voellmy_slide_follows_the_tanh_law() {
    let sc = scene("voellmy-slide");
    let Material::Voellmy { mu, xi, .. } = sc.material else {
        panic!("voellmy-slide is a Voellmy scene");
    };
    let (tan, h) = ((30.0 * DEG).tan(), 1.0);
    let u_inf = (xi * h * (tan - mu)).sqrt();
    let hist = probe_history(&sc);
    let worst = hist
        .iter()
        .map(|&(t, u)| (u - voellmy_speed(G, tan, mu, xi, h, t)).abs() / u_inf)
        .fold(0.0, f64::max);
    let (t_end, u_end) = hist[hist.len() - 1];
    eprintln!(
        "voellmy-slide: worst |u - u_exact| / u_inf = {worst:.2e} over {} probes; u({t_end}) = {u_end:.4} m/s, u_inf = {u_inf:.4} m/s",
        hist.len()
    );
    assert!(worst < 1e-3, "{worst:e}");
    // It has gone most of the way to u∞: the test is of the drag, not of the start.
    assert!(u_end > 0.95 * u_inf);
}

#[test]
fn mu_i_flow_reaches_the_flow_rule_and_a_layer_below_h_stop_stays_put() {
    let sc = scene("mu-i-flow");
    let Material::MuI {
        mu1, mu2, beta, l, ..
    } = sc.material
    else {
        panic!("mu-i-flow is a mu-i scene");
    };
    let tan = (25.0 * DEG).tan();
    let Release::Box { depth: h, .. } = sc.releases[0] else {
        panic!("mu-i-flow releases a box");
    };
    let u_rule = mu_i_froude(mu1, mu2, beta, l, tan, h) * (G * h).sqrt();
    let hist = probe_history(&sc);
    let (_, u_end) = hist[hist.len() - 1];
    let err = (u_end - u_rule).abs() / u_rule;
    eprintln!("mu-i-flow: u = {u_end:.6e} m/s against the flow rule's {u_rule:.6e} ({err:.1e})");
    assert!(err < 1e-5, "{err:e}");
    // Half the stopping depth: held by μ_stop(h) = 0.50 against the slope's 0.466.
    let h_stop = mu_i_h_stop(mu1, mu2, l, tan);
    let mut thin = sc.clone();
    if let Release::Box { depth, .. } = &mut thin.releases[0] {
        *depth = 0.5 * h_stop;
    }
    thin.run.t_end = 1.0;
    let hist = probe_history(&thin);
    assert!(hist.iter().all(|&(_, u)| u == 0.0), "{hist:?}");
}

/// The small granular cylinder with its material replaced by `material`.
fn cylinder_with(material: Material) -> Scene {
    let mut sc = scene("cylinder-collapse");
    sc.grid.nx = 40;
    sc.grid.ny = 40;
    sc.grid.dx = 0.15;
    sc.material = material;
    sc
}

#[test]
fn kernel_and_host_are_bit_identical_with_every_friction_law() {
    let laws = [
        Material::Voellmy {
            mu: 0.25,
            xi: 200.0,
            yield_stress: 50.0,
            density: 2000.0,
            k: 1.0,
            g: G,
        },
        Material::MuI {
            mu1: 0.3,
            mu2: 0.6,
            beta: 0.136,
            l: 0.05,
            k: 1.0,
            g: G,
            density: 1500.0,
        },
    ];
    for m in laws {
        let steps = assert_kernel_matches_host::<40, 40>(&cylinder_with(m), 1.0);
        eprintln!("{m:?}: {steps} steps bit-identical");
    }
}

#[test]
fn bad_friction_parameters_are_named_with_their_range() {
    let cases = [
        ("voellmy-slide", "mu = 0.25 ", "mu = -0.1 ", "mu"),
        ("voellmy-slide", "xi = 500.0 ", "xi = 0.0 ", "xi"),
        (
            "voellmy-slide",
            "yield_stress = 0.0 ",
            "yield_stress = -5.0 ",
            "yield_stress",
        ),
        (
            "voellmy-slide",
            "density = 2000.0 ",
            "density = 0.0 ",
            "density",
        ),
        ("mu-i-flow", "mu2 = 0.593689", "mu2 = 0.3", "mu2"),
        ("mu-i-flow", "beta = 0.136", "beta = 0.0", "beta"),
        ("mu-i-flow", "l = 0.00065", "l = -1.0", "l"),
        ("entrainment-slide", "rate = 0.01", "rate = -0.01", "rate"),
        ("entrainment-slide", "depth = 50.0", "depth = -1.0", "depth"),
    ];
    for (case, from, to, key) in cases {
        let base = cases::case(case).unwrap().toml;
        assert!(base.contains(from), "{from}");
        let sc = Scene::from_toml(&base.replace(from, to), "bad").unwrap();
        let Err(err) = sc.build(Path::new(".")) else {
            panic!("{key}: accepted");
        };
        let err = err.to_string();
        assert!(err.contains(key) && err.contains("valid"), "{key}: {err}");
    }
}

#[test]
fn entrainment_slide_follows_the_growth_law_and_balances_its_volume() {
    let sc = scene("entrainment-slide");
    let (tan, mu) = ((30.0 * DEG).tan(), (20.0 * DEG).tan());
    let e_s = sc.entrainment.as_ref().unwrap().rate;
    let u_inf = (G * (tan - mu) / e_s).sqrt();
    let mut sim = HostSim::from_scene(&sc).unwrap();
    let (nx, _) = sim.size();
    let (v0, e0) = (sim.grid.volume(), sim.grid.erodible_volume());
    let (mut outflow, mut steps) = (0.0, 0u32);
    let (mut worst_h, mut worst_u, mut t) = (0.0f64, 0.0f64, 0.0);
    while t < sc.run.t_end - 1e-9 {
        let next = t + sc.run.probe_interval;
        run_to(&mut sim, t, next, sc.run.dt_max, 10_000_000, |_, _, r| {
            outflow += r.outflow;
            steps += 1;
        })
        .unwrap();
        let c = sim.state()[220];
        let (h, u) = talus_kernel::exact::entrainment_state(G, tan, mu, e_s, 1.0, next);
        worst_h = worst_h.max((c.h - h).abs() / h);
        worst_u = worst_u.max((c.hu / c.h - u).abs() / u_inf);
        t = next;
    }
    let h_end = sim.state()[220].h;
    eprintln!(
        "entrainment-slide: worst |h - h_exact| / h = {worst_h:.2e}, |u - u_exact| / u_inf = {worst_u:.2e}; h(8 s) = {h_end:.4} m"
    );
    assert!(worst_h < 1e-3 && worst_u < 1e-3, "{worst_h:e} {worst_u:e}");
    assert!(h_end > 1.7, "it entrained: {h_end}");
    // Open at both ends, the layer leaves through the east edge: the balance holds with the
    // outflow measured from the edge faces' fluxes.
    let (v1, e1) = (sim.grid.volume(), sim.grid.erodible_volume());
    let balance = (v0 + (e0 - e1) - outflow - v1) / (v0 + e0 - e1);
    eprintln!(
        "entrainment-slide: initial {v0:.3}, entrained {:.3}, outflow {outflow:.3}, final {v1:.3} m^3; balance {balance:.1e}",
        e0 - e1
    );
    assert!(outflow > 0.1 * v0, "{outflow}");
    // Round-off: a few rounding errors of the volume per step, summed over the steps.
    let bound = 4.0 * f64::from(steps) * f64::EPSILON;
    assert!(
        balance.abs() < bound,
        "{balance:e} against {bound:e} ({steps} steps)"
    );
    assert_eq!(nx, 240);
    // Closed, on a slope onto a floor: what the bed lost the flow gained, to round-off.
    let mut closed = scene("entrainment-slide");
    closed.terrain = scene("granular-stop").terrain;
    closed.grid.nx = 200;
    closed.grid.dx = 0.15;
    if let Release::Box { x_min, x_max, .. } = &mut closed.releases[0] {
        (*x_min, *x_max) = (2.0, 4.0);
    }
    (closed.probes[0].x, closed.probes[0].y) = (20.0, 0.05);
    let wall = BcSpec::Named(BcName::Wall);
    closed.boundaries = BoundarySpec {
        west: wall.clone(),
        east: wall.clone(),
        south: wall.clone(),
        north: wall,
    };
    let mut sim = HostSim::from_scene(&closed).unwrap();
    let (v0, e0) = (sim.grid.volume(), sim.grid.erodible_volume());
    let steps = run_to(&mut sim, 0.0, 6.0, 0.01, 10_000_000, |_, _, _| {})
        .unwrap()
        .steps;
    let (v1, e1) = (sim.grid.volume(), sim.grid.erodible_volume());
    let entrained = e0 - e1;
    let err = (v0 + entrained - v1).abs() / v1;
    eprintln!("closed slope: entrained {entrained:.4} m^3 onto {v0:.4}; balance {err:.1e}");
    assert!(entrained > 0.1 * v0, "{entrained}");
    let bound = 4.0 * steps as f64 * f64::EPSILON;
    assert!(err < bound, "{err:e} against {bound:e} ({steps} steps)");
}

/// With entrainment too: the kernel's grid with its `Erodible` layer and the host's grid take
/// the same steps to the last bit, and their beds erode alike.
#[test]
fn kernel_and_host_are_bit_identical_when_entraining() {
    use talus_kernel::fv::{Cell, Erodible, Grid};
    use talus_tests::fv::Sim;
    let mut sc = cylinder_with(Material::Voellmy {
        mu: 0.2,
        xi: 500.0,
        yield_stress: 0.0,
        density: 2000.0,
        k: 1.0,
        g: G,
    });
    sc.entrainment = Some(talus_host::scene::EntrainmentSpec {
        rate: 0.05,
        depth: Some(0.1),
        raster: None,
    });
    let built = sc.build(Path::new(".")).unwrap();
    let host = &built.grid;
    let mut zb = [[0.0; 40]; 40];
    for (k, &z) in host.bed().iter().enumerate() {
        zb[k / 40][k % 40] = z;
    }
    let (dx, dy) = host.spacing();
    let mut grid = Grid::<f64, 40, 40, (), Erodible<f64, 40, 40>>::new(dx, dy, zb).unwrap();
    for (k, (c, &e)) in host.cells().iter().zip(host.erodible()).enumerate() {
        grid.set(k % 40, k / 40, Cell { ..*c }).unwrap();
        grid.set_erodible(k % 40, k / 40, e).unwrap();
    }
    let mut k = Sim {
        grid,
        model: built.model.clone(),
    };
    let mut h = HostSim::from_built(built);
    let steps = lockstep(&mut k, &mut h, 1.0, 1_000_000, |kg, hg, a, b| {
        assert_eq!(a, b);
        assert_eq!(kg.state(), hg.state());
        assert_eq!(kg.erodible(), hg.erodible());
    })
    .unwrap();
    let eroded = 0.1 * 1600.0 - h.grid.erodible().iter().sum::<f64>();
    eprintln!(
        "entraining cylinder: {steps} steps bit-identical, {eroded:.3} m of depth eroded over the cells"
    );
    assert!(eroded > 0.1);
}
