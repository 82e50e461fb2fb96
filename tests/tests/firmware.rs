//! The firmware against the host: the exported scenes equal the scenes they were exported from,
//! and the numbers the Cortex-M4F computes under QEMU (`kernel/firmware/src/bin/qemu_demo.rs`)
//! equal those of the host.
//!
//! Tolerance of the QEMU comparison: none, bit for bit, and the same for f64 and f32. The kernel
//! computes with + − × ÷ and `sqrt`, which IEEE 754 rounds correctly on both machines (x86-64's
//! SSE; on the M4F its FPU for f32, in its reset mode of round-to-nearest without flush-to-zero,
//! and the compiler's soft-float routines for f64, which are correctly rounded too), and with
//! `libm` for everything else, the same code on both; Rust never contracts a·b + c into a fused
//! multiply-add on its own. So any difference is a bug of a target, not rounding. Against the
//! host's f64 solver the f32 dam break is bounded by the rounding growth of the tests in
//! `tests/tests/fv.rs`, N ε32 h0 after N steps.
//!
//! The QEMU comparison needs the firmware's output, which `scripts/check` makes (it runs the
//! demo under `qemu-system-arm` and passes the file in `TALUS_FIRMWARE_OUTPUT`), so it is
//! `#[ignore]`d in a plain `cargo test`; with the variable unset it fails rather than pass.
#![allow(clippy::unwrap_used)]

use std::path::{Path, PathBuf};
use talus_host::commands::export::render;
use talus_host::commands::steady::HumpArgs;
use talus_host::commands::steady::hump_run;
use talus_host::fv::any::{AnyEarth, AnyFriction};
use talus_host::scene::Scene;
use talus_host::steady::HumpModel;
use talus_host::steady::numerics::{MethodKind, Numerics, ScalarKind};
use talus_kernel::Real;
use talus_kernel::bed::GaussianHump;
use talus_kernel::flow::SteadyFlow;
use talus_kernel::fv::FrictionLaw;
use talus_kernel::ode::Rk4;
use talus_kernel::steady::{HumpProblem, Shooting};
use talus_tests::fv::{HostSim, run_with_steps};

#[rustfmt::skip]
#[allow(dead_code, clippy::approx_constant, clippy::excessive_precision)]
#[path = "../../kernel/firmware/src/scenes/fw_water_dam.rs"]
mod water;

#[rustfmt::skip]
#[allow(dead_code, clippy::approx_constant, clippy::excessive_precision)]
#[path = "../../kernel/firmware/src/scenes/fw_granular_nh.rs"]
mod granular;

#[rustfmt::skip]
#[allow(dead_code, clippy::approx_constant, clippy::excessive_precision)]
#[path = "../../kernel/firmware/src/scenes/fw_voellmy.rs"]
mod voellmy;

#[rustfmt::skip]
#[allow(dead_code, clippy::approx_constant, clippy::excessive_precision)]
#[path = "../../kernel/firmware/src/scenes/fw_entrainment.rs"]
mod entrainment;

fn firmware_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../kernel/firmware")
}

fn scene(name: &str) -> Scene {
    Scene::read(&firmware_dir().join(format!("scenes/{name}.toml"))).unwrap()
}

/// A table of the module against values at the cells, row-major from the south.
fn same_table<const NX: usize, const NY: usize>(t: &[[f32; NX]; NY], v: &[f64]) -> bool {
    t.iter()
        .flatten()
        .zip(v)
        .all(|(&a, &b)| a.to_bits() == (b as f32).to_bits())
        && v.len() == NX * NY
}

/// Checks an exported module against its scene: the committed file is what the export writes
/// now, the bed is the scene's terrain at the cell centres and the state its releases.
macro_rules! check_export {
    ($m:ident, $name:expr, $file:expr) => {{
        let sc = scene($name);
        let base = firmware_dir().join("scenes");
        let text = render(&sc, &base, ScalarKind::F32).unwrap();
        let committed =
            std::fs::read_to_string(firmware_dir().join("src/scenes").join($file)).unwrap();
        assert!(
            text == committed,
            "{}: the committed module is stale; export it again",
            $file
        );
        assert_eq!($m::NAME, $name);
        assert_eq!(($m::NX, $m::NY), (sc.grid.nx, sc.grid.ny));
        assert_eq!($m::DX, sc.grid.dx as f32);
        // The bed from the scene's analytic terrain at each cell centre, independently of the
        // built grid the export reads.
        let mut zb = Vec::new();
        for j in 0..sc.grid.ny {
            for i in 0..sc.grid.nx {
                let x = sc.grid.x0 + (i as f64 + 0.5) * sc.grid.dx;
                let y = sc.grid.y0 + (j as f64 + 0.5) * sc.grid.dy.unwrap_or(sc.grid.dx);
                zb.push(sc.bed_at(x, y).unwrap());
            }
        }
        assert!(same_table(&$m::ZB, &zb), "{}: bed", $name);
        let built = sc.build(&base).unwrap();
        let cells = built.grid.cells();
        let field = |f: fn(&talus_kernel::fv::Cell<f64>) -> f64| -> Vec<f64> {
            cells.iter().map(f).collect()
        };
        assert!(same_table(&$m::H, &field(|c| c.h)), "{}: h", $name);
        assert!(same_table(&$m::HU, &field(|c| c.hu)), "{}: hu", $name);
        assert!(same_table(&$m::HV, &field(|c| c.hv)), "{}: hv", $name);
        // The grid the module builds holds the tables.
        let mut g = Box::new($m::SceneGrid::blank());
        $m::init(&mut g).unwrap();
        assert_eq!(g.bed(), &$m::ZB);
        assert!(
            g.cells()
                .iter()
                .flatten()
                .zip($m::H.iter().flatten())
                .all(|(c, &h)| c.h == h)
        );
        // Physics and scheme: the values the host makes in f32 for the same scene.
        let host = sc.material.physics::<f32>(sc.numerics.h_dry).unwrap();
        let model = $m::model().unwrap();
        let phys = *model.physics();
        assert_eq!((phys.g(), phys.h_dry()), (host.g(), host.h_dry()));
        assert_eq!(
            model.scheme().cfl(),
            sc.numerics.scheme::<f32>().unwrap().cfl()
        );
        assert_eq!(model.dt_max(), sc.run.dt_max as f32);
        (sc, host, model)
    }};
}

#[test]
fn the_exported_water_scene_is_its_scene() {
    let (sc, host, model) = check_export!(water, "fw-water-dam", "fw_water_dam.rs");
    let phys = model.physics();
    assert!(matches!(host.earth(), AnyEarth::Water));
    assert!(matches!(host.friction(), AnyFriction::None));
    let _: &talus_kernel::fv::Water = phys.earth();
    let _: &talus_kernel::fv::Frictionless = phys.friction();
    assert_eq!(
        sc.numerics.pressure,
        talus_host::scene::Pressure::Hydrostatic
    );
}

#[test]
fn the_exported_granular_scene_is_its_scene() {
    let (sc, host, model) = check_export!(granular, "fw-granular-nh", "fw_granular_nh.rs");
    let phys = model.physics();
    let (AnyEarth::Granular(e), AnyFriction::Coulomb(c)) = (host.earth(), host.friction()) else {
        panic!("the scene is granular with Coulomb friction");
    };
    assert_eq!(phys.earth(), e);
    assert_eq!(phys.friction(), c);
    let nh = model.dispersion();
    let n = &sc.numerics;
    assert_eq!(
        (nh.alpha(), nh.sweeps(), nh.switch_off()),
        (
            n.alpha as f32,
            n.nh_sweeps,
            (n.nh_off_depth as f32, n.nh_off_froude as f32)
        )
    );
    let b = nh.breaking();
    assert_eq!(
        (b.slope(), b.froude()),
        (n.nh_break_slope as f32, n.nh_break_froude as f32)
    );
}

#[test]
fn the_exported_voellmy_scene_is_its_scene() {
    let (_, host, model) = check_export!(voellmy, "fw-voellmy", "fw_voellmy.rs");
    let phys = model.physics();
    let (AnyEarth::Constant(k), AnyFriction::Voellmy(v)) = (host.earth(), host.friction()) else {
        panic!("the scene is Voellmy with a constant K");
    };
    assert_eq!(phys.earth(), k);
    assert_eq!(phys.friction(), v);
    assert_eq!((v.mu(), v.xi(), v.yield_per_density()), (0.2, 1500.0, 0.0));
}

#[test]
fn the_exported_entrainment_scene_is_its_scene() {
    let (sc, host, model) = check_export!(entrainment, "fw-entrainment", "fw_entrainment.rs");
    let AnyFriction::Voellmy(v) = host.friction() else {
        panic!("the scene is Voellmy");
    };
    let law = model.physics().friction();
    assert_eq!(law.law(), v);
    let rate = sc.entrainment.as_ref().unwrap().rate;
    assert_eq!(law.growth(), rate as f32);
    // The grid the module builds carries the scene's erodible bed.
    let mut g = Box::new(entrainment::SceneGrid::blank());
    entrainment::init(&mut g).unwrap();
    let built = sc.build(&firmware_dir().join("scenes")).unwrap();
    assert!(same_table(&entrainment::E, built.grid.erodible()));
    assert!(
        g.erodible()
            .iter()
            .zip(entrainment::E.iter().flatten())
            .all(|(a, b)| a == b)
    );
}

/// The firmware's output: `key...` → the values after it, for lines whose first words are
/// given as the key.
struct Output {
    lines: Vec<Vec<String>>,
}

impl Output {
    fn read() -> Output {
        let path = std::env::var("TALUS_FIRMWARE_OUTPUT").expect(
            "TALUS_FIRMWARE_OUTPUT names the output of the QEMU demo (scripts/check sets it)",
        );
        let text = std::fs::read_to_string(&path).unwrap();
        Output {
            lines: text
                .lines()
                .map(|l| l.split_whitespace().map(str::to_string).collect())
                .collect(),
        }
    }

    fn values(&self, key: &[&str]) -> &[String] {
        let found = self
            .lines
            .iter()
            .find(|l| l.len() >= key.len() && l.iter().zip(key).all(|(a, b)| a == b));
        match found {
            Some(l) => &l[key.len()..],
            None => panic!("no line `{}` in the firmware output", key.join(" ")),
        }
    }

    fn hex(&self, key: &[&str], k: usize) -> u64 {
        let v = &self.values(key)[k];
        u64::from_str_radix(v.trim_start_matches("0x"), 16).unwrap()
    }

    fn uint(&self, key: &[&str], k: usize) -> u64 {
        self.values(key)[k].parse().unwrap()
    }
}

fn bits<T: Real>(v: f64) -> u64 {
    // The printed bits of a value of the scalar T.
    if T::NAME == "f32" {
        u64::from((v as f32).to_bits())
    } else {
        v.to_bits()
    }
}

/// The hump of the demo in the scalar `T` through `talus hump`'s own code path, and one RK4 shot
/// through the kernel, against the firmware's numbers.
fn hump_against_host<T: Real>(out: &Output) {
    let name = T::NAME;
    let key = |k: &'static str| ["hump", name, k];
    let inputs = key("inputs");
    let f = |k| f64::from_bits(out.hex(&inputs, k));
    let (x_start, x_end, points, rtol, rk4_step) =
        (f(0), f(1), out.uint(&inputs, 2) as usize, f(3), f(4));
    let scalar = if name == "f32" {
        ScalarKind::F32
    } else {
        ScalarKind::F64
    };
    let numerics = Numerics {
        method: MethodKind::Dopri,
        step: None,
        rtol: None,
        atol: None,
        scalar,
    };
    // The firmware used the host's default tolerances.
    let default = if name == "f32" { 1e-6 } else { 1e-12 };
    assert_eq!(rtol, default);
    let args = HumpArgs {
        q: talus_kernel::flow::SIVAKUMARAN_Q,
        amplitude: talus_kernel::bed::SIVAKUMARAN_AMPLITUDE,
        sigma: talus_kernel::bed::SIVAKUMARAN_SIGMA,
        model: HumpModel::Boussinesq,
        k: 1.0,
        alpha: 3.0,
        g: talus_kernel::flow::G,
        x_start: Some(x_start),
        x_end: Some(x_end),
        points,
        out: None,
        summary: None,
        numerics,
    };
    let run = hump_run(&args).unwrap();
    let s = &run.summary;
    let check = |k: &'static str, v: f64| {
        assert_eq!(
            out.hex(&key(k), 0),
            bits::<T>(v),
            "{name} {k}: host {v:e}, firmware {:e}",
            if name == "f32" {
                f64::from(f32::from_bits(out.hex(&key(k), 0) as u32))
            } else {
                f64::from_bits(out.hex(&key(k), 0))
            }
        );
    };
    check("upstream_depth", s.upstream_depth);
    check("residual", s.residual);
    check("crest_depth", s.crest_depth);
    check("crest_pb", s.crest_bed_pressure_head);
    check("crest_eta", s.crest_eta);
    check("x_valid", s.x_valid);
    assert_eq!(out.uint(&key("shots"), 0), s.shots as u64, "{name} shots");
    assert_eq!(
        out.uint(&key("evaluations"), 0),
        s.evaluations,
        "{name} evaluations"
    );
    assert_eq!(
        out.uint(&key("valid"), 0),
        run.points.len() as u64,
        "{name} valid"
    );
    for (i, p) in run.points.iter().enumerate() {
        let line = out
            .lines
            .iter()
            .find(|l| l.len() == 5 && l[..3] == ["hump", name, "h"] && l[3] == i.to_string())
            .unwrap_or_else(|| panic!("{name}: no depth {i} in the firmware output"));
        let fw = u64::from_str_radix(line[4].trim_start_matches("0x"), 16).unwrap();
        assert_eq!(fw, bits::<T>(p.h), "{name} h[{i}] at x = {}", p.x);
    }
    // The RK4 shot from the converged upstream depth.
    let g = T::from_f64;
    let problem = HumpProblem::new(
        SteadyFlow::new(g(args.q), g(args.g), g(args.k), g(args.alpha)).unwrap(),
        GaussianHump::new(g(args.amplitude), g(args.sigma)).unwrap(),
        g(x_start),
        g(x_end),
    )
    .unwrap();
    let (shot, evaluations) = problem
        .shoot(
            &Rk4::new(g(rk4_step)),
            &Shooting::default(),
            g(s.upstream_depth),
        )
        .unwrap();
    assert_eq!(out.hex(&key("rk4_shot"), 0), bits::<T>(shot.x_end.to_f64()));
    assert_eq!(out.uint(&key("rk4_shot"), 1), u64::from(evaluations));
    eprintln!(
        "hump {name}: {} shots, {} evaluations, upstream depth {:.15e} m, crest pb {:.15e} m, \
         {} profile points: bit-identical to the host",
        s.shots,
        s.evaluations,
        s.upstream_depth,
        s.crest_bed_pressure_head,
        run.points.len()
    );
}

#[test]
#[ignore = "needs the QEMU demo's output in TALUS_FIRMWARE_OUTPUT (scripts/check runs it)"]
fn the_firmware_hump_is_the_host_hump_bit_for_bit() {
    let out = Output::read();
    hump_against_host::<f64>(&out);
    hump_against_host::<f32>(&out);
}

#[test]
#[ignore = "needs the QEMU demo's output in TALUS_FIRMWARE_OUTPUT (scripts/check runs it)"]
fn the_firmware_dam_break_is_the_kernel_on_the_host_and_near_the_host_in_f64() {
    let out = Output::read();
    let steps = out.uint(&["dam", "steps"], 0) as usize;
    let dt = f32::from_bits(out.hex(&["dam", "steps"], 1) as u32);
    // The kernel in f32 on x86-64, from the same module, the same steps.
    let mut g = Box::new(water::SceneGrid::blank());
    water::init(&mut g).unwrap();
    let model = water::model().unwrap();
    for _ in 0..steps {
        let r = model.step(&mut *g, dt).unwrap();
        assert_eq!(r.dt, dt, "the step was not shortened");
    }
    let v = out.values(&["dam", "volume"]);
    let vol = |k: usize| u32::from_str_radix(v[k].trim_start_matches("0x"), 16).unwrap();
    assert_eq!(vol(1), g.volume().to_bits(), "volume after the steps");
    let mut fw = Vec::new();
    for (j, row) in g.cells().iter().enumerate() {
        let line = out.values(&["dam", "h", &j.to_string()]);
        assert_eq!(line.len(), water::NX);
        for (c, s) in row.iter().zip(line) {
            let b = u32::from_str_radix(s.trim_start_matches("0x"), 16).unwrap();
            assert_eq!(b, c.h.to_bits(), "row {j}");
            fw.push(f32::from_bits(b));
        }
    }
    // The host's own solver in f64 on the scene file, the same fixed steps.
    let mut host = HostSim::from_scene(&scene("fw-water-dam")).unwrap();
    // The scene's paths are none; the grid is the module's.
    let r = run_with_steps(&mut host, 0.0, &vec![f64::from(dt); steps]).unwrap();
    assert!(r.iter().all(|r| r.dt == f64::from(dt)));
    let h0 = 2.0;
    let dh = fw
        .iter()
        .zip(host.grid.cells())
        .map(|(&a, c)| (f64::from(a) - c.h).abs())
        .fold(0.0, f64::max);
    let bound = steps as f64 * f64::from(f32::EPSILON) * h0;
    eprintln!(
        "dam break, {steps} steps of {dt} s on {} x {} cells: firmware = kernel f32 on x86-64 \
         bit for bit; against the host in f64 max |dh| {dh:.2e} m (bound N eps32 h0 = \
         {bound:.2e} m)",
        water::NX,
        water::NY
    );
    assert!(dh <= bound, "{dh:e} > {bound:e}");
}
