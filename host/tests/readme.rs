//! The README's "Run your own terrain" example, run as written: the scene file it shows, saved in
//! the repository's root, and the command it shows produce the rasters it lists, with the DEM's
//! CRS, the numbers it quotes, and the maps it shows, byte for byte.

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("the repository root")
}

/// The fenced block that follows `marker` in the README.
fn block<'a>(readme: &'a str, marker: &str) -> &'a str {
    let (_, rest) = readme.split_once(marker).expect("the marker");
    let (_, rest) = rest.split_once("```").expect("a fenced block");
    let (_, rest) = rest.split_once('\n').expect("the fence's line");
    let (body, _) = rest.split_once("```").expect("the block's end");
    body
}

/// Removes the files it names when dropped, also when the test fails.
struct Cleanup(Vec<PathBuf>);

impl Drop for Cleanup {
    fn drop(&mut self) {
        for p in &self.0 {
            let _ = std::fs::remove_file(p);
            let _ = std::fs::remove_dir_all(p);
        }
    }
}

#[test]
fn the_run_your_own_terrain_example_produces_what_the_readme_shows() {
    let readme = std::fs::read_to_string(root().join("README.md")).expect("README.md");
    let scene = block(&readme, "<!-- readme-example: my-terrain.toml -->");
    let command = block(&readme, "<!-- readme-example: command -->").trim();
    // The command as written, run by the test's own binary: `cargo run --release -p talus-host
    // -- ARGS`; the scene's file name and the output directory are made the test's own.
    let (cargo, args) = command.split_once(" -- ").expect("cargo run ... -- ARGS");
    assert_eq!(cargo, "cargo run --release -p talus-host");
    let name = format!(".readme-test-{}-my-terrain.toml", std::process::id());
    let out = std::env::temp_dir().join(format!("talus-readme-{}", std::process::id()));
    let _cleanup = Cleanup(vec![root().join(&name), out.clone()]);
    std::fs::write(root().join(&name), scene).expect("write the scene");
    let args: Vec<String> = args
        .split_whitespace()
        .map(|a| match a {
            "my-terrain.toml" => name.clone(),
            "runs/my-terrain" => out.display().to_string(),
            other => other.to_string(),
        })
        .collect();
    assert_eq!(args[0], "run");
    let status = Command::new(env!("CARGO_BIN_EXE_talus"))
        .args(&args)
        .arg("--quiet")
        .current_dir(root())
        .status()
        .expect("talus runs");
    assert!(status.success(), "{status}");

    // The rasters the README lists, GeoTIFFs because the DEM is one, each named in the README.
    for stem in [
        "peak_depth",
        "peak_speed",
        "peak_pressure",
        "peak_basal_pressure",
        "arrival_time",
        "final_depth",
        "depth_t020",
        "speed_t020",
        "depth_t060",
        "speed_t060",
    ] {
        let file = format!("{stem}.tif");
        assert!(out.join(&file).is_file(), "{file} not written");
        assert!(
            readme.contains(&format!("`{file}`")),
            "{file} not in the README"
        );
        // Each carries the DEM's GeoKeys (EPSG:31287 as ProjectedCSTypeGeoKey 3072).
        let (_, keys) = talus_host::io::geotiff::read(&out.join(&file)).expect("a GeoTIFF");
        let epsg = keys
            .directory
            .get(4..)
            .expect("keys")
            .chunks_exact(4)
            .find(|k| k[0] == 3072)
            .map(|k| k[3]);
        assert_eq!(epsg, Some(31287), "{file}");
    }
    // The numbers the README quotes.
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("summary.json")).expect("summary"))
            .expect("JSON");
    let placed = summary["release_volumes"][0].as_f64().expect("a volume");
    assert!((placed - 1e5).abs() < 1e-9 * 1e5, "{placed}");
    assert!(
        summary["volume_balance_error"]
            .as_f64()
            .expect("balance")
            .abs()
            < 1e-14
    );
    let ro = &summary["runout"];
    let quoted = [
        (ro["crown"][2].as_f64().expect("z"), "2021 m"),
        (ro["tip"][2].as_f64().expect("z"), "1074 m"),
        (ro["length_m"].as_f64().expect("L"), "1551 m"),
    ];
    for (v, text) in quoted {
        assert!(
            readme.contains(&format!("{v:.0} m")),
            "{v} (README: {text})"
        );
    }
    let alpha = ro["travel_angle_deg"].as_f64().expect("alpha");
    assert!(
        readme.contains(&format!("travel angle of {alpha:.1}°")),
        "{alpha}"
    );
    // The maps the README shows are the ones this run draws.
    for map in ["peak_depth.png", "peak_speed.png", "peak_pressure.png"] {
        let shown = root().join("docs/terrain").join(map);
        assert!(readme.contains(&format!("(docs/terrain/{map})")), "{map}");
        assert!(
            std::fs::read(out.join(map)).expect("the run's map")
                == std::fs::read(&shown).expect("the README's map"),
            "{map} differs from docs/terrain/{map}: rerun the README's example and copy its maps"
        );
    }
}
