//! `talus sweep PLAN --out DIR` on the binary, against truths known by construction: a bad plan
//! exits with status 2 naming its key before anything runs; Ritter's dam break with its
//! reservoir depth varied over a list, where a reservoir cell the rarefaction has not reached
//! keeps its initial depth (so exactly k of n members exceed a threshold there, p = k/n, and its
//! quantiles are those of the listed depths) and a cell beyond the front stays dry; a member out
//! of range is recorded and the others go on; the same plan gives the same bytes, twice and on
//! one thread; the rasters carry a GeoTIFF DEM's GeoKeys.
//!
//! Every test works in its own directory under the system's temporary directory, removed when
//! the test ends.

use std::collections::BTreeMap;
use std::path::Path;
use talus_host::io::geotiff;
use talus_host::io::raster::Raster;

mod common;
use common::{Scratch, talus};

/// The Ritter scene of `talus case ritter-dam-break` as base.toml: 1 m of water over
/// x in [0, 10] m of a 20 m channel of 400 cells, for 1 s.
fn ritter_base(s: &Scratch) {
    let r = talus(s.path(), &["case", "ritter-dam-break"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    s.write("base.toml", &r.stdout);
}

/// Every file of a directory by name, with its bytes.
fn files(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir)
        .expect("list")
        .map(|e| {
            let e = e.expect("entry");
            (
                e.file_name().to_string_lossy().into_owned(),
                std::fs::read(e.path()).expect("read"),
            )
        })
        .collect()
}

fn csv_rows(path: &Path) -> Vec<BTreeMap<String, String>> {
    let mut r = csv::Reader::from_path(path).expect("members.csv");
    let header: Vec<String> = r
        .headers()
        .expect("header")
        .iter()
        .map(String::from)
        .collect();
    r.records()
        .map(|rec| {
            let rec = rec.expect("row");
            header
                .iter()
                .cloned()
                .zip(rec.iter().map(String::from))
                .collect()
        })
        .collect()
}

#[test]
fn bad_plans_exit_2_with_one_line_naming_the_key_and_write_nothing() {
    let s = Scratch::new("bad");
    ritter_base(&s);
    let vary = "[[vary]]\nkey = \"release.0.depth\"\nvalues = [0.5, 1.0]\n";
    let cases: [(&str, String, &[&str]); 8] = [
        ("unknown key", format!("base = \"base.toml\"\nmembrs = 4\n{vary}"), &["membrs"]),
        (
            "bad range",
            "base = \"base.toml\"\nmembers = 4\n[[vary]]\nkey = \"release.0.depth\"\nrange = [1.0, 0.5]\n".into(),
            &["range", "release.0.depth", "[1, 0.5]", "lo < hi"],
        ),
        (
            "unknown scene key",
            "base = \"base.toml\"\n[[vary]]\nkey = \"release.0.dpth\"\nvalues = [1.0]\n".into(),
            &["release.0.dpth", "dpth"],
        ),
        (
            "no such release",
            "base = \"base.toml\"\n[[vary]]\nkey = \"release.3.depth\"\nvalues = [1.0]\n".into(),
            &["release.3.depth", "no release.3"],
        ),
        (
            "no such base",
            format!("base = \"missing.toml\"\n{vary}"),
            &["base", "missing.toml", "a scene file"],
        ),
        (
            "wrong type",
            "base = \"base.toml\"\n[[vary]]\nkey = \"release.0.depth\"\nvalues = [\"deep\"]\n".into(),
            &["release.0.depth", "\"deep\""],
        ),
        (
            "normal without sd",
            "base = \"base.toml\"\nmembers = 3\n[[vary]]\nkey = \"release.0.depth\"\nrange = [0.5, 1.0]\ndistribution = \"normal\"\nmean = 0.7\n".into(),
            &["sd", "release.0.depth", "> 0"],
        ),
        (
            "bad threshold",
            format!("base = \"base.toml\"\n{vary}[maps]\ndepth = [1.0, 0.5]\n"),
            &["maps.depth", "0.5", "increasing"],
        ),
    ];
    for (what, plan, words) in cases {
        s.write("plan.toml", &plan);
        let r = talus(s.path(), &["sweep", "plan.toml", "--out", "out", "--quiet"]);
        assert_eq!(r.code, 2, "{what}: {}", r.stderr);
        assert_eq!(r.stderr.trim().lines().count(), 1, "{what}: {}", r.stderr);
        for w in words {
            assert!(r.stderr.contains(w), "{what}: {w:?} not in {}", r.stderr);
        }
        assert!(!s.path().join("out").exists(), "{what}: nothing written");
    }
}

/// Five reservoir depths and one out of range. At x = 2 m the rarefaction (head at
/// x = 10 − √(g h0) t, 6.9 m for h0 = 1 m at t = 1 s) has not arrived: the peak depth is h0, so
/// exactly 3 of the 5 successful members exceed 0.5 m there, and the quantiles are those of
/// {0.2, 0.4, 0.6, 0.8, 1.0}. At x = 19.9 m, beyond every front (at most 10 + 2 √(g h0) t =
/// 16.3 m), every peak is 0.
#[test]
fn probabilities_and_quantiles_are_those_known_by_construction() {
    let s = Scratch::new("known");
    ritter_base(&s);
    s.write(
        "plan.toml",
        "base = \"base.toml\"\n[[vary]]\nkey = \"release.0.depth\"\n\
         values = [0.2, 0.4, 0.6, 0.8, 1.0, -1.0]\n\
         [maps]\ndepth = [0.1, 0.5]\nspeed = [1.0]\npressure = [1.0]\nquantiles = [0.0, 0.5, 0.9, 1.0]\n",
    );
    let r = talus(s.path(), &["sweep", "plan.toml", "--out", "out", "--quiet"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let out = s.path().join("out");
    let read = |stem: &str| {
        Raster::read(&out.join(format!("{stem}.asc")))
            .expect(stem)
            .data
    };
    let (reservoir, beyond) = (40, 398); // cell centres at x = 2.025 m and 19.925 m
    let p = read("p_depth_gt_0.5");
    assert_eq!(p[reservoir], 3.0 / 5.0);
    assert_eq!(p[beyond], 0.0);
    assert_eq!(read("p_depth_gt_0.1")[reservoir], 1.0);
    let q = |quantile: &str| read(&format!("q_depth_{quantile}"))[reservoir];
    assert_eq!(q("0"), 0.2);
    assert_eq!(q("1"), 1.0);
    assert!((q("0.5") - 0.6).abs() < 1e-15, "{}", q("0.5"));
    // Linear between order statistics: h = 4 × 0.9 = 3.6, 0.8 + 0.6 × (1.0 − 0.8).
    assert!((q("0.9") - 0.92).abs() < 1e-12, "{}", q("0.9"));
    assert_eq!(read("q_depth_0.9")[beyond], 0.0);
    for png in [
        "p_depth_gt_0.5.png",
        "p_speed_gt_1.png",
        "p_pressure_gt_1.png",
    ] {
        assert!(out.join(png).is_file(), "{png}");
    }
    // Every member once, in id order; the one out of range is recorded with its message.
    let rows = csv_rows(&out.join("members.csv"));
    let ids: Vec<&str> = rows.iter().map(|r| r["id"].as_str()).collect();
    assert_eq!(ids, ["m0000", "m0001", "m0002", "m0003", "m0004", "m0005"]);
    for (row, h0) in rows.iter().zip([0.2, 0.4, 0.6, 0.8, 1.0]) {
        assert_eq!(row["release.0.depth"].parse::<f64>().expect("depth"), h0);
        assert_eq!(row["status"], "ok", "{row:?}");
        // h0 over 10 m of a channel 0.05 m wide; the reservoir's depth is the run's peak.
        let volume: f64 = row["volume_m3"].parse().expect("volume");
        assert!((volume - h0 * 10.0 * 0.05).abs() < 1e-12, "{volume}");
        let peak: f64 = row["peak_depth_m"].parse().expect("peak");
        assert!((peak - h0).abs() < 1e-9, "{peak}");
    }
    let bad = &rows[5];
    assert_eq!(
        (bad["status"].as_str(), bad["release.0.depth"].as_str()),
        ("failed", "-1.0")
    );
    assert!(
        bad["error"].contains("depth") && bad["error"].contains("-1"),
        "{}",
        bad["error"]
    );
    let json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("sweep.json")).expect("sweep.json"))
            .expect("JSON");
    assert_eq!(
        (json["members"].as_u64(), json["failed"].as_u64()),
        (Some(6), Some(1))
    );
    assert_eq!(json["failures"][0]["id"], "m0005");
    let plan_text = std::fs::read_to_string(s.path().join("plan.toml")).expect("plan");
    assert_eq!(json["plan"]["text"], plan_text.as_str());
    assert_eq!(json["talus_version"], env!("CARGO_PKG_VERSION"));
}

#[test]
fn the_same_plan_gives_the_same_bytes_twice_and_on_one_thread() {
    let s = Scratch::new("same");
    ritter_base(&s);
    s.write(
        "plan.toml",
        "base = \"base.toml\"\nmembers = 5\nseed = 11\n[set]\nrun.t_end = 0.5\n\
         [[vary]]\nkey = \"release.0.depth\"\nrange = [0.3, 1.0]\ndistribution = \"normal\"\n\
         mean = 0.6\nsd = 0.2\n[[vary]]\nkey = \"numerics.cfl\"\nrange = [0.3, 0.45]\n\
         [[vary]]\nkey = \"numerics.reconstruction\"\nchoice = [\"minmod\", \"van-leer\"]\n\
         [[vary]]\nkey = \"numerics.nh_sweeps\"\nrange = [1.0, 8.0]\n",
    );
    for (dir, threads) in [("a", None), ("b", None), ("c", Some("1"))] {
        let mut args = vec!["sweep", "plan.toml", "--out", dir, "--quiet"];
        if let Some(n) = threads {
            args.extend(["--threads", n]);
        }
        let r = talus(s.path(), &args);
        assert_eq!(r.code, 0, "{}", r.stderr);
    }
    // A Sobol design of the same keys, twice.
    let sobol = std::fs::read_to_string(s.path().join("plan.toml"))
        .expect("plan")
        .replace("seed = 11\n", "seed = 11\ndesign = \"sobol\"\n");
    s.write("sobol.toml", &sobol);
    for dir in ["s1", "s2"] {
        let r = talus(s.path(), &["sweep", "sobol.toml", "--out", dir, "--quiet"]);
        assert_eq!(r.code, 0, "{}", r.stderr);
    }
    assert_eq!(
        files(&s.path().join("s1")),
        files(&s.path().join("s2")),
        "sobol twice"
    );
    let a = files(&s.path().join("a"));
    assert!(a.contains_key("p_depth_gt_0.5.asc") && a.contains_key("q_speed_0.9.asc"));
    assert_eq!(a, files(&s.path().join("b")), "the same plan twice");
    assert_eq!(a, files(&s.path().join("c")), "--threads 1");
    // Sampled values within their ranges, each member once.
    let rows = csv_rows(&s.path().join("a").join("members.csv"));
    assert_eq!(rows.len(), 5);
    for r in &rows {
        let d: f64 = r["release.0.depth"].parse().expect("depth");
        let c: f64 = r["numerics.cfl"].parse().expect("cfl");
        assert!(
            (0.3..=1.0).contains(&d) && (0.3..=0.45).contains(&c),
            "{r:?}"
        );
        assert!(["minmod", "van-leer"].contains(&r["numerics.reconstruction"].as_str()));
        // A count sampled from a range is rounded to an integer the scene accepts.
        let sweeps: u32 = r["numerics.nh_sweeps"].parse().expect("an integer");
        assert!((1..=8).contains(&sweeps), "{sweeps}");
        assert_eq!(r["status"], "ok", "{r:?}");
    }
}

#[test]
fn the_rasters_carry_the_geotiff_dems_geokeys() {
    let s = Scratch::new("crs");
    let dem = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/avaframe_avaKot_dem/avaKot.tif");
    s.write(
        "base.toml",
        &format!(
            "name = \"kot-tif\"\n[terrain]\nkind = \"dem\"\npath = {:?}\n\
             bbox = [177700.0, 376500.0, 178000.0, 376800.0]\ncellsize = 20.0\nnodata = \"wall\"\n\
             [material]\nkind = \"voellmy\"\nmu = 0.25\nxi = 1500.0\n\
             [[release]]\nshape = \"box\"\nx_min = 177764.3\nx_max = 177906.8\n\
             y_min = 376563.9\ny_max = 376716.4\ndepth = 1.0\n\
             [boundaries]\nwest = \"open\"\neast = \"open\"\nsouth = \"open\"\nnorth = \"open\"\n\
             [run]\nt_end = 3.0\n",
            dem.display().to_string()
        ),
    );
    s.write(
        "plan.toml",
        "base = \"base.toml\"\n[[vary]]\nkey = \"material.mu\"\nvalues = [0.2, 0.3]\n",
    );
    let r = talus(s.path(), &["sweep", "plan.toml", "--out", "out", "--quiet"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let keys = geotiff::read_keys(&dem).expect("the DEM's keys");
    assert!(!keys.directory.is_empty());
    for stem in ["p_depth_gt_0.5", "q_depth_0.9", "p_pressure_gt_3"] {
        let (raster, k) =
            geotiff::read(&s.path().join("out").join(format!("{stem}.tif"))).expect(stem);
        assert_eq!(k, keys, "{stem}");
        assert_eq!((raster.georef.cellsize, raster.georef.dy), (20.0, 20.0));
    }
    // The release cells are deeper than 0.5 m in both members.
    let (p, _) = geotiff::read(&s.path().join("out/p_depth_gt_0.5.tif")).expect("p");
    assert!(p.data.contains(&1.0));
    assert!(
        p.data
            .iter()
            .all(|&v| v.is_nan() || (0.0..=1.0).contains(&v))
    );
}

#[test]
fn the_example_is_the_shipped_plan_and_is_valid() {
    let s = Scratch::new("example");
    let r = talus(s.path(), &["sweep", "--example"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let shipped = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/sweeps/avakot-sweep.toml");
    assert_eq!(
        r.stdout,
        std::fs::read_to_string(&shipped).expect("shipped")
    );
    let plan = talus_host::sweep::plan::Plan::read(&shipped).expect("a valid plan");
    let ids: Vec<String> = plan.members.iter().map(|m| m.id.clone()).collect();
    assert_eq!(ids, (0..16).map(|i| format!("m{i:04}")).collect::<Vec<_>>());
    assert_eq!(
        plan.members,
        talus_host::sweep::plan::Plan::read(&shipped)
            .expect("again")
            .members
    );
}

#[test]
fn a_member_off_the_base_grid_fails_alone_and_a_sweep_of_failures_exits_3() {
    let s = Scratch::new("grid");
    ritter_base(&s);
    // 800 cells of 5 cm: a 40 m channel, not the base scene's grid.
    s.write(
        "plan.toml",
        "base = \"base.toml\"\n[[vary]]\nkey = \"grid.nx\"\nvalues = [400, 800]\n",
    );
    let r = talus(s.path(), &["sweep", "plan.toml", "--out", "out", "--quiet"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let rows = csv_rows(&s.path().join("out/members.csv"));
    assert_eq!(
        (rows[0]["status"].as_str(), rows[1]["status"].as_str()),
        ("ok", "failed")
    );
    assert!(rows[1]["error"].contains("800 x 1"), "{}", rows[1]["error"]);
    // Every member out of range: the files are written, and the status says no solution.
    s.write(
        "plan.toml",
        "base = \"base.toml\"\n[[vary]]\nkey = \"release.0.depth\"\nvalues = [-1.0, -2.0]\n",
    );
    let r = talus(
        s.path(),
        &["sweep", "plan.toml", "--out", "none", "--quiet"],
    );
    assert_eq!(r.code, 3, "{}", r.stderr);
    assert!(r.stderr.contains("every member"), "{}", r.stderr);
    let rows = csv_rows(&s.path().join("none/members.csv"));
    assert!(rows.iter().all(|r| r["status"] == "failed"), "{rows:?}");
}
