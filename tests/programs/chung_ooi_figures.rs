//! Figures and CSVs of the Chung & Ooi (2011) benchmark tests 1, 3 and 4 as run by the World,
//! beside their analytic references (docs/verification.md).
//!
//! Run: `cargo run --release --example chung_ooi_figures` (from the crate root; writes
//! docs/figures/chung_ooi_*.svg and .csv, a few seconds).

#[path = "../support/chung_ooi.rs"]
mod chung_ooi;

use chung_ooi::*;
use nalgebra::Vector3;
use sandfish::engine::io::write_atomically;
use sandfish::study::plot::svg::{LinePlot, Series, SeriesStyle};
use std::fmt::Write as _;
use std::path::Path;

const STEPS_PER_CONTACT: f64 = 1000.0;

/// A [`LinePlot`] of `series`, rendered.
fn plot(title: &str, x_label: &str, y_label: &str, series: Vec<Series>) -> String {
    series
        .into_iter()
        .fold(
            LinePlot::new(title, x_label, y_label),
            LinePlot::with_series,
        )
        .to_svg()
}

fn write(dir: &Path, name: &str, text: &str) -> sandfish::Result<()> {
    write_atomically(&dir.join(name), text.as_bytes())
}

fn main() -> sandfish::Result<()> {
    let dir = Path::new("docs/figures");
    std::fs::create_dir_all(dir).map_err(|e| sandfish::SandfishError::io(dir, e))?;
    test1_force_time(dir)?;
    test3_restitution(dir)?;
    test4_oblique(dir)?;
    println!("wrote docs/figures/chung_ooi_*.svg and .csv");
    Ok(())
}

/// Test 1: force–time of the head-on impacts of glass and limestone against Hertz theory.
fn test1_force_time(dir: &Path) -> sandfish::Result<()> {
    let (r, v) = (0.010, 10.0);
    let mut series = Vec::new();
    let mut csv = String::from("material,time_s,force_world_n,force_hertz_n\n");
    for (name, mat, colour) in [
        ("glass", glass(), "#1f77b4"),
        ("limestone", limestone(), "#d62728"),
    ] {
        let hertz = hertz_two_spheres(&mat, r, 2.0 * v);
        let rec = head_on(mat, r, v, 1.0, hertz.duration / STEPS_PER_CONTACT);
        let reference = hertz.force_history(rec.dt, rec.force.len() - 1, 20);
        let mut world_pts = Vec::new();
        let mut hertz_pts = Vec::new();
        for (k, (f, g)) in rec.force.iter().zip(&reference).enumerate() {
            let t = k as f64 * rec.dt;
            if k % 10 == 0 {
                let _ = writeln!(csv, "{name},{t:e},{f:e},{g:e}");
            }
            if k % 25 == 0 {
                world_pts.push((t * 1e6, f / 1e3));
            }
            hertz_pts.push((t * 1e6, g / 1e3));
        }
        series.push(
            Series::new(
                format!("{name}: Hertz theory"),
                hertz_pts,
                SeriesStyle::Line,
            )
            .with_color(colour),
        );
        series.push(
            Series::new(
                format!("{name}: sandfish World"),
                world_pts,
                SeriesStyle::Markers,
            )
            .with_color(colour),
        );
    }
    write(dir, "chung_ooi_test1_force_time.csv", &csv)?;
    write(
        dir,
        "chung_ooi_test1_force_time.svg",
        &plot(
            "Chung–Ooi test 1: R = 10 mm spheres head-on at ±10 m/s",
            "time (µs)",
            "normal force (kN)",
            series,
        ),
    )
}

/// Test 3: realised restitution of Al oxide and cast iron onto a plane against the input.
fn test3_restitution(dir: &Path) -> sandfish::Result<()> {
    let (r, v) = (0.0025, 3.9);
    let inputs: Vec<f64> = std::iter::once(0.01)
        .chain((1..=10).map(|k| k as f64 / 10.0))
        .collect();
    let mut csv = String::from("material,e_in,e_out\n");
    let mut series = vec![
        Series::new(
            "e_out = e_in",
            vec![(0.0, 0.0), (1.0, 1.0)],
            SeriesStyle::Line,
        )
        .with_color("black"),
    ];
    for (name, mat, colour) in [
        ("Al oxide", al_oxide(), "#1f77b4"),
        ("cast iron", cast_iron(), "#d62728"),
    ] {
        let dt = hertz_sphere_plane(&mat, r, v).duration / STEPS_PER_CONTACT;
        let mut pts = Vec::new();
        for &e in &inputs {
            let rec = onto_plane(mat, r, Vector3::new(0.0, 0.0, -v), e, 0.0, dt);
            let e_out = rec.velocity_after.z / v;
            let _ = writeln!(csv, "{name},{e},{e_out:.8}");
            pts.push((e, e_out));
        }
        series.push(Series::new(name, pts, SeriesStyle::Markers).with_color(colour));
    }
    write(dir, "chung_ooi_test3_restitution.csv", &csv)?;
    write(
        dir,
        "chung_ooi_test3_restitution.svg",
        &plot(
            "Chung–Ooi test 3: R = 2.5 mm onto a plane at 3.9 m/s",
            "input restitution e_in",
            "realised restitution e_out",
            series,
        ),
    )
}

/// Test 4: oblique impacts of Al oxide (e 0.98, μ 0.092) at 1°–85° incidence against
/// rigid-body theory: tangential restitution, R ω' / V and the rebound angle.
fn test4_oblique(dir: &Path) -> sandfish::Result<()> {
    let (r, v) = (0.0025, 3.9);
    let (e, mu) = (0.98, 0.092);
    let mat = al_oxide();
    let dt = hertz_sphere_plane(&mat, r, v).duration / STEPS_PER_CONTACT;
    let mut csv = String::from(
        "incidence_deg,e_t_world,e_t_rigid,r_omega_over_v_world,r_omega_over_v_rigid,\
         rebound_deg_world,rebound_deg_rigid\n",
    );
    let mut sim = [Vec::new(), Vec::new(), Vec::new()];
    let mut rigid = [Vec::new(), Vec::new(), Vec::new()];
    for k in 1..=85 {
        let deg = k as f64;
        let theta = deg.to_radians();
        let rec = onto_plane(
            mat,
            r,
            Vector3::new(v * theta.sin(), 0.0, -v * theta.cos()),
            e,
            mu,
            dt,
        );
        let o = oblique_outcome(&rec, r, v, theta);
        let t = rigid_oblique(e, mu, theta);
        let _ = writeln!(
            csv,
            "{deg},{:.8},{:.8},{:.8},{:.8},{:.6},{:.6}",
            o.0,
            t.0,
            o.1,
            t.1,
            o.2.to_degrees(),
            t.2.to_degrees()
        );
        for (i, (a, b)) in [(o.0, t.0), (o.1, t.1), (o.2.to_degrees(), t.2.to_degrees())]
            .into_iter()
            .enumerate()
        {
            sim[i].push((deg, a));
            rigid[i].push((deg, b));
        }
    }
    write(dir, "chung_ooi_test4_oblique.csv", &csv)?;
    plot_oblique(dir, &sim, &rigid)
}

/// One SVG per outcome of test 4: `sim[i]` (World) against `rigid[i]` (theory), (deg, value).
fn plot_oblique(
    dir: &Path,
    sim: &[Vec<(f64, f64)>; 3],
    rigid: &[Vec<(f64, f64)>; 3],
) -> sandfish::Result<()> {
    let labels = [
        ("tangential_restitution", "tangential restitution v_t'/v_t"),
        ("angular_velocity", "R ω' / V"),
        ("rebound_angle", "contact-point rebound angle (°)"),
    ];
    for (i, (file, label)) in labels.iter().enumerate() {
        let series = [
            Series::new(
                "rigid-body theory (Coulomb, no compliance)",
                rigid[i].clone(),
                SeriesStyle::Line,
            )
            .with_color("black"),
            Series::new(
                "sandfish World (Hertz–Mindlin)",
                sim[i].clone(),
                SeriesStyle::Markers,
            )
            .with_color("#1f77b4"),
        ];
        write(
            dir,
            &format!("chung_ooi_test4_{file}.svg"),
            &plot(
                "Chung–Ooi test 4: Al oxide, 3.9 m/s, e 0.98, μ 0.092",
                "incidence angle (°)",
                label,
                series.to_vec(),
            ),
        )?;
    }
    Ok(())
}
