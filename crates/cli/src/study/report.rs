//! The study's tables: `study.csv` (every measurement) and `study.md` (the equal-time ranking by
//! efficiency, the convergence ladder, and the fitted convergence slopes).

use super::{Measurement, ReferenceSource};
use radiant_render::output::atomic::write_atomically;
use std::io::Write;
use std::path::Path;

/// Writes every measurement as CSV. Numbers use Rust's shortest round-trip form, so a value read
/// back is the value measured.
pub fn write_csv(path: &Path, rows: &[Measurement]) -> Result<(), String> {
    let mut text = String::from("strategy,measure,spp,seconds,rmse,rel_mse,efficiency,image\n");
    for r in rows {
        text.push_str(&format!(
            "{},{},{},{:e},{:e},{:e},{:e},{}\n",
            r.strategy,
            r.kind,
            r.spp,
            r.seconds,
            r.rmse,
            r.rel_mse,
            r.efficiency,
            r.image.as_deref().unwrap_or("")
        ));
    }
    write_text(path, &text)
}

/// The equal-time rows, best efficiency first.
fn ranked(rows: &[Measurement]) -> Vec<&Measurement> {
    let mut equal: Vec<&Measurement> = rows.iter().filter(|r| r.kind == "equal-time").collect();
    equal.sort_by(|a, b| b.efficiency.total_cmp(&a.efficiency));
    equal
}

/// The Markdown table of the equal-time ranking.
pub fn ranking_table(rows: &[Measurement]) -> String {
    let equal = ranked(rows);
    let best = equal.first().map_or(1.0, |r| r.efficiency);
    let mut t = String::from(
        "| rank | strategy | spp | seconds | RMSE | relMSE | efficiency 1/(relMSE·s) | relative | slope |\n\
         |---:|---|---:|---:|---:|---:|---:|---:|---:|\n",
    );
    for (i, r) in equal.iter().enumerate() {
        let slope =
            convergence_slope(rows, &r.strategy).map_or("–".to_owned(), |s| format!("{s:.2}"));
        t.push_str(&format!(
            "| {} | {} | {} | {:.2} | {:.4e} | {:.4e} | {:.4e} | {:.3} | {slope} |\n",
            i + 1,
            r.strategy,
            r.spp,
            r.seconds,
            r.rmse,
            r.rel_mse,
            r.efficiency,
            r.efficiency / best
        ));
    }
    t
}

/// Least-squares slope of log relMSE against log seconds over a strategy's measurements (−1 for
/// an unbiased estimator whose variance falls as 1/time); `None` with fewer than 2 points.
pub fn convergence_slope(rows: &[Measurement], strategy: &str) -> Option<f64> {
    let points: Vec<(f64, f64)> = rows
        .iter()
        .filter(|r| r.strategy == strategy && r.seconds > 0.0 && r.rel_mse > 0.0)
        .map(|r| (r.seconds.ln(), r.rel_mse.ln()))
        .collect();
    if points.len() < 2 {
        return None;
    }
    let n = points.len() as f64;
    let (mx, my) = (
        points.iter().map(|p| p.0).sum::<f64>() / n,
        points.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let sxx: f64 = points.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = points.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    (sxx > 0.0).then(|| sxy / sxx)
}

/// (strategy, [(seconds, relMSE)]) per strategy in order of first appearance.
pub fn convergence_series(rows: &[Measurement]) -> Vec<(String, Vec<(f64, f64)>)> {
    let mut series: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    for r in rows {
        let point = (r.seconds, r.rel_mse);
        match series.iter_mut().find(|(name, _)| *name == r.strategy) {
            Some((_, points)) => points.push(point),
            None => series.push((r.strategy.clone(), vec![point])),
        }
    }
    series
}

/// Writes `study.md`.
pub fn write_markdown(
    path: &Path,
    scene: &Path,
    resolution: [u32; 2],
    time: f64,
    reference: &ReferenceSource,
    rows: &[Measurement],
) -> Result<(), String> {
    let mut t = format!(
        "# Strategy study: {}\n\n{}×{} pixels, {time} s of rendering per strategy.\n\n",
        scene.display(),
        resolution[0],
        resolution[1]
    );
    t.push_str(&match reference {
        ReferenceSource::File(p) => format!("Reference: `{}` (given).\n\n", p.display()),
        ReferenceSource::Rendered(strategy, spp, seconds) => format!(
            "Reference: **rendered by this study** (no `--reference` given) with the default \
             strategy `{strategy}` for {seconds:.1} s ({spp} spp), saved as `reference.exr`. \
             Its own noise is part of every error below.\n\n"
        ),
    });
    t.push_str(
        "## Equal time, ranked by efficiency\n\nrelMSE = mean((a − b)² / (b² + 10⁻²)), \
         efficiency = 1 / (relMSE · seconds); slope: fitted log relMSE against log seconds \
         (−1 for an unbiased estimator). Images: `equal-time-STRATEGY.exr`, \
         `equal-time.png`.\n\n",
    );
    t.push_str(&ranking_table(rows));
    t.push_str(
        "\n## Convergence ladder\n\n![relMSE against seconds](convergence.png)\n\n\
         | strategy | spp | seconds | RMSE | relMSE | efficiency |\n|---|---:|---:|---:|---:|---:|\n",
    );
    for r in rows {
        t.push_str(&format!(
            "| {} | {} | {:.3} | {:.4e} | {:.4e} | {:.4e} |\n",
            r.strategy, r.spp, r.seconds, r.rmse, r.rel_mse, r.efficiency
        ));
    }
    write_text(path, &t)
}

fn write_text(path: &Path, text: &str) -> Result<(), String> {
    write_atomically(path, |w| w.write_all(text.as_bytes())).map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(strategy: &str, seconds: f64, rel_mse: f64, kind: &'static str) -> Measurement {
        Measurement {
            strategy: strategy.into(),
            kind,
            spp: 1,
            seconds,
            rmse: rel_mse.sqrt(),
            rel_mse,
            efficiency: 1.0 / (rel_mse * seconds),
            image: None,
        }
    }

    #[test]
    fn slopes_rankings_and_series() {
        let rows = vec![
            row("a", 1.0, 1.0, "ladder"),
            row("a", 4.0, 0.25, "ladder"),
            row("a", 10.0, 0.1, "equal-time"),
            row("b", 1.0, 0.5, "ladder"),
            row("b", 10.0, 0.05, "equal-time"),
        ];
        assert!((convergence_slope(&rows, "a").unwrap() + 1.0).abs() < 1e-12);
        assert_eq!(convergence_slope(&rows, "c"), None);
        let table = ranking_table(&rows);
        let (b_at, a_at) = (table.find("| b |").unwrap(), table.find("| a |").unwrap());
        assert!(b_at < a_at, "{table}");
        let series = convergence_series(&rows);
        assert_eq!(series.len(), 2);
        assert_eq!(series[0].1.len(), 3);
    }
}
