//! Laboratory data shipped with Talus, embedded in the binary at compile time.
//!
//! The files and their origin are in `host/data/`, each folder with its `SOURCE.txt`.

/// One measured point: abscissa (m) and value (m).
pub type Point = (f64, f64);

/// Sivakumaran, Tingsanchali & Hosking (1983), flow over a Gaussian hump, q = 0.11197 m²/s:
/// free-surface elevation η (m) against x (m), digitised (±2 mm).
pub const SIVAKUMARAN_ETA_CSV: &str =
    include_str!("../../data/sivakumaran1983_hump_digitized/free_surface_eta.csv");

/// The same experiment: bed pressure head p_b/(ρ g) (m) against x (m), digitised (±2 mm).
pub const SIVAKUMARAN_PB_CSV: &str =
    include_str!("../../data/sivakumaran1983_hump_digitized/bed_pressure_head.csv");

/// Parses a two-column CSV with a header line.
pub fn parse_xy(csv_text: &str) -> Result<Vec<Point>, String> {
    let mut rdr = csv::ReaderBuilder::new()
        .has_headers(true)
        .from_reader(csv_text.as_bytes());
    let mut out = Vec::new();
    for rec in rdr.records() {
        let rec = rec.map_err(|e| e.to_string())?;
        let get = |i: usize| -> Result<f64, String> {
            rec.get(i)
                .ok_or_else(|| format!("missing column {i}"))?
                .trim()
                .parse::<f64>()
                .map_err(|e| e.to_string())
        };
        out.push((get(0)?, get(1)?));
    }
    Ok(out)
}

/// The measured free surface η(x) over the hump.
pub fn sivakumaran_eta() -> Vec<Point> {
    parse_xy(SIVAKUMARAN_ETA_CSV).unwrap_or_default()
}

/// The measured bed pressure head p_b(x) over the hump.
pub fn sivakumaran_pb() -> Vec<Point> {
    parse_xy(SIVAKUMARAN_PB_CSV).unwrap_or_default()
}

/// Linear interpolation of the samples (`xs` increasing) at `x`; `None` outside their range.
pub fn interpolate(xs: &[f64], ys: &[f64], x: f64) -> Option<f64> {
    let i = xs.partition_point(|&v| v <= x);
    if i == 0 || i > xs.len() {
        return None;
    }
    if i == xs.len() {
        return (xs[i - 1] == x).then(|| ys[i - 1]);
    }
    let (x0, x1, y0, y1) = (xs[i - 1], xs[i], ys[i - 1], ys[i]);
    Some(y0 + (y1 - y0) * (x - x0) / (x1 - x0))
}

/// Root-mean-square difference between a computed profile (`xs`, `ys`) and the data points inside
/// its range, with the number of points used.
pub fn rms_against(xs: &[f64], ys: &[f64], data: &[Point]) -> (f64, usize) {
    let diffs: Vec<f64> = data
        .iter()
        .filter_map(|&(x, v)| interpolate(xs, ys, x).map(|c| c - v))
        .collect();
    if diffs.is_empty() {
        return (f64::NAN, 0);
    }
    let ms = diffs.iter().map(|d| d * d).sum::<f64>() / diffs.len() as f64;
    (ms.sqrt(), diffs.len())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_data_files_parse() {
        let eta = sivakumaran_eta();
        let pb = sivakumaran_pb();
        assert_eq!(eta.len(), 24);
        assert_eq!(pb.len(), 24);
        // Upstream, on the nearly flat bed, the pressure head equals the depth (~0.33 m).
        assert!((pb[0].1 - 0.3319).abs() < 1e-3);
    }

    #[test]
    fn interpolation_and_rms() {
        let xs = [0.0, 1.0, 2.0];
        let ys = [0.0, 2.0, 4.0];
        assert_eq!(interpolate(&xs, &ys, 0.5), Some(1.0));
        assert_eq!(interpolate(&xs, &ys, 2.0), Some(4.0));
        assert_eq!(interpolate(&xs, &ys, 2.5), None);
        assert_eq!(interpolate(&xs, &ys, -0.1), None);
        let (rms, n) = rms_against(&xs, &ys, &[(0.5, 2.0), (1.5, 3.0), (9.0, 0.0)]);
        assert_eq!(n, 2);
        assert!((rms - (0.5f64).sqrt()).abs() < 1e-15);
    }
}
