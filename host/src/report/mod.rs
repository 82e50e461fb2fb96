//! `talus report`: reports on the numerics, one topic a module, and `talus report all`, which
//! puts every topic, the kernel against the host, the paper's figures and a map of maximum depth
//! in one document with its plots ([`write_all`]).
//!
//! | topic | module | what |
//! |---|---|---|
//! | `ode` | [`ode`] | error against run time of the steady problems, eqs. (66), (70), (74)-(75) |
//! | `fv` | [`fv`] | error against run time of the 2-D step: the Ritter dam break and the dispersive family |
//! | `scalar` | [`scalar`] | the scalar backends: error of sqrt, exp, cos and of the steady problems |
//! | `stability` | [`stability`] | the stability matrix on stiff and extreme cases |
//! | `lab` | [`lab`] | the dispersive laboratory cases: Dingemans's bar, Synolakis's beach |
//! | `all` only | [`kernel_host`] | the kernel's grid against the host's on one 2-D case |
//! | `all` only | [`paper`] | the paper's Figures 2 to 6 (also `talus paper`) |
//!
//! [`common`] holds what several topics share. The topics import [`common`] (and the scalar
//! backends the ODE sweep's problems, [`ode`]); only this module imports the topics.

pub mod common;
pub mod fv;
pub mod kernel_host;
pub mod lab;
pub mod ode;
pub mod paper;
pub mod scalar;
pub mod stability;

use crate::failure::Failure;
use crate::io::output;
use crate::io::plot::LineChart;
use crate::progress::Progress;
use crate::report::ode::Problem;
use clap::{Args, ValueEnum};
use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

/// Which report.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Topic {
    /// Error against run time of the steady problems, eqs. (66), (70), (74)-(75).
    Ode,
    /// The stability matrix on stiff and extreme cases.
    Stability,
    /// Error against run time of the 2-D step on the Ritter dam break (markdown only).
    Fv,
    /// The scalar backends (f32, micromath, fixed point): error of sqrt, exp, cos and of the
    /// steady problems (markdown only).
    Scalar,
    /// The dispersive laboratory cases against their data: Dingemans's submerged bar and
    /// Synolakis's solitary wave on a beach (markdown; `--out FILE.md` also writes the plots
    /// next to it).
    Lab,
    /// Everything above in one report: `--out DIR` gets `report.md` and its plots.
    All,
}

/// Output format of a report table.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Format {
    /// A markdown table, then notes and the summary.
    Markdown,
    /// The table as CSV only (`ode` and `stability`; the other reports are markdown only).
    Csv,
}

/// Flags of `talus report`.
#[derive(Debug, Clone, Args)]
pub struct ReportArgs {
    /// Which report.
    #[arg(value_enum)]
    pub topic: Topic,
    /// Timed samples per case (the median is reported; slow cases take fewer, at least 3).
    #[arg(long, default_value_t = 9)]
    pub repeats: usize,
    /// Output file, written atomically (stdout if absent).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Markdown)]
    pub format: Format,
    /// A reduced sweep (fewer steps and tolerances), for tests.
    #[arg(long)]
    pub quick: bool,
    /// No progress and no closing line on stderr.
    #[arg(long)]
    pub quiet: bool,
}

/// `talus report`.
pub fn run(args: &ReportArgs) -> Result<(), Failure> {
    if !(1..=1000).contains(&args.repeats) {
        return Err(Failure::input(format!(
            "invalid --repeats: {} (valid: 1 <= repeats <= 1000)",
            args.repeats
        )));
    }
    let topic = format!("{:?}", args.topic).to_lowercase();
    if args.format == Format::Csv && !matches!(args.topic, Topic::Ode | Topic::Stability) {
        return Err(Failure::input(format!(
            "invalid --format: csv for report {topic} (valid: markdown; csv for ode and stability)"
        )));
    }
    let mut progress = Progress::new(!args.quiet, "talus report");
    match args.topic {
        Topic::Ode => {
            if cfg!(debug_assertions) {
                eprintln!("note: a debug build; the times are not those of a release build");
            }
            let rows = ode::measure(&ode::cases(args.quick), args.repeats, &mut |k, n| {
                progress.update(k as f64 / n as f64, || {
                    format!("ode: {k} of {n} cases done")
                });
            });
            let bytes = match args.format {
                Format::Markdown => {
                    let check = ode::hump_reference_check();
                    ode::render_markdown(&rows, args.repeats, Some(&check)).into_bytes()
                }
                Format::Csv => ode::render_csv(&rows),
            };
            output::emit(args.out.as_deref(), &bytes)?;
        }
        Topic::All => {
            let Some(dir) = args.out.as_deref() else {
                return Err(Failure::input(
                    "talus report all needs --out DIR (a directory for report.md and its plots)",
                ));
            };
            write_all(dir, args.repeats, args.quick, &mut progress)?;
        }
        Topic::Fv => {
            progress.update(0.0, || "fv: the Ritter dam break".to_string());
            let rows = fv::measure(args.quick)?;
            progress.update(0.5, || "fv: the dispersive family".to_string());
            let nh = fv::measure_dispersive(args.quick)?;
            let mut text = fv::render_markdown(&rows);
            text.push_str(&fv::render_dispersive(&nh));
            let bytes = text.into_bytes();
            output::emit(args.out.as_deref(), &bytes)?;
        }
        Topic::Scalar => {
            let bytes =
                scalar::render_markdown(&scalar::function_errors(), &scalar::physics_errors())
                    .into_bytes();
            output::emit(args.out.as_deref(), &bytes)?;
        }
        Topic::Lab => {
            progress.update(0.0, || "lab: Dingemans and Synolakis".to_string());
            let lab = lab::measure(args.quick)?;
            let text = lab::render_markdown(&lab);
            if let Some(out) = args.out.as_deref() {
                use crate::io::plot::{ImageFormat, Staged};
                let dir = match out.parent() {
                    Some(p) if !p.as_os_str().is_empty() => p,
                    _ => std::path::Path::new("."),
                };
                std::fs::create_dir_all(dir)
                    .map_err(|e| Failure::io(format!("cannot create {}: {e}", dir.display())))?;
                let mut files: Vec<Staged> = Vec::new();
                for (stem, chart) in lab::charts(&lab) {
                    files.push(chart.stage(&dir.join(format!("{stem}.png")), ImageFormat::Png)?);
                }
                files.push(Staged::bytes(out, text.into_bytes()));
                crate::io::plot::commit_all(files)?;
            } else {
                output::emit(None, text.as_bytes())?;
            }
        }
        Topic::Stability => {
            let steps = if args.quick { 10_000 } else { 1_000_000 };
            let rows = stability::matrix(steps);
            let bytes = match args.format {
                Format::Markdown => stability::render_markdown(&rows).into_bytes(),
                Format::Csv => stability::render_csv(&rows),
            };
            output::emit(args.out.as_deref(), &bytes)?;
        }
    }
    let elapsed = progress.elapsed();
    progress.close(|| {
        let to = match &args.out {
            Some(p) => format!("; written to {}", p.display()),
            None => String::new(),
        };
        format!("{topic} in {elapsed:.1} s{to}")
    });
    Ok(())
}

/// The case of the report's map of maximum depth: a built-in case the host runs in about a
/// second (`quick`: on a 40 × 40 grid of the same 9 m box).
pub const MAP_CASE: &str = "cylinder-collapse";

/// The plots `talus report all` writes next to `report.md`, in the order the report shows them
/// (the paper's figures, `fig2_*` to `fig6_*`, are listed by [`paper::figures`]).
pub fn plot_files() -> Vec<&'static str> {
    let mut names: Vec<&'static str> = Problem::ALL.iter().map(|p| p.file_stem()).collect();
    names.extend([
        "fv_work_precision",
        "fv_convergence",
        "nh_work_precision",
        "kernel_host",
        "max_depth",
    ]);
    names.extend(lab::PLOTS);
    names
}

/// Runs [`MAP_CASE`] on the host and draws its maximum depth (the map `talus run` writes).
/// Returns the PNG and the report's paragraph on it: steps, volume, and the symmetry of the
/// maximum depth about the box's middle lines and its diagonal (the problem is radially
/// symmetric).
fn map_section(quick: bool) -> Result<(Vec<u8>, String), Failure> {
    let mut scene = crate::scene::cases::scene(MAP_CASE)
        .ok_or_else(|| Failure::input(format!("invalid case: {MAP_CASE}")))?;
    if quick {
        scene.grid.nx = 40;
        scene.grid.ny = 40;
        scene.grid.dx = 0.225;
    }
    let mut built = scene.build(std::path::Path::new("."))?;
    let opts = crate::simulate::Options {
        threads: None,
        progress: false,
    };
    let r = crate::simulate::simulate(&mut built, &opts)?;
    let png = crate::simulate::outputs::max_depth_png(&built, &r)?;
    let stats = crate::simulate::outputs::depth_stats(&built, &r);
    let (nx, ny) = built.grid.size();
    let at = |i: usize, j: usize| r.max_depth.get(j * nx + i).copied().unwrap_or(f64::NAN);
    let (mut mirror, mut diagonal) = (0.0_f64, 0.0_f64);
    for j in 0..ny {
        for i in 0..nx {
            mirror = mirror.max((at(i, j) - at(nx - 1 - i, j)).abs());
            if nx == ny {
                diagonal = diagonal.max((at(i, j) - at(j, i)).abs());
            }
        }
    }
    let volume = if r.mass_initial > 0.0 {
        (r.mass_final - r.mass_initial) / r.mass_initial
    } else {
        0.0
    };
    let extent = match stats.extent {
        Some(e) => format!(
            "x ∈ [{:.2}, {:.2}] m, y ∈ [{:.2}, {:.2}] m",
            e.x_min, e.x_max, e.y_min, e.y_max
        ),
        None => "none".to_string(),
    };
    let mut s = String::new();
    let _ = writeln!(
        s,
        "## A map of maximum depth
"
    );
    let _ = writeln!(
        s,
        "The built-in case `{MAP_CASE}` (`talus case {MAP_CASE}`: a granular cylinder of radius \
         1 m and height 1 m collapsing on a flat bed, φ_int = 30°, φ_bed = 22°), {nx} × {ny} cells \
         of {} m, run by the host to t = {} s on {} threads: {} steps in {:.1} s; volume change \
         {volume:+.1e} (relative); reached (maximum depth above {} m) {extent}. The problem is \
         radially symmetric: the largest difference of the maximum depth between mirror cells \
         about x = 4.5 m is {mirror:.1e} m, between cells mirrored about the diagonal {diagonal:.1e} m \
         (of a largest depth {:.3} m).\n",
        scene.grid.dx,
        r.t_end,
        r.threads,
        r.steps,
        r.wall_seconds,
        crate::io::maps::short(stats.threshold),
        stats.max_depth,
    );
    let _ = writeln!(
        s,
        "![Maximum depth of the cylinder collapse](max_depth.png)"
    );
    Ok((png, s))
}

/// The parts of `talus report all`, in the order it computes them (its progress).
pub const ALL_PARTS: [&str; 9] = [
    "the steady problems",
    "the Ritter dam break",
    "the dispersive family",
    "the dispersive laboratory cases",
    "kernel against host",
    "the paper's figures",
    "the map of maximum depth",
    "the stability matrix",
    "the scalar backends",
];

/// `talus report all --out DIR`: `report.md` and its plots in DIR (module [`crate::report`] and
/// the sections it calls); nothing is written until every section and plot is computed.
/// `progress` is told which of the [`ALL_PARTS`] parts are done.
pub fn write_all(
    dir: &std::path::Path,
    repeats: usize,
    quick: bool,
    progress: &mut Progress,
) -> Result<(), Failure> {
    use crate::io::plot::{ImageFormat, Staged};
    std::fs::create_dir_all(dir)
        .map_err(|e| Failure::io(format!("cannot create {}: {e}", dir.display())))?;
    let started = Instant::now();
    let parts = ALL_PARTS.len() as f64;
    let mut part = |k: usize, within: f64| {
        let name = ALL_PARTS.get(k).copied().unwrap_or_default();
        progress.update((k as f64 + within) / parts, || {
            format!("all: {name}, part {} of {}", k + 1, ALL_PARTS.len())
        });
    };
    part(0, 0.0);
    let ode = ode::measure(&ode::cases(quick), repeats, &mut |k, n| {
        part(0, k as f64 / n as f64);
    });
    let check = ode::hump_reference_check();
    part(1, 0.0);
    let fv = fv::measure(quick)?;
    part(2, 0.0);
    let nh = fv::measure_dispersive(quick)?;
    part(3, 0.0);
    let lab = lab::measure(quick)?;
    part(4, 0.0);
    let kh = kernel_host::measure(quick)?;
    part(5, 0.0);
    let paper = paper::figures()?;
    part(6, 0.0);
    let (map_png, map_md) = map_section(quick)?;
    let steps = if quick { 10_000 } else { 1_000_000 };
    part(7, 0.0);
    let stability = stability::matrix(steps);
    part(8, 0.0);
    let scalar = scalar::render_markdown(&scalar::function_errors(), &scalar::physics_errors());
    let demote = |md: String| md.replacen("# ", "## ", 1);
    let png = |stem: &str| format!("{stem}.png");

    let mut files: Vec<Staged> = Vec::new();
    let mut stage = |stem: &str, chart: &LineChart| -> Result<(), Failure> {
        files.push(chart.stage(&dir.join(png(stem)), ImageFormat::Png)?);
        Ok(())
    };
    let mut ode_plots = String::new();
    for problem in Problem::ALL {
        stage(
            problem.file_stem(),
            &ode::work_precision_chart(&ode, problem),
        )?;
        let _ = writeln!(
            ode_plots,
            "![{}: error against run time]({})\n",
            problem.id(),
            png(problem.file_stem())
        );
    }
    stage("fv_work_precision", &fv::work_precision_chart(&fv))?;
    stage("fv_convergence", &fv::convergence_chart(&fv))?;
    stage("nh_work_precision", &fv::dispersive_chart(&nh))?;
    stage("kernel_host", &kernel_host::chart(&kh))?;
    for (stem, chart) in lab::charts(&lab) {
        stage(stem, &chart)?;
    }
    let mut profiles = String::new();
    let _ = writeln!(
        profiles,
        "## Profiles against data and against the paper
"
    );
    let [(rms_eta, n_eta), (rms_pb, n_pb)] = paper.hump_rms;
    let _ = writeln!(
        profiles,
        "The paper's Figures 2 to 6 drawn by the code of `talus paper` (Dormand-Prince f64, \
         rtol 1e-12). Figure 6 sets the hump's free surface η and bed piezometric line \
         z_b + p_b against the laboratory data of Sivakumaran et al. (1983) (host/data, \
         digitised, ±2 mm): RMS difference of the Boussinesq (α = 3) profile {rms_eta:.4} m in η \
         (n = {n_eta}) and {rms_pb:.4} m in p_b (n = {n_pb}), at the data points inside its valid \
         range. Figures 2 to 5 are the solitary waves (eq. 66) and free overfalls (eq. 70) as the \
         paper draws them, integrated, with the paper's closed forms (67), (66), (71) and (72) as \
         circles: the largest difference of any profile from its closed form is {:.1e} (per \
         profile in the key numbers below).\n",
        paper.closed_form_worst
    );
    for (stem, chart) in &paper.charts {
        stage(stem, chart)?;
        let _ = writeln!(profiles, "![{stem}]({})\n", png(stem));
    }
    let _ = writeln!(
        profiles,
        "{}",
        paper.key_numbers.replace("\n## ", "\n#### ").replacen(
            "# Key numbers of `talus paper`",
            "### Key numbers",
            1
        )
    );
    files.push(Staged::bytes(&dir.join(png("max_depth")), map_png));

    let text = format!(
        "# Talus report\n\nWritten by `talus report all --out DIR{}` in {:.0} s. Every number \
         below comes from this run; the errors are deterministic, the times vary between runs.\n\n\
         ## Error against run time of the steady problems\n\n{}\n{}\n{}\n\
         ![L1 error against run time](fv_work_precision.png)\n\n\
         ![L1 error against Δx](fv_convergence.png)\n{}\n\
         ![L∞ error against run time](nh_work_precision.png)\n\n{}\n{}\n{}\n{}\n{}\n{}",
        if quick { " --quick" } else { "" },
        started.elapsed().as_secs_f64(),
        ode::render_markdown(&ode, repeats, Some(&check)),
        ode_plots,
        demote(fv::render_markdown(&fv)),
        demote(fv::render_dispersive(&nh)),
        demote(lab::render_markdown(&lab)),
        kernel_host::render_markdown(&kh, Some("kernel_host.png")),
        profiles,
        map_md,
        demote(stability::render_markdown(&stability)),
        demote(scalar),
    );
    files.push(Staged::bytes(&dir.join("report.md"), text.into_bytes()));
    crate::io::plot::commit_all(files)
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Parser)]
    struct Cli {
        #[command(flatten)]
        args: ReportArgs,
    }

    #[test]
    fn the_command_line_and_its_validation() {
        let cli = Cli::try_parse_from(["talus", "ode", "--quick", "--format", "csv"]).unwrap();
        assert_eq!(cli.args.topic, Topic::Ode);
        assert_eq!(cli.args.format, Format::Csv);
        assert!(cli.args.quick);
        assert_eq!(cli.args.repeats, 9);
        assert!(Cli::try_parse_from(["talus", "nothing"]).is_err());
        let mut args = cli.args.clone();
        args.repeats = 0;
        assert_eq!(run(&args).unwrap_err().code, 2);
    }

    /// `talus report all --quick`: every plot the report links is in DIR as a PNG of more than a
    /// few bytes, nothing else is left there, and the kernel-against-host section states what its
    /// numbers show (bit-identical, within Ritter's bound; asserted on the numbers themselves in
    /// `kernel_host::tests`).
    #[test]
    fn the_quick_full_report_writes_every_plot_it_links() {
        let dir = std::env::temp_dir().join(format!("talus-report-all-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        write_all(&dir, 1, true, &mut Progress::new(false, "talus report")).unwrap();
        let text = std::fs::read_to_string(dir.join("report.md")).unwrap();
        let paper: Vec<&str> = paper::figures()
            .unwrap()
            .charts
            .iter()
            .map(|(stem, _)| *stem)
            .collect();
        assert_eq!(paper.len(), 5);
        let stems: Vec<&str> = plot_files().into_iter().chain(paper).collect();
        for stem in &stems {
            let name = format!("{stem}.png");
            let bytes = std::fs::read(dir.join(&name)).unwrap();
            assert!(bytes.len() > 10_000, "{name}: {} bytes", bytes.len());
            assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{name} is not a PNG");
            assert!(text.contains(&format!("]({name})")), "{name} is not linked");
        }
        // Every link points at one of these files, and nothing else is in DIR.
        assert_eq!(text.matches("](").count(), stems.len(), "{text}");
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), stems.len() + 1);
        assert!(text.contains("bit-identical to the kernel's"), "{text}");
        assert!(text.contains("Every error is within the bound"), "{text}");
        assert!(!text.contains("failed"), "{text}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn the_quick_report_is_written_whole() {
        let dir = std::env::temp_dir().join(format!("talus-report-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("ode.md");
        let args = ReportArgs {
            topic: Topic::Ode,
            repeats: 1,
            out: Some(path.clone()),
            format: Format::Markdown,
            quick: true,
            quiet: true,
        };
        run(&args).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        let rows = text
            .lines()
            .filter(|l| l.starts_with("| ") && !l.starts_with("| problem"))
            .count();
        assert_eq!(rows, ode::cases(true).len());
        assert!(!text.contains("failed"), "{text}");
        assert_eq!(text.matches("fastest to a relative error").count(), 4);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
