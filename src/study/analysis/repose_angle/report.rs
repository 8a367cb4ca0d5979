//! A measurement as a profile CSV, a profile plot with the fitted lines, and a markdown summary.

use std::fmt::Write;

use super::measurement::ReposeMeasurement;
use crate::study::plot::svg::{LinePlot, Series, SeriesStyle};

impl ReposeMeasurement {
    /// The surface profile as CSV: `sector,azimuth_deg,radial_m,height_m,in_fit`.
    pub fn profile_csv(&self) -> String {
        let mut s = String::from("sector,azimuth_deg,radial_m,height_m,in_fit\n");
        for p in &self.profile {
            let _ = writeln!(
                s,
                "{},{},{},{},{}",
                p.sector, p.azimuth_deg, p.radial_m, p.height_m, p.in_fit
            );
        }
        s
    }

    /// Profile (mm) with the fitted lines of the left/right pair 0 and the mean-angle line.
    pub fn profile_plot(&self) -> LinePlot {
        let mm = |v: f64| 1e3 * v;
        let outside: Vec<(f64, f64)> = self
            .profile
            .iter()
            .filter(|p| !p.in_fit)
            .map(|p| (mm(p.radial_m), mm(p.height_m)))
            .collect();
        let inside: Vec<(f64, f64)> = self
            .profile
            .iter()
            .filter(|p| p.in_fit)
            .map(|p| (mm(p.radial_m), mm(p.height_m)))
            .collect();
        let r_end = self.profile.iter().map(|p| p.radial_m).fold(0.0, f64::max);
        let mean_intercept =
            self.sectors.iter().map(|f| f.intercept_m).sum::<f64>() / self.sectors.len() as f64;
        let slope = -self.mean_angle_deg.to_radians().tan();
        let x_end = (mean_intercept / -slope).min(r_end);
        let mean_line = vec![
            (0.0, mm(mean_intercept)),
            (mm(x_end), mm(mean_intercept + slope * x_end)),
        ];
        let mut plot = LinePlot::new(
            format!(
                "Angle of repose {:.2}° ± {:.2}° ({} sectors)",
                self.mean_angle_deg,
                self.mean_se_deg,
                self.sectors.len()
            ),
            "radial distance from pile axis (mm)",
            "height above floor (mm)",
        )
        .with_series(
            Series::new(
                "surface, outside slope region",
                outside,
                SeriesStyle::Markers,
            )
            .with_color("#bbbbbb"),
        )
        .with_series(
            Series::new("surface, fitted", inside, SeriesStyle::Markers).with_color("#1f77b4"),
        );
        for f in &self.sectors {
            let line = vec![
                (0.0, mm(f.intercept_m)),
                (mm(x_end), mm(f.intercept_m + f.slope * x_end)),
            ];
            let label = if f.sector == 0 { "sector fits" } else { "" };
            plot =
                plot.with_series(Series::new(label, line, SeriesStyle::Line).with_color("#ff7f0e"));
        }
        plot.with_series(
            Series::new(
                format!("mean {:.2}°", self.mean_angle_deg),
                mean_line,
                SeriesStyle::DashedLine,
            )
            .with_color("black"),
        )
    }

    /// A short human-readable summary (markdown table of the sectors).
    pub fn summary_markdown(&self) -> String {
        let mut s = format!(
            "Angle of repose: **{:.2}°** (sector spread sd {:.2}°, standard error of the mean {:.2}°, \
             mean fit standard error {:.2}°); pile height {:.2} mm, axis ({:.2}, {:.2}) mm.\n\n",
            self.mean_angle_deg,
            self.sector_sd_deg,
            self.mean_se_deg,
            self.fit_se_deg,
            1e3 * self.pile_height_m,
            1e3 * self.axis_xy_m.0,
            1e3 * self.axis_xy_m.1
        );
        let rows: Vec<Vec<String>> = self
            .sectors
            .iter()
            .map(|f| {
                vec![
                    f.sector.to_string(),
                    format!("{:.1}", f.azimuth_deg),
                    format!("{:.2}", f.angle_deg),
                    format!("{:.2}", f.angle_se_deg),
                    f.points.to_string(),
                ]
            })
            .collect();
        s.push_str(&crate::engine::io::markdown_table(
            &["sector", "azimuth_deg", "angle_deg", "fit_se_deg", "points"],
            &rows,
        ));
        s.push('\n');
        for (k, (l, r)) in self.left_right_deg.iter().enumerate() {
            let _ = writeln!(
                s,
                "Left/right pair {k} (sectors {} / {k}): {l:.2}° / {r:.2}°, mean {:.2}°",
                k + self.left_right_deg.len(),
                0.5 * (l + r)
            );
        }
        s
    }
}
