//! Cells and CSV text of the tools section: a mean ± half width, a CSV table, the drift cell of
//! a tool, the force series of a tool's runs, a range of heights in millimetres.

use crate::study::experiments::study::ToolSummary;

/// `m ± h` at `digits` decimals.
pub(super) fn pm(m: f64, h: f64, digits: usize) -> String {
    format!("{m:.digits$} ± {h:.digits$}")
}

/// A CSV table: the header line, then one line per row.
pub(super) fn csv(header: &str, rows: &[Vec<String>]) -> String {
    let mut s = format!("{header}\n");
    for r in rows {
        s.push_str(&r.join(","));
        s.push('\n');
    }
    s
}

/// The sweep table's drift cell: mean relative change across the window over the seeds, and
/// how many seeds' windows are steady.
pub(super) fn drift_cell(s: &ToolSummary) -> String {
    format!(
        "{:+.0} % ({}/{})",
        100.0 * mean_relative_drift(s),
        s.runs.iter().filter(|r| r.drift.steady).count(),
        s.runs.len()
    )
}

/// The mean over a tool's seeds of the relative change across the window.
pub(super) fn mean_relative_drift(s: &ToolSummary) -> f64 {
    s.runs.iter().map(|r| r.drift.relative_change).sum::<f64>() / s.runs.len().max(1) as f64
}

/// CSV of −F_x every step for each seed's run of one tool: time (s), travel (m), one column per
/// seed (rows up to the shortest run).
pub(super) fn force_series_csv(s: &ToolSummary, speed_m_s: f64) -> String {
    let header = std::iter::once("time_s,travel_m".to_string())
        .chain(s.runs.iter().map(|r| format!("minus_fx_n_seed{}", r.seed)))
        .collect::<Vec<_>>()
        .join(",");
    let n = s.runs.iter().map(|r| r.series.len()).min().unwrap_or(0);
    let rows: Vec<Vec<String>> = (0..n)
        .map(|i| {
            let t = s.runs[0].series[i].0;
            let mut row = vec![t.to_string(), (speed_m_s * t).to_string()];
            row.extend(s.runs.iter().map(|r| r.series[i].1.to_string()));
            row
        })
        .collect();
    csv(&header, &rows)
}

/// The range of heights (m) as "min–max mm", one decimal; one value alone if they are equal.
pub(super) fn mm_range(heights_m: impl Iterator<Item = f64>) -> String {
    let (lo, hi) = heights_m.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), z| {
        (lo.min(z), hi.max(z))
    });
    let (lo, hi) = (format!("{:.1}", lo * 1e3), format!("{:.1}", hi * 1e3));
    if lo == hi {
        format!("{lo} mm")
    } else {
        format!("{lo}–{hi} mm")
    }
}

#[cfg(test)]
mod tests {
    use super::mm_range;

    #[test]
    fn mm_range_prints_millimetres_and_collapses_equal_ends() {
        assert_eq!(
            mm_range([0.0377, 0.0382, 0.0380].into_iter()),
            "37.7–38.2 mm"
        );
        assert_eq!(mm_range([0.05704, 0.05696].into_iter()), "57.0 mm");
    }
}
