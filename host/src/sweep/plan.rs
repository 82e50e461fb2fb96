//! Sweep plans (TOML): what to vary in a base scene, how many members, and which maps to make.
//! See [`super`] for the format; [`Plan::read`] validates a plan and [`Plan::members`] lists its
//! members, the same ones every time.

use super::design::{
    Layout, SOBOL_MAX_DIMENSIONS, SOBOL_MAX_POINTS, truncated_normal, unit_points,
};
use crate::failure::Failure;
use crate::scene::Scene;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Most members of one sweep.
pub const MAX_MEMBERS: usize = 100_000;

/// Most values of one list-varied key, strings of one choice, thresholds or quantiles.
pub const MAX_LIST: usize = 1000;

/// A plan as read from TOML.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanSpec {
    /// The base scene, relative to the plan file's directory.
    pub base: PathBuf,
    /// Members sampled from the `range` and `choice` keys (for each point of the factorial of
    /// the `values` keys); none: 1, and only without sampled keys.
    #[serde(default)]
    pub members: Option<usize>,
    /// Seed of the sampling (any u64).
    #[serde(default)]
    pub seed: u64,
    /// How the sampled keys are sampled.
    #[serde(default)]
    pub design: Design,
    /// Keys set in every member (dotted paths, as in `[[vary]]`), before the varied ones.
    #[serde(default)]
    pub set: toml::Table,
    /// The varied keys.
    #[serde(default)]
    pub vary: Vec<Vary>,
    /// The maps made of the members.
    #[serde(default)]
    pub maps: Maps,
}

/// The design of the sampled keys.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Design {
    /// A Latin hypercube: each key's range in `members` strata of equal probability, one
    /// member in each.
    #[default]
    LatinHypercube,
    /// Independent uniform points.
    MonteCarlo,
    /// An Owen-scrambled Sobol sequence (at most 65 536 members and 256 sampled keys).
    Sobol,
}

/// The distribution of a `range` key.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Distribution {
    /// Uniform on the range.
    #[default]
    Uniform,
    /// Normal of `mean` and `sd`, truncated to the range.
    Normal,
}

/// One varied key: exactly one of `values`, `range` or `choice`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Vary {
    /// The scene key by its dotted path (`material.mu`; `release.0.depth` for the first
    /// `[[release]]`).
    pub key: String,
    /// The values, each in every combination with the other list keys' (full factorial).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub values: Option<Vec<toml::Value>>,
    /// The range [lo, hi] sampled by the design.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub range: Option<[f64; 2]>,
    /// The distribution on the range (default uniform).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub distribution: Option<Distribution>,
    /// The mean of a normal distribution (in the key's unit).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mean: Option<f64>,
    /// The standard deviation of a normal distribution (> 0, in the key's unit).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sd: Option<f64>,
    /// Strings sampled by the design, each with equal probability.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub choice: Option<Vec<String>>,
}

/// The thresholds of the probability maps and the quantiles of the quantile maps.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Maps {
    /// Peak-depth thresholds (m), increasing, > 0.
    #[serde(default = "depths")]
    pub depth: Vec<f64>,
    /// Peak-speed thresholds (m/s), increasing, > 0.
    #[serde(default = "speeds")]
    pub speed: Vec<f64>,
    /// Peak impact-pressure thresholds (kPa), increasing, > 0.
    #[serde(default = "pressures")]
    pub pressure: Vec<f64>,
    /// Quantiles of the per-cell peak depth, speed and pressure, increasing, in [0, 1].
    #[serde(default = "quantiles")]
    pub quantiles: Vec<f64>,
}

fn depths() -> Vec<f64> {
    vec![0.5, 1.0]
}
fn speeds() -> Vec<f64> {
    vec![1.0, 5.0]
}
fn pressures() -> Vec<f64> {
    vec![3.0, 30.0]
}
fn quantiles() -> Vec<f64> {
    vec![0.5, 0.9]
}

impl Default for Maps {
    fn default() -> Self {
        Maps {
            depth: depths(),
            speed: speeds(),
            pressure: pressures(),
            quantiles: quantiles(),
        }
    }
}

/// One member: its id, its varied values (in plan order) and its scene.
#[derive(Debug, Clone, PartialEq)]
pub struct Member {
    /// Position in the plan (0-based): the order of members.csv.
    pub index: usize,
    /// `m0000`, `m0001`, … (more digits past 10 000 members).
    pub id: String,
    /// The value of each `[[vary]]` key, in plan order.
    pub values: Vec<toml::Value>,
    /// The member's scene as TOML text.
    pub text: String,
}

/// A validated plan.
#[derive(Debug, Clone)]
pub struct Plan {
    /// The plan as read.
    pub spec: PlanSpec,
    /// The plan file's text.
    pub text: String,
    /// The plan file's name (for messages and `sweep.json`).
    pub name: String,
    /// The base scene's path (resolved against the plan's directory).
    pub base: PathBuf,
    /// The directory the base scene's relative paths resolve against (the members' too).
    pub base_dir: PathBuf,
    /// The base scene file's text.
    pub base_text: String,
    /// The base scene with `[set]` written in, as TOML: the members' template, whose grid
    /// every member keeps.
    pub template: String,
    /// The `[set]` keys by their dotted paths, with their values.
    pub sets: Vec<(String, toml::Value)>,
    /// Every member, in order.
    pub members: Vec<Member>,
}

/// A bad plan: one line naming the key, the value and the valid range (exit status 2).
fn bad(plan: &str, key: &str, value: impl std::fmt::Display, valid: &str) -> Failure {
    Failure::input(format!(
        "invalid {key} in the plan {plan}: {value} (valid: {valid})"
    ))
}

/// A value as written in TOML (strings quoted), on one line.
pub fn show(v: &toml::Value) -> String {
    v.to_string().replace('\n', " ")
}

/// A value for members.csv: strings bare, numbers in TOML's form.
pub fn cell(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => s.clone(),
        other => show(other),
    }
}

/// Sets the scalar at the dotted path `key` of `root` (numeric segments index arrays) to
/// `value`; every segment but the last must exist, and the last must be absent or a scalar.
/// A float given for an integer key is rounded to the nearest integer.
pub fn set_path(root: &mut toml::Table, key: &str, value: toml::Value) -> Result<(), String> {
    let segments: Vec<&str> = key.split('.').collect();
    if segments.iter().any(|s| s.is_empty()) {
        return Err("an empty segment in the key".into());
    }
    let mut whole = toml::Value::Table(std::mem::take(root));
    let done = set_in(&mut whole, &segments, 0, value, key);
    if let toml::Value::Table(t) = whole {
        *root = t;
    }
    done
}

/// [`set_path`] below `here`, the value at `segments[..depth]`.
fn set_in(
    here: &mut toml::Value,
    segments: &[&str],
    depth: usize,
    value: toml::Value,
    key: &str,
) -> Result<(), String> {
    let seg = segments[depth];
    if depth + 1 == segments.len() {
        return match here {
            toml::Value::Table(t) => place(t, seg, value, key),
            toml::Value::Array(a) => match seg.parse::<usize>().ok().and_then(|i| a.get_mut(i)) {
                Some(s) if is_scalar(s) => {
                    *s = coerce(s, value);
                    Ok(())
                }
                Some(_) => Err(format!("{key} is a table or an array, not a scalar")),
                None => Err(format!("the base scene has no {key}")),
            },
            _ => Err(format!("the base scene has no {key}")),
        };
    }
    let path = segments[..=depth].join(".");
    let child = match here {
        toml::Value::Table(t) => t.get_mut(seg),
        toml::Value::Array(a) => seg.parse::<usize>().ok().and_then(|i| a.get_mut(i)),
        _ => None,
    };
    match child {
        Some(c) if !is_scalar(c) => set_in(c, segments, depth + 1, value, key),
        Some(_) => Err(format!("{path} is a value, not a table or an array")),
        None => Err(format!("the base scene has no {path}")),
    }
}

fn place(t: &mut toml::Table, last: &str, value: toml::Value, key: &str) -> Result<(), String> {
    match t.get_mut(last) {
        Some(s) if is_scalar(s) => {
            *s = coerce(s, value);
            Ok(())
        }
        Some(_) => Err(format!("{key} is a table or an array, not a scalar")),
        None => {
            t.insert(last.to_string(), value);
            Ok(())
        }
    }
}

fn is_scalar(v: &toml::Value) -> bool {
    !matches!(v, toml::Value::Table(_) | toml::Value::Array(_))
}

/// `value` in the type of `old` where a float meets an integer key (rounded).
fn coerce(old: &toml::Value, value: toml::Value) -> toml::Value {
    match (old, &value) {
        (toml::Value::Integer(_), toml::Value::Float(f)) if f.is_finite() => {
            toml::Value::Integer(f.round() as i64)
        }
        _ => value,
    }
}

/// The (dotted path, scalar) pairs of a `[set]` table: nested tables are path segments (so
/// `terrain.cellsize = 20.0` and `"terrain.cellsize" = 20.0` are the same).
fn flatten(prefix: &str, t: &toml::Table, out: &mut Vec<(String, toml::Value)>) {
    for (k, v) in t {
        let key = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        match v {
            toml::Value::Table(inner) => flatten(&key, inner, out),
            other => out.push((key, other.clone())),
        }
    }
}

/// A sampled key's distribution, validated.
#[derive(Debug, Clone)]
enum Sampled {
    Uniform(f64, f64),
    Normal {
        lo: f64,
        hi: f64,
        mean: f64,
        sd: f64,
    },
    Choice(Vec<String>),
}

impl Sampled {
    fn at(&self, u: f64) -> toml::Value {
        match self {
            Sampled::Uniform(lo, hi) => toml::Value::Float((lo + u * (hi - lo)).clamp(*lo, *hi)),
            Sampled::Normal { lo, hi, mean, sd } => {
                toml::Value::Float(truncated_normal(u, *mean, *sd, *lo, *hi))
            }
            Sampled::Choice(c) => {
                let k = ((u * c.len() as f64) as usize).min(c.len() - 1);
                toml::Value::String(c[k].clone())
            }
        }
    }
}

fn check_list(
    plan: &str,
    key: &str,
    list: &[f64],
    lo: f64,
    hi: f64,
    valid: &str,
) -> Result<(), Failure> {
    if list.len() > MAX_LIST {
        return Err(bad(
            plan,
            key,
            format!("{} entries", list.len()),
            &format!("at most {MAX_LIST}"),
        ));
    }
    let mut last = f64::NEG_INFINITY;
    for &v in list {
        if !(v.is_finite() && v > last && v >= lo && v <= hi) {
            return Err(bad(plan, key, v, valid));
        }
        last = v;
    }
    Ok(())
}

impl Plan {
    /// Reads and validates the plan file at `path`.
    pub fn read(path: &Path) -> Result<Plan, Failure> {
        let text = crate::io::input::read_text(path, "plan", crate::io::input::MAX_TEXT_BYTES)?;
        let dir = match path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let name = path.file_name().map_or_else(
            || path.display().to_string(),
            |n| n.to_string_lossy().into_owned(),
        );
        Plan::parse(&text, &name, &dir)
    }

    /// Validates the plan `text` named `name`, its base relative to `dir`.
    pub fn parse(text: &str, name: &str, dir: &Path) -> Result<Plan, Failure> {
        let spec: PlanSpec = toml::from_str(text).map_err(|e| {
            let msg = e.to_string().replace('\n', " ");
            Failure::input(format!(
                "{}: {}",
                crate::io::input::escape(name),
                crate::io::input::escape(msg.trim())
            ))
        })?;
        let p = name;
        let maps = &spec.maps;
        check_list(
            p,
            "maps.depth",
            &maps.depth,
            f64::MIN_POSITIVE,
            f64::MAX,
            "finite, > 0 m and increasing",
        )?;
        check_list(
            p,
            "maps.speed",
            &maps.speed,
            f64::MIN_POSITIVE,
            f64::MAX,
            "finite, > 0 m/s and increasing",
        )?;
        check_list(
            p,
            "maps.pressure",
            &maps.pressure,
            f64::MIN_POSITIVE,
            f64::MAX,
            "finite, > 0 kPa and increasing",
        )?;
        check_list(
            p,
            "maps.quantiles",
            &maps.quantiles,
            0.0,
            1.0,
            "0 <= q <= 1, increasing",
        )?;
        let base = dir.join(&spec.base);
        if !base.is_file() {
            return Err(bad(
                p,
                "base",
                format!("{:?}", spec.base.display().to_string()),
                "a scene file, relative to the plan's directory",
            ));
        }
        let base_text =
            crate::io::input::read_text(&base, "base scene", crate::io::input::MAX_TEXT_BYTES)?;
        Scene::from_toml(&base_text, &base.display().to_string())?;
        let base_dir = match std::path::absolute(&base)
            .map_err(|e| Failure::io(format!("cannot resolve {}: {e}", base.display())))?
            .parent()
        {
            Some(d) => d.to_path_buf(),
            None => PathBuf::from("/"),
        };
        let mut table: toml::Table = toml::from_str(&base_text)
            .map_err(|e| Failure::input(format!("{}: {e}", base.display())))?;
        // `[set]`, each key checked as a scene key.
        let mut sets = Vec::new();
        flatten("", &spec.set, &mut sets);
        let mut seen: Vec<String> = Vec::new();
        for (key, value) in &sets {
            set_path(&mut table, key, value.clone()).map_err(|e| {
                bad(
                    p,
                    &format!("set key {key:?}"),
                    show(value),
                    &format!("a scalar key of the base scene ({e})"),
                )
            })?;
            seen.push(key.clone());
        }
        let set_text = toml::to_string(&table).unwrap_or_default();
        Scene::from_toml(&set_text, "the base scene with [set]").map_err(|e| {
            bad(
                p,
                "set",
                "the base scene with it",
                &format!("keys and values the scene accepts: {}", e.message),
            )
        })?;
        // `[[vary]]`.
        let mut lists: Vec<(usize, Vec<toml::Value>)> = Vec::new();
        let mut sampled: Vec<(usize, Sampled, bool)> = Vec::new();
        if spec.vary.is_empty() {
            return Err(bad(p, "vary", "none", "at least one [[vary]] table"));
        }
        for (k, v) in spec.vary.iter().enumerate() {
            let what = |field: &str| format!("{field} of vary key {:?}", v.key);
            if seen.contains(&v.key) {
                return Err(bad(
                    p,
                    &what("key"),
                    format!("{:?}", v.key),
                    "each key varied or set once",
                ));
            }
            seen.push(v.key.clone());
            let given = [v.values.is_some(), v.range.is_some(), v.choice.is_some()];
            if given.iter().filter(|&&g| g).count() != 1 {
                return Err(bad(
                    p,
                    &format!("vary key {:?}", v.key),
                    "values, range and choice",
                    "exactly one of values, range or choice",
                ));
            }
            let normal_keys = v.distribution.is_some() || v.mean.is_some() || v.sd.is_some();
            if v.range.is_none() && normal_keys {
                return Err(bad(
                    p,
                    &what("distribution"),
                    "given",
                    "distribution, mean and sd only with range",
                ));
            }
            // The values whose types the scene must accept: all listed, or the range's ends.
            let probe: Vec<toml::Value> = if let Some(values) = &v.values {
                if values.is_empty() || values.len() > MAX_LIST {
                    return Err(bad(
                        p,
                        &what("values"),
                        format!("{} values", values.len()),
                        &format!("1 to {MAX_LIST} values"),
                    ));
                }
                if let Some(x) = values.iter().find(|x| !is_scalar(x)) {
                    return Err(bad(
                        p,
                        &what("values"),
                        show(x),
                        "scalars (numbers, strings, booleans)",
                    ));
                }
                lists.push((k, values.clone()));
                values.clone()
            } else if let Some([lo, hi]) = v.range {
                if !(lo.is_finite() && hi.is_finite() && lo < hi) {
                    return Err(bad(
                        p,
                        &what("range"),
                        format!("[{lo}, {hi}]"),
                        "[lo, hi], finite, lo < hi",
                    ));
                }
                let s = match v.distribution.unwrap_or_default() {
                    Distribution::Uniform => {
                        if v.mean.is_some() || v.sd.is_some() {
                            return Err(bad(
                                p,
                                &what("mean"),
                                "given",
                                "mean and sd only with distribution = \"normal\"",
                            ));
                        }
                        Sampled::Uniform(lo, hi)
                    }
                    Distribution::Normal => {
                        let mean = v.mean.unwrap_or(f64::NAN);
                        let sd = v.sd.unwrap_or(f64::NAN);
                        if !mean.is_finite() {
                            return Err(bad(
                                p,
                                &what("mean"),
                                mean,
                                "a finite mean with distribution = \"normal\"",
                            ));
                        }
                        if !(sd.is_finite() && sd > 0.0) {
                            return Err(bad(
                                p,
                                &what("sd"),
                                sd,
                                "a finite sd > 0 with distribution = \"normal\"",
                            ));
                        }
                        Sampled::Normal { lo, hi, mean, sd }
                    }
                };
                // A key the scene reads as an integer (a count) is sampled and rounded.
                let accepts = |value: toml::Value| -> bool {
                    let mut t = table.clone();
                    set_path(&mut t, &v.key, value).is_ok()
                        && toml::to_string(&t)
                            .ok()
                            .is_some_and(|text| Scene::from_toml(&text, "member").is_ok())
                };
                let (ilo, ihi) = (lo.round() as i64, hi.round() as i64);
                let integer = !accepts(toml::Value::Float(lo))
                    && accepts(toml::Value::Integer(ilo))
                    && accepts(toml::Value::Integer(ihi));
                sampled.push((k, s, integer));
                if integer {
                    vec![toml::Value::Integer(ilo), toml::Value::Integer(ihi)]
                } else {
                    vec![toml::Value::Float(lo), toml::Value::Float(hi)]
                }
            } else {
                let c = v.choice.clone().unwrap_or_default();
                if c.is_empty() || c.len() > MAX_LIST {
                    return Err(bad(
                        p,
                        &what("choice"),
                        format!("{} strings", c.len()),
                        &format!("1 to {MAX_LIST} strings"),
                    ));
                }
                sampled.push((k, Sampled::Choice(c.clone()), false));
                c.into_iter().map(toml::Value::String).collect()
            };
            for value in probe {
                let mut t = table.clone();
                set_path(&mut t, &v.key, value.clone()).map_err(|e| {
                    bad(p, &what("key"), format!("{:?}", v.key), &format!("a scalar key of the base scene by its dotted path, as release.0.depth ({e})"))
                })?;
                let text = toml::to_string(&t).unwrap_or_default();
                Scene::from_toml(&text, "member").map_err(|e| {
                    if e.message.contains("unknown field") {
                        bad(
                            p,
                            "vary key",
                            format!("{:?}", v.key),
                            &format!("a key the scene accepts: {}", e.message),
                        )
                    } else {
                        bad(
                            p,
                            &what("value"),
                            show(&value),
                            &format!("a value the scene's key accepts: {}", e.message),
                        )
                    }
                })?;
            }
        }
        let samples = match (sampled.is_empty(), spec.members) {
            (false, Some(n)) => n,
            (false, None) => {
                return Err(bad(
                    p,
                    "members",
                    "none",
                    "members >= 1 with a range or choice to sample",
                ));
            }
            (true, None) | (true, Some(1)) => 1,
            (true, Some(n)) => {
                return Err(bad(
                    p,
                    "members",
                    n,
                    "1 or none without a range or choice to sample (the values lists make the members)",
                ));
            }
        };
        let factorial = lists
            .iter()
            .try_fold(1_usize, |a, (_, l)| a.checked_mul(l.len()));
        let total = factorial
            .and_then(|f| f.checked_mul(samples))
            .filter(|t| (1..=MAX_MEMBERS).contains(t));
        let Some(total) = total else {
            return Err(bad(
                p,
                "members",
                format!("{samples} (times the factorial of the values lists)"),
                &format!("1 <= members x product of the values lists' lengths <= {MAX_MEMBERS}"),
            ));
        };
        if spec.design == Design::Sobol
            && (samples > SOBOL_MAX_POINTS || sampled.len() > SOBOL_MAX_DIMENSIONS)
        {
            return Err(bad(
                p,
                "design",
                format!(
                    "\"sobol\" with {samples} members of {} sampled keys",
                    sampled.len()
                ),
                &format!(
                    "\"sobol\" for at most {SOBOL_MAX_POINTS} members and {SOBOL_MAX_DIMENSIONS} sampled keys; \"latin-hypercube\" beyond"
                ),
            ));
        }
        let layout = match spec.design {
            Design::LatinHypercube => Layout::Latin,
            Design::MonteCarlo => Layout::Random,
            Design::Sobol => Layout::Sobol,
        };
        let points = unit_points(samples, sampled.len(), spec.seed, layout);
        let width = format!("{}", total - 1).len().max(4);
        let mut members = Vec::with_capacity(total);
        for index in 0..total {
            let (mut f, s) = (index / samples, index % samples);
            let mut values = vec![toml::Value::Boolean(false); spec.vary.len()];
            for (k, list) in lists.iter().rev() {
                values[*k] = list[f % list.len()].clone();
                f /= list.len();
            }
            for (d, (k, dist, integer)) in sampled.iter().enumerate() {
                values[*k] = match dist.at(points[s][d]) {
                    toml::Value::Float(x) if *integer => toml::Value::Integer(x.round() as i64),
                    other => other,
                };
            }
            let mut t = table.clone();
            for (v, value) in spec.vary.iter().zip(&values) {
                set_path(&mut t, &v.key, value.clone())
                    .map_err(|e| bad(p, "vary key", &v.key, &e))?;
            }
            // The value as the scene holds it (a float rounded for an integer key).
            let values = spec
                .vary
                .iter()
                .zip(values)
                .map(|(v, value)| lookup(&t, &v.key).unwrap_or(value))
                .collect();
            members.push(Member {
                index,
                id: format!("m{index:0width$}"),
                values,
                text: toml::to_string(&t)
                    .map_err(|e| Failure::io(format!("cannot render a member scene: {e}")))?,
            });
        }
        Ok(Plan {
            spec,
            text: text.to_string(),
            name: name.to_string(),
            base,
            base_dir,
            base_text,
            template: set_text,
            sets,
            members,
        })
    }

    /// The varied keys, in plan order.
    pub fn keys(&self) -> Vec<&str> {
        self.spec.vary.iter().map(|v| v.key.as_str()).collect()
    }

    /// The member of id `id`.
    pub fn member(&self, id: &str) -> Option<&Member> {
        let index: usize = id.strip_prefix('m')?.parse().ok()?;
        self.members.get(index).filter(|m| m.id == id)
    }
}

/// The value at the dotted path `key` of `root`.
fn lookup(root: &toml::Table, key: &str) -> Option<toml::Value> {
    let mut segments = key.split('.');
    let mut here = root.get(segments.next()?)?;
    for seg in segments {
        here = match here {
            toml::Value::Table(t) => t.get(seg)?,
            toml::Value::Array(a) => a.get(seg.parse::<usize>().ok()?)?,
            _ => return None,
        };
    }
    Some(here.clone())
}
