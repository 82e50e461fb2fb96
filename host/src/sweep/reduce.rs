//! The reduction of a sweep's members to its output files (see [`super`] for the list).
//!
//! A [`Reducer`] is fed each member's outcome once, in any order ([`Reducer::add`]; a second
//! outcome of the same member, from a retried task, is ignored), and writes the files when all
//! are in ([`Reducer::finish`]). Nothing depends on the order of arrival: the exceedance maps
//! are integer counts per cell, the quantiles are taken over each cell's values sorted, and the
//! rows of `members.csv` are in id order; so the outputs are the same bytes whatever the order
//! or the number of workers.
//!
//! The quantile maps need every member's peak maps at the end, 3 × 8 bytes per cell and member:
//! they are streamed to a spill file as the members come in (each member at the place of its
//! index, so the file does not depend on the order of arrival either), not held in memory, and
//! read back a block of cells at a time, its values for every member within
//! [`QUANTILE_BLOCK_BYTES`]. Memory stays that block and the counts, whatever the number of
//! members; without quantiles (`quantiles = []`) there is no spill file.

use super::MemberOutcome;
use super::plan::{Plan, cell, show};
use crate::failure::Failure;
use crate::io::maps::{self, DepthMap};
use crate::io::output::write_all_atomic;
use crate::io::raster::{Georef, Raster};
use crate::io::raster_file::{Crs, raster_files};
use crate::scene::Scene;
use crate::simulate::checkpoint::{InputFile, input_files, sha256};
use crate::simulate::runout::areas_above;
use std::collections::{BTreeMap, BTreeSet};
use std::io::{Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The most bytes of members' values the quantile maps read back at once: a block of cells
/// times the successful members times 8 bytes.
pub const QUANTILE_BLOCK_BYTES: usize = 64 << 20;

/// The members' peak maps on disk for the quantiles: a temporary file, member `index` at byte
/// `index × 3 × cells × 8`, each of its three maps in turn as little-endian f64; removed when
/// dropped.
struct Spill {
    file: std::fs::File,
    path: PathBuf,
    cells: usize,
}

impl Spill {
    /// A new spill file for maps of `cells` cells, in the system's temporary directory.
    fn new(cells: usize) -> Result<Spill, Failure> {
        use std::sync::atomic::{AtomicUsize, Ordering};
        static NEXT: AtomicUsize = AtomicUsize::new(0);
        let n = NEXT.fetch_add(1, Ordering::Relaxed);
        let path =
            std::env::temp_dir().join(format!("talus-sweep-{}-{n}.peaks", std::process::id()));
        let file = std::fs::OpenOptions::new()
            .read(true)
            .write(true)
            .create_new(true)
            .open(&path)
            .map_err(|e| Failure::io(format!("cannot create {}: {e}", path.display())))?;
        Ok(Spill { file, path, cells })
    }

    fn io(&self, e: std::io::Error) -> Failure {
        Failure::io(format!("spill file {}: {e}", self.path.display()))
    }

    /// Writes member `index`'s three maps.
    fn write(&mut self, index: usize, maps: [&[f64]; 3]) -> Result<(), Failure> {
        let mut bytes = Vec::with_capacity(3 * self.cells * 8);
        for m in maps {
            for v in m {
                bytes.extend_from_slice(&v.to_le_bytes());
            }
        }
        let at = (index * 3 * self.cells * 8) as u64;
        let done = self
            .file
            .seek(SeekFrom::Start(at))
            .and_then(|_| self.file.write_all(&bytes));
        done.map_err(|e| self.io(e))
    }

    /// Member `index`'s values of field `f` at cells `range`, appended to `out`.
    fn read(
        &self,
        index: usize,
        f: usize,
        range: std::ops::Range<usize>,
        out: &mut Vec<f64>,
    ) -> Result<(), Failure> {
        let at = ((index * 3 + f) * self.cells + range.start) * 8;
        let mut bytes = vec![0u8; range.len() * 8];
        let mut file = &self.file;
        let done = file
            .seek(SeekFrom::Start(at as u64))
            .and_then(|_| file.read_exact(&mut bytes));
        done.map_err(|e| self.io(e))?;
        out.extend(
            bytes
                .chunks_exact(8)
                .map(|b| f64::from_le_bytes([b[0], b[1], b[2], b[3], b[4], b[5], b[6], b[7]])),
        );
        Ok(())
    }
}

impl Drop for Spill {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.path);
    }
}

/// The three mapped fields: name in file names, what it is, unit of its thresholds.
pub const FIELDS: [(&str, &str, &str); 3] = [
    ("depth", "peak depth", "m"),
    ("speed", "peak speed", "m/s"),
    ("pressure", "peak impact pressure", "kPa"),
];

/// A member's row of `members.csv` once it is in.
#[derive(Debug, Clone)]
struct Row {
    outcome: Result<Numbers, String>,
}

/// The key numbers of a successful member.
#[derive(Debug, Clone)]
struct Numbers {
    values: Vec<f64>,
    runout: [Option<f64>; 2],
    areas: Vec<f64>,
}

/// What a finished sweep did.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Finished {
    /// Members in the plan.
    pub members: usize,
    /// Members that failed (or whose outcome never came).
    pub failed: usize,
    /// The files written, in order.
    pub files: Vec<String>,
}

/// The reduction of a sweep (module documentation).
pub struct Reducer {
    plan: Arc<Plan>,
    nx: usize,
    ny: usize,
    georef: Georef,
    crs: Option<Crs>,
    solid: Vec<bool>,
    zb: Vec<f64>,
    inputs: Vec<InputFile>,
    /// Per field and threshold (depth first, then speed, pressure), the members exceeding it
    /// at each cell.
    counts: Vec<Vec<u32>>,
    /// The peak maps of the successful members on disk (only with quantiles), and their indices.
    spill: Option<Spill>,
    kept: BTreeSet<usize>,
    rows: BTreeMap<usize, Row>,
    ok: usize,
}

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

impl Reducer {
    /// A reducer for `plan`: the base scene (with `[set]`) is built for its grid, bed, walls and
    /// coordinate system, which every member must share; the input files of the members are
    /// hashed. The plan is shared (`Arc`) with whoever runs the members.
    pub fn new(plan: impl Into<Arc<Plan>>) -> Result<Reducer, Failure> {
        let plan: Arc<Plan> = plan.into();
        let template = Scene::from_toml(&plan.template, &plan.base.display().to_string())?;
        let built = template.build(&plan.base_dir)?;
        let (nx, ny) = built.grid.size();
        let maps = &plan.spec.maps;
        let thresholds = maps.depth.len() + maps.speed.len() + maps.pressure.len();
        let spill = if maps.quantiles.is_empty() {
            None
        } else {
            Some(Spill::new(nx * ny)?)
        };
        // The input files of every distinct set of string values.
        let mut seen: BTreeSet<Vec<String>> = BTreeSet::new();
        let mut inputs: BTreeMap<PathBuf, InputFile> = BTreeMap::new();
        for m in &plan.members {
            let strings: Vec<String> = m
                .values
                .iter()
                .filter_map(|v| v.as_str().map(str::to_string))
                .collect();
            if !seen.insert(strings) {
                continue;
            }
            let scene = Scene::from_toml(&m.text, &m.id)?;
            for f in input_files(&scene, &plan.base_dir)? {
                inputs.insert(f.path.clone(), f);
            }
        }
        Ok(Reducer {
            nx,
            ny,
            georef: built.georef,
            crs: built.crs.clone(),
            solid: built.solid.clone(),
            zb: built.grid.bed().to_vec(),
            inputs: inputs.into_values().collect(),
            counts: vec![vec![0; nx * ny]; thresholds],
            spill,
            kept: BTreeSet::new(),
            rows: BTreeMap::new(),
            ok: 0,
            plan,
        })
    }

    /// The plan.
    pub fn plan(&self) -> &Plan {
        &self.plan
    }

    /// Whether the member `id` is in.
    pub fn has(&self, id: &str) -> bool {
        self.plan
            .member(id)
            .is_some_and(|m| self.rows.contains_key(&m.index))
    }

    /// Takes in the outcome of the member `id` (an unknown id is an error; a second outcome of
    /// a member is ignored). A member whose grid is not the base scene's counts as failed.
    pub fn add(&mut self, id: &str, outcome: MemberOutcome) -> Result<(), Failure> {
        let Some(index) = self.plan.member(id).map(|m| m.index) else {
            return Err(Failure::input(format!(
                "invalid member id {id:?} (valid: m0000 to the plan's last, {})",
                self.plan.members.last().map_or("none", |m| m.id.as_str())
            )));
        };
        if self.rows.contains_key(&index) {
            return Ok(());
        }
        let g = &self.georef;
        let base = [g.xll, g.yll, g.cellsize, g.dy];
        let n = self.nx * self.ny;
        let outcome = outcome.and_then(|r| {
            let fits = [r.depth.len(), r.speed.len(), r.pressure_kpa.len()]
                .iter()
                .all(|&l| l == n);
            if (r.nx, r.ny) != (self.nx, self.ny) || r.georef != base || !fits {
                return Err(format!(
                    "the member's grid is {} x {} cells at {:?} (x, y, dx, dy), the base \
                     scene's {} x {} at {base:?} (valid: keys that keep the base scene's grid)",
                    r.nx, r.ny, r.georef, self.nx, self.ny
                ));
            }
            Ok(r)
        });
        let row = match outcome {
            Err(e) => Row { outcome: Err(e) },
            Ok(r) => {
                let maps = &self.plan.spec.maps;
                let fields: [(&Vec<f64>, &Vec<f64>); 3] = [
                    (&r.depth, &maps.depth),
                    (&r.speed, &maps.speed),
                    (&r.pressure_kpa, &maps.pressure),
                ];
                let cell_area = g.cellsize * g.dy;
                let mut areas = Vec::new();
                let mut c = 0;
                for (peak, thresholds) in fields {
                    for &t in thresholds {
                        for (count, &v) in self.counts[c].iter_mut().zip(peak) {
                            if v > t {
                                *count += 1;
                            }
                        }
                        c += 1;
                    }
                    areas.extend(
                        areas_above(peak, &self.solid, thresholds, cell_area)
                            .iter()
                            .map(|a| a.area_m2),
                    );
                }
                let numbers = Numbers {
                    values: vec![
                        r.volume_m3,
                        r.steps as f64,
                        r.peak_depth_m,
                        r.peak_speed_m_s,
                        r.peak_pressure_kpa,
                    ],
                    runout: [r.runout_length_m, r.travel_angle_deg],
                    areas,
                };
                self.ok += 1;
                if let Some(spill) = &mut self.spill {
                    spill.write(index, [&r.depth, &r.speed, &r.pressure_kpa])?;
                    self.kept.insert(index);
                }
                Row {
                    outcome: Ok(numbers),
                }
            }
        };
        self.rows.insert(index, row);
        Ok(())
    }

    /// The header of `members.csv`.
    fn header(&self) -> Vec<String> {
        let mut h: Vec<String> = vec!["id".into()];
        h.extend(self.plan.keys().iter().map(|k| k.to_string()));
        for s in [
            "status",
            "error",
            "scene_sha256",
            "volume_m3",
            "steps",
            "peak_depth_m",
            "peak_speed_m_s",
            "peak_pressure_kpa",
            "runout_length_m",
            "travel_angle_deg",
        ] {
            h.push(s.into());
        }
        let maps = &self.plan.spec.maps;
        for ((name, _, _), list) in FIELDS
            .iter()
            .zip([&maps.depth, &maps.speed, &maps.pressure])
        {
            for t in list {
                h.push(format!("area_{name}_gt_{t}_m2"));
            }
        }
        h
    }

    /// `members.csv`.
    fn members_csv(&self) -> Vec<u8> {
        let mut w = csv::Writer::from_writer(Vec::new());
        let header = self.header();
        // Writing to a Vec cannot fail.
        let _ = w.write_record(&header);
        for m in &self.plan.members {
            let mut rec: Vec<String> = vec![m.id.clone()];
            rec.extend(m.values.iter().map(cell));
            let sha = hex(&sha256(m.text.as_bytes()));
            match self.rows.get(&m.index).map(|r| &r.outcome) {
                Some(Ok(n)) => {
                    rec.extend(["ok".to_string(), String::new(), sha]);
                    rec.extend(n.values.iter().map(|v| format!("{v}")));
                    rec.extend(
                        n.runout
                            .iter()
                            .map(|v| v.map_or_else(String::new, |x| format!("{x}"))),
                    );
                    rec.extend(n.areas.iter().map(|v| format!("{v}")));
                }
                other => {
                    let e = match other {
                        Some(Err(e)) => e.clone(),
                        _ => "no outcome reached the reducer".to_string(),
                    };
                    rec.extend(["failed".to_string(), e.replace('\n', " "), sha]);
                    rec.resize(header.len(), String::new());
                }
            }
            let _ = w.write_record(&rec);
        }
        w.into_inner().unwrap_or_default()
    }

    fn raster(&self, data: Vec<f64>) -> Raster {
        Raster {
            ncols: self.nx,
            nrows: self.ny,
            georef: self.georef,
            data: data
                .into_iter()
                .zip(&self.solid)
                .map(|(v, &wall)| if wall { f64::NAN } else { v })
                .collect(),
        }
    }

    /// The probability maps: (stem, what, threshold with unit, probabilities).
    fn probabilities(&self) -> Vec<(String, String, Vec<f64>)> {
        let maps = &self.plan.spec.maps;
        let mut out = Vec::new();
        let mut c = 0;
        for ((name, what, unit), list) in
            FIELDS
                .iter()
                .zip([&maps.depth, &maps.speed, &maps.pressure])
        {
            for t in list {
                let p: Vec<f64> = self.counts[c]
                    .iter()
                    .map(|&k| {
                        if self.ok == 0 {
                            f64::NAN
                        } else {
                            f64::from(k) / self.ok as f64
                        }
                    })
                    .collect();
                out.push((
                    format!("p_{name}_gt_{t}"),
                    format!("P({what} > {t} {unit})"),
                    p,
                ));
                c += 1;
            }
        }
        out
    }

    /// The quantile maps: (stem, values); quantile q of a cell's n values sorted x₀ ≤ … ≤
    /// xₙ₋₁ is x_l + (h − l)(x_{l+1} − x_l), h = (n − 1) q, l = ⌊h⌋.
    fn quantiles(&self) -> Result<Vec<(String, Vec<f64>)>, Failure> {
        let qs = &self.plan.spec.maps.quantiles;
        let cells = self.nx * self.ny;
        let mut out = Vec::new();
        let Some(spill) = &self.spill else {
            return Ok(out);
        };
        let members = self.kept.len();
        // Cells per block: every member's values of a block within QUANTILE_BLOCK_BYTES.
        let block = (QUANTILE_BLOCK_BYTES / (8 * members.max(1))).clamp(1, cells.max(1));
        let mut values = Vec::with_capacity(members);
        let mut column = Vec::with_capacity(block * members);
        for (f, (name, _, _)) in FIELDS.iter().enumerate() {
            let mut maps: Vec<Vec<f64>> = vec![vec![f64::NAN; cells]; qs.len()];
            let mut start = 0;
            while start < cells {
                let range = start..(start + block).min(cells);
                column.clear();
                for &index in &self.kept {
                    spill.read(index, f, range.clone(), &mut column)?;
                }
                let width = range.len();
                for (c, k) in range.clone().enumerate() {
                    values.clear();
                    values.extend((0..members).map(|m| column[m * width + c]));
                    values.sort_by(f64::total_cmp);
                    if values.is_empty() {
                        continue;
                    }
                    for (map, &q) in maps.iter_mut().zip(qs) {
                        let h = (values.len() - 1) as f64 * q;
                        let l = (h.floor() as usize).min(values.len() - 1);
                        let u = (l + 1).min(values.len() - 1);
                        map[k] = values[l] + (h - l as f64) * (values[u] - values[l]);
                    }
                }
                start = range.end;
            }
            for (map, q) in maps.into_iter().zip(qs) {
                out.push((format!("q_{name}_{q}"), map));
            }
        }
        Ok(out)
    }

    /// `sweep.json`.
    fn sweep_json(&self, files: &[String]) -> Result<Vec<u8>, Failure> {
        let rel = |p: &Path| -> String {
            p.strip_prefix(&self.plan.base_dir)
                .unwrap_or(p)
                .display()
                .to_string()
        };
        let failures: Vec<serde_json::Value> = self
            .plan
            .members
            .iter()
            .filter_map(|m| match self.rows.get(&m.index).map(|r| &r.outcome) {
                Some(Ok(_)) => None,
                Some(Err(e)) => Some(serde_json::json!({"id": m.id, "error": e})),
                None => {
                    Some(serde_json::json!({"id": m.id, "error": "no outcome reached the reducer"}))
                }
            })
            .collect();
        let spec = &self.plan.spec;
        let v = serde_json::json!({
            "talus_version": env!("CARGO_PKG_VERSION"),
            "plan": {
                "name": self.plan.name,
                "sha256": hex(&sha256(self.plan.text.as_bytes())),
                "text": self.plan.text,
            },
            "base": {
                "path": spec.base.display().to_string(),
                "sha256": hex(&sha256(self.plan.base_text.as_bytes())),
            },
            "inputs": self.inputs.iter().map(|f| serde_json::json!({
                "path": rel(&f.path),
                "sha256": hex(&f.sha256),
            })).collect::<Vec<_>>(),
            "design": spec.design,
            "seed": spec.seed,
            "keys": self.plan.keys(),
            "set": self.plan.sets.iter().map(|(k, v)| serde_json::json!({"key": k, "value": show(v)})).collect::<Vec<_>>(),
            "members": self.plan.members.len(),
            "succeeded": self.ok,
            "failed": failures.len(),
            "failures": failures,
            "grid": {"nx": self.nx, "ny": self.ny, "xllcorner": self.georef.xll, "yllcorner": self.georef.yll, "dx": self.georef.cellsize, "dy": self.georef.dy},
            "maps": spec.maps,
            "files": files,
            "units": "depth m, speed m/s, pressure kPa (impact rho |u|^2), probabilities as fractions of the successful members, areas m^2",
        });
        serde_json::to_vec_pretty(&v)
            .map_err(|e| Failure::io(format!("cannot render sweep.json: {e}")))
    }

    /// Every output file in memory, `sweep.json` last (module documentation of [`super`]).
    pub fn render(&self) -> Result<Vec<(String, Vec<u8>)>, Failure> {
        let mut files = vec![("members.csv".to_string(), self.members_csv())];
        let crs = self.crs.as_ref();
        let probabilities = self.probabilities();
        let name = self
            .plan
            .name
            .strip_suffix(".toml")
            .unwrap_or(&self.plan.name);
        let plan = maps::Plan {
            nx: self.nx,
            ny: self.ny,
            xll: self.georef.xll,
            yll: self.georef.yll,
            dx: self.georef.cellsize,
            dy: self.georef.dy,
            zb: &self.zb,
            solid: &self.solid,
        };
        let mut pngs = Vec::new();
        for (stem, what, p) in probabilities {
            let raster = self.raster(p);
            files.extend(raster_files(&stem, &raster, crs)?);
            let shown: Vec<f64> = raster
                .data
                .iter()
                .map(|v| if v.is_finite() { *v } else { 0.0 })
                .collect();
            let title = format!("{name}: {what}");
            let subtitle = format!(
                "fraction of the {} successful members of {}; colour on a square-root scale; 0 not coloured",
                self.ok,
                self.plan.members.len()
            );
            let png = maps::render(&DepthMap {
                title: &title,
                subtitle: &subtitle,
                plan,
                depth: &shown,
                final_depth: &[],
                threshold: 0.0,
                label: "probability",
                name: "probability of exceedance",
            })?;
            pngs.push((format!("{stem}.png"), png));
        }
        for (stem, q) in self.quantiles()? {
            files.extend(raster_files(&stem, &self.raster(q), crs)?);
        }
        files.extend(pngs);
        let mut names: Vec<String> = files.iter().map(|(n, _)| n.clone()).collect();
        names.push("sweep.json".to_string());
        files.push(("sweep.json".to_string(), self.sweep_json(&names)?));
        Ok(files)
    }

    /// Writes the output files into `dir` (created if missing) as one set, `sweep.json` last
    /// ([`write_all_atomic`]). Members whose outcome never came are recorded as failed.
    pub fn finish(&self, dir: &Path) -> Result<Finished, Failure> {
        let files = self.render()?;
        std::fs::create_dir_all(dir)
            .map_err(|e| Failure::io(format!("cannot create directory {}: {e}", dir.display())))?;
        let paths: Vec<PathBuf> = files.iter().map(|(n, _)| dir.join(n)).collect();
        let pairs: Vec<(&Path, &[u8])> = paths
            .iter()
            .zip(&files)
            .map(|(p, (_, b))| (p.as_path(), b.as_slice()))
            .collect();
        write_all_atomic(&pairs)?;
        Ok(Finished {
            members: self.plan.members.len(),
            failed: self.plan.members.len() - self.ok,
            files: files.into_iter().map(|(n, _)| n).collect(),
        })
    }
}

#[cfg(test)]
mod spill_tests {
    use super::Spill;

    #[test]
    fn members_written_in_any_order_read_back_by_index_and_block() {
        let mut s = Spill::new(5).unwrap();
        let map = |m: usize, f: usize| -> Vec<f64> {
            (0..5)
                .map(|c| (100 * m + 10 * f + c) as f64 + 0.25)
                .collect()
        };
        for m in [2, 0, 1] {
            let (a, b, c) = (map(m, 0), map(m, 1), map(m, 2));
            s.write(m, [&a, &b, &c]).unwrap();
        }
        for m in 0..3 {
            for f in 0..3 {
                let mut out = Vec::new();
                s.read(m, f, 1..4, &mut out).unwrap();
                assert_eq!(out, map(m, f)[1..4].to_vec());
            }
        }
        let path = s.path.clone();
        assert!(path.exists());
        drop(s);
        assert!(!path.exists(), "the spill file is removed");
    }
}
