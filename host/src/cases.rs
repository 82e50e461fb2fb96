//! The canonical scenes: one per test of the unsteady solver, printed by `talus case NAME`.
//!
//! Each is a complete scene file with every key commented; `talus case NAME > s.toml && talus
//! run s.toml --out DIR` runs it. The comparison tests load the same text (with [`scene`]), so the
//! cases and the tests cannot drift apart.

use crate::scene::Scene;

/// A canonical case: name, one-line description, scene text.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Case {
    /// Name (lower case, digits, `-`).
    pub name: &'static str,
    /// What it shows, in one line.
    pub description: &'static str,
    /// The scene, TOML with comments.
    pub toml: &'static str,
}

/// Every canonical case, in the order `talus case --list` prints them.
pub const CASES: &[Case] = &[
    Case {
        name: "lake-at-rest",
        description: "still water over bumpy terrain with islands: must stay at rest (well-balancing, wet/dry margins)",
        toml: LAKE_AT_REST,
    },
    Case {
        name: "ritter-dam-break",
        description: "dam break of 1 m of water onto a dry bed, against Ritter's (1892) solution",
        toml: RITTER,
    },
    Case {
        name: "granular-incline",
        description: "granular dam break on a 30 degree incline with Coulomb friction, against Mangeney et al. (2000)",
        toml: GRANULAR_INCLINE,
    },
    Case {
        name: "granular-stop",
        description: "granular mass released on a 35 degree slope: runs out, stops on the flat floor, stays stopped",
        toml: GRANULAR_STOP,
    },
    Case {
        name: "cylinder-collapse",
        description: "collapse of a granular cylinder on a flat bed: the deposit keeps its radial symmetry",
        toml: CYLINDER,
    },
];

/// The case called `name`.
pub fn case(name: &str) -> Option<&'static Case> {
    CASES.iter().find(|c| c.name == name)
}

/// The scene of the case called `name`, parsed.
pub fn scene(name: &str) -> Option<Scene> {
    case(name).and_then(|c| Scene::from_toml(c.toml, c.name).ok())
}

const LAKE_AT_REST: &str = r#"# Lake at rest: still water at level 0.5 m over a bed with three Gaussian bumps, two of which
# rise above the surface as islands. The exact solution is the initial state for all time: the
# velocity must stay zero (to round-off) everywhere, also on the wet/dry margins of the islands.
name = "lake-at-rest"  # the scene's name
description = "still water over bumpy terrain with islands: must stay at rest" # what it shows, in one line

[grid]
nx = 60                # cells along x
ny = 40                # cells along y
dx = 0.1               # cell size along x (m); dy defaults to dx
x0 = 0.0               # lower-left corner (m)
y0 = 0.0               # y of the lower-left corner (m)

[terrain]
kind = "bumps"         # a base plane plus Gaussian bumps z = height exp(-r^2 / (2 radius^2))
elevation = 0.0        # base plane at x = y = 0 (m)
slope_x_deg = 1.0      # base plane falls 1 degree towards +x, so the lake has a sloping shore too
bumps = [              # Gaussian bumps: centre (m), height (m), radius (m)
  { x = 2.0, y = 2.0, height = 0.8, radius = 0.4 },   # an island (top at 0.8 m > 0.5 m)
  { x = 4.3, y = 1.2, height = 0.6, radius = 0.3 },   # an island
  { x = 4.5, y = 3.0, height = 0.3, radius = 0.3 },   # a submerged bump
]

[material]
kind = "water"         # K = 1, no bed friction
g = 9.81               # gravity (m/s^2)

[[release]]
shape = "lake"         # h = max(0, level - z_b)
level = 0.5            # still-water level (m)

[boundaries]           # "wall", "open", or { inflow = [[t, q, h], ...] }
west = "wall"          # x = x0: "wall", "open" or { inflow = [[t, q, h], ...] }
east = "wall"          # x = x0 + nx dx
south = "wall"         # y = y0
north = "wall"         # y = y0 + ny dy

[numerics]
flux = "hllc"          # "hll" or "hllc"
reconstruction = "minmod" # "first-order", "minmod", "van-leer" or "superbee"
cfl = 0.45             # Courant number, <= 0.5
h_dry = 1e-10          # depth below which a cell is dry (m)

[run]
t_end = 5.0            # end time (s)
probe_interval = 0.5   # probes recorded every 0.5 s
dt_max = 1.0           # largest time step (s)

[[probe]]
name = "shore"         # on the margin of the first island
x = 2.55               # (m)
y = 2.05               # (m)

[[probe]]
name = "open-water"    # name in probes.csv
x = 1.0                # (m)
y = 3.5                # (m)
"#;

const RITTER: &str = r#"# Ritter's dam break: 1 m of water at rest for x < 10 m, a dry bed beyond, the dam removed at
# t = 0. Exact solution (Ritter 1892), c0 = (g h0)^(1/2), xi = (x - 10)/t:
#   h = h0 for xi <= -c0;  h = (2 c0 - xi)^2 / (9 g) for -c0 <= xi <= 2 c0;  h = 0 beyond.
# A 1-D case: a grid one cell wide with walls north and south.
name = "ritter-dam-break" # the scene's name
description = "dam break of 1 m of water onto a dry bed, against Ritter's solution" # what it shows, in one line

[grid]
nx = 400               # 20 m in cells of 5 cm
ny = 1                 # one cell wide: 1-D
dx = 0.05              # (m)

[terrain]
kind = "flat"          # "flat", "plane", "slope-to-flat", "bumps" or "dem"
elevation = 0.0        # bed elevation at x = y = 0 (m)

[material]
kind = "water"         # "water", "granular", "coulomb" or "constant-k"
g = 9.81               # gravity (m/s^2)

[[release]]
shape = "box"          # depth over [x_min, x_max] (all y)
x_min = 0.0            # (m)
x_max = 10.0           # (m)
depth = 1.0            # h0 (m)

[boundaries]
west = "open"          # the reservoir's far end: transmissive (the rarefaction does not reach it by t_end)
east = "open"          # x = x0 + nx dx
south = "wall"         # y = y0
north = "wall"         # y = y0 + ny dy

[numerics]
flux = "hllc"          # "hll" or "hllc"
reconstruction = "van-leer" # "first-order", "minmod", "van-leer" or "superbee"
cfl = 0.45             # Courant number, <= 0.5
h_dry = 1e-10          # depth below which a cell is dry (m)

[run]
t_end = 1.0            # (s); the front is then at 10 + 2 c0 t = 16.26 m
probe_interval = 0.05  # probes are recorded every this many seconds

[[probe]]
name = "dam"           # name in probes.csv
x = 10.0               # (m)
y = 0.025              # (m)

[[probe]]
name = "downstream"    # name in probes.csv
x = 14.0               # (m)
y = 0.025              # (m)
"#;

const GRANULAR_INCLINE: &str = r#"# Granular dam break on an incline (Mangeney, Heinrich & Roche 2000), in the Cartesian form of
# eqs. (40)-(43): z_b = -x tan(theta), K = 1, Coulomb friction tan(delta) on the basal normal
# stress rho g h. The mass accelerates as a whole at a = g (tan(theta) - tan(delta)), and in the
# frame moving with it the dam break is Ritter's: with c0 = (g h0)^(1/2), x_d = 20 m and
# xi = (x - x_d - a t^2 / 2) / t,
#   h = (2 c0 - xi)^2 / (9 g),  u = 2 (xi + c0) / 3 + a t   for -c0 <= xi <= 2 c0,
# the front at x_d + 2 c0 t + a t^2 / 2. It holds until the rarefaction from the back of the
# 20 m reservoir reaches the one from the dam, t = 20 / (2 c0) = 3.2 s.
name = "granular-incline" # the scene's name
description = "granular dam break on a 30 degree incline with Coulomb friction, against Mangeney et al. (2000)" # what it shows, in one line

[grid]
nx = 1000              # 100 m in cells of 10 cm
ny = 1                 # cells along y (1: a 1-D case)
dx = 0.1               # cell size along x (m); dy defaults to dx
x0 = -10.0             # the domain runs from x = -10 m to 90 m

[terrain]
kind = "plane"         # "flat", "plane", "slope-to-flat", "bumps" or "dem"
elevation = 0.0        # bed elevation at x = y = 0 (m)
slope_x_deg = 30.0     # theta: the bed falls towards +x
slope_y_deg = 0.0      # slope along y (degrees, falling towards +y)

[material]
kind = "coulomb"       # fixed K with Coulomb friction
k = 1.0                # isotropic stresses, as in Mangeney et al. (2000)
phi_bed_deg = 20.0     # delta: a = 9.81 (tan 30 - tan 20) = 2.08 m/s^2
g = 9.81               # gravity (m/s^2)

[[release]]
shape = "box"          # "box", "cylinder", "lake" or "raster"
x_min = 0.0            # (m)
x_max = 20.0           # the dam at x_d = 20 m
depth = 1.0            # h0 (m)

[boundaries]
west = "open"          # x = x0: "wall", "open" or { inflow = [[t, q, h], ...] }
east = "open"          # x = x0 + nx dx
south = "wall"         # y = y0
north = "wall"         # y = y0 + ny dy

[numerics]
flux = "hllc"          # "hll" or "hllc"
reconstruction = "minmod" # "first-order", "minmod", "van-leer" or "superbee"
cfl = 0.45             # Courant number, <= 0.5
h_dry = 1e-10          # depth below which a cell is dry (m)

[run]
t_end = 2.5            # (s): front at 20 + 2 c0 t + a t^2/2 = 42.2 m
probe_interval = 0.1   # probes are recorded every this many seconds

[[probe]]
name = "dam"           # name in probes.csv
x = 20.0               # (m)
y = 0.05               # (m)
"#;

const GRANULAR_STOP: &str = r#"# A granular mass released from rest on a 35 degree slope, which runs out onto a horizontal
# floor at x = 10 m. phi_bed = 28 degrees: the slope is steeper (the mass slides), the floor
# flatter (friction decelerates it at g tan(28) = 5.2 m/s^2 and stops it). After it stops it
# must stay exactly at rest, and the walls keep its volume exactly.
name = "granular-stop" # the scene's name
description = "granular mass released on a 35 degree slope: runs out, stops on the flat floor, stays stopped" # what it shows, in one line

[grid]
nx = 600               # 30 m in cells of 5 cm
ny = 1                 # cells along y (1: a 1-D case)
dx = 0.05              # cell size along x (m); dy defaults to dx

[terrain]
kind = "slope-to-flat" # "flat", "plane", "slope-to-flat", "bumps" or "dem"
slope_deg = 35.0       # the slope, falling towards +x
x_break = 10.0         # where it meets the floor at elevation 0 (m)

[material]
kind = "granular"      # K active/passive from eq. (41), Coulomb friction with phi_bed
phi_int_deg = 34.0     # internal friction angle (degrees)
phi_bed_deg = 28.0     # bed friction angle (degrees), <= phi_int
g = 9.81               # gravity (m/s^2)

[[release]]
shape = "box"          # "box", "cylinder", "lake" or "raster"
x_min = 2.0            # (m)
x_max = 4.0            # (m)
depth = 0.5            # (m)

[boundaries]
west = "wall"          # x = x0: "wall", "open" or { inflow = [[t, q, h], ...] }
east = "wall"          # x = x0 + nx dx
south = "wall"         # y = y0
north = "wall"         # y = y0 + ny dy

[numerics]
flux = "hllc"          # "hll" or "hllc"
reconstruction = "minmod" # "first-order", "minmod", "van-leer" or "superbee"
cfl = 0.45             # Courant number, <= 0.5
h_dry = 1e-10          # depth below which a cell is dry (m)

[run]
t_end = 10.0           # end time (s)
probe_interval = 0.1   # probes are recorded every this many seconds
dt_max = 0.01          # largest time step (s)

[[probe]]
name = "toe"           # where the slope meets the floor
x = 10.0               # (m)
y = 0.025              # (m)
"#;

const CYLINDER: &str = r#"# Collapse of a granular cylinder (radius 1 m, height 1 m) on a flat bed. The problem is
# radially symmetric; on the Cartesian grid the solution must stay symmetric about x = 4.5 m,
# y = 4.5 m and the diagonals, and come to rest as a deposit (radius about 3.2 m, inside the
# 9 m box).
name = "cylinder-collapse" # the scene's name
description = "collapse of a granular cylinder on a flat bed: the deposit keeps its radial symmetry" # what it shows, in one line

[grid]
nx = 120               # 9 m x 9 m in cells of 7.5 cm
ny = 120               # cells along y (1: a 1-D case)
dx = 0.075             # cell size along x (m); dy defaults to dx

[terrain]
kind = "flat"          # "flat", "plane", "slope-to-flat", "bumps" or "dem"
elevation = 0.0        # bed elevation at x = y = 0 (m)

[material]
kind = "granular"      # "water", "granular", "coulomb" or "constant-k"
phi_int_deg = 30.0     # internal friction angle (degrees)
phi_bed_deg = 22.0     # bed friction angle (degrees), <= phi_int
g = 9.81               # gravity (m/s^2)

[[release]]
shape = "cylinder"     # "box", "cylinder", "lake" or "raster"
x = 4.5               # centre (m)
y = 4.5               # centre y (m)
radius = 1.0           # (m)
depth = 1.0            # (m)

[boundaries]
west = "wall"          # x = x0: "wall", "open" or { inflow = [[t, q, h], ...] }
east = "wall"          # x = x0 + nx dx
south = "wall"         # y = y0
north = "wall"         # y = y0 + ny dy

[numerics]
flux = "hllc"          # "hll" or "hllc"
reconstruction = "minmod" # "first-order", "minmod", "van-leer" or "superbee"
cfl = 0.45             # Courant number, <= 0.5
h_dry = 1e-10          # depth below which a cell is dry (m)

[run]
t_end = 2.0            # end time (s)
probe_interval = 0.1   # probes are recorded every this many seconds
dt_max = 0.01          # largest time step (s)

[[probe]]
name = "centre"        # name in probes.csv
x = 4.5                # (m)
y = 4.5                # (m)

[[probe]]
name = "rim"           # name in probes.csv
x = 5.5                # (m)
y = 4.5                # (m)
"#;

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    #[test]
    fn every_case_parses_builds_and_is_named_as_listed() {
        for c in CASES {
            let s = Scene::from_toml(c.toml, c.name).unwrap();
            assert_eq!(s.name, c.name);
            assert!(
                c.name
                    .chars()
                    .all(|ch| ch.is_ascii_lowercase() || ch.is_ascii_digit() || ch == '-')
            );
            let b = s.build(Path::new(".")).unwrap();
            assert!(b.grid.volume() > 0.0, "{}", c.name);
            // Every key is commented.
            for l in c.toml.lines() {
                let t = l.trim();
                if t.contains('=') && !t.starts_with('#') && !t.starts_with('{') {
                    assert!(l.contains('#'), "{}: uncommented key {l:?}", c.name);
                }
            }
        }
        assert!(case("no-such-case").is_none());
    }
}

/// Flags of `talus case`.
#[derive(Debug, Clone, clap::Args)]
pub struct CaseArgs {
    /// The case to print (see --list).
    pub name: Option<String>,
    /// List the cases, one a line: name, then description.
    #[arg(long)]
    pub list: bool,
}

/// `talus case`.
pub fn run(a: &CaseArgs) -> Result<(), crate::failure::Failure> {
    use crate::failure::Failure;
    let mut out = String::new();
    match (&a.name, a.list) {
        (None, true) | (None, false) => {
            for c in CASES {
                out.push_str(&format!("{:<20} {}\n", c.name, c.description));
            }
        }
        (Some(n), false) => match case(n) {
            Some(c) => out.push_str(c.toml),
            None => {
                let names: Vec<&str> = CASES.iter().map(|c| c.name).collect();
                return Err(Failure::input(format!(
                    "invalid case: {n} (valid: {})",
                    names.join(", ")
                )));
            }
        },
        (Some(_), true) => {
            return Err(Failure::input(
                "invalid case: give a NAME or --list, not both".to_string(),
            ));
        }
    }
    crate::output::emit(None, out.as_bytes())
}
