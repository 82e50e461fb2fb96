//! Fuzzing of what a user hands the command line: scene text, DEM text (ESRI ASCII) and
//! readings CSV streams, each a valid file mutated line by line (a value replaced by NaN, an
//! infinity, a huge or tiny number, a huge count, a string, a table, control characters; a line
//! deleted or repeated; characters replaced by random bytes).
//!
//! What must hold, from the promise of issue 15: nothing panics (proptest catches a panic and
//! shrinks it); a refusal is a bad input (exit status 2) or no solution (3) on one line without
//! a control character; an accepted scene builds a grid of at most `MAX_CELLS` cells within the
//! memory limit given (64 MiB here, so no case allocates more); an accepted raster has
//! ncols × nrows values, finite or NaN (NODATA), at a finite georeference. A fixed number of
//! cases with a fixed seed, so CI runs the same few seconds every time.

use crate::{R, config};
use proptest::prelude::*;
use proptest::sample::select;
use talus_host::commands::replay::parse_readings;
use talus_host::failure::Failure;
use talus_host::io::input::MAX_CELLS;
use talus_host::io::raster::Raster;
use talus_host::scene::Scene;

/// A scene that builds: 20 cells of water, a box release, an inflow, a probe.
const SCENE: &str = "name = \"fuzz\"
[grid]
nx = 20
ny = 2
dx = 0.1
x0 = 0.0
[terrain]
kind = \"plane\"
slope_x_deg = 5.0
[material]
kind = \"granular\"
phi_int_deg = 34.0
phi_bed_deg = 28.0
[[release]]
shape = \"box\"
x_min = 0.0
x_max = 1.0
depth = 0.5
[boundaries]
west = { inflow = [[0.0, 0.1, 0.1], [1.0, 0.2, 0.1]] }
east = \"open\"
[numerics]
cfl = 0.45
[run]
t_end = 0.5
dt_max = 0.01
probe_interval = 0.1
[[probe]]
name = \"p\"
x = 1.0
y = 0.1
";

/// A DEM that parses: 3 x 2 cells with one NODATA.
const DEM: &str = "ncols 3
nrows 2
xllcorner 100.0
yllcorner 200.0
cellsize 5.0
NODATA_value -9999
1 2 3
4 -9999 6
";

/// Readings that parse.
const READINGS: &str = "t,depth,velocity
0,0.1,
10,0.2,0.5
20,0.3,1.0
";

/// Values that break things.
const NASTY: [&str; 20] = [
    "nan",
    "inf",
    "-inf",
    "1e308",
    "-1e308",
    "1e-300",
    "0",
    "-0.0",
    "4294967296",
    "18446744073709551616",
    "1e20",
    "-1",
    "\"x\"",
    "[1, 2]",
    "{ a = 1 }",
    "\u{1b}[31m",
    "\u{b}",
    "",
    "100000",
    "3000000000",
];

/// One mutation of a line-structured text.
#[derive(Debug, Clone)]
enum Mutation {
    /// The value after the line's separator (`=`, a space or a comma) replaced.
    Value(usize, &'static str),
    /// The line deleted.
    Delete(usize),
    /// The line written twice.
    Repeat(usize),
    /// The character at a position replaced by a byte (as a char).
    Byte(usize, u8),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        4 => (0..64usize, select(NASTY.to_vec())).prop_map(|(l, v)| Mutation::Value(l, v)),
        1 => (0..64usize).prop_map(Mutation::Delete),
        1 => (0..64usize).prop_map(Mutation::Repeat),
        1 => (0..4096usize, any::<u8>()).prop_map(|(p, b)| Mutation::Byte(p, b)),
    ]
}

/// `text` with the mutations applied in order; `sep` separates a line's key from its value.
fn mutate(text: &str, mutations: &[Mutation], sep: char) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    for m in mutations {
        let n = lines.len().max(1);
        match *m {
            Mutation::Value(l, v) => {
                if let Some(line) = lines.get_mut(l % n) {
                    *line = match line.find(sep) {
                        Some(k) => format!("{}{sep}{v}", &line[..k]),
                        None => v.to_string(),
                    };
                }
            }
            Mutation::Delete(l) => {
                if !lines.is_empty() {
                    lines.remove(l % n);
                }
            }
            Mutation::Repeat(l) => {
                if let Some(line) = lines.get(l % n).cloned() {
                    lines.insert(l % n, line);
                }
            }
            Mutation::Byte(p, b) => {
                let joined = lines.join("\n");
                let mut chars: Vec<char> = joined.chars().collect();
                if !chars.is_empty() {
                    let k = p % chars.len();
                    chars[k] = char::from(b);
                }
                lines = chars
                    .into_iter()
                    .collect::<String>()
                    .lines()
                    .map(str::to_string)
                    .collect();
            }
        }
    }
    lines.join("\n") + "\n"
}

/// A refusal as the command line prints it: status 2 or 3, one line, no control character.
fn clean(e: &Failure) -> R {
    prop_assert!(
        e.code == 2 || e.code == 3,
        "status {}: {}",
        e.code,
        e.message
    );
    prop_assert!(
        !e.message.chars().any(char::is_control),
        "a control character in {:?}",
        e.message
    );
    Ok(())
}

proptest! {
    #![proptest_config(config(400))]

    #[test]
    fn mutated_scenes_build_or_are_refused_cleanly(ms in prop::collection::vec(mutation(), 1..4)) {
        let text = mutate(SCENE, &ms, '=');
        let base = std::env::temp_dir();
        match Scene::from_toml(&text, "fuzz.toml") {
            Err(e) => clean(&e)?,
            Ok(scene) => match scene.build_within(&base, 64 << 20) {
                Err(e) => clean(&e)?,
                Ok(built) => {
                    let (nx, ny) = built.grid.size();
                    prop_assert!(nx * ny <= MAX_CELLS);
                    prop_assert!(built.georef.xll.is_finite() && built.georef.yll.is_finite());
                    prop_assert!(built.grid.cells().iter().all(|c| c.h.is_finite() && c.h >= 0.0));
                }
            },
        }
    }

    #[test]
    fn mutated_dems_parse_or_are_refused_cleanly(ms in prop::collection::vec(mutation(), 1..4)) {
        let text = mutate(DEM, &ms, ' ');
        match Raster::parse(&text, "fuzz.asc") {
            Err(e) => clean(&e)?,
            Ok(r) => {
                prop_assert_eq!(r.data.len(), r.ncols * r.nrows);
                prop_assert!(r.ncols * r.nrows <= MAX_CELLS);
                let g = r.georef;
                prop_assert!(g.xll.is_finite() && g.yll.is_finite());
                prop_assert!(g.cellsize.is_finite() && g.cellsize > 0.0 && g.dy > 0.0);
                prop_assert!(r.data.iter().all(|v| v.is_finite() || v.is_nan()));
            }
        }
    }

    #[test]
    fn mutated_readings_parse_or_are_refused_cleanly(ms in prop::collection::vec(mutation(), 1..4)) {
        let text = mutate(READINGS, &ms, ',');
        match parse_readings(&text, "fuzz.csv") {
            Err(e) => clean(&e)?,
            Ok(rows) => prop_assert!(rows.len() <= text.lines().count()),
        }
    }
}

/// The unmutated texts are valid, so that the mutations explore the neighbourhood of inputs
/// that are accepted.
#[test]
fn the_base_texts_are_accepted() {
    let scene = Scene::from_toml(SCENE, "fuzz.toml").expect("the scene parses");
    let built = scene
        .build_within(&std::env::temp_dir(), 64 << 20)
        .expect("the scene builds");
    assert_eq!(built.grid.size(), (20, 2));
    let r = Raster::parse(DEM, "fuzz.asc").expect("the DEM parses");
    assert_eq!((r.ncols, r.nrows), (3, 2));
    assert_eq!(r.data.iter().filter(|v| v.is_nan()).count(), 1);
    assert_eq!(
        parse_readings(READINGS, "fuzz.csv")
            .expect("readings")
            .len(),
        3
    );
}
