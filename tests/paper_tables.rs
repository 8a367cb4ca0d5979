//! The typed loader reads every table of `paper_data/`: row counts and spot values against the
//! paper's text. Equalities are exact: the CSV holds the printed decimal strings, and `f64`
//! parsing of the same string is exact to the nearest double on both sides.

use sandfish::study::paper::calibration_tables::*;
use sandfish::study::paper::soil_tables::*;
use sandfish::study::paper::tool_tables::*;

#[test]
fn soil_tables_load_with_printed_values() {
    let t1 = table1_moisture().unwrap();
    assert_eq!(t1.len(), 3);
    assert_eq!(
        (t1[0].m0_g, t1[0].md_g, t1[0].omega0_percent),
        (499.52, 410.56, 21.67)
    );
    assert_eq!(
        (t1[2].m0_g, t1[2].md_g, t1[2].omega0_percent),
        (500.32, 412.52, 21.28)
    );

    let t2 = table2_density().unwrap();
    assert_eq!(t2.len(), 3);
    assert!(t2.iter().all(|r| r.v_m3 == 9.8e-5));
    assert_eq!((t2[1].m_kg, t2[1].density_kg_m3), (0.172, 1755.0));

    let f5 = fig5c_particle_sizes().unwrap();
    assert_eq!(f5.len(), 16);
    assert_eq!((f5[4].size_hi_um, f5[4].accumulation_percent), (2.0, 8.65));
    assert_eq!((f5[15].size_lo_um, f5[15].size_hi_um), (100.0, 150.0));

    let t3 = table3_texture().unwrap();
    let classes: Vec<&str> = t3.iter().map(|r| r.class.as_str()).collect();
    assert_eq!(classes, ["sand", "silt", "clay"]);
    assert_eq!(t3[0].mass_percent, 57.26);
    assert_eq!((t3[1].size_lo_mm, t3[1].size_hi_mm), (0.002, 0.02));
}

#[test]
fn fig5c_bins_are_contiguous_and_accumulate() {
    let rows = fig5c_particle_sizes().unwrap();
    for pair in rows.windows(2) {
        assert_eq!(
            pair[0].size_hi_um, pair[1].size_lo_um,
            "bins must tile the size axis"
        );
    }
    let mut cumulative = 0.0;
    for r in &rows {
        cumulative += r.content_percent;
        // Both columns are printed to 0.01 %, so rounding could have made them drift apart by up
        // to 0.005 % per bin; they do not drift at all: the bound 1e-9 % only admits the f64
        // round-off of summing 16 two-decimal numbers below 100 (~1e-13).
        assert!(
            (cumulative - r.accumulation_percent).abs() < 1e-9,
            "bin ending {} µm: running sum {cumulative} vs printed {}",
            r.size_hi_um,
            r.accumulation_percent
        );
    }
}

#[test]
fn calibration_tables_load_with_printed_values() {
    let t4 = table4_factor_levels().unwrap();
    let letters: String = t4.iter().map(|r| r.factor.as_str()).collect();
    assert_eq!(letters, "ABCDEFGHJK");
    assert_eq!(
        (
            t4[2].unit_si.as_str(),
            t4[2].level_minus1,
            t4[2].level_plus1
        ),
        ("Pa", 1.0e7, 3.0e7)
    );
    assert_eq!(
        (t4[5].level_minus1, t4[5].level_0, t4[5].level_plus1),
        (0.1, 0.2, 0.7)
    );

    let t5 = table5_plackett_burman().unwrap();
    assert_eq!(t5.len(), 12);
    assert_eq!(t5[3].response_deg, 56.36);
    assert_eq!(t5[0].factor_values()[2], 3.0e7);
    // Every Table 5 factor value is one of the ±1 levels of Table 4 (a PB design has no centre runs).
    for row in &t5 {
        for (value, level) in row.factor_values().iter().zip(&t4) {
            assert!(
                *value == level.level_minus1 || *value == level.level_plus1,
                "run {} factor {}: {value}",
                row.run,
                level.factor
            );
        }
        assert!(row.l_coded == -1.0 || row.l_coded == 1.0);
    }

    let t6 = table6_pb_significance().unwrap();
    assert_eq!(t6.len(), 11);
    assert_eq!(
        (t6[5].factor.as_str(), t6[5].sum_of_squares, t6[5].rank),
        ("F", 309.88, 1)
    );

    let t7 = table7_steepest_ascent().unwrap();
    assert_eq!(t7.len(), 5);
    assert_eq!(
        (t7[3].response_deg, t7[3].relative_error_percent),
        (50.76, 4.23)
    );

    let t8 = table8_box_behnken().unwrap();
    assert_eq!(t8.len(), 29);
    assert_eq!(
        (t8[24].d, t8[24].g, t8[24].response_deg),
        (0.01, 0.2, 76.03)
    );
    let centre_runs = t8
        .iter()
        .filter(|r| (r.d, r.e, r.f, r.g) == (0.105, 0.45, 0.55, 0.3))
        .count();
    assert_eq!(
        centre_runs, 5,
        "a 4-factor BBD of 29 runs has 5 centre points"
    );

    let eq5 = eq5_coefficients().unwrap();
    let terms: Vec<&str> = eq5.iter().map(|c| c.term.as_str()).collect();
    assert_eq!(
        terms,
        [
            "intercept",
            "D",
            "E",
            "F",
            "G",
            "DE",
            "DF",
            "DG",
            "EF",
            "EG",
            "FG",
            "D2",
            "E2",
            "F2",
            "G2"
        ]
    );
    assert_eq!(eq5[7].coefficient, 815.26);
    let stats = eq5_statistics().unwrap();
    assert_eq!(stats.len(), 6);
    assert_eq!(
        (stats[0].statistic.as_str(), stats[0].value),
        ("r_squared", 0.9330)
    );

    let t9 = table9_calibrated_parameters().unwrap();
    assert_eq!(t9.len(), 13);
    assert_eq!(t9[5].value_si, 7.9e10);
    assert_eq!(t9[3].factor, None);
    assert_eq!(
        (t9[6].factor.as_deref(), t9[6].value_si),
        (Some("D"), 0.187)
    );
}

#[test]
fn tool_tables_load_with_printed_values() {
    let t10 = table10_serration_factors().unwrap();
    assert_eq!(t10.len(), 3);
    assert_eq!(t10[0].level_plus1, "staggered");

    let t11 = table11_serrated_wedges().unwrap();
    assert_eq!(t11.len(), 9);
    assert_eq!(
        (t11[0].resistance_n, t11[0].drag_reduction_percent),
        (87.09, None)
    );
    assert_eq!(t11[0].serrated_tail_height, None);
    let e = &t11[5];
    assert_eq!(e.wedge, "e");
    assert_eq!(e.serrated_tail_height.as_deref(), Some("high"));
    assert_eq!(e.distribution_density.as_deref(), Some("sparse"));
    assert_eq!(e.distribution_method.as_deref(), Some("staggered"));
    assert_eq!(
        (e.resistance_n, e.drag_reduction_percent),
        (78.01, Some(10.73))
    );

    let f10 = fig10_wedge_resistance().unwrap();
    let angles: Vec<f64> = f10.iter().map(|r| r.wedge_angle_deg).collect();
    assert_eq!(angles, [20.0, 30.0, 40.0, 50.0, 60.0, 70.0, 80.0, 90.0]);
    assert_eq!(f10[2].resistance_n, 86.07);
}

#[test]
fn table11_drag_reduction_follows_from_resistances_except_wedge_e() {
    // Drag reduction = (R_smooth − R)/R_smooth. Printed to 0.01 %, so a consistent value is within
    // 0.005 % plus the effect of the 0.005 N rounding of both resistances (≤ 0.012 %): bound 0.02 %.
    // Wedge e is the documented exception (docs/paper-discrepancies.md): 10.43 % recomputed, 10.73 % printed.
    let t11 = table11_serrated_wedges().unwrap();
    let smooth = t11[0].resistance_n;
    for row in &t11[1..] {
        let recomputed = (smooth - row.resistance_n) / smooth * 100.0;
        let printed = row.drag_reduction_percent.unwrap();
        if row.wedge == "e" {
            assert!((recomputed - 10.426).abs() < 1e-3);
            assert!((printed - recomputed).abs() > 0.3);
        } else {
            assert!((recomputed - printed).abs() < 0.02, "wedge {}", row.wedge);
        }
    }
}
