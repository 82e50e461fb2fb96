//! `talus export-firmware`: every module it writes compiles against the kernel, in f32 and f64,
//! keeping the earth pressure coefficients per cell only for a law that varies them, and a
//! value the firmware's scalar cannot hold is refused naming its key.

use std::path::{Path, PathBuf};
use std::process::Command;
use talus_host::commands::export::{load, render};
use talus_host::scene::cases::CASES;
use talus_host::steady::numerics::ScalarKind;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// The firmware scenes and every canonical case small enough for a firmware grid, exported in
/// f32 and f64, compiled as the modules of one crate that depends on the kernel (`cargo check`,
/// offline, with the workspace's lock file): the build fails on any module that is not Rust.
#[test]
fn every_exported_module_compiles() {
    let fw = root().join("kernel/firmware/scenes");
    let mut scenes: Vec<String> = std::fs::read_dir(&fw)
        .expect("firmware scenes")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .map(|p| p.display().to_string())
        .collect();
    scenes.sort();
    assert_eq!(scenes.len(), 4, "{scenes:?}");
    scenes.extend(CASES.iter().map(|c| c.name.to_string()));
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("export-compiles");
    let src = dir.join("src");
    let _ = std::fs::remove_dir_all(&src);
    std::fs::create_dir_all(&src).expect("temporary crate");
    let mut lib = String::from("#![no_std]\n#![allow(dead_code, clippy::all)]\n");
    let mut modules = 0;
    // Boussinesq modules with one K and with the granular switch.
    let mut kinds = [0; 2];
    for arg in &scenes {
        let (scene, base) = load(arg).expect("scene");
        for scalar in [ScalarKind::F32, ScalarKind::F64] {
            let text = match render(&scene, &base, scalar) {
                Ok(t) => t,
                // Grids above 64 x 64 are refused (tested in export.rs); the firmware scenes fit.
                Err(e) if e.message.contains("4096") && !arg.ends_with(".toml") => continue,
                Err(e) => panic!("{arg} in {scalar:?}: {}", e.message),
            };
            // The dispersive part's storage keeps K per cell only for the granular switch.
            if let Some(line) = text
                .lines()
                .find(|l| l.starts_with("pub type Scratch = NhScratch"))
            {
                let varies = text.contains("pub type Earth = Granular<T>;");
                let want = if varies {
                    "pub type Scratch = NhScratch<T, NX, NY>;"
                } else {
                    "pub type Scratch = NhScratch<T, NX, NY, ()>;"
                };
                assert_eq!(line, want, "{arg} in {scalar:?}");
                kinds[usize::from(varies)] += 1;
            }
            let name = format!("m{modules}");
            std::fs::write(src.join(format!("{name}.rs")), text).expect("module");
            lib += &format!("/// {arg} in {scalar:?}\npub mod {name};\n");
            modules += 1;
        }
    }
    std::fs::write(src.join("lib.rs"), lib).expect("lib.rs");
    let kernel = root().join("kernel").canonicalize().expect("kernel");
    std::fs::write(
        dir.join("Cargo.toml"),
        format!(
            "[package]\nname = \"export-compiles\"\nversion = \"0.0.0\"\nedition = \"2024\"\n\
             publish = false\n\n[workspace]\n\n[dependencies]\n\
             talus-kernel = {{ path = {:?} }}\n",
            kernel.display().to_string()
        ),
    )
    .expect("Cargo.toml");
    std::fs::copy(root().join("Cargo.lock"), dir.join("Cargo.lock")).expect("Cargo.lock");
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out = Command::new(cargo)
        .args(["check", "--offline", "--quiet", "--lib"])
        .current_dir(&dir)
        .env("CARGO_TARGET_DIR", dir.join("target"))
        .env_remove("RUSTFLAGS")
        .output()
        .expect("cargo runs");
    assert!(
        out.status.success(),
        "{modules} exported modules do not compile:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    println!("{modules} exported modules compile");
    // 4 firmware scenes and at least lake-at-rest, in two scalars.
    assert!(modules >= 10, "{modules}");
    assert!(kinds[0] >= 2 && kinds[1] >= 2, "{kinds:?}");
}

#[test]
fn a_value_outside_the_scalar_is_refused_naming_its_key() {
    let (scene, base) = load("lake-at-rest").expect("case");
    for (key, edit) in [
        (
            "run.dt_max",
            (|s: &mut talus_host::scene::Scene| s.run.dt_max = 1e39) as fn(&mut _),
        ),
        // A nonzero value that f32 rounds to 0 (a step budget check refuses a dt_max this
        // small in any scalar, so the grid's origin carries it).
        ("grid.x0", |s| s.grid.x0 = 1e-50),
    ] {
        let mut s = scene.clone();
        edit(&mut s);
        let e = render(&s, &base, ScalarKind::F32).expect_err("refused in f32");
        assert_eq!(e.code, 2);
        assert!(
            e.message.contains(key) && e.message.contains("f32") && e.message.contains("e38"),
            "{}",
            e.message
        );
        // The same scene in f64 is written.
        let text = render(&s, &base, ScalarKind::F64).expect("f64 holds it");
        assert!(!text.contains("inf") && !text.contains("NaN"));
    }
}
