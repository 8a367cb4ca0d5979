//! The SVG plots' layout, checked on every plot kind the commands write, from synthetic data:
//! the legend stands outside the plotting area, every title line fits the canvas, a line series
//! of one point is drawn as a marker, and an interval is a filled polygon.
//!
//! With `SANDFISH_PLOT_DIR` set, the gallery is also written there as SVG files, to render
//! (`rsvg-convert -o x.png x.svg`) and look at.

use sandfish::study::analysis::repose_angle::{
    ReposeOptions, measure_repose_angle, synthetic_cone_pile,
};
use sandfish::study::plot::svg::{Band, HeatMap, LinePlot, Series, SeriesStyle};
use sandfish::study::plot::text::text_width_px;

/// One plot of each kind, shaped like the commands' plots (their titles, labels and styles).
fn gallery() -> Vec<(&'static str, String)> {
    let pile = synthetic_cone_pile(38.0, 0.03, (0.0, 0.0), 4).unwrap();
    let profile = measure_repose_angle(&pile, &ReposeOptions::default())
        .unwrap()
        .profile_plot();
    vec![
        ("profile", profile.to_svg()),
        ("parity", parity().to_svg()),
        ("sweep", sweep().to_svg()),
        ("swing", swing().to_svg()),
        ("swing_narrow", {
            let mut narrow = swing();
            narrow.width_px = 300.0;
            narrow.to_svg()
        }),
        ("one_point", one_point().to_svg()),
        ("heat_map", heat_map().to_svg().unwrap()),
    ]
}

/// `calibrate`'s parity plot: four marker tables and y = x.
fn parity() -> LinePlot {
    let mut plot = LinePlot::new(
        "Repose angle: sandfish (quick scale) vs the paper's EDEM runs",
        "paper's angle (°)",
        "sandfish angle (°)",
    )
    .with_series(
        Series::new(
            "y = x",
            vec![(20.0, 20.0), (48.0, 48.0)],
            SeriesStyle::DashedLine,
        )
        .with_color("#7f7f7f"),
    );
    for (k, (label, color)) in [
        ("Table 5 (Plackett–Burman)", "#1f77b4"),
        ("Table 7 (steepest ascent)", "#2ca02c"),
        ("Table 8 (Box–Behnken)", "#d62728"),
        ("Table 9 (calibrated)", "#000000"),
    ]
    .into_iter()
    .enumerate()
    {
        let points = (0..12)
            .map(|i| {
                let x = 20.0 + 2.3 * i as f64 + k as f64;
                (x, x + 3.0 * ((i * 7 + k) as f64).sin())
            })
            .collect();
        plot = plot.with_series(Series::new(label, points, SeriesStyle::Markers).with_color(color));
    }
    plot
}

/// `tools`' wedge sweep: the seed mean with its 95 % band, the paper's points and the model.
fn sweep() -> LinePlot {
    let angles = [20.0, 30.0, 40.0, 50.0, 60.0, 70.0, 80.0, 90.0];
    let mean = |a: f64| 0.6 + 0.01 * a;
    LinePlot::new(
        "Wedge resistance normalised to 40° (reference preset)",
        "included wedge angle α (°)",
        "R / R(40°)",
    )
    .with_band(Band::new(
        "sandfish 95 % interval",
        angles
            .iter()
            .map(|&a| (a, mean(a) - 0.08, mean(a) + 0.08))
            .collect(),
        "#1f77b4",
    ))
    .with_series(
        Series::new(
            "sandfish (mean of seeds)",
            angles.iter().map(|&a| (a, mean(a))).collect(),
            SeriesStyle::LineAndMarkers,
        )
        .with_color("#1f77b4"),
    )
    .with_series(Series::new(
        "paper (Figure 10)",
        angles.iter().map(|&a| (a, 0.55 + 0.012 * a)).collect(),
        SeriesStyle::LineAndMarkers,
    ))
    .with_series(Series::new(
        "eqs 6–10, face α/2, φ = atan 0.7, τs = G",
        (20..=90)
            .map(|a| (f64::from(a), 0.7 + 0.0075 * f64::from(a)))
            .collect(),
        SeriesStyle::Line,
    ))
}

/// `tools`' swing plot: a long title over two time series.
fn swing() -> LinePlot {
    let t = |k: usize| k as f64 * 0.01;
    LinePlot::new(
        "Sandfish body: lateral pressure on the front flanks (1/16-period means, mean of 6 seeds)",
        "time (s)",
        "pressure (Pa)",
    )
    .with_series(Series::new(
        "left flank",
        (0..80)
            .map(|k| (t(k), 12_000.0 + 9_000.0 * (6.0 * t(k)).sin()))
            .collect(),
        SeriesStyle::Line,
    ))
    .with_series(Series::new(
        "right flank",
        (0..80)
            .map(|k| (t(k), 12_000.0 - 9_000.0 * (6.0 * t(k)).sin()))
            .collect(),
        SeriesStyle::Line,
    ))
}

/// A one-seed run: every series and the band have a single point.
fn one_point() -> LinePlot {
    LinePlot::new("One seed", "included wedge angle α (°)", "R / R(40°)")
        .with_band(Band::new(
            "95 % interval",
            vec![(40.0, 0.9, 1.1)],
            "#1f77b4",
        ))
        .with_series(Series::new("mean", vec![(40.0, 1.0)], SeriesStyle::Line))
        .with_series(Series::new(
            "paper",
            vec![(40.0, 1.05)],
            SeriesStyle::DashedLine,
        ))
}

/// `tools`' pressure map on a wedge face, one empty cell.
fn heat_map() -> HeatMap {
    let (nx, ny) = (10, 10);
    let values = (0..nx * ny)
        .map(|k| {
            if k == 37 {
                f64::NAN
            } else {
                20_000.0 + 1_500.0 * (k % nx) as f64 + 300.0 * (k / nx) as f64
            }
        })
        .collect();
    HeatMap {
        title: "wedge serrated_c: mean pressure on the upper face, stable window".into(),
        x_label: "u along the face from the tip (mm)".into(),
        y_label: "w across the face (mm)".into(),
        value_label: "pressure (Pa)".into(),
        x_edges: (0..=nx).map(|i| 8.0 * i as f64).collect(),
        y_edges: (0..=ny).map(|j| 10.0 * j as f64 - 50.0).collect(),
        values,
        width_px: 640.0,
        height_px: 480.0,
    }
}

/// The numeric attribute `name` of the first element starting with `open`.
fn attr(svg: &str, open: &str, name: &str) -> Option<f64> {
    let start = svg.find(open)?;
    let tag = &svg[start..start + svg[start..].find('>')?];
    let key = format!(" {name}=\"");
    let at = tag.find(&key)? + key.len();
    tag[at..at + tag[at..].find('"')?].parse().ok()
}

/// (x, y, width, height) of the first `<rect class="{class}"`.
fn rect(svg: &str, class: &str) -> Option<(f64, f64, f64, f64)> {
    let open = format!("<rect class=\"{class}\"");
    Some((
        attr(svg, &open, "x")?,
        attr(svg, &open, "y")?,
        attr(svg, &open, "width")?,
        attr(svg, &open, "height")?,
    ))
}

fn canvas_width(svg: &str) -> f64 {
    attr(svg, "<svg ", "width").unwrap()
}

#[test]
fn legends_stand_outside_the_plotting_area_and_inside_the_canvas() {
    for (name, svg) in gallery().iter().filter(|(n, _)| *n != "heat_map") {
        let (px, _, pw, _) = rect(svg, "plot-area").unwrap();
        let (lx, _, lw, _) = rect(svg, "legend").unwrap_or_else(|| panic!("{name}: a legend"));
        assert!(
            lx >= px + pw,
            "{name}: legend at x = {lx} inside the plot ending at {}",
            px + pw
        );
        assert!(
            lx + lw <= canvas_width(svg),
            "{name}: legend past the canvas"
        );
        // Every legend label fits in the box: its measured width from its x to the box edge.
        let after = &svg[svg.find("<rect class=\"legend\"").unwrap()..];
        for text in after.split("<text ").skip(1) {
            let x: f64 = text
                .split("x=\"")
                .nth(1)
                .unwrap()
                .split('"')
                .next()
                .unwrap()
                .parse()
                .unwrap();
            let label = text.split('>').nth(1).unwrap().split('<').next().unwrap();
            let label = label
                .replace("&amp;", "&")
                .replace("&lt;", "<")
                .replace("&gt;", ">");
            assert!(
                x + text_width_px(&label, 11.0) <= lx + lw,
                "{name}: legend label `{label}` overflows its box"
            );
        }
    }
}

/// Checks that every title line of `svg` is at least 11 px and lies within the canvas; returns
/// the number of lines.
fn check_title(name: &str, svg: &str) -> usize {
    let width = canvas_width(svg);
    let lines: Vec<&str> = svg.split("<text class=\"title\"").skip(1).collect();
    assert!(!lines.is_empty(), "{name}: a title");
    for line in &lines {
        let get = |k: &str| -> f64 {
            let v = line.split(&format!("{k}=\"")).nth(1).unwrap();
            v.split('"').next().unwrap().parse().unwrap()
        };
        let (size, x) = (get("font-size"), get("x"));
        let text = line.split('>').nth(1).unwrap().split('<').next().unwrap();
        let w = text_width_px(text, size);
        assert!(size >= 11.0, "{name}: title at {size} px");
        assert!(
            x - w / 2.0 >= 0.0 && x + w / 2.0 <= width,
            "{name}: `{text}` ({w} px) cut"
        );
    }
    lines.len()
}

#[test]
fn every_title_line_fits_the_canvas() {
    for (name, svg) in gallery() {
        check_title(name, &svg);
    }
    // On a 300 px canvas the swing title is too long even at 11 px: it is broken into lines,
    // each within the canvas, not cut.
    let mut narrow = swing();
    narrow.width_px = 300.0;
    assert!(check_title("narrow swing", &narrow.to_svg()) >= 2);
}

#[test]
fn a_one_point_series_is_a_marker_and_a_one_point_band_a_bar() {
    let svg = one_point().to_svg();
    let (px, py, pw, ph) = rect(&svg, "plot-area").unwrap();
    let markers: Vec<(f64, f64)> = svg
        .split("<circle ")
        .skip(1)
        .map(|c| {
            let get = |k: &str| -> f64 {
                c.split(&format!("{k}=\""))
                    .nth(1)
                    .unwrap()
                    .split('"')
                    .next()
                    .unwrap()
                    .parse()
                    .unwrap()
            };
            (get("cx"), get("cy"))
        })
        .filter(|(x, y)| *x > px && *x < px + pw && *y > py && *y < py + ph)
        .collect();
    assert_eq!(
        markers.len(),
        2,
        "one marker per one-point series inside the plot: {svg}"
    );
    assert!(
        svg.contains("<path class=\"band\""),
        "the one-point band is a bar"
    );
}

#[test]
fn an_interval_is_a_filled_polygon() {
    let svg = sweep().to_svg();
    let polygon = svg
        .split("<polygon class=\"band\"")
        .nth(1)
        .expect("a band polygon");
    let tag = &polygon[..polygon.find("/>").unwrap()];
    assert!(tag.contains("fill=\"#1f77b4\"") && tag.contains("fill-opacity=\"0.25\""));
    // 8 points along the top and 8 back along the bottom.
    let points = tag
        .split("points=\"")
        .nth(1)
        .unwrap()
        .split('"')
        .next()
        .unwrap();
    assert_eq!(points.split(' ').count(), 16);
    assert!(
        !svg.contains("stroke-dasharray=\"6,4\" points"),
        "no dashed interval lines"
    );
}

#[test]
fn heat_map_colour_bar_and_labels_fit_the_canvas() {
    let svg = heat_map().to_svg().unwrap();
    let width = canvas_width(&svg);
    assert_eq!(width, 640.0);
    let (px, _, pw, _) = rect(&svg, "plot-area").unwrap();
    // The rotated value label is the last text; its centre lies inside the canvas with room for
    // its 12 px height.
    let label = svg.rsplit("translate(").next().unwrap();
    let x: f64 = label.split(',').next().unwrap().parse().unwrap();
    assert!(x > px + pw && x + 6.0 <= width, "value label at {x}");
}

#[test]
fn gallery_is_written_for_viewing_when_asked() {
    let plots = gallery();
    for (name, svg) in &plots {
        assert!(
            svg.starts_with("<svg ") && svg.trim_end().ends_with("</svg>"),
            "{name}"
        );
    }
    if let Ok(dir) = std::env::var("SANDFISH_PLOT_DIR") {
        std::fs::create_dir_all(&dir).unwrap();
        for (name, svg) in plots {
            std::fs::write(std::path::Path::new(&dir).join(format!("{name}.svg")), svg).unwrap();
        }
    }
}
