//! The command-line contract (the README's "Command line" section), tested on the `talus`
//! binary: the CSV and JSON outputs against closed forms and conservation laws,
//! exit status 2 with one line naming the flag, the value and the valid range for a bad value,
//! exit status 3 with one line saying why for a problem without a solution, and output files
//! written whole or not at all.
//!
//! Every test works in its own directory under the system's temporary directory (process id and
//! test name), removed when the test ends.

use std::path::Path;
use talus_kernel::flow::G;

mod common;
use common::{Run, Scratch, talus};

/// Every entry below the test's directory (relative paths, sorted), hidden ones included.
fn tree(dir: &Scratch) -> Vec<String> {
    fn walk(base: &Path, dir: &Path, out: &mut Vec<String>) {
        for entry in std::fs::read_dir(dir).expect("read the test directory") {
            let path = entry.expect("directory entry").path();
            let rel = path.strip_prefix(base).expect("below the base");
            out.push(rel.to_string_lossy().into_owned());
            if path.is_dir() {
                walk(base, &path, out);
            }
        }
    }
    let mut out = Vec::new();
    walk(dir.path(), dir.path(), &mut out);
    out.sort();
    out
}

/// A CSV table: header line and numeric rows.
fn csv(text: &str) -> (String, Vec<Vec<f64>>) {
    let mut lines = text.lines();
    let header = lines.next().expect("a header line").to_string();
    let rows = lines
        .map(|l| {
            l.split(',')
                .map(|c| {
                    c.parse::<f64>()
                        .unwrap_or_else(|e| panic!("cell {c:?} in {l:?}: {e}"))
                })
                .collect()
        })
        .collect();
    (header, rows)
}

/// The numbers written in a line of text.
fn numbers(line: &str) -> Vec<f64> {
    line.split(|c: char| !(c.is_ascii_digit() || "+-.eE".contains(c)))
        .filter_map(|t| t.trim_end_matches('.').parse::<f64>().ok())
        .collect()
}

/// The line names the value as given: literally (any case), or as a number equal to it.
fn mentions_value(line: &str, value: &str) -> bool {
    if line.to_lowercase().contains(&value.to_lowercase()) {
        return true;
    }
    match value.parse::<f64>() {
        Ok(v) => numbers(line).contains(&v),
        Err(_) => false,
    }
}

/// The line states a valid range: the word "valid" (not as part of "invalid"), "expected" or
/// "possible values".
fn states_range(line: &str) -> bool {
    let lower = line.to_lowercase();
    let valid = lower
        .match_indices("valid")
        .any(|(i, _)| i < 2 || &lower[i - 2..i] != "in");
    valid || lower.contains("expected") || lower.contains("possible values")
}

/// The single line of stderr (fails if there is not exactly one).
fn one_line(run: &Run) -> String {
    let lines: Vec<&str> = run
        .stderr
        .lines()
        .filter(|l| !l.trim().is_empty())
        .collect();
    assert_eq!(
        lines.len(),
        1,
        "expected one line on stderr, got {:?}",
        run.stderr
    );
    lines[0].to_string()
}

/// A bad value: status 2, nothing on stdout, one line on stderr naming the flag and the value
/// (and, where `range`, the valid range).
fn assert_bad_value(dir: &Path, args: &[&str], flag: &str, value: &str, range: bool) {
    let run = talus(dir, args);
    assert_eq!(
        run.code, 2,
        "{args:?}: status {}, stderr {:?}",
        run.code, run.stderr
    );
    assert!(run.stdout.is_empty(), "{args:?} wrote to stdout");
    let line = one_line(&run);
    assert!(
        line.contains(flag),
        "{args:?}: {line:?} does not name {flag}"
    );
    assert!(
        mentions_value(&line, value),
        "{args:?}: {line:?} does not name the value {value}"
    );
    if range {
        assert!(
            states_range(&line),
            "{args:?}: {line:?} does not state the valid range"
        );
    }
}

const PAPER_SOLITARY: [&str; 7] = ["solitary", "--froude", "1.5", "--k", "1", "--alpha", "3"];

#[test]
fn solitary_profile_starts_at_the_crest_and_is_eq_67() {
    let dir = Scratch::new("solitary");
    let run = talus(dir.path(), &PAPER_SOLITARY);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let (header, rows) = csv(&run.stdout);
    assert_eq!(header, "chi,y");
    assert_eq!(rows.len(), 201, "the default is 201 points");
    // The crest: χ = 0 and y = F0²/K = 2.25 (the initial state: exact to round-off, 1e-15).
    assert_eq!(rows[0][0], 0.0);
    assert!((rows[0][1] - 2.25).abs() < 1e-15, "crest {}", rows[0][1]);
    // χ from 0 to the default 4, evenly.
    for (i, r) in rows.iter().enumerate() {
        assert!(
            (r[0] - 4.0 * i as f64 / 200.0).abs() < 1e-12,
            "row {i}: {r:?}"
        );
    }
    // Eq. (67), K = 1, α = 3, F0 = 1.5: y = 1 + 1.25 sech²(χ) (κ = (α/3)^½ = 1). The default
    // Dormand-Prince rtol 1e-12, with errors amplified at most e⁴ ≈ 55 over χ ≤ 4, gives ≲ 1e-10;
    // 1e-8 is safe. The profile falls monotonically towards the undisturbed depth 1.
    for w in rows.windows(2) {
        assert!(w[1][1] < w[0][1], "not decreasing: {w:?}");
    }
    for r in &rows {
        let exact = 1.0 + 1.25 / r[0].cosh().powi(2);
        assert!(
            (r[1] - exact).abs() < 1e-8,
            "chi {}: {} vs {exact}",
            r[0],
            r[1]
        );
        assert!(r[1] > 1.0);
    }
    let last = rows.last().expect("rows")[1];
    assert!(last - 1.0 < 0.002, "y(4) = {last} is not close to 1");

    // --out FILE: the same bytes in the file, nothing on stdout.
    let file = dir.file("wave.csv");
    let mut args = PAPER_SOLITARY.to_vec();
    let file_arg = file.to_string_lossy().into_owned();
    args.extend(["--out", &file_arg]);
    let to_file = talus(dir.path(), &args);
    assert_eq!(to_file.code, 0, "{}", to_file.stderr);
    assert!(to_file.stdout.is_empty());
    assert_eq!(
        std::fs::read(&file).expect("the output file"),
        run.stdout.as_bytes()
    );
    assert_eq!(
        tree(&dir),
        vec!["wave.csv".to_string()],
        "temporary files left"
    );
}

#[test]
fn overfall_profile_is_eq_71() {
    let dir = Scratch::new("overfall");
    let run = talus(
        dir.path(),
        &["overfall", "--k", "1", "--alpha", "3", "--bc=-3.5,0.958"],
    );
    assert_eq!(run.code, 0, "{}", run.stderr);
    let (header, rows) = csv(&run.stdout);
    assert_eq!(header, "s,y");
    // The boundary point (the initial state: exact to round-off, 1e-15).
    assert_eq!(rows[0][0], -3.5);
    assert!(
        (rows[0][1] - 0.958).abs() < 1e-15,
        "y(-3.5) = {}",
        rows[0][1]
    );
    assert_eq!(rows.last().expect("rows")[0], 0.0, "the brink");
    // Eq. (71) with the sign for a depth falling towards the brink:
    // y = 1 − (2 (λ/3)^½ / (C − s))², λ = 3K/α = 1, C = s_bc + 2 (λ/3)^½ / (1 − y_bc)^½.
    // Dormand-Prince at rtol 1e-12 on a profile without unstable modes: 1e-6 is generous.
    let lambda: f64 = 3.0 * 1.0 / 3.0;
    let a = 2.0 * (lambda / 3.0).sqrt();
    let c = -3.5 + a / (1.0 - 0.958f64).sqrt();
    for r in &rows {
        let exact = 1.0 - (a / (c - r[0])).powi(2);
        assert!(
            (r[1] - exact).abs() < 1e-6,
            "s {}: {} vs {exact}",
            r[0],
            r[1]
        );
    }
    for w in rows.windows(2) {
        assert!(w[1][0] > w[0][0] && w[1][1] < w[0][1], "{w:?}");
    }
}

/// The Gaussian hump of Sivakumaran et al. (1983), eq. (73): z_b = 0.20 exp(−½ (x/0.24)²) m.
fn bed(x: f64) -> f64 {
    0.20 * (-0.5 * (x / 0.24).powi(2)).exp()
}

const Q: f64 = 0.11197;

/// Checks the columns of a hump CSV that hold for any model: the header, x increasing from
/// −10 h_c, η = z_b + h to round-off, z_b the Gaussian hump, h > 0.
fn hump_rows(text: &str) -> Vec<Vec<f64>> {
    let (header, rows) = csv(text);
    assert_eq!(header, "x,zb,h,eta,pb");
    assert!(rows.len() > 100, "only {} rows", rows.len());
    let hc = (Q * Q / G).cbrt();
    assert!(
        (rows[0][0] + 10.0 * hc).abs() < 1e-12,
        "x starts at {}",
        rows[0][0]
    );
    for w in rows.windows(2) {
        assert!(w[1][0] > w[0][0], "x not increasing: {w:?}");
    }
    for r in &rows {
        assert_eq!(r.len(), 5);
        let (x, zb, h, eta, pb) = (r[0], r[1], r[2], r[3], r[4]);
        // Values below 1 m printed in their shortest exact form: round-off is below 1e-15 m.
        assert!(
            (eta - (zb + h)).abs() < 1e-15,
            "x {x}: eta {eta} vs zb + h {}",
            zb + h
        );
        assert!((zb - bed(x)).abs() < 1e-15, "x {x}: zb {zb} vs {}", bed(x));
        assert!(h > 0.0 && pb.is_finite(), "x {x}: h {h}, pb {pb}");
    }
    rows
}

/// The summary's numbers, which must be JSON numbers.
fn summary_numbers(path: &Path) -> (f64, f64, f64) {
    let text = std::fs::read_to_string(path).expect("the summary file");
    let v: serde_json::Value = serde_json::from_str(&text).expect("the summary is JSON");
    let num = |key: &str| {
        v.get(key)
            .and_then(serde_json::Value::as_f64)
            .unwrap_or_else(|| panic!("{key} is not a number in {text}"))
    };
    (
        num("upstream_depth"),
        num("crest_depth"),
        num("crest_bed_pressure_head"),
    )
}

/// The row at x = 0 (the crest), which the default grid of 401 points contains.
fn crest_row(rows: &[Vec<f64>]) -> &Vec<f64> {
    rows.iter().find(|r| r[0] == 0.0).expect("a row at x = 0")
}

#[test]
fn hump_boussinesq_columns_and_summary() {
    let dir = Scratch::new("hump");
    let run = talus(dir.path(), &["hump", "--summary", "s.json"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let rows = hump_rows(&run.stdout);
    let (h0, hc_depth, pb_crest) = summary_numbers(&dir.file("s.json"));
    // The summary is the profile's: the depth at x_start and at the crest, the bed pressure
    // there (the same integration; 1e-9 m covers any difference in output interpolation).
    assert!((rows[0][2] - h0).abs() < 1e-9, "{} vs {h0}", rows[0][2]);
    let crest = crest_row(&rows);
    assert!(
        (crest[2] - hc_depth).abs() < 1e-9,
        "{crest:?} vs {hc_depth}"
    );
    assert!(
        (crest[4] - pb_crest).abs() < 1e-9,
        "{crest:?} vs {pb_crest}"
    );
    // Physics: the transcritical flow comes from a subcritical upstream state (h0 > h_c), and
    // over the convex crest the centripetal acceleration lowers the bed pressure below the
    // hydrostatic value (p_b < h, eq. 75).
    let hc = (Q * Q / G).cbrt();
    assert!(h0 > hc, "upstream depth {h0} not subcritical (h_c {hc})");
    assert!(
        pb_crest < hc_depth,
        "p_b {pb_crest} >= h {hc_depth} at the crest"
    );
}

#[test]
fn hump_saint_venant_is_hydrostatic_and_critical_at_the_crest() {
    let dir = Scratch::new("hump-sv");
    let run = talus(
        dir.path(),
        &["hump", "--model", "saint-venant", "--summary", "s.json"],
    );
    assert_eq!(run.code, 0, "{}", run.stderr);
    let rows = hump_rows(&run.stdout);
    assert_eq!(rows.len(), 401, "the default 401 points");
    for r in &rows {
        assert_eq!(
            r[4], r[2],
            "p_b = h in the hydrostatic theory, x = {}",
            r[0]
        );
    }
    // Critical at the crest: h_c = (q²/g)^(1/3) (K = 1), to 1e-9 m.
    let hc = (Q * Q / G).cbrt();
    let (h0, crest_depth, pb) = summary_numbers(&dir.file("s.json"));
    assert!((crest_depth - hc).abs() < 1e-9, "{crest_depth} vs {hc}");
    assert!((pb - hc).abs() < 1e-9);
    assert!((rows[0][2] - h0).abs() < 1e-12);
    // Bernoulli: E = h + q²/(2 g h²) + z_b is constant, (3/2) h_c + a, to the precision of the
    // depths (bisected to neighbouring numbers: 1e-12 m covers the slope of E).
    let e = 1.5 * hc + 0.20;
    for r in &rows {
        let (h, zb) = (r[2], r[1]);
        let ep = h + Q * Q / (2.0 * G * h * h) + zb;
        assert!((ep - e).abs() < 1e-12, "x {}: E = {ep}, not {e}", r[0]);
    }
}

#[test]
fn bad_values_exit_2_with_one_line_naming_the_flag_the_value_and_the_range() {
    let dir = Scratch::new("bad-values");
    let d = dir.path();
    let sol = |extra: &[&'static str]| {
        let mut a = PAPER_SOLITARY.to_vec();
        a.extend_from_slice(extra);
        a
    };
    let with = |flag: &'static str, value: &'static str| {
        let mut a = PAPER_SOLITARY.to_vec();
        let i = a
            .iter()
            .position(|x| *x == flag)
            .expect("a flag of the paper case");
        a[i + 1] = value;
        a
    };
    assert_bad_value(d, &with("--froude", "-1"), "--froude", "-1", true);
    assert_bad_value(d, &with("--froude", "nan"), "--froude", "nan", true);
    assert_bad_value(d, &with("--k", "0"), "--k", "0", true);
    assert_bad_value(d, &with("--alpha", "-3"), "--alpha", "-3", true);
    assert_bad_value(d, &sol(&["--points", "1"]), "--points", "1", true);
    assert_bad_value(d, &sol(&["--rtol", "0"]), "--rtol", "0", true);
    let fall = ["overfall", "--k", "1", "--alpha", "3"];
    let mut a = fall.to_vec();
    a.push("--bc=-3.5,1.2");
    assert_bad_value(d, &a, "--bc", "1.2", true);
    let mut a = fall.to_vec();
    a.push("--bc=x");
    assert_bad_value(d, &a, "--bc", "x", true);
    assert_bad_value(d, &["hump", "--q", "-0.1"], "--q", "-0.1", true);
    assert_bad_value(d, &["hump", "--sigma", "0"], "--sigma", "0", true);
    // An unparsable number and an unknown flag: the flag and the value.
    assert_bad_value(d, &with("--froude", "abc"), "--froude", "abc", false);
    assert_bad_value(d, &sol(&["--bogus", "1"]), "--bogus", "--bogus", false);
    assert!(
        tree(&dir).is_empty(),
        "a failed command wrote {:?}",
        tree(&dir)
    );
}

#[test]
fn a_negative_step_is_a_bad_value() {
    // `--step -1` is parsed as a flag followed by a stray argument "-1" (the integrator flags
    // do not allow hyphen values, unlike the physical ones): the line then names neither the
    // flag nor a range. The flag must be validated whatever the method.
    let dir = Scratch::new("negative-step");
    let d = dir.path();
    for extra in [
        &["--method", "rk4", "--step", "-1"][..],
        &["--step", "-1"][..],
        &["--method", "rk4", "--step=-1"][..],
        &["--step=-1"][..],
    ] {
        let mut a = PAPER_SOLITARY.to_vec();
        a.extend_from_slice(extra);
        assert_bad_value(d, &a, "--step", "-1", true);
    }
}

#[test]
fn integrator_flags_are_validated_whatever_the_method() {
    // A tolerance is a bad value with RK4 too (and a step with Dormand-Prince): a flag the user
    // gave is never silently ignored when it is out of range.
    let dir = Scratch::new("ignored-flags");
    let d = dir.path();
    let cases: [(&[&str], &str, &str); 3] = [
        (&["--method", "rk4", "--rtol", "0"], "--rtol", "0"),
        (&["--method", "rk4", "--atol=-1"], "--atol", "-1"),
        (&["--step", "0"], "--step", "0"),
    ];
    for (extra, flag, value) in cases {
        let mut a = PAPER_SOLITARY.to_vec();
        a.extend_from_slice(extra);
        assert_bad_value(d, &a, flag, value, true);
    }
}

#[test]
fn a_missing_flag_is_named_on_its_one_line() {
    // clap reports a missing required argument on two lines ("the following required arguments
    // were not provided:" and then "  --froude <FROUDE>"); the binary keeps only the first, which
    // names nothing.
    let dir = Scratch::new("missing-flag");
    let run = talus(dir.path(), &["solitary", "--k", "1", "--alpha", "3"]);
    assert_eq!(run.code, 2);
    let line = one_line(&run);
    assert!(line.contains("--froude"), "{line:?} does not name --froude");
}

#[test]
fn a_bad_choice_lists_the_valid_ones() {
    // `--model foo`: the valid range is the list of models.
    let dir = Scratch::new("bad-choice");
    let run = talus(dir.path(), &["hump", "--model", "foo"]);
    assert_eq!(run.code, 2);
    let line = one_line(&run);
    assert!(line.contains("--model") && line.contains("foo"), "{line:?}");
    assert!(
        line.contains("boussinesq") && line.contains("saint-venant"),
        "{line:?} does not list the valid models"
    );
}

#[test]
fn an_f32_run_reports_the_value_as_given() {
    // The message must name the value the user gave, not its f32 rounding printed in full
    // (0.0000000009999999717180685 for 1e-9).
    let dir = Scratch::new("f32-value");
    let mut a = PAPER_SOLITARY.to_vec();
    a.extend(["--scalar", "f32", "--rtol", "1e-9"]);
    assert_bad_value(dir.path(), &a, "--rtol", "1e-9", true);
}

#[test]
fn no_solution_exits_3_with_one_line_saying_why() {
    let dir = Scratch::new("no-solution");
    let d = dir.path();
    // Eq. (66) has no solitary wave for F0 ≤ 1 or F0² ≤ K.
    for (f, k) in [("0.9", "1"), ("1.2", "1.5")] {
        let run = talus(d, &["solitary", "--froude", f, "--k", k, "--alpha", "3"]);
        assert_eq!(run.code, 3, "F0 {f}, K {k}: {}", run.stderr);
        assert!(run.stdout.is_empty());
        let line = one_line(&run);
        assert!(line.to_lowercase().contains("solitary wave"), "{line:?}");
        assert!(
            mentions_value(&line, f) && mentions_value(&line, k),
            "{line:?}"
        );
    }
    // K = 0.6, α = 4, y(−3.5) = 0.998: the depth vanishes before the brink, where eq. (72)
    // (through the boundary point) reaches y = 0: with λ = 3K/α, r = (3/λ)^½, b = (1 − K)^½,
    // s(y) = (1 − K y)^½ and g(v) = ln((v − b)/(v + b))/b, ς_end = ς_bc + (g(1) − g(s(y_bc)))/r.
    // The message must say where (printed to 6 decimals: 1e-5).
    let run = talus(
        d,
        &["overfall", "--k", "0.6", "--alpha", "4", "--bc=-3.5,0.998"],
    );
    assert_eq!(run.code, 3, "{}", run.stderr);
    assert!(run.stdout.is_empty());
    let line = one_line(&run);
    let (k, alpha, s_bc, y_bc) = (0.6f64, 4.0f64, -3.5f64, 0.998f64);
    let lambda = 3.0 * k / alpha;
    let (r, b) = ((3.0 / lambda).sqrt(), (1.0 - k).sqrt());
    let g = |v: f64| ((v - b) / (v + b)).ln() / b;
    let end = s_bc + (g(1.0) - g((1.0 - k * y_bc).sqrt())) / r;
    assert!((end + 0.0058).abs() < 1e-4, "closed form {end}");
    assert!(
        numbers(&line).iter().any(|v| (v - end).abs() < 1e-5),
        "{line:?} does not say the profile ends at {end:.6}"
    );
    assert!(tree(&dir).is_empty());
}

#[test]
fn failed_commands_leave_files_alone() {
    let dir = Scratch::new("whole-or-nothing");
    let d = dir.path();
    let failing: [(&[&str], i32); 4] = [
        (
            &["solitary", "--froude", "-1", "--k", "1", "--alpha", "3"],
            2,
        ),
        (
            &["solitary", "--froude", "0.9", "--k", "1", "--alpha", "3"],
            3,
        ),
        (
            &["overfall", "--k", "0.6", "--alpha", "4", "--bc=-3.5,0.998"],
            3,
        ),
        (&["hump", "--q", "-0.1"], 2),
    ];
    std::fs::write(dir.file("old.csv"), b"precious\n").expect("write");
    std::fs::write(dir.file("old.json"), b"{\"precious\": 1}\n").expect("write");
    let before = tree(&dir);
    for (args, code) in failing {
        let hump = args[0] == "hump";
        for (out, summary) in [("new.csv", "new.json"), ("old.csv", "old.json")] {
            let mut a = args.to_vec();
            a.extend(["--out", out]);
            if hump {
                a.extend(["--summary", summary]);
            }
            let run = talus(d, &a);
            assert_eq!(run.code, code, "{a:?}: {}", run.stderr);
            one_line(&run);
            assert_eq!(tree(&dir), before, "{a:?} changed the directory");
            assert_eq!(
                std::fs::read(dir.file("old.csv")).expect("old"),
                b"precious\n"
            );
            assert_eq!(
                std::fs::read(dir.file("old.json")).expect("old"),
                b"{\"precious\": 1}\n"
            );
        }
    }
}

#[test]
fn hump_writes_its_csv_and_summary_together() {
    let dir = Scratch::new("hump-both");
    let d = dir.path();
    let reference = talus(d, &["hump", "--model", "saint-venant"]);
    assert_eq!(reference.code, 0);
    let run = talus(
        d,
        &[
            "hump",
            "--model",
            "saint-venant",
            "--out",
            "h.csv",
            "--summary",
            "s.json",
        ],
    );
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert!(run.stdout.is_empty());
    assert_eq!(
        std::fs::read(dir.file("h.csv")).expect("csv"),
        reference.stdout.as_bytes()
    );
    summary_numbers(&dir.file("s.json"));
    assert_eq!(tree(&dir), vec!["h.csv".to_string(), "s.json".to_string()]);
}

/// `hump` with --out and --summary where one of them cannot be written: the command fails
/// (status 1, an I/O failure, one line) and writes neither; files that existed keep their
/// contents, and no temporary is left.
fn hump_writes_neither(test: &str, out: &str, summary: &str, make_dirs: &[&str]) {
    let dir = Scratch::new(test);
    for m in make_dirs {
        std::fs::create_dir_all(dir.file(m)).expect("mkdir");
    }
    let args = [
        "hump",
        "--model",
        "saint-venant",
        "--out",
        out,
        "--summary",
        summary,
    ];
    // First with no files there, then with old files in the writable place.
    let run = talus(dir.path(), &args);
    assert_eq!(run.code, 1, "{args:?}: status {}, {}", run.code, run.stderr);
    one_line(&run);
    let mut expected: Vec<String> = make_dirs.iter().map(|s| s.to_string()).collect();
    expected.sort();
    assert_eq!(tree(&dir), expected, "{args:?} wrote a file");

    for (p, old) in [(out, "old csv\n"), (summary, "old json\n")] {
        let _ = std::fs::write(dir.file(p), old);
    }
    let before = tree(&dir);
    let run = talus(dir.path(), &args);
    assert_eq!(run.code, 1, "{args:?}: {}", run.stderr);
    assert_eq!(tree(&dir), before, "{args:?} left a temporary");
    for (p, old) in [(out, "old csv\n"), (summary, "old json\n")] {
        if let Ok(text) = std::fs::read_to_string(dir.file(p)) {
            assert_eq!(text, old, "{p} was overwritten although {args:?} failed");
        }
    }
}

#[test]
fn hump_writes_neither_when_the_csv_cannot_be_staged() {
    hump_writes_neither("no-csv", "missing/h.csv", "s.json", &[]);
}

#[test]
fn hump_writes_neither_when_the_summary_cannot_be_staged() {
    hump_writes_neither("no-summary", "h.csv", "missing/s.json", &[]);
}

#[test]
fn hump_writes_neither_when_the_csv_path_is_a_directory() {
    // The CSV can be staged next to its destination, but the final rename onto a directory
    // fails, after the summary has already been renamed into place.
    hump_writes_neither("csv-is-dir", "sub", "s.json", &["sub"]);
}

#[test]
fn hump_writes_neither_when_the_summary_path_is_a_directory() {
    hump_writes_neither("summary-is-dir", "h.csv", "sub", &["sub"]);
}

#[test]
fn help_exits_0() {
    let dir = Scratch::new("help");
    let run = talus(dir.path(), &["--help"]);
    assert_eq!(run.code, 0);
    let text = run.stdout;
    for command in ["solitary", "overfall", "hump"] {
        assert!(text.contains(command), "--help does not list {command}");
    }
    let run = talus(dir.path(), &["solitary", "--help"]);
    assert_eq!(run.code, 0);
    assert!(run.stdout.contains("--froude"));
}
