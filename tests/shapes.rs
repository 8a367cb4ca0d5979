//! Generated tools: dimension checks against their constructions (docs/geometry.md, "Shapes").

use nalgebra::Vector3;
use sandfish::engine::geometry::motion::{Motion, MovingMesh, TravellingWave};
use sandfish::engine::geometry::shapes::bin::{BinParams, bin};
use sandfish::engine::geometry::shapes::cylinder::{CylinderParams, cylinder};
use sandfish::engine::geometry::shapes::sandfish_body::{SandfishBodyParams, sandfish_body};
use sandfish::engine::geometry::shapes::serrated::{
    Arrangement, Density, SerratedWedge, SerratedWedgeParams, Serration, TailHeight,
    figure11_variants, serrated_wedge,
};
use sandfish::engine::geometry::shapes::wedge::{
    FaceFrame, WedgeFace, WedgeParams, area_facing, wedge,
};
use sandfish::engine::geometry::stl::{parse_stl, stl_ascii_string};
use sandfish::engine::geometry::{
    MeshContactScratch, SphereState, TriangleGrid, TriangleMesh, WallVelocity, sphere_mesh_contacts,
};
use std::f64::consts::PI;

fn has_vertex(mesh: &TriangleMesh, p: &Vector3<f64>) -> bool {
    // Generated points are welded within 1e-10 m.
    mesh.vertices().iter().any(|v| (v - p).norm() < 1e-10)
}

#[test]
fn wedge_angle_from_normals_and_equal_facing_area() {
    let mut areas = Vec::new();
    for alpha_deg in [20.0, 27.0, 30.0, 40.0, 50.0, 60.0, 70.0, 80.0, 90.0] {
        let p = WedgeParams::with_angle_deg(alpha_deg);
        let w = wedge(&p).unwrap();
        let m = &w.mesh;
        assert_eq!(m.boundary_edge_count(), 0, "{alpha_deg}°: closed solid");
        // The working faces are the triangles touching the tip edge (x = 0) whose normals are
        // not ±y (the side triangles). Measure α from their normals: α = π − ∠(n₁, n₂).
        let mut normals: Vec<Vector3<f64>> = Vec::new();
        for t in 0..m.triangles().len() {
            let touches_tip = m.triangle_vertices(t).iter().any(|v| v.x.abs() < 1e-12);
            let n = m.normal(t);
            if touches_tip && n.y.abs() < 0.5 && !normals.iter().any(|k| (k - n).norm() < 1e-9) {
                normals.push(n);
            }
        }
        assert_eq!(normals.len(), 2, "{alpha_deg}°: two working faces");
        let measured = (PI - normals[0].dot(&normals[1]).clamp(-1.0, 1.0).acos()).to_degrees();
        // Normals from cross products of exact-to-round-off vertices: ~1e-13° is round-off.
        assert!(
            (measured - alpha_deg).abs() < 1e-9,
            "{alpha_deg}°: measured {measured}°"
        );
        let facing: f64 = normals.iter().map(|n| area_facing(m, n)).sum();
        areas.push(facing);
        // Volume of the triangular prism ½·(length)·(back height)·W.
        let vol = 0.5 * p.length_m() * p.back_height_m() * p.width_m;
        assert!(
            (m.enclosed_volume() - vol).abs() < 1e-12 * vol.max(1e-9) + 1e-15,
            "{alpha_deg}°"
        );
    }
    let reference = 2.0 * WedgeParams::with_angle_deg(40.0).face_area_m2();
    for a in &areas {
        // Equal facing areas within 0.1 % across the series; the construction (fixed W and
        // slant s) is exact, so the measured areas agree to summation round-off.
        assert!((a - reference).abs() / reference < 1e-3);
        assert!(
            (a - reference).abs() / reference < 1e-12,
            "{a} vs {reference}"
        );
    }
    assert!(WedgeParams::with_angle_deg(15.0).validate().is_err());
    assert!(WedgeParams::with_angle_deg(95.0).validate().is_err());
}

#[test]
fn figure11_levels_map_to_table10() {
    let v = figure11_variants();
    let letters: String = v.iter().map(|x| x.0).collect();
    assert_eq!(letters, "abcdefgh");
    // a: low-tail sparse staggered … h: high-tail dense parallel (Figure 11 caption).
    let (a, e, h) = (v[0].1, v[4].1, v[7].1);
    assert_eq!(
        (a.tail, a.density, a.arrangement),
        (TailHeight::Low, Density::Sparse, Arrangement::Staggered)
    );
    assert_eq!(
        (e.tail, e.density, e.arrangement),
        (TailHeight::High, Density::Sparse, Arrangement::Staggered)
    );
    assert_eq!(
        (h.tail, h.density, h.arrangement),
        (TailHeight::High, Density::Dense, Arrangement::Parallel)
    );
    // Eight distinct combinations: a full 2³ factorial.
    for i in 0..8 {
        for j in 0..i {
            assert_ne!(v[i].1, v[j].1);
        }
    }
}

#[test]
fn every_serration_has_its_dimensions_and_arrangement() {
    for (letter, levels) in figure11_variants() {
        let p = SerratedWedgeParams::from_levels(levels);
        let sw = serrated_wedge(&p).unwrap();
        let m = &sw.mesh;
        assert_eq!(
            m.boundary_edge_count(),
            0,
            "{letter}: closed, conforming surface"
        );
        let (rows, cols) = (p.rows(), p.columns());
        let per_face = match levels.arrangement {
            Arrangement::Parallel => rows * cols,
            Arrangement::Staggered => rows.div_ceil(2) * cols + (rows / 2) * (cols - 1),
        };
        assert_eq!(sw.serrations.len(), 2 * per_face, "{letter}");
        assert!((0.8..=1.1).contains(&(p.width_m / p.length_m)));
        assert!((0.3..=0.5).contains(&(p.height_m / p.length_m)));
        for s in &sw.serrations {
            assert_serration_dimensions(letter, &p, m, s);
        }
        for face in [WedgeFace::Upper, WedgeFace::Lower] {
            assert_row_arrangement(letter, &p, &sw, face);
        }
        // Volume: the prism plus one tetrahedron-like ramp (⅓·base·H, base ½ L W) per serration.
        let wp = &p.wedge;
        let prism = 0.5 * wp.length_m() * wp.back_height_m() * wp.width_m;
        let ramps = sw.serrations.len() as f64 * (0.5 * p.length_m * p.width_m) * p.height_m / 3.0;
        assert!(
            (m.enclosed_volume() - (prism + ramps)).abs() < 1e-12 * prism,
            "{letter}: volume"
        );
    }
    let mut bad = SerratedWedgeParams::from_levels(figure11_variants()[0].1);
    bad.width_m = 1.2 * bad.length_m;
    assert!(
        bad.validate()
            .unwrap_err()
            .to_string()
            .contains("width_over_length")
    );
}

/// One serration has width W, length L along its face and height H normal to it, and its four
/// corners are mesh vertices; the raised tail point belongs to the two flanks and the two tail
/// halves.
fn assert_serration_dimensions(
    letter: char,
    p: &SerratedWedgeParams,
    m: &TriangleMesh,
    s: &Serration,
) {
    let f = FaceFrame::new(s.face, p.wedge.included_angle_rad);
    let tail_mid = 0.5 * (s.tail_corners[0] + s.tail_corners[1]);
    // Dimensions to round-off of the generated coordinates (~1e-17 m).
    assert!(
        ((s.tail_corners[1] - s.tail_corners[0]).norm() - p.width_m).abs() < 1e-12,
        "{letter}: W"
    );
    assert!(
        ((tail_mid - s.apex).norm() - p.length_m).abs() < 1e-12,
        "{letter}: L"
    );
    assert!(
        ((tail_mid - s.apex).normalize() - f.e_u).norm() < 1e-9,
        "{letter}: L along the face"
    );
    assert!(
        ((s.tail_top - tail_mid) - f.normal * p.height_m).norm() < 1e-12,
        "{letter}: H normal to the face"
    );
    for v in [s.apex, s.tail_corners[0], s.tail_corners[1], s.tail_top] {
        assert!(has_vertex(m, &v), "{letter}: serration vertex in the mesh");
    }
    let top = m
        .vertices()
        .iter()
        .position(|v| (v - s.tail_top).norm() < 1e-10)
        .unwrap() as u32;
    assert_eq!(m.vertex_triangles(top).len(), 4, "{letter}");
}

/// Arrangement on one face: the centre lines of every row coincide with row 0's (parallel, and
/// even rows of a staggered pattern) or lie midway between two of them (odd staggered rows).
fn assert_row_arrangement(
    letter: char,
    p: &SerratedWedgeParams,
    sw: &SerratedWedge,
    face: WedgeFace,
) {
    let (rows, cols) = (p.rows(), p.columns());
    let row_centres = |r: usize| {
        let mut c: Vec<f64> = sw
            .serrations
            .iter()
            .filter(|s| s.face == face && s.row == r)
            .map(|s| s.centre_w_m)
            .collect();
        c.sort_by(f64::total_cmp);
        c
    };
    let first = row_centres(0);
    assert_eq!(first.len(), cols);
    for r in 1..rows {
        let c = row_centres(r);
        match (p.arrangement, r % 2) {
            (Arrangement::Parallel, _) | (Arrangement::Staggered, 0) => {
                assert_eq!(c.len(), first.len());
                assert!(
                    c.iter().zip(&first).all(|(a, b)| (a - b).abs() < 1e-12),
                    "{letter}: row {r} aligned"
                );
            }
            (Arrangement::Staggered, _) => {
                assert_eq!(c.len(), cols - 1);
                // Shifted by half a pitch: each lies midway between two of row 0.
                for (k, w) in c.iter().enumerate() {
                    assert!(
                        (w - 0.5 * (first[k] + first[k + 1])).abs() < 1e-12,
                        "{letter}: row {r} staggered"
                    );
                }
            }
        }
    }
}

#[test]
fn sandfish_body_follows_equation_2_and_moves_by_equation_1() {
    let p = SandfishBodyParams::default();
    let body = sandfish_body(&p).unwrap();
    let m = &body.mesh;
    assert_eq!(m.boundary_edge_count(), 0);
    // Lateral shear preserves the section area w·h, so the volume is the straight body's.
    let lh = p.head_length_m();
    let vol = p.width_m * p.height_m * (p.body_length_m - lh) + 0.5 * p.width_m * p.height_m * lh;
    assert!(
        (m.enclosed_volume() - vol).abs() < 1e-9 * vol,
        "{} vs {vol}",
        m.enclosed_volume()
    );
    // Head: the jaws meet at α = 27°: the top edge rises by h/2 over ℓ_h.
    assert!((2.0 * (0.5 * p.height_m / lh).atan() - 27f64.to_radians()).abs() < 1e-12);
    // Centreline at t = 0 is eq. (2): the mid-point of each section's top corners.
    let k = 2.0 * PI / p.wavelength_m;
    // Eq. (2)'s "9": 2π/λ with λ = 0.7 body lengths is 8.98 rad per body length.
    assert!((2.0 * PI / 0.7 - 9.0).abs() < 0.03);
    assert!((k - 52.36).abs() < 0.01, "k = 2π/120 mm = 52.36 rad/m");
    let wave = TravellingWave {
        amplitude_m: p.amplitude_m,
        wavelength_m: p.wavelength_m,
        wave_speed_m_s: 0.3,
        advance_speed_m_s: 0.0,
        ramp_s: 0.0,
    };
    let mut moving = MovingMesh::new(m.clone(), Motion::TravellingWave(wave), 3e-3, 1e-3).unwrap();
    for &t in &[0.0, 0.013, 0.1, 0.37] {
        moving.set_time(t).unwrap();
        let WallVelocity::PerVertex(vel) = moving.wall_velocity().clone() else {
            panic!("a travelling wave gives per-vertex velocities");
        };
        for (i, (x0, x)) in moving
            .reference_vertices()
            .iter()
            .zip(moving.mesh().vertices())
            .enumerate()
        {
            let expected_dy = p.amplitude_m * ((k * (x0.x + 0.3 * t)).sin() - (k * x0.x).sin());
            // Sines of arguments ≤ 10 rad: round-off ~1e-17 m.
            assert!(
                ((x.y - x0.y) - expected_dy).abs() < 1e-15,
                "vertex {i} at t = {t}"
            );
            assert_eq!(x.x, x0.x);
            assert_eq!(x.z, x0.z);
            let expected_vy = p.amplitude_m * k * 0.3 * (k * (x0.x + 0.3 * t)).cos();
            assert!((vel[i].y - expected_vy).abs() < 1e-14);
        }
        // Each section's centreline point (mid-point of its left and right corners) is on eq. (1).
        for x in p.section_xs() {
            let ys: Vec<f64> = moving
                .mesh()
                .vertices()
                .iter()
                .filter(|v| (v.x - x).abs() < 1e-12)
                .map(|v| v.y)
                .collect();
            assert!(ys.len() >= 2);
            let mid = 0.5
                * (ys.iter().cloned().fold(f64::INFINITY, f64::min)
                    + ys.iter().cloned().fold(f64::NEG_INFINITY, f64::max));
            assert!(
                (mid - wave.centreline_y(x, t)).abs() < 1e-15,
                "section x = {x} at t = {t}"
            );
        }
    }
}

#[test]
fn cylinder_and_bin_dimensions() {
    let cp = CylinderParams::default();
    let c = cylinder(&cp).unwrap();
    for v in c.vertices() {
        assert!(((v.x * v.x + v.y * v.y).sqrt() - cp.radius_m).abs() < 1e-15);
        assert!(v.z >= 0.0 && v.z <= cp.height_m + 1e-15);
    }
    assert_eq!(
        c.boundary_edge_count(),
        2 * cp.segments,
        "open at both ends"
    );
    let n = cp.segments as f64;
    let area = 2.0 * n * cp.radius_m * (PI / n).sin() * cp.height_m;
    assert!((c.area() - area).abs() < 1e-12 * area);
    for t in 0..c.triangles().len() {
        let centroid: Vector3<f64> = c.triangle_vertices(t).iter().sum::<Vector3<f64>>() / 3.0;
        assert!(
            c.normal(t).dot(&Vector3::new(centroid.x, centroid.y, 0.0)) < 0.0,
            "normals face the soil inside"
        );
    }
    assert_eq!(
        cp.lift_motion(),
        Motion::Translation {
            velocity: Vector3::new(0.0, 0.0, 0.05)
        }
    );

    let bp = BinParams::default();
    let b = bin(&bp).unwrap();
    assert_eq!(b.triangles().len(), 10);
    assert_eq!(b.boundary_edge_count(), 4, "open top");
    assert_eq!(b.patch_count(), 5);
    let area = bp.length_m * bp.width_m + 2.0 * (bp.length_m + bp.width_m) * bp.height_m;
    assert!((b.area() - area).abs() < 1e-14);
}

#[test]
fn every_shape_round_trips_through_ascii_stl() {
    let shapes: Vec<TriangleMesh> = vec![
        wedge(&WedgeParams::with_angle_deg(40.0)).unwrap().mesh,
        serrated_wedge(&SerratedWedgeParams::from_levels(figure11_variants()[4].1))
            .unwrap()
            .mesh,
        sandfish_body(&SandfishBodyParams::default()).unwrap().mesh,
        cylinder(&CylinderParams::default()).unwrap(),
        bin(&BinParams::default()).unwrap(),
    ];
    for m in shapes {
        let text = stl_ascii_string(&m, 1e-3);
        let back = parse_stl(m.name(), text.as_bytes(), 1e-3).unwrap();
        assert_eq!(back.triangles().len(), m.triangles().len(), "{}", m.name());
        assert_eq!(
            back.vertices().len(),
            m.vertices().len(),
            "{}: welding restores sharing",
            m.name()
        );
        assert_eq!(back.patch_count(), m.patch_count(), "{}", m.name());
    }
}

#[test]
fn grid_search_finds_exactly_the_brute_force_contacts() {
    let sw = serrated_wedge(&SerratedWedgeParams::from_levels(figure11_variants()[6].1)).unwrap();
    let m = &sw.mesh;
    let r = 1.5e-3;
    let grid = TriangleGrid::build(m, r, 1e-3).unwrap();
    // A single-cell "grid" (reach 10 m) lists every triangle: the brute-force reference.
    let all = TriangleGrid::build(m, 10.0, 1e-3).unwrap();
    let (lo, hi) = m.bounding_box();
    let mut seed = 12345u64;
    let mut next = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let (mut a, mut b) = (Vec::new(), Vec::new());
    let mut scratch = MeshContactScratch::default();
    let mut touching = 0;
    let mut max_candidates = 0;
    for _ in 0..3000 {
        let c = Vector3::new(
            lo.x + (hi.x - lo.x) * next(),
            lo.y + (hi.y - lo.y) * next(),
            lo.z + (hi.z - lo.z) * next(),
        );
        let s = SphereState {
            centre: c,
            radius: r,
            velocity: Vector3::zeros(),
            omega: Vector3::zeros(),
        };
        a.clear();
        b.clear();
        sphere_mesh_contacts(
            m,
            &grid,
            &WallVelocity::at_rest(),
            &s,
            0.0,
            &mut scratch,
            &mut a,
        );
        sphere_mesh_contacts(
            m,
            &all,
            &WallVelocity::at_rest(),
            &s,
            0.0,
            &mut scratch,
            &mut b,
        );
        assert_eq!(a, b, "centre {c:?}");
        touching += usize::from(!a.is_empty());
        max_candidates = max_candidates.max(grid.candidates(&c).len());
    }
    assert!(touching > 50, "the sample hit the surface ({touching})");
    // The point of the grid: a sphere tests a few dozen of the mesh's triangles, not all.
    assert!(
        max_candidates * 20 < m.triangles().len(),
        "{max_candidates} of {}",
        m.triangles().len()
    );
}

#[test]
fn named_shapes_parse_and_refuse_unknown_names() {
    use sandfish::engine::geometry::shapes::NamedShape;
    assert_eq!(
        NamedShape::parse("wedge", Some(30.0), None).unwrap(),
        NamedShape::Wedge { alpha_deg: 30.0 }
    );
    assert_eq!(
        NamedShape::parse("serrated", None, Some('h')).unwrap(),
        NamedShape::Serrated { variant: 'h' }
    );
    let e = NamedShape::parse("cone", None, None)
        .unwrap_err()
        .to_string();
    assert!(e.contains("shape") && e.contains("cone"), "{e}");
    let e = NamedShape::parse("serrated", None, Some('z'))
        .unwrap_err()
        .to_string();
    assert!(e.contains("variant") && e.contains('z'), "{e}");
    let e = NamedShape::Wedge { alpha_deg: 10.0 }
        .generate()
        .unwrap_err()
        .to_string();
    assert!(e.contains("wedge.alpha_deg"), "{e}");
}
