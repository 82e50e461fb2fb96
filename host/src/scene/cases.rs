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
        name: "voellmy-slide",
        description: "a uniform layer accelerating down a 30 degree plane with Voellmy friction, against u(t) = u_inf tanh(a t / u_inf)",
        toml: VOELLMY_SLIDE,
    },
    Case {
        name: "mu-i-flow",
        description: "a 3 mm layer of glass beads on a 25 degree plane with mu(I) friction, against the flow rule Fr = beta h / h_stop",
        toml: MU_I_FLOW,
    },
    Case {
        name: "entrainment-slide",
        description: "a uniform Coulomb layer on a 30 degree plane entraining its bed at dh/dt = E_s h |u|, against u = u_inf tanh(a t / u_inf), h = h0 cosh(a t / u_inf)",
        toml: ENTRAINMENT_SLIDE,
    },
    Case {
        name: "cylinder-collapse",
        description: "collapse of a granular cylinder on a flat bed: the deposit keeps its radial symmetry",
        toml: CYLINDER,
    },
    Case {
        name: "solitary-water",
        description: "a solitary wave of Serre-Green-Naghdi (K = 1, alpha = 3, amplitude 0.2 m on 1 m) keeps its speed and shape",
        toml: SOLITARY_WATER,
    },
    Case {
        name: "solitary-granular",
        description: "a granular solitary wave of eq. (66) (constant K = 1.667, alpha = 3, F0 = 1.414) keeps its speed and shape",
        toml: SOLITARY_GRANULAR,
    },
    Case {
        name: "hump-unsteady",
        description: "water flowing over Sivakumaran's hump (q = 0.11197 m^2/s) to its steady transcritical state, Boussinesq alpha = 3",
        toml: HUMP_UNSTEADY,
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
reconstruction = "minmod" # "first-order", "minmod", "van-leer", "superbee" or "generalized-minmod"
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
kind = "water"         # "water", "granular", "coulomb", "voellmy", "mu-i" or "constant-k"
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
reconstruction = "van-leer" # "first-order", "minmod", "van-leer", "superbee" or "generalized-minmod"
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
reconstruction = "minmod" # "first-order", "minmod", "van-leer", "superbee" or "generalized-minmod"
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
reconstruction = "minmod" # "first-order", "minmod", "van-leer", "superbee" or "generalized-minmod"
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

const VOELLMY_SLIDE: &str = r#"# A uniform layer 1 m deep released from rest on a plane of 30 degrees with Voellmy friction
# S = mu sigma + g |u|^2 / xi. Away from the ends it stays uniform and its speed follows
#   u(t) = u_inf tanh(a t / u_inf),  a = g (tan(theta) - mu) = 3.21 m/s^2,
#   u_inf = (xi h (tan(theta) - mu))^(1/2) = 12.8 m/s,
# exactly. The west edge lets a rarefaction in at u + c <= 16 m/s, 130 m in at t = 8 s; the probe
# is at 220 m. mu and xi are in the range of practice: RAMMS and the Swiss guideline (Salm et al.
# 1990) take mu = 0.155 (large avalanches, long return periods) to 0.3 (small ones) and xi = 1000
# (channels, gullies, forest) to 3000 m/s^2 (open slopes); debris flows use xi = 100-1000 m/s^2.
name = "voellmy-slide" # the scene's name
description = "a uniform layer accelerating down a 30 degree plane with Voellmy friction, against u(t) = u_inf tanh(a t / u_inf)" # what it shows, in one line

[grid]
nx = 240               # 240 m in cells of 1 m
ny = 1                 # cells along y (1: a 1-D case)
dx = 1.0               # cell size along x (m); dy defaults to dx

[terrain]
kind = "plane"         # "flat", "plane", "slope-to-flat", "bumps" or "dem"
elevation = 1000.0     # bed elevation at x = y = 0 (m)
slope_x_deg = 30.0     # theta: the bed falls towards +x

[material]
kind = "voellmy"       # mu sigma + yield_stress / density + g |u|^2 / xi, fixed K
mu = 0.25              # dry-Coulomb coefficient (-)
xi = 500.0             # turbulence coefficient (m/s^2)
yield_stress = 0.0     # (Pa): 0, plain Voellmy
density = 2000.0       # (kg/m^3), turns the yield stress into yield_stress / density
k = 1.0                # earth pressure coefficient (-), isotropic as in RAMMS
g = 9.81               # gravity (m/s^2)

[[release]]
shape = "box"          # "box", "cylinder", "lake" or "raster"
x_min = 0.0            # (m)
x_max = 240.0          # the whole plane
depth = 1.0            # h (m)

[boundaries]
west = "open"          # x = x0: "wall", "open" or { inflow = [[t, q, h], ...] }
east = "open"          # x = x0 + nx dx
south = "wall"         # y = y0
north = "wall"         # y = y0 + ny dy

[numerics]
flux = "hll"           # "hll" or "hllc"
reconstruction = "minmod" # "first-order", "minmod", "van-leer", "superbee" or "generalized-minmod"
cfl = 0.45             # Courant number, <= 0.5
h_dry = 1e-6           # depth below which a cell is dry (m)

[run]
t_end = 8.0            # end time (s): two time scales u_inf / a
probe_interval = 0.5   # probes are recorded every this many seconds
dt_max = 0.004         # largest time step (s): the friction is first order in it

[[probe]]
name = "plane"         # far from both ends
x = 220.5              # (m)
y = 0.5                # (m)
"#;

const MU_I_FLOW: &str = r#"# A uniform layer of glass beads 3 mm deep released from rest on a plane of 25 degrees with the
# depth-averaged mu(I) law of Pouliquen & Forterre (2002),
#   mu(h, Fr) = mu1 + (mu2 - mu1) / (1 + beta h / (L Fr)),  Fr = |u| / (g h)^(1/2),
# with the static branch mu_stop(h) below Fr = beta. Their beads (d = 0.5 mm): delta1 = 21,
# delta2 = 30.7 degrees, beta = 0.136, L = 0.65 mm; on 25 degrees
#   h_stop = L (mu2 - tan(theta)) / (tan(theta) - mu1) = 1.00 mm,
# and the layer tends to the flow rule Fr = beta h / h_stop = 0.406, u = 0.0697 m/s. A layer
# thinner than h_stop would not move.
name = "mu-i-flow"     # the scene's name
description = "a 3 mm layer of glass beads on a 25 degree plane with mu(I) friction, against the flow rule Fr = beta h / h_stop" # what it shows, in one line

[grid]
nx = 240               # 0.96 m in cells of 4 mm
ny = 1                 # cells along y (1: a 1-D case)
dx = 0.004             # cell size along x (m); dy defaults to dx

[terrain]
kind = "plane"         # "flat", "plane", "slope-to-flat", "bumps" or "dem"
elevation = 1.0        # bed elevation at x = y = 0 (m)
slope_x_deg = 25.0     # theta: the bed falls towards +x

[material]
kind = "mu-i"          # mu(h, Fr) sigma, fixed K
mu1 = 0.383864         # tan(21 degrees)
mu2 = 0.593689         # tan(30.7 degrees)
beta = 0.136           # slope of the flow rule (-)
l = 0.00065            # depth scale of h_stop (m)
k = 1.0                # earth pressure coefficient (-)
g = 9.81               # gravity (m/s^2)

[[release]]
shape = "box"          # "box", "cylinder", "lake" or "raster"
x_min = 0.0            # (m)
x_max = 0.96           # the whole plane
depth = 0.003          # h (m)

[boundaries]
west = "open"          # x = x0: "wall", "open" or { inflow = [[t, q, h], ...] }
east = "open"          # x = x0 + nx dx
south = "wall"         # y = y0
north = "wall"         # y = y0 + ny dy

[numerics]
flux = "hll"           # "hll" or "hllc"
reconstruction = "minmod" # "first-order", "minmod", "van-leer", "superbee" or "generalized-minmod"
cfl = 0.45             # Courant number, <= 0.5
h_dry = 1e-9           # depth below which a cell is dry (m)

[run]
t_end = 2.5            # end time (s): the rarefaction from the west edge (u + c = 0.24 m/s) is 0.6 m in
probe_interval = 0.25  # probes are recorded every this many seconds
dt_max = 1.0           # largest time step (s)

[[probe]]
name = "plane"         # far from both ends
x = 0.882              # (m)
y = 0.002              # (m)
"#;

const ENTRAINMENT_SLIDE: &str = r#"# A uniform layer 1 m deep released from rest on a plane of 30 degrees with Coulomb friction
# (phi_bed = 20 degrees, K = 1) over a bed that it erodes at the volume-growth rate of DAN3D and
# r.avaflow, dh/dt = E_s h |u|, the eroded material arriving at rest. With a = g (tan(theta) -
# tan(phi_bed)) = 2.09 m/s^2 and E_s = 0.01 /m the layer stays uniform and
#   u(t) = u_inf tanh(a t / u_inf),  h(t) = h0 cosh(a t / u_inf),  u_inf = (a / E_s)^(1/2) = 14.5 m/s,
# exactly: h grows from 1 m to 1.73 m by t = 8 s, well inside the 50 m of erodible bed. E_s is
# in the range back-analyses give (1e-4 to 1e-2 /m; E_s = ln(V_final / V_initial) / path length).
# The west edge lets a rarefaction in at u + c <= 19 m/s, 150 m in at 8 s; the probe is at 220 m.
name = "entrainment-slide" # the scene's name
description = "a uniform Coulomb layer on a 30 degree plane entraining its bed at dh/dt = E_s h |u|, against u = u_inf tanh(a t / u_inf), h = h0 cosh(a t / u_inf)" # what it shows, in one line

[grid]
nx = 240               # 240 m in cells of 1 m
ny = 1                 # cells along y (1: a 1-D case)
dx = 1.0               # cell size along x (m); dy defaults to dx

[terrain]
kind = "plane"         # "flat", "plane", "slope-to-flat", "bumps" or "dem"
elevation = 1000.0     # bed elevation at x = y = 0 (m)
slope_x_deg = 30.0     # theta: the bed falls towards +x

[material]
kind = "coulomb"       # fixed K with Coulomb friction
k = 1.0                # earth pressure coefficient (-)
phi_bed_deg = 20.0     # bed friction angle (degrees)
g = 9.81               # gravity (m/s^2)

[entrainment]
rate = 0.01            # E_s (1/m)
depth = 50.0           # erodible depth everywhere (m); or raster = "file.asc"

[[release]]
shape = "box"          # "box", "cylinder", "lake" or "raster"
x_min = 0.0            # (m)
x_max = 240.0          # the whole plane
depth = 1.0            # h0 (m)

[boundaries]
west = "open"          # x = x0: "wall", "open" or { inflow = [[t, q, h], ...] }
east = "open"          # x = x0 + nx dx
south = "wall"         # y = y0
north = "wall"         # y = y0 + ny dy

[numerics]
flux = "hll"           # "hll" or "hllc"
reconstruction = "minmod" # "first-order", "minmod", "van-leer", "superbee" or "generalized-minmod"
cfl = 0.45             # Courant number, <= 0.5
h_dry = 1e-6           # depth below which a cell is dry (m)

[run]
t_end = 8.0            # end time (s)
probe_interval = 0.5   # probes are recorded every this many seconds
dt_max = 0.004         # largest time step (s): the splitting is first order in it

[[probe]]
name = "plane"         # far from both ends
x = 220.5              # (m)
y = 0.5                # (m)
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
kind = "granular"      # "water", "granular", "coulomb", "voellmy", "mu-i" or "constant-k"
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
reconstruction = "minmod" # "first-order", "minmod", "van-leer", "superbee" or "generalized-minmod"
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

const SOLITARY_WATER: &str = r#"# A solitary wave of Serre-Green-Naghdi, eta = A sech^2(kappa (x - c t)), A = 0.2 m on h0 = 1 m,
# kappa^2 = 3 A / (4 h0^2 (h0 + A)), c = (g (h0 + A))^(1/2) = 3.431 m/s: the K = 1, alpha = 3 case of
# eq. (66) (F0 = 1.2^(1/2)). The Boussinesq step keeps its speed and shape (the hydrostatic one
# steepens it into a bore). Walls far from the wave.
name = "solitary-water" # the scene's name
description = "a Serre-Green-Naghdi solitary wave keeps its speed and shape" # one line

[grid]
nx = 800               # 80 m in cells of 10 cm
ny = 1                 # one cell wide: 1-D
dx = 0.1               # (m)

[terrain]
kind = "flat"          # "flat", "plane", "slope-to-flat", "bumps" or "dem"
elevation = 0.0        # bed elevation (m)

[material]
kind = "water"         # "water", "granular", "coulomb", "voellmy", "mu-i" or "constant-k"
g = 9.81               # gravity (m/s^2)

[[release]]
shape = "solitary"     # eq. (66): crest at x, on still water of depth h0
x = 20.0               # crest (m)
depth = 1.0            # h0 (m)
froude = 1.0954451150103321 # F0 = c / (g h0)^(1/2) = 1.2^(1/2): A = (F0^2 - 1) h0 = 0.2 m
k = 1.0                # K of eq. (66): water
alpha = 3.0            # alpha of eq. (66)

[boundaries]
west = "wall"          # x = x0
east = "wall"          # x = x0 + nx dx
south = "wall"         # y = y0
north = "wall"         # y = y0 + ny dy

[numerics]
flux = "hllc"          # "hll" or "hllc"
reconstruction = "minmod" # "first-order", "minmod", "van-leer", "superbee" or "generalized-minmod"
cfl = 0.45             # Courant number, <= 0.5
h_dry = 1e-4           # depth below which a cell is dry (m)
pressure = "boussinesq" # "hydrostatic" or "boussinesq" (eqs. 29-32)
alpha = 3.0            # dispersion coefficient (3: the paper's theory)
nh_sweeps = 1          # line sweeps per elliptic solve (1-D: one sweep is the exact solve)

[run]
t_end = 8.0            # (s)
probe_interval = 0.5   # probes are recorded every this many seconds

[[probe]]
name = "start"         # name in probes.csv
x = 20.0               # (m)
y = 0.05               # (m)

[[probe]]
name = "end"           # name in probes.csv: the crest passes here near t_end
x = 47.45                # (m)
y = 0.05               # (m)
"#;

const SOLITARY_GRANULAR: &str = r#"# A granular solitary wave of eq. (66) with a constant K = 1.667 (eq. 68 with phi = 30 degrees),
# alpha = 3 and F0 = 2^(1/2) on h0 = 1 m: crest y_max = F0^2 / K = 1.2, speed c = F0 (g h0)^(1/2)
# = 4.429 m/s, no friction (a dispersive test of the K-scaled model, not a real avalanche).
name = "solitary-granular" # the scene's name
description = "a granular solitary wave of eq. (66) keeps its speed and shape" # one line

[grid]
nx = 800               # 80 m in cells of 10 cm
ny = 1                 # one cell wide: 1-D
dx = 0.1               # (m)

[terrain]
kind = "flat"          # "flat", "plane", "slope-to-flat", "bumps" or "dem"
elevation = 0.0        # bed elevation (m)

[material]
kind = "constant-k"    # a constant earth pressure coefficient, no friction
k = 1.6666666666666667 # K = (1 + sin^2 phi) / (1 - sin^2 phi) at phi = 30 degrees, eq. (68)
g = 9.81               # gravity (m/s^2)

[[release]]
shape = "solitary"     # eq. (66): crest at x, on still layer of depth h0
x = 20.0               # crest (m)
depth = 1.0            # h0 (m)
froude = 1.4142135623730951 # F0 = 2^(1/2): y_max = F0^2 / K = 1.2
k = 1.6666666666666667 # K of eq. (66), as in the material
alpha = 3.0            # alpha of eq. (66), as in the numerics

[boundaries]
west = "wall"          # x = x0
east = "wall"          # x = x0 + nx dx
south = "wall"         # y = y0
north = "wall"         # y = y0 + ny dy

[numerics]
flux = "hllc"          # "hll" or "hllc"
reconstruction = "minmod" # "first-order", "minmod", "van-leer", "superbee" or "generalized-minmod"
cfl = 0.45             # Courant number, <= 0.5
h_dry = 1e-4           # depth below which a cell is dry (m)
pressure = "boussinesq" # "hydrostatic" or "boussinesq" (eqs. 29-32)
alpha = 3.0            # dispersion coefficient (3: the paper's theory)
nh_sweeps = 1          # line sweeps per elliptic solve (1-D: one sweep is the exact solve)

[run]
t_end = 8.0            # (s)
probe_interval = 0.5   # probes are recorded every this many seconds

[[probe]]
name = "start"         # name in probes.csv
x = 20.0               # (m)
y = 0.05               # (m)

[[probe]]
name = "end"           # name in probes.csv: the crest passes here near t_end
x = 55.43                # (m)
y = 0.05               # (m)
"#;

const HUMP_UNSTEADY: &str = r#"# Steady transcritical water flow over the Gaussian hump of Sivakumaran, Tingsanchali & Hosking
# (1983), z_b = 0.2 exp(-x^2 / (2 0.24^2)) m, q = 0.11197 m^2/s, reached as the end of an unsteady
# run: still water upstream, the discharge let in at the west edge, free outflow east.
# With the Boussinesq correction (alpha = 3) the steady state is that of the 1-D ODE of eqs.
# (74)-(75) (`talus hump`), whose free surface and bed pressure match the laboratory's; the
# hydrostatic model (pressure = "hydrostatic") over-predicts the bed pressure over the crest.
# A 1-D case: one cell wide, walls north and south.
name = "hump-unsteady" # the scene's name
description = "water over Sivakumaran's hump to its steady transcritical state, Boussinesq alpha = 3" # one line

[grid]
nx = 280               # 2.8 m in cells of 1 cm
ny = 1                 # one cell wide: 1-D
dx = 0.01              # (m)
x0 = -2.0              # the inflow edge, 8.3 hump widths upstream of the crest at x = 0 (m)
y0 = 0.0               # (m)

[terrain]
kind = "bumps"         # a base plane plus Gaussian bumps z = height exp(-r^2 / (2 radius^2))
elevation = 0.0        # base plane (m)
slope_x_deg = 0.0      # horizontal
bumps = [              # the hump, centred on the row of cell centres (y = dy/2), so r = |x|
  { x = 0.0, y = 0.005, height = 0.2, radius = 0.24 },
]

[material]
kind = "water"         # "water", "granular", "coulomb", "voellmy", "mu-i" or "constant-k"
g = 9.81               # gravity (m/s^2)

[[release]]
shape = "box"          # still water upstream of the hump, a dry bed downstream: the flow becomes
x_min = -2.0           # transcritical over the crest (a lake over the whole channel would stay
x_max = -0.5           # drowned: the open edge holds any subcritical level) (m)
depth = 0.343396       # the upstream depth of the ODE's steady Boussinesq flow, alpha = 3 (m)

[boundaries]
west = { inflow = [[0.0, 0.11197, 0.343396]] } # Sivakumaran's discharge (m^2/s) with the upstream depth (m)
east = "open"          # free (supercritical) outflow
south = "wall"         # y = y0
north = "wall"         # y = y0 + ny dy

[numerics]
flux = "hllc"          # "hll" or "hllc"
reconstruction = "minmod" # "first-order", "minmod", "van-leer", "superbee" or "generalized-minmod"
cfl = 0.45             # Courant number, <= 0.5
h_dry = 1e-6           # depth below which a cell is dry (m)
pressure = "boussinesq" # "hydrostatic" or "boussinesq" (eqs. 29-32)
alpha = 3.0            # dispersion coefficient (3: the paper's theory; 4: Denlinger & Iverson)
nh_sweeps = 1          # line sweeps per elliptic solve (1-D: one sweep is the exact solve)
nh_off_depth = 0.0     # no switch-off but at dry margins (m)
nh_off_froude = 1000.0 # no Froude switch-off

[run]
t_end = 90.0           # (s): the start-up's seiche between the inflow and the crest has decayed by then
probe_interval = 1.0   # probes are recorded every this many seconds

[[probe]]
name = "upstream"      # name in probes.csv
x = -1.0               # (m)
y = 0.005              # (m)

[[probe]]
name = "crest"         # name in probes.csv
x = 0.0                # (m)
y = 0.005              # (m)

[[probe]]
name = "downstream"    # name in probes.csv
x = 0.4                # (m)
y = 0.005              # (m)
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
