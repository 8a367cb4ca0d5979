//! Tests of the angle-of-repose measurement on synthetic cones and hand-made piles.

use super::*;
use nalgebra::Vector3;

fn synthetic_cone(angle_deg: f64, base_m: f64, axis: (f64, f64), seed: u64) -> Vec<PileParticle> {
    synthetic_cone_pile(angle_deg, base_m, axis, seed).unwrap()
}

/// The measured angle recovers the cone's angle within 1° at 20°, 35°, 53° and 70°.
/// Sources of error: the surface roughness (sphere tops sit up to r(1/cos α − 1) below the
/// ideal cone, uniformly along the slope, so the fit's intercept moves but not its slope) and
/// sampling noise of the fit, whose size the measurement reports itself (mean_se_deg, here
/// well below 1°). The tolerance is the 1° the measurement is required to meet.
#[test]
fn recovers_synthetic_cone_angles() {
    for (angle, base, seed) in [
        (20.0, 0.06, 1),
        (35.0, 0.06, 2),
        (53.0, 0.045, 3),
        (70.0, 0.025, 4),
    ] {
        let axis = (0.013, -0.007);
        let pile = synthetic_cone(angle, base, axis, seed);
        let m = measure_repose_angle(&pile, &ReposeOptions::default()).unwrap();
        eprintln!(
            "cone {angle}°: {} particles, measured {:.3}° (sd {:.3}°, se {:.3}°, fit se {:.3}°), axis ({:.4},{:.4})",
            pile.len(),
            m.mean_angle_deg,
            m.sector_sd_deg,
            m.mean_se_deg,
            m.fit_se_deg,
            m.axis_xy_m.0,
            m.axis_xy_m.1
        );
        assert!(
            (m.mean_angle_deg - angle).abs() < 1.0,
            "cone {angle}: {}",
            m.mean_angle_deg
        );
        // Sector by sector, the same fits (the same code path: bit-identical).
        let per_sector = sector_angles_deg(&pile, &ReposeOptions::default()).unwrap();
        let fitted: Vec<Option<f64>> = m.sectors.iter().map(|f| Some(f.angle_deg)).collect();
        assert_eq!(per_sector, fitted);
        // The estimated uncertainty must be small enough that the 1° test means something.
        assert!(m.mean_se_deg < 0.5, "cone {angle}: se {}", m.mean_se_deg);
        // Footprint centroid: within 2 mm of the true axis (sampling noise of ~10² bottom
        // particles spread over a few-cm disc).
        assert!((m.axis_xy_m.0 - axis.0).hypot(m.axis_xy_m.1 - axis.1) < 2e-3);
        // Given the axis, the result is equally good.
        let given = ReposeOptions {
            axis_xy_m: Some(axis),
            ..ReposeOptions::default()
        };
        let m2 = measure_repose_angle(&pile, &given).unwrap();
        assert!((m2.mean_angle_deg - angle).abs() < 1.0);
    }
}

/// A pile whose +x half is a 40° cone and whose −x half is a 50° cone (same apex): the
/// left/right pair 0 (sectors 4 / 0, the −x / +x flanks) must see each flank. Tolerance: three
/// fit standard errors of the sector (a 3σ band of the fit noise the measurement reports).
#[test]
fn left_right_pair_sees_each_flank() {
    use crate::engine::factory::{FillSpec, FillTarget, Region, fill_region};
    let apex = 0.045;
    let (tan40, tan50) = (40f64.to_radians().tan(), 50f64.to_radians().tan());
    let packing = fill_region(&FillSpec {
        distribution: crate::study::theory::soil::paper_sandy_loam().unwrap(),
        region: Region::Cylinder {
            base_center_m: Vector3::zeros(),
            radius_m: apex / tan40,
            height_m: apex,
        },
        target: FillTarget::PackingFraction(0.3),
        seed: 17,
        max_attempts_per_particle: 20_000,
    })
    .unwrap();
    let pile: Vec<PileParticle> = packing
        .spheres()
        .into_iter()
        .filter(|(c, r)| {
            let tan = if c.x >= 0.0 { tan40 } else { tan50 };
            let cos = 1.0 / (1.0 + tan * tan).sqrt();
            (apex - c.x.hypot(c.y) * tan - c.z) * cos >= *r
        })
        .map(|(c, r)| PileParticle {
            position_m: c,
            radius_m: r,
        })
        .collect();
    let opts = ReposeOptions {
        axis_xy_m: Some((0.0, 0.0)),
        ..ReposeOptions::default()
    };
    let m = measure_repose_angle(&pile, &opts).unwrap();
    let (left, right) = m.left_right_deg[0];
    let (se_left, se_right) = (m.sectors[4].angle_se_deg, m.sectors[0].angle_se_deg);
    eprintln!(
        "{} particles: left {left:.2}° ± {se_left:.2}°, right {right:.2}° ± {se_right:.2}°",
        pile.len()
    );
    assert!(
        (left - 50.0).abs() < 3.0 * se_left,
        "left {left} ± {se_left}"
    );
    assert!(
        (right - 40.0).abs() < 3.0 * se_right,
        "right {right} ± {se_right}"
    );
    // The errors must be small enough that a swapped pair would fail.
    assert!(3.0 * se_left.max(se_right) < 5.0);
}

#[test]
fn raised_floor_is_honoured() {
    let mut pile = synthetic_cone(35.0, 0.04, (0.0, 0.0), 9);
    for p in &mut pile {
        p.position_m.z += 0.25;
    }
    let opts = ReposeOptions {
        floor_z_m: 0.25,
        ..ReposeOptions::default()
    };
    let m = measure_repose_angle(&pile, &opts).unwrap();
    assert!((m.mean_angle_deg - 35.0).abs() < 1.0);
    assert!(m.pile_height_m < 0.04 * 35f64.to_radians().tan());
}

#[test]
fn empty_small_or_flat_piles_are_errors() {
    assert!(measure_repose_angle(&[], &ReposeOptions::default()).is_err());
    let few: Vec<PileParticle> = (0..10)
        .map(|i| PileParticle {
            position_m: Vector3::new(i as f64 * 0.003, 0.0, 0.0015),
            radius_m: 0.0015,
        })
        .collect();
    assert!(measure_repose_angle(&few, &ReposeOptions::default()).is_err());
    // A flat monolayer: 400 particles all at the same height; the slope region is empty
    // or degenerate, never a number.
    let flat: Vec<PileParticle> = (0..400)
        .map(|i| PileParticle {
            position_m: Vector3::new((i % 20) as f64 * 0.003, (i / 20) as f64 * 0.003, 0.0015),
            radius_m: 0.0015,
        })
        .collect();
    assert!(measure_repose_angle(&flat, &ReposeOptions::default()).is_err());
    // Sector by sector the flat layer is a pile without flanks; too few grains is no pile.
    assert_eq!(
        sector_angles_deg(&flat, &ReposeOptions::default()).unwrap(),
        vec![None; 8]
    );
    assert!(sector_angles_deg(&few, &ReposeOptions::default()).is_err());
    let odd = ReposeOptions {
        sectors: 7,
        ..ReposeOptions::default()
    };
    assert!(measure_repose_angle(&synthetic_cone(35.0, 0.04, (0.0, 0.0), 1), &odd).is_err());
}

#[test]
fn pile_csv_parses_with_or_without_header_and_names_bad_lines() {
    let with_header = "# a pile\nx_m,y_m,z_m,radius_m\n0,0,0.001,0.001\n\n1e-3, 2e-3, 3e-3, 5e-4\n";
    let p = parse_pile_csv("pile.csv", with_header).unwrap();
    assert_eq!(p.len(), 2);
    assert_eq!(p[1].position_m, Vector3::new(1e-3, 2e-3, 3e-3));
    let without = "0,0,0.001,0.001\n";
    assert_eq!(parse_pile_csv("p", without).unwrap().len(), 1);
    let bad =
        parse_pile_csv("pile.csv", "x,y,z,radius\n0,0,0.001,0.001\n0,0,abc,0.001\n").unwrap_err();
    assert_eq!(
        bad.to_string(),
        "pile.csv: line 3: column 3 `abc` is not a finite number"
    );
    let short = parse_pile_csv("pile.csv", "0,0,0.001\n").unwrap_err();
    assert!(short.to_string().contains("line 1: expected 4"));
    assert!(
        parse_pile_csv("pile.csv", "0,0,0,-1\n")
            .unwrap_err()
            .to_string()
            .contains("line 1")
    );
    assert!(parse_pile_csv("pile.csv", "a,b,c,d\n").is_err());
    assert!(
        parse_pile_csv("empty.csv", "# nothing\n\n")
            .unwrap_err()
            .to_string()
            .contains("empty.csv")
    );
}

#[test]
fn outputs_are_well_formed() {
    let pile = synthetic_cone(35.0, 0.04, (0.0, 0.0), 5);
    let m = measure_repose_angle(&pile, &ReposeOptions::default()).unwrap();
    let csv = m.profile_csv();
    assert_eq!(csv.lines().count(), m.profile.len() + 1);
    assert!(m.profile.iter().filter(|p| p.in_fit).count() >= 8 * MIN_POINTS_PER_SECTOR);
    let svg = m.profile_plot().to_svg();
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    assert!(m.summary_markdown().contains("Left/right pair 0"));
    assert_eq!(m.left_right_deg.len(), 4);
    // Determinism: the same pile gives the same bits.
    assert_eq!(
        m,
        measure_repose_angle(&pile, &ReposeOptions::default()).unwrap()
    );
}
