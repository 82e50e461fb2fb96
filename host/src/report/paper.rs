//! `talus paper --out DIR [--format png|svg]`: the paper's Figures 2 to 6 redrawn from the code,
//! and a table of the key numbers (`key-numbers.md`).
//!
//! Every curve is computed in this run by the kernel through [`crate::steady`]; this module only
//! chooses the cases, scales the results for plotting and describes them:
//!
//! | file | figure | what |
//! |---|---|---|
//! | `fig2_solitary_isotropic` | 2 | solitary waves, K = 1, α = 3 and 4, Y = (y − 1)/(y_max − 1) against χ (eqs. 66-67) |
//! | `fig3_solitary_granular` | 3 | solitary waves, K = 1.667 (φ = 30°, eq. 68), α = 3 and 4, y = h/h0 against χ |
//! | `fig4_overfall_isotropic` | 4 | free overfall, K = 1, y(−3.5) = 0.958 (eqs. 70-71) |
//! | `fig5_overfall_granular` | 5 | free overfall, K = 0.6 and 0.75, y(−3.5) = 0.998 (eqs. 70, 72) |
//! | `fig6_hump` | 6 | flow over the Sivakumaran hump: Boussinesq (eqs. 74-75) and Saint-Venant against the data |
//!
//! Nothing is written until every figure and the table are computed and rendered; each file
//! then appears whole (see [`crate::io::plot::Staged`]).

use crate::failure::Failure;
use crate::io::data;
use crate::io::plot::{
    Annotation, Axis, ImageFormat, LegendPosition, LineChart, Marker, PALETTE, Series, Staged,
    commit_all,
};
use crate::steady::numerics::AnyMethod;
use crate::steady::{self, HumpInputs, HumpModel, HumpRun, Profile};
use clap::Args;
use std::fmt::Write as _;
use std::path::PathBuf;
use talus_kernel::bed::{Bed, GaussianHump};
use talus_kernel::material::k_equal_friction;
use talus_kernel::ode::DormandPrince;
use talus_kernel::steady::SolitaryWave;
use talus_kernel::{Error, NoSolution, exact};

/// Flags of `talus paper`.
#[derive(Debug, Clone, Args)]
pub struct PaperArgs {
    /// Output directory (created if missing).
    #[arg(long)]
    pub out: PathBuf,
    /// Image format of the figures.
    #[arg(long, value_enum, default_value_t = ImageFormat::Png)]
    pub format: ImageFormat,
}

/// Relative tolerance of the Dormand-Prince integrator used for every figure.
const RTOL: f64 = 1e-12;
/// Absolute tolerance (rtol / 100, the command-line default).
const ATOL: f64 = 1e-14;
/// The solitary waves are drawn for χ in [−CHI_MAX, CHI_MAX].
const CHI_MAX: f64 = 4.0;
/// Points of a solitary half-profile (χ ≥ 0).
const SOLITARY_POINTS: usize = 401;
/// F0 of Figure 2 (the scaled curves of eq. 67 do not depend on it).
const FROUDE_ISOTROPIC: f64 = 1.5;
/// The paper does not print the F0 of Figure 3: two values are drawn.
const FROUDE_GRANULAR: [f64; 2] = [1.5, 2.0];
/// Friction angle of Figure 3, φ_int = φ_bed (degrees).
const PHI_DEGREES: f64 = 30.0;
/// The two members of the α family (3: the paper's theory; 4: Denlinger & Iverson).
const ALPHAS: [f64; 2] = [3.0, 4.0];
/// Boundary point of Figure 4, y(−3.5) = 0.958.
const BC_ISOTROPIC: (f64, f64) = (-3.5, 0.958);
/// Boundary point of Figure 5, y(−3.5) = 0.998.
const BC_GRANULAR: (f64, f64) = (-3.5, 0.998);
/// The active earth-pressure coefficients of Figure 5.
const K_GRANULAR: [f64; 2] = [0.6, 0.75];
/// Points of an overfall profile from s = −3.5 to the brink.
const OVERFALL_POINTS: usize = 3501;
/// A profile that ends before the brink is drawn up to this distance (in s) before its end.
const END_MARGIN: f64 = 1e-5;

/// Closed-form markers on a solitary wave: every this many of its 2 × 401 − 1 points (21 a wave).
const MARKER_EVERY: usize = 40;
/// Closed-form markers on an overfall: every this many of its 3501 points (21 a profile).
const OVERFALL_MARKER_EVERY: usize = 175;

/// The largest |y − truth(x)| over a profile; a point without a truth counts as infinite.
fn max_deviation(p: &Profile, truth: impl Fn(f64) -> Option<f64>) -> f64 {
    p.x.iter().zip(&p.y).fold(0.0_f64, |worst, (&x, &y)| {
        let d = truth(x).map_or(f64::INFINITY, |t| (y - t).abs());
        if d.is_nan() {
            f64::INFINITY
        } else {
            worst.max(d)
        }
    })
}

/// The legend entry of the closed-form markers (a series without points).
fn closed_form_key(equation: &str) -> Series {
    Series::markers(
        format!("closed form, {equation}"),
        Vec::new(),
        PALETTE[0],
        Marker::Circle,
    )
}

/// The integrator of every figure: Dormand-Prince 5(4), rtol 1e-12, atol 1e-14, in f64.
fn method() -> AnyMethod<f64> {
    AnyMethod::Dopri(DormandPrince::new(RTOL, ATOL))
}

/// The figures and the key numbers of `talus paper`, computed in this run (also drawn by
/// `talus report all`, which calls [`figures`]).
#[derive(Debug, Clone)]
pub struct Figures {
    /// (file stem, chart) for Figures 2 to 6, in the order of the module table.
    pub charts: Vec<(&'static str, LineChart)>,
    /// The table of key numbers (`key-numbers.md`), markdown.
    pub key_numbers: String,
    /// RMS difference (m) of the Boussinesq (α = 3) hump's η and of its bed pressure head p_b
    /// from the data of Sivakumaran et al. (1983), with the number of points compared.
    pub hump_rms: [(f64, usize); 2],
    /// The largest |y − closed form| of any solitary wave or overfall of Figures 2 to 5
    /// (eqs. 66-67, 71, 72), over their profiles' points.
    pub closed_form_worst: f64,
}

/// Computes every figure of the paper and the key numbers.
pub fn figures() -> Result<Figures, Error> {
    let results = Results::compute()?;
    let charts = vec![
        ("fig2_solitary_isotropic", figure2(&results)),
        ("fig3_solitary_granular", figure3(&results)),
        ("fig4_overfall_isotropic", figure4(&results)),
        ("fig5_overfall_granular", figure5(&results)),
        ("fig6_hump", figure6(&results)),
    ];
    let boussinesq = &results.humps[0];
    let solitary = results
        .isotropic
        .iter()
        .chain(&results.granular)
        .chain(&results.granular_reference)
        .map(Solitary::closed_form_error);
    let overfall = results
        .overfall_isotropic
        .iter()
        .chain(&results.overfall_granular)
        .map(Overfall::closed_form_error);
    let closed_form_worst = solitary.chain(overfall).fold(0.0, f64::max);
    Ok(Figures {
        closed_form_worst,
        charts,
        key_numbers: key_numbers(&results),
        hump_rms: [boussinesq.rms_eta, boussinesq.rms_pb],
    })
}

/// `talus paper`.
pub fn run(args: &PaperArgs) -> Result<(), Failure> {
    let figures = figures()?;
    std::fs::create_dir_all(&args.out).map_err(|e| {
        Failure::io(format!(
            "cannot create directory {}: {e}",
            args.out.display()
        ))
    })?;
    let mut files = Vec::with_capacity(figures.charts.len() + 1);
    for (name, chart) in &figures.charts {
        let path = args.out.join(format!("{name}.{}", args.format.extension()));
        files.push(chart.stage(&path, args.format)?);
    }
    files.push(Staged::bytes(
        &args.out.join("key-numbers.md"),
        figures.key_numbers.into_bytes(),
    ));
    commit_all(files)
}

// ---------------------------------------------------------------------------------------------
// The computations.

/// A solitary wave of eq. (66) and its crest.
struct Solitary {
    froude: f64,
    k: f64,
    alpha: f64,
    /// y_max = F0²/K.
    crest: f64,
    /// χ ≥ 0 from the crest.
    profile: Profile,
}

impl Solitary {
    fn compute(froude: f64, k: f64, alpha: f64) -> Result<Self, Error> {
        let crest = SolitaryWave::new(froude, k, alpha)?.crest();
        let profile =
            steady::solitary::<f64, _>(froude, k, alpha, CHI_MAX, SOLITARY_POINTS, &method())?;
        Ok(Solitary {
            froude,
            k,
            alpha,
            crest,
            profile,
        })
    }

    /// The closed form at χ: eq. (67) for K = 1, else the general form of eq. (66)
    /// ([`exact::solitary`]).
    fn closed_form(&self, chi: f64) -> f64 {
        if self.k == 1.0 {
            exact::solitary_k1(self.froude, self.alpha, chi)
        } else {
            exact::solitary(self.froude, self.k, self.alpha, chi)
        }
    }

    /// The largest |y − y_closed form| over the profile's points.
    fn closed_form_error(&self) -> f64 {
        max_deviation(&self.profile, |chi| Some(self.closed_form(chi)))
    }

    /// The closed form at every [`MARKER_EVERY`]-th point of both sides, `f` applied to y.
    fn closed_form_markers(&self, f: impl Fn(f64) -> f64) -> Vec<(f64, f64)> {
        self.both_sides(|y| y)
            .iter()
            .step_by(MARKER_EVERY)
            .map(|&(chi, _)| (chi, f(self.closed_form(chi.abs()))))
            .collect()
    }

    /// Both sides of the crest (the wave is symmetric), with `f` applied to y.
    fn both_sides(&self, f: impl Fn(f64) -> f64) -> Vec<(f64, f64)> {
        let p = &self.profile;
        let left = p.x.iter().zip(&p.y).rev().map(|(x, y)| (-x, f(*y)));
        let right = p.x.iter().zip(&p.y).skip(1).map(|(x, y)| (*x, f(*y)));
        left.chain(right).collect()
    }
}

/// A free-overfall profile of eq. (70).
struct Overfall {
    k: f64,
    alpha: f64,
    bc: (f64, f64),
    profile: Profile,
    /// Where the profile ends before the brink (`None`: it reaches s = 0).
    ends_at: Option<f64>,
}

impl Overfall {
    fn compute(k: f64, alpha: f64, bc: (f64, f64)) -> Result<Self, Error> {
        let m = method();
        let solve = |to| steady::overfall::<f64, _>(k, alpha, bc.0, bc.1, to, OVERFALL_POINTS, &m);
        match solve(0.0) {
            Ok(profile) => Ok(Overfall {
                k,
                alpha,
                bc,
                profile,
                ends_at: None,
            }),
            Err(Error::NoSolution(NoSolution::ProfileEnds { at, .. })) => Ok(Overfall {
                k,
                alpha,
                bc,
                profile: solve(at - END_MARGIN)?,
                ends_at: Some(at),
            }),
            Err(e) => Err(e),
        }
    }

    fn points(&self) -> Vec<(f64, f64)> {
        pairs(&self.profile.x, &self.profile.y)
    }

    /// Eq. (71) for K = 1, eq. (72) for K < 1, through the same boundary point.
    fn closed_form(&self, s: f64) -> Option<f64> {
        exact::overfall(self.k, self.alpha, self.bc.0, self.bc.1, s)
    }

    /// The largest |y − y_closed form| over the profile's points (infinite where the closed form
    /// has no depth).
    fn closed_form_error(&self) -> f64 {
        max_deviation(&self.profile, |s| self.closed_form(s))
    }

    /// The closed form at every [`OVERFALL_MARKER_EVERY`]-th point of the profile.
    fn closed_form_markers(&self) -> Vec<(f64, f64)> {
        self.profile
            .x
            .iter()
            .step_by(OVERFALL_MARKER_EVERY)
            .filter_map(|&s| self.closed_form(s).map(|y| (s, y)))
            .collect()
    }

    /// y(0), or `None` when the profile ends before the brink.
    fn brink_depth(&self) -> Option<f64> {
        match self.ends_at {
            None => self.profile.y.last().copied(),
            Some(_) => None,
        }
    }

    /// "y(0) = 0.707" or "ends at s = −0.0058".
    fn outcome(&self, digits: usize) -> String {
        match (self.brink_depth(), self.ends_at) {
            (Some(y), _) => format!("y(0) = {y:.digits$}"),
            (None, Some(at)) => format!("ends at s = {}", minus(&format!("{at:.4}"))),
            (None, None) => "no profile".to_string(),
        }
    }
}

/// A hump run and its comparison with the laboratory data.
struct Hump {
    label: &'static str,
    run: HumpRun,
    /// RMS difference of η (m) and the number of data points inside the valid range.
    rms_eta: (f64, usize),
    /// RMS difference of the bed pressure head p_b (m), and the number of points.
    rms_pb: (f64, usize),
}

impl Hump {
    fn compute(label: &'static str, inputs: &HumpInputs, model: HumpModel) -> Result<Self, Error> {
        let run = steady::hump::<f64>(inputs, model, &method())?;
        let xs: Vec<f64> = run.points.iter().map(|p| p.x).collect();
        let eta: Vec<f64> = run.points.iter().map(|p| p.eta).collect();
        let pb: Vec<f64> = run.points.iter().map(|p| p.pb).collect();
        let rms_eta = data::rms_against(&xs, &eta, &data::sivakumaran_eta());
        let rms_pb = data::rms_against(&xs, &pb, &data::sivakumaran_pb());
        Ok(Hump {
            label,
            run,
            rms_eta,
            rms_pb,
        })
    }
}

/// Everything the figures and the table show.
struct Results {
    /// Figure 2: K = 1, α = 3 and 4.
    isotropic: Vec<Solitary>,
    /// K of Figure 3 from eq. (68).
    k_granular: f64,
    /// Figure 3: K = 1.667 for each F0 and α.
    granular: Vec<Solitary>,
    /// Figure 3, dashed: K = 1 for the same F0 and α.
    granular_reference: Vec<Solitary>,
    /// Figure 4.
    overfall_isotropic: Vec<Overfall>,
    /// Figure 5.
    overfall_granular: Vec<Overfall>,
    /// The hump inputs (Sivakumaran et al. 1983).
    hump_inputs: HumpInputs,
    /// Boussinesq α = 3, Boussinesq α = 4, Saint-Venant.
    humps: Vec<Hump>,
}

impl Results {
    fn compute() -> Result<Self, Error> {
        let isotropic = ALPHAS
            .iter()
            .map(|&a| Solitary::compute(FROUDE_ISOTROPIC, 1.0, a))
            .collect::<Result<_, _>>()?;
        let k_granular = k_equal_friction(PHI_DEGREES.to_radians())?;
        let cases = |k: f64| -> Result<Vec<Solitary>, Error> {
            FROUDE_GRANULAR
                .iter()
                .flat_map(|&f| ALPHAS.iter().map(move |&a| (f, a)))
                .map(|(f, a)| Solitary::compute(f, k, a))
                .collect()
        };
        let granular = cases(k_granular)?;
        let granular_reference = cases(1.0)?;
        let overfall_isotropic = ALPHAS
            .iter()
            .map(|&a| Overfall::compute(1.0, a, BC_ISOTROPIC))
            .collect::<Result<_, _>>()?;
        let overfall_granular = K_GRANULAR
            .iter()
            .flat_map(|&k| ALPHAS.iter().map(move |&a| (k, a)))
            .map(|(k, a)| Overfall::compute(k, a, BC_GRANULAR))
            .collect::<Result<_, _>>()?;
        let hump_inputs = HumpInputs::default();
        let alpha4 = HumpInputs {
            alpha: 4.0,
            ..hump_inputs
        };
        let humps = vec![
            Hump::compute("Boussinesq α = 3", &hump_inputs, HumpModel::Boussinesq)?,
            Hump::compute("Boussinesq α = 4", &alpha4, HumpModel::Boussinesq)?,
            Hump::compute("Saint-Venant", &hump_inputs, HumpModel::SaintVenant)?,
        ];
        Ok(Results {
            isotropic,
            k_granular,
            granular,
            granular_reference,
            overfall_isotropic,
            overfall_granular,
            hump_inputs,
            humps,
        })
    }
}

// ---------------------------------------------------------------------------------------------
// The figures.

/// Colour of the n-th curve of a figure (black is kept for references).
fn color(n: usize) -> crate::io::plot::RGBColor {
    PALETTE[1 + n % (PALETTE.len() - 1)]
}

fn pairs(x: &[f64], y: &[f64]) -> Vec<(f64, f64)> {
    x.iter().copied().zip(y.iter().copied()).collect()
}

/// A number with a true minus sign.
fn minus(s: &str) -> String {
    s.replace('-', "−")
}

/// Figure 2: isotropic solitary waves in the scaling of eq. (67).
fn figure2(r: &Results) -> LineChart {
    let mut chart = LineChart::new(
        "Figure 2 — Solitary waves, isotropic stresses (K = 1)",
        Axis::new("χ = x/x₀ [–]").range(-CHI_MAX, CHI_MAX),
        Axis::new("Y = (y − 1)/(yₘₐₓ − 1) [–]").range(0.0, 1.08),
    )
    .subtitle("Eq. (66) integrated from the crest χ = 0, mirrored; circles: the closed form (67)")
    .subtitle(format!(
        "In this scaling (eq. 67) the curves do not depend on F₀: computed with F₀ = \
         {FROUDE_ISOTROPIC}"
    ));
    for (i, w) in r.isotropic.iter().enumerate() {
        let label = format!("α = {}{}", w.alpha, alpha_name(w.alpha));
        let scale = |y: f64| (y - 1.0) / (w.crest - 1.0);
        chart.push(Series::line(label, w.both_sides(scale), color(i)));
        chart.push(Series::markers(
            "",
            w.closed_form_markers(scale),
            color(i),
            Marker::Circle,
        ));
    }
    chart.push(closed_form_key("eq. (67)"));
    chart
}

fn alpha_name(alpha: f64) -> &'static str {
    if alpha == 3.0 {
        " (this theory)"
    } else if alpha == 4.0 {
        " (Denlinger & Iverson)"
    } else {
        ""
    }
}

/// Figure 3: granular solitary waves, K from φ_int = φ_bed = 30°.
fn figure3(r: &Results) -> LineChart {
    let mut chart = LineChart::new(
        format!(
            "Figure 3 — Granular solitary waves, K = {:.3} (φ_int = φ_bed = {PHI_DEGREES}°)",
            r.k_granular
        ),
        Axis::new("χ = x/x₀ [–]").range(-CHI_MAX, CHI_MAX),
        Axis::new("y = h/h₀ [–]"),
    )
    .subtitle(format!(
        "Eq. (66) integrated numerically; the paper does not print its F₀: F₀ = {:.1} and \
         {:.1} drawn, crest yₘₐₓ = F₀²/K",
        FROUDE_GRANULAR[0], FROUDE_GRANULAR[1]
    ))
    .subtitle(
        "Dashed: the isotropic waves (K = 1) of the same F₀ and α; circles: the closed form of \
         eq. (66)",
    );
    for (i, w) in r.granular.iter().enumerate() {
        let label = format!("K = {:.3}, F₀ = {:.1}, α = {}", w.k, w.froude, w.alpha);
        chart.push(Series::line(label, w.both_sides(|y| y), color(i)));
        chart.push(Series::markers(
            "",
            w.closed_form_markers(|y| y),
            color(i),
            Marker::Circle,
        ));
    }
    for (i, w) in r.granular_reference.iter().enumerate() {
        let label = format!("K = 1, F₀ = {:.1}, α = {}", w.froude, w.alpha);
        chart.push(Series::dashed(label, w.both_sides(|y| y), color(i)));
    }
    chart.push(closed_form_key("eq. (66)"));
    chart
}

/// Figure 4: isotropic free overfall.
fn figure4(r: &Results) -> LineChart {
    let (s, y) = BC_ISOTROPIC;
    let mut chart = LineChart::new(
        "Figure 4 — Free overfall, isotropic stresses (K = 1)",
        Axis::new("s = x/h_c [–]").range(s, 0.0),
        Axis::new("y = h/h_c [–]"),
    )
    .subtitle(format!(
        "Eq. (70) integrated from the boundary point y({}) = {y} to the brink s = 0",
        minus(&s.to_string())
    ))
    .subtitle("Circles: the closed form (71)")
    .legend(LegendPosition::LowerLeft);
    overfall_series(&mut chart, &r.overfall_isotropic);
    chart.push(closed_form_key("eq. (71)"));
    chart
}

/// Figure 5: granular free overfall (active earth pressure, K < 1).
fn figure5(r: &Results) -> LineChart {
    let (s, y) = BC_GRANULAR;
    let mut chart = LineChart::new(
        "Figure 5 — Granular free overfall, anisotropic stresses (K < 1)",
        Axis::new("s = x/h_c [–]").range(s, 0.0),
        Axis::new("y = h/h_c [–]"),
    )
    .subtitle(format!(
        "Eq. (70) integrated from the boundary point y({}) = {y} towards the brink s = 0",
        minus(&s.to_string())
    ))
    .subtitle("Circles: the closed form (72)")
    .legend(LegendPosition::LowerLeft);
    overfall_series(&mut chart, &r.overfall_granular);
    chart.push(closed_form_key("eq. (72)"));
    chart
}

fn overfall_series(chart: &mut LineChart, cases: &[Overfall]) {
    for (i, o) in cases.iter().enumerate() {
        let label = format!("K = {}, α = {}: {}", o.k, o.alpha, o.outcome(3));
        chart.push(Series::line(label, o.points(), color(i)));
        chart.push(Series::markers(
            "",
            o.closed_form_markers(),
            color(i),
            Marker::Circle,
        ));
        if let (Some(at), Some(&(x, y))) = (o.ends_at, o.points().last()) {
            chart.annotate(Annotation {
                at: (x, y),
                text: format!("ends at s = {}", minus(&format!("{at:.4}"))),
                offset: (-150, -24),
                color: color(i),
                marker: Marker::Cross,
            });
        }
    }
}

/// Figure 6: free surface and bed piezometric line over the Sivakumaran hump.
fn figure6(r: &Results) -> LineChart {
    let inputs = &r.hump_inputs;
    let hc = inputs.critical_depth();
    let boussinesq = &r.humps[0];
    let saint_venant = &r.humps[2];
    let scaled = |run: &HumpRun, f: &dyn Fn(&talus_kernel::steady::HumpPoint<f64>) -> f64| {
        run.points
            .iter()
            .map(|p| (p.x / hc, f(p) / hc))
            .collect::<Vec<_>>()
    };
    let bed = GaussianHump::<f64>::sivakumaran();
    let eta_data: Vec<(f64, f64)> = data::sivakumaran_eta()
        .iter()
        .map(|&(x, eta)| (x / hc, eta / hc))
        .collect();
    // The data's p_b is a pressure head: the piezometric line adds the bed elevation.
    let piezometric_data: Vec<(f64, f64)> = data::sivakumaran_pb()
        .iter()
        .map(|&(x, pb)| (x / hc, (bed.at(x).zb + pb) / hc))
        .collect();
    let x_valid = boussinesq.run.summary.x_valid;
    let mut chart = LineChart::new(
        "Figure 6 — Flow over a hump (Sivakumaran et al. 1983)",
        Axis::new("x/h_c [–]").range(-10.0, 10.0),
        Axis::new("η/h_c,  (z_b + p_b)/h_c,  z_b/h_c [–]").range(-0.1, 3.6),
    )
    .subtitle(format!(
        "q = {} m²/s, h_c = {:.4} m, z_b = {} exp(−½(x/{})²) m, K = 1; all lengths divided by h_c",
        inputs.q, hc, inputs.amplitude, inputs.sigma
    ))
    .subtitle(format!(
        "Boussinesq (α = {}) shown where valid, x ≤ {:.3} m ({:.2} h_c); \
         Saint-Venant: p_b = h, one line",
        inputs.alpha,
        x_valid,
        x_valid / hc
    ))
    .legend(LegendPosition::UpperRight);
    let (blue, red, green, grey) = (PALETTE[1], PALETTE[2], PALETTE[3], PALETTE[7]);
    // Upstream the two lines of the Boussinesq flow coincide (hydrostatic): the piezometric
    // line is drawn first and wider, so that both stay visible.
    let piezometric = Series::line(
        "Boussinesq z_b + p_b",
        scaled(&boussinesq.run, &|p| p.zb + p.pb),
        red,
    )
    .with_width(3);
    chart.push(piezometric);
    chart.push(Series::line(
        "Boussinesq η",
        scaled(&boussinesq.run, &|p| p.eta),
        blue,
    ));
    chart.push(Series::dashed(
        "Saint-Venant η = z_b + p_b",
        scaled(&saint_venant.run, &|p| p.eta),
        green,
    ));
    chart.push(Series::line(
        "bed z_b",
        scaled(&saint_venant.run, &|p| p.zb),
        grey,
    ));
    chart.push(Series::markers(
        "measured η",
        eta_data,
        blue,
        Marker::Circle,
    ));
    chart.push(Series::markers(
        "measured z_b + p_b",
        piezometric_data,
        red,
        Marker::Triangle,
    ));
    chart
}

// ---------------------------------------------------------------------------------------------
// The table.

fn key_numbers(r: &Results) -> String {
    let mut md = String::new();
    let inputs = &r.hump_inputs;
    let hc = inputs.critical_depth();
    let h = &r.humps[0].run.summary;
    let _ = writeln!(md, "# Key numbers of `talus paper`\n");
    let _ = writeln!(
        md,
        "Computed in this run by the kernel in f64 with Dormand-Prince 5(4), rtol = {RTOL:e}, \
         atol = {ATOL:e}.\n"
    );

    let _ = writeln!(md, "## Flow over the Sivakumaran hump (Figure 6)\n");
    let _ = writeln!(
        md,
        "Inputs: q = {} m²/s, g = {} m/s², h_c = (q²/g)^(1/3) = {hc:.6} m, Gaussian bed \
         z_b = a exp(−½(x/σ)²) with a = {} m and σ = {} m, K = {}; domain x = {:.4} m to {:.4} m \
         (±10 h_c), {} points. Boussinesq: shooting on the upstream depth from x = {:.4} m with \
         h_x = 0 and hydrostatic M (eqs. 74-75, D1-D7).\n",
        inputs.q,
        inputs.g,
        inputs.amplitude,
        inputs.sigma,
        inputs.k,
        h.x_start,
        h.x_end,
        inputs.points,
        h.x_start
    );
    let _ = writeln!(
        md,
        "| model | upstream depth h0 (m) | crest depth (m) | crest bed pressure head (m) | \
         x_valid (m) | shooting residual (m) | shots | RMS η (m) | RMS p_b (m) |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|");
    for hump in &r.humps {
        let s = &hump.run.summary;
        let (residual, shots) = match s.model {
            HumpModel::Boussinesq => (format!("{:.1e}", s.residual), s.shots.to_string()),
            HumpModel::SaintVenant => ("–".to_string(), "–".to_string()),
        };
        let _ = writeln!(
            md,
            "| {} | {:.6} | {:.6} | {:.6} | {:.4} | {} | {} | {} | {} |",
            hump.label,
            s.upstream_depth,
            s.crest_depth,
            s.crest_bed_pressure_head,
            s.x_valid,
            residual,
            shots,
            rms(hump.rms_eta),
            rms(hump.rms_pb),
        );
    }
    let _ = writeln!(
        md,
        "\nRMS: difference from the digitised data of Sivakumaran et al. (1983) (±2 mm) at the \
         data points inside the model's valid range (n points); p_b is compared as a pressure \
         head. Saint-Venant has p_b = h.\n"
    );

    let _ = writeln!(md, "## Solitary waves (Figures 2 and 3)\n");
    let _ = writeln!(
        md,
        "K = 1.667 from eq. (68) with φ_int = φ_bed = {PHI_DEGREES}°: K = {:.6}. Profiles for \
         χ = 0 to {CHI_MAX}, mirrored; the last column is the largest difference from the closed \
         form over the profile's {SOLITARY_POINTS} points (eq. 67 for K = 1, the general form of \
         eq. 66 otherwise, `talus_kernel::exact`).\n",
        r.k_granular
    );
    let _ = writeln!(
        md,
        "| figure | K | F0 | α | crest y_max = F0²/K | max \\|y − closed form\\| |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|");
    let rows = r
        .isotropic
        .iter()
        .map(|w| ("2", w))
        .chain(r.granular.iter().map(|w| ("3", w)))
        .chain(r.granular_reference.iter().map(|w| ("3 (dashed)", w)));
    for (fig, w) in rows {
        let _ = writeln!(
            md,
            "| {fig} | {:.4} | {:.1} | {} | {:.6} | {:.1e} |",
            w.k,
            w.froude,
            w.alpha,
            w.crest,
            w.closed_form_error()
        );
    }

    let _ = writeln!(md, "\n## Free overfall (Figures 4 and 5)\n");
    let _ = writeln!(
        md,
        "Eq. (70) from the boundary point to the brink s = 0 (s = x/h_c, y = h/h_c); the last \
         column is the largest difference from the closed form through the same boundary point \
         (eq. 71 for K = 1, eq. 72 for K < 1) over the profile's points.\n"
    );
    let _ = writeln!(
        md,
        "| figure | K | α | boundary point | brink depth y(0) | max \\|y − closed form\\| |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|");
    let rows = r
        .overfall_isotropic
        .iter()
        .map(|o| ("4", o))
        .chain(r.overfall_granular.iter().map(|o| ("5", o)));
    for (fig, o) in rows {
        let outcome = match o.brink_depth() {
            Some(y) => format!("{y:.5}"),
            None => o.outcome(5),
        };
        let _ = writeln!(
            md,
            "| {fig} | {} | {} | y({}) = {} | {outcome} | {:.1e} |",
            o.k,
            o.alpha,
            o.bc.0,
            o.bc.1,
            o.closed_form_error()
        );
    }
    md
}

fn rms((value, n): (f64, usize)) -> String {
    if n == 0 {
        "– (0 points)".to_string()
    } else {
        format!("{value:.5} (n = {n})")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const NAMES: [&str; 5] = [
        "fig2_solitary_isotropic",
        "fig3_solitary_granular",
        "fig4_overfall_isotropic",
        "fig5_overfall_granular",
        "fig6_hump",
    ];

    fn fresh_dir(tag: &str) -> PathBuf {
        let dir =
            std::env::temp_dir().join(format!("talus-paper-test-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        // Two levels deep: the command must create missing directories.
        dir.join("out")
    }

    /// The Saint-Venant upstream depth of the hump from the energy balance alone, by bisection:
    /// critical flow at the crest gives E = 1.5 h_c + a, and upstream (flat bed) the subcritical
    /// root of h + q²/(2 g h²) = E.
    fn saint_venant_upstream_depth(q: f64, g: f64, a: f64) -> f64 {
        let hc = (q * q / g).cbrt();
        let e = 1.5 * hc + a;
        let f = |h: f64| h + q * q / (2.0 * g * h * h) - e;
        let (mut lo, mut hi) = (hc, e);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if f(mid) > 0.0 {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        0.5 * (lo + hi)
    }

    /// The first number in the `column`-th cell of the table row whose first cell is `label`.
    fn cell(md: &str, label: &str, column: usize) -> f64 {
        let line = md
            .lines()
            .find(|l| l.starts_with(&format!("| {label} |")))
            .unwrap_or_else(|| panic!("no row {label} in\n{md}"));
        let text = line.split('|').nth(column + 1).unwrap().trim();
        text.split_whitespace().next().unwrap().parse().unwrap()
    }

    #[test]
    fn paper_writes_every_figure_and_the_key_numbers() {
        let dir = fresh_dir("png");
        run(&PaperArgs {
            out: dir.clone(),
            format: ImageFormat::Png,
        })
        .unwrap();
        for name in NAMES {
            let bytes = std::fs::read(dir.join(format!("{name}.png"))).unwrap();
            assert!(bytes.len() > 1000, "{name}.png is too small");
            assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{name}.png is not a PNG");
        }
        let md = std::fs::read_to_string(dir.join("key-numbers.md")).unwrap();
        assert!(!md.is_empty());
        // Nothing else is left in the directory (no temporary files).
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 6);

        // The Saint-Venant upstream depth against the energy balance. At x_start = −10 h_c the
        // bed is 0.20 exp(−½ (1.085/0.24)²) ≈ 7e-6 m high rather than flat, and the table
        // prints 6 decimals: both are far below the 1e-3 m tolerance, which still catches a
        // wrong branch of the energy equation (the supercritical root is ≈ 0.05 m) or a wrong
        // crest energy.
        let inputs = HumpInputs::default();
        let h0 = saint_venant_upstream_depth(inputs.q, inputs.g, inputs.amplitude);
        let got = cell(&md, "Saint-Venant", 1);
        assert!((got - h0).abs() < 1e-3, "SV upstream depth {got} vs {h0}");

        // The isotropic overfall brink depth against the closed form (71), α = 3: the table
        // prints 5 decimals and the integrator runs at rtol 1e-12, so 2e-5 covers the rounding.
        let (s, y) = BC_ISOTROPIC;
        let exact = talus_kernel::exact::overfall_k1(3.0, s, y, 0.0).unwrap();
        let line = md.lines().find(|l| l.starts_with("| 4 | 1 | 3 |")).unwrap();
        let brink: f64 = line.split('|').nth(5).unwrap().trim().parse().unwrap();
        assert!((brink - exact).abs() < 2e-5, "brink {brink} vs {exact}");
        std::fs::remove_dir_all(dir.parent().unwrap()).unwrap();
    }

    /// The numerical profiles of Figures 2 to 5 against the closed forms (66)-(67), (71), (72):
    /// integrated at rtol 1e-12, they are within 1e-9 of them (the profiles are O(1)); a wrong
    /// closed form, K or boundary point in a figure would be off by more than 1e-3.
    #[test]
    fn the_drawn_profiles_match_the_closed_forms() {
        let f = figures().unwrap();
        assert!(f.closed_form_worst < 1e-9, "{}", f.closed_form_worst);
        assert!(f.closed_form_worst > 0.0);
    }

    #[test]
    fn paper_writes_svg_on_request() {
        let dir = fresh_dir("svg");
        run(&PaperArgs {
            out: dir.clone(),
            format: ImageFormat::Svg,
        })
        .unwrap();
        for name in NAMES {
            let text = std::fs::read_to_string(dir.join(format!("{name}.svg"))).unwrap();
            assert!(text.starts_with("<svg"), "{name}.svg is not an SVG");
            assert!(text.contains("Figure"), "{name}.svg has no title");
        }
        std::fs::remove_dir_all(dir.parent().unwrap()).unwrap();
    }
}
