//! Eqs (3) and (4) and the texture calculators against Tables 1–3 and Figure 5c (docs/soil.md).

use sandfish::SandfishError;
use sandfish::study::paper::soil_tables::*;
use sandfish::study::theory::soil::*;

/// The paper prints ω0 and ρ rounded to 0.01 % and 1 kg/m³; a value that follows from the printed
/// masses lies within half a unit of the last printed digit (plus f64 round-off, ~1e-12 here).
const HALF_UNIT_PERCENT: f64 = 0.005 + 1e-9;
const HALF_UNIT_KG_M3: f64 = 0.5 + 1e-9;

#[test]
fn eq3_recomputes_table1_per_group_and_the_quoted_average() {
    let rows = table1_moisture().unwrap();
    let recomputed: Vec<f64> = rows
        .iter()
        .map(|r| dry_basis_moisture_percent(r.m0_g / 1000.0, r.md_g / 1000.0).unwrap())
        .collect();
    // Hand values (m0/md − 1)·100: 88.96/410.56, 84.36/415.12, 87.80/412.52.
    let expected = [21.667966, 20.321835, 21.283817];
    for ((r, w), e) in rows.iter().zip(&recomputed).zip(expected) {
        // Hand values carry 6 decimals: 1e-6 is their rounding.
        assert!((w - e).abs() < 1e-6, "group {}: {w}", r.group);
        assert!(
            (w - r.omega0_percent).abs() <= HALF_UNIT_PERCENT,
            "group {}: {w}",
            r.group
        );
    }
    let mean = recomputed.iter().sum::<f64>() / 3.0;
    // The text quotes 21.09 % (two decimals): the mean of the groups is 21.0912 %.
    assert!((mean - 21.09).abs() <= HALF_UNIT_PERCENT, "mean {mean}");
}

#[test]
fn eq4_recomputes_table2_per_group_and_the_quoted_average() {
    let rows = table2_density().unwrap();
    let recomputed: Vec<f64> = rows
        .iter()
        .map(|r| bulk_density_kg_m3(r.m_kg, r.v_m3).unwrap())
        .collect();
    for (r, rho) in rows.iter().zip(&recomputed) {
        assert!(
            (rho - r.density_kg_m3).abs() <= HALF_UNIT_KG_M3,
            "group {}: {rho}",
            r.group
        );
    }
    let mean = recomputed.iter().sum::<f64>() / 3.0;
    // 0.489 kg / (3 × 9.8e-5 m³) = 1663.265306 kg/m³ (literal rounded to 1e-6, hence the bound);
    // the text says "approximately 1663".
    assert!((mean - 1663.265306).abs() < 1e-6, "mean {mean}");
    assert!((mean - 1663.0).abs() <= HALF_UNIT_KG_M3);
}

#[test]
fn calculators_reject_impossible_masses_naming_the_field() {
    let field_of = |e: SandfishError| match e {
        SandfishError::InvalidParameter { field, .. } => field,
        other => panic!("unexpected error {other:?}"),
    };
    assert_eq!(
        field_of(dry_basis_moisture_percent(0.0, 0.4).unwrap_err()),
        "wet_mass_kg"
    );
    assert_eq!(
        field_of(dry_basis_moisture_percent(0.5, -1.0).unwrap_err()),
        "dry_mass_kg"
    );
    assert_eq!(
        field_of(dry_basis_moisture_percent(0.4, 0.5).unwrap_err()),
        "dry_mass_kg"
    );
    assert_eq!(
        field_of(dry_basis_moisture_percent(f64::NAN, 0.5).unwrap_err()),
        "wet_mass_kg"
    );
    assert_eq!(
        field_of(bulk_density_kg_m3(-0.1, 1e-4).unwrap_err()),
        "mass_kg"
    );
    assert_eq!(
        field_of(bulk_density_kg_m3(0.1, 0.0).unwrap_err()),
        "volume_m3"
    );
    // Dry soil (m0 = md) is valid and has zero moisture.
    assert_eq!(dry_basis_moisture_percent(0.4, 0.4).unwrap(), 0.0);
}

#[test]
fn isss_fractions_of_fig5c_reproduce_table3() {
    let bins = fig5c_particle_sizes().unwrap();
    let f = texture_fractions_from_distribution(&bins, ISSS_LIMITS).unwrap();
    let t3 = table3_texture().unwrap();
    // Sums of two-decimal contents: the only error is f64 round-off (~1e-13); bound 1e-9 %.
    assert!(
        (f.sand_percent - t3[0].mass_percent).abs() < 1e-9,
        "sand {}",
        f.sand_percent
    );
    assert!(
        (f.silt_percent - t3[1].mass_percent).abs() < 1e-9,
        "silt {}",
        f.silt_percent
    );
    assert!(
        (f.clay_percent - t3[2].mass_percent).abs() < 1e-9,
        "clay {}",
        f.clay_percent
    );
}

#[test]
fn table3_is_sandy_loam_in_the_isss_triangle() {
    let f = TextureFractions::new(57.26, 34.09, 8.65).unwrap();
    assert_eq!(isss_texture_class(&f), IsssTextureClass::SandyLoam);
    assert_eq!(isss_texture_class(&f).to_string(), "sandy loam");
    // The same three numbers read in the USDA triangle also land in sandy loam (clay < 20, sand > 52),
    // but they are ISSS fractions: see the next test for the data's USDA fractions.
    assert_eq!(usda_texture_class(&f), UsdaTextureClass::SandyLoam);
}

#[test]
fn fig5c_by_usda_limits_is_silt() {
    let bins = fig5c_particle_sizes().unwrap();
    let f = texture_fractions_from_distribution(&bins, USDA_LIMITS).unwrap();
    // USDA sand is > 50 µm: 5.74 + 3.06 + 0.71 + 0.02 = 9.53 %; silt 2–50 µm = 90.47 − 8.65 = 81.82 %.
    // Round-off bound as above.
    assert!((f.sand_percent - 9.53).abs() < 1e-9);
    assert!((f.silt_percent - 81.82).abs() < 1e-9);
    assert!((f.clay_percent - 8.65).abs() < 1e-9);
    assert_eq!(usda_texture_class(&f), UsdaTextureClass::Silt);
}

#[test]
fn triangle_classifiers_cover_named_corners() {
    let class = |s, si, c| {
        let f = TextureFractions::new(s, si, c).unwrap();
        (isss_texture_class(&f), usda_texture_class(&f))
    };
    assert_eq!(
        class(92.0, 5.0, 3.0),
        (IsssTextureClass::SandAndLoamySand, UsdaTextureClass::Sand)
    );
    assert_eq!(
        class(40.0, 40.0, 20.0),
        (IsssTextureClass::ClayLoam, UsdaTextureClass::Loam)
    );
    assert_eq!(
        class(10.0, 30.0, 60.0),
        (IsssTextureClass::Clay, UsdaTextureClass::Clay)
    );
    assert_eq!(class(5.0, 85.0, 10.0).1, UsdaTextureClass::Silt);
    assert_eq!(
        class(20.0, 65.0, 15.0),
        (IsssTextureClass::SiltyClayLoam, UsdaTextureClass::SiltLoam)
    );
    assert_eq!(
        class(60.0, 10.0, 30.0),
        (IsssTextureClass::SandyClay, UsdaTextureClass::SandyClayLoam)
    );
}

#[test]
fn fractions_and_limits_are_validated() {
    assert!(
        TextureFractions::new(60.0, 30.0, 5.0).is_err(),
        "sums to 95"
    );
    assert!(TextureFractions::new(-1.0, 91.0, 10.0).is_err());
    let bins = fig5c_particle_sizes().unwrap();
    let off_edge = ClassLimits {
        silt_sand_m: 25e-6,
        ..ISSS_LIMITS
    };
    match texture_fractions_from_distribution(&bins, off_edge) {
        Err(SandfishError::InvalidParameter { field, .. }) => {
            assert_eq!(field, "limits.silt_sand_m")
        }
        other => panic!("expected an error, got {other:?}"),
    }
    let mut gap = bins.clone();
    gap.remove(7);
    assert!(
        texture_fractions_from_distribution(&gap, ISSS_LIMITS).is_err(),
        "8–10 µm bin missing"
    );
    let low_gravel = ClassLimits {
        sand_gravel_m: 100e-6,
        ..ISSS_LIMITS
    };
    assert!(texture_fractions_from_distribution(&bins, low_gravel).is_err());
}

#[test]
fn dem_size_distribution_maps_table3_to_three_spheres() {
    let d = dem_size_distribution().unwrap();
    let expected = [(1e-3, 0.0865), (2e-3, 0.3409), (3e-3, 0.5726)];
    assert_eq!(d.len(), 3);
    for (&(diameter, fraction), (e_diameter, e_fraction)) in d.iter().zip(expected) {
        assert_eq!(diameter, e_diameter);
        // percent/100 in f64 differs from the decimal literal by at most one ulp (~1e-16).
        assert!(
            (fraction - e_fraction).abs() < 1e-15,
            "{diameter}: {fraction}"
        );
    }
    let total: f64 = d.iter().map(|&(_, w)| w).sum();
    // 57.26 + 34.09 + 8.65 = 100.00 exactly in decimal; the f64 sum of the quotients is 1 to ~1e-16.
    assert!((total - 1.0).abs() < 1e-12);
}

#[test]
fn report_section_recomputes_tables_1_to_3_and_the_wedge_table() {
    let section = sandfish::study::report::soil_section::section().unwrap();
    assert_eq!(section.title, "Soil tests and wedge theory");
    let names: Vec<&str> = section.files.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(
        names,
        [
            "table1_recomputed.csv",
            "table2_recomputed.csv",
            "table3_recomputed.csv",
            "wedge_theory.csv"
        ]
    );
    assert!(section.markdown.contains("**sandy loam**"));
    // Header + 3 groups + mean; header + 3 classes; header + 8 wedge angles.
    let lines = |i: usize| section.files[i].1.lines().count();
    assert_eq!((lines(0), lines(1), lines(2), lines(3)), (5, 5, 4, 9));
}

#[test]
fn cli_soil_subcommands_print_results_and_fail_on_bad_input() {
    let run = |args: &[&str]| {
        std::process::Command::new(env!("CARGO_BIN_EXE_sandfish"))
            .args(args)
            .output()
            .unwrap()
    };
    let out = run(&["soil", "moisture", "--wet-g", "499.52", "--dry-g", "410.56"]);
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stdout).contains("21.6680 %"));
    let out = run(&[
        "soil",
        "density",
        "--mass-kg",
        "0.153",
        "--volume-m3",
        "9.8e-5",
    ]);
    assert!(String::from_utf8_lossy(&out.stdout).contains("1561.224 kg/m^3"));
    let out = run(&["soil", "texture"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("ISSS class: sandy loam") && text.contains("USDA class: silt"));
    let out = run(&["soil", "wedge", "--alpha-deg", "60", "--phi-deg", "35"]);
    assert!(!out.status.success(), "α + φ ≥ 90° must be an error");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("--alpha-deg + --phi-deg") && err.contains("95 degrees"),
        "{err}"
    );
    let out = run(&["soil", "moisture", "--wet-g", "400", "--dry-g", "500"]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("--dry-g") && err.contains("500 g"), "{err}");
}
