//! Report section "Soil tests and wedge theory": Tables 1–3 recomputed from the paper's own
//! measurements beside the printed values, and the wedge force balance (eqs 6–10) for α = 20..90°.

use super::Section;
use crate::engine::io::markdown_table;
use crate::study::paper::calibration_tables::table9_calibrated_parameters;
use crate::study::paper::soil_tables::{
    fig5c_particle_sizes, table1_moisture, table2_density, table3_texture,
};
use crate::study::theory::soil::{
    ISSS_LIMITS, TextureFractions, USDA_LIMITS, bulk_density_kg_m3, dem_size_distribution,
    dry_basis_moisture_percent, isss_texture_class, texture_fractions_from_distribution,
    usda_texture_class,
};
use crate::study::theory::wedge_balance::{
    WedgeForceBalance, friction_angle_rad, resistance_curve,
};
use crate::{Result, SandfishError};

/// Average moisture quoted in the text of §3.2.1, %.
const PAPER_MEAN_MOISTURE_PERCENT: f64 = 21.09;
/// Average density quoted ("approximately") in the text of §3.2.1, kg/m³.
const PAPER_MEAN_DENSITY_KG_M3: f64 = 1663.0;
/// Wedge angles of the paper's sweep (§3.2.4), degrees.
const WEDGE_ANGLES_DEG: [f64; 8] = [20.0, 30.0, 40.0, 50.0, 60.0, 70.0, 80.0, 90.0];

fn csv_text(header: &str, rows: &[Vec<String>]) -> String {
    let mut s = format!("{header}\n");
    for row in rows {
        s.push_str(&row.join(","));
        s.push('\n');
    }
    s
}

/// The section, with `table1_recomputed.csv`, `table2_recomputed.csv`, `table3_recomputed.csv` and
/// `wedge_theory.csv`.
pub fn section() -> Result<Section> {
    let mut md = String::new();
    let mut files = Vec::new();
    table1(&mut md, &mut files)?;
    table2(&mut md, &mut files)?;
    table3(&mut md, &mut files)?;
    let (md_w, csv_w) = wedge_theory_tables()?;
    md.push_str(&md_w);
    files.push(("wedge_theory.csv".to_string(), csv_w));
    Ok(Section {
        title: "Soil tests and wedge theory".to_string(),
        markdown: md,
        files,
    })
}

/// Table 1 recomputed by eq. (3), ω0 = (m0/md − 1)·100 %, beside the printed moistures and the
/// text's mean.
fn table1(md: &mut String, files: &mut Vec<(String, String)>) -> Result<()> {
    let t1 = table1_moisture()?;
    let mut md_rows = Vec::new();
    let mut csv_rows = Vec::new();
    let mut sum = 0.0;
    for r in &t1 {
        let w = dry_basis_moisture_percent(r.m0_g / 1000.0, r.md_g / 1000.0)?;
        sum += w;
        md_rows.push(vec![
            r.group.to_string(),
            format!("{}", r.m0_g),
            format!("{}", r.md_g),
            format!("{:.2}", r.omega0_percent),
            format!("{w:.4}"),
            format!("{:+.4}", w - r.omega0_percent),
        ]);
        csv_rows.push(vec![
            r.group.to_string(),
            r.m0_g.to_string(),
            r.md_g.to_string(),
            r.omega0_percent.to_string(),
            w.to_string(),
            (w - r.omega0_percent).to_string(),
        ]);
    }
    let mean = sum / t1.len() as f64;
    md_rows.push(vec![
        "mean".into(),
        String::new(),
        String::new(),
        format!("{PAPER_MEAN_MOISTURE_PERCENT:.2} (text)"),
        format!("{mean:.4}"),
        format!("{:+.4}", mean - PAPER_MEAN_MOISTURE_PERCENT),
    ]);
    csv_rows.push(vec![
        "mean".into(),
        String::new(),
        String::new(),
        PAPER_MEAN_MOISTURE_PERCENT.to_string(),
        mean.to_string(),
        (mean - PAPER_MEAN_MOISTURE_PERCENT).to_string(),
    ]);
    md.push_str("### Table 1: dry-basis moisture, eq. (3) ω0 = (m0/md − 1)·100 %\n\n");
    md.push_str(&markdown_table(
        &[
            "group",
            "m0 (g)",
            "md (g)",
            "ω0 paper (%)",
            "ω0 recomputed (%)",
            "difference (%)",
        ],
        &md_rows,
    ));
    md.push_str("\nEvery printed value follows from the printed masses (differences below the 0.005 % rounding).\n\n");
    files.push((
        "table1_recomputed.csv".to_string(),
        csv_text(
            "group,m0_g,md_g,omega0_paper_percent,omega0_recomputed_percent,difference_percent",
            &csv_rows,
        ),
    ));
    Ok(())
}

/// Table 2 recomputed by eq. (4), ρ = m/V, beside the printed densities and the text's mean.
fn table2(md: &mut String, files: &mut Vec<(String, String)>) -> Result<()> {
    let t2 = table2_density()?;
    let mut md_rows = Vec::new();
    let mut csv_rows = Vec::new();
    let mut sum = 0.0;
    for r in &t2 {
        let rho = bulk_density_kg_m3(r.m_kg, r.v_m3)?;
        sum += rho;
        md_rows.push(vec![
            r.group.to_string(),
            format!("{}", r.m_kg),
            format!("{:e}", r.v_m3),
            format!("{:.0}", r.density_kg_m3),
            format!("{rho:.2}"),
            format!("{:+.2}", rho - r.density_kg_m3),
        ]);
        csv_rows.push(vec![
            r.group.to_string(),
            r.m_kg.to_string(),
            r.v_m3.to_string(),
            r.density_kg_m3.to_string(),
            rho.to_string(),
            (rho - r.density_kg_m3).to_string(),
        ]);
    }
    let mean = sum / t2.len() as f64;
    md_rows.push(vec![
        "mean".into(),
        String::new(),
        String::new(),
        format!("≈{PAPER_MEAN_DENSITY_KG_M3:.0} (text)"),
        format!("{mean:.2}"),
        format!("{:+.2}", mean - PAPER_MEAN_DENSITY_KG_M3),
    ]);
    csv_rows.push(vec![
        "mean".into(),
        String::new(),
        String::new(),
        PAPER_MEAN_DENSITY_KG_M3.to_string(),
        mean.to_string(),
        (mean - PAPER_MEAN_DENSITY_KG_M3).to_string(),
    ]);
    md.push_str("### Table 2: density, eq. (4) ρ = m/V\n\n");
    md.push_str(&markdown_table(
        &[
            "group",
            "m (kg)",
            "V (m³)",
            "ρ paper (kg/m³)",
            "ρ recomputed (kg/m³)",
            "difference (kg/m³)",
        ],
        &md_rows,
    ));
    md.push_str("\nEvery printed value follows from the printed masses and volume (differences below the 0.5 kg/m³ rounding).\n\n");
    files.push((
        "table2_recomputed.csv".to_string(),
        csv_text(
            "group,m_kg,v_m3,density_paper_kg_m3,density_recomputed_kg_m3,difference_kg_m3",
            &csv_rows,
        ),
    ));
    Ok(())
}

/// Table 3 from the Figure 5c distribution by ISSS and USDA limits, the texture classes, and the
/// DEM size mixture.
fn table3(md: &mut String, files: &mut Vec<(String, String)>) -> Result<()> {
    let t3 = table3_texture()?;
    let bins = fig5c_particle_sizes()?;
    let isss = texture_fractions_from_distribution(&bins, ISSS_LIMITS)?;
    let usda = texture_fractions_from_distribution(&bins, USDA_LIMITS)?;
    let pick = |f: &TextureFractions, class: &str| match class {
        "sand" => f.sand_percent,
        "silt" => f.silt_percent,
        _ => f.clay_percent,
    };
    let mut md_rows = Vec::new();
    let mut csv_rows = Vec::new();
    for r in &t3 {
        let ours = pick(&isss, &r.class);
        let usda_value = pick(&usda, &r.class);
        md_rows.push(vec![
            r.class.clone(),
            format!("{:.2}", r.mass_percent),
            format!("{ours:.2}"),
            format!("{:+.2}", ours - r.mass_percent),
            format!("{usda_value:.2}"),
        ]);
        csv_rows.push(vec![
            r.class.clone(),
            r.mass_percent.to_string(),
            ours.to_string(),
            (ours - r.mass_percent).to_string(),
            usda_value.to_string(),
        ]);
    }
    let paper = TextureFractions::new(
        pick_row(&t3, "sand")?,
        pick_row(&t3, "silt")?,
        pick_row(&t3, "clay")?,
    )?;
    md.push_str("### Table 3: texture from the Figure 5c distribution\n\n");
    md.push_str(&markdown_table(
        &[
            "class",
            "paper (%)",
            "Fig. 5c, ISSS limits (%)",
            "difference (%)",
            "Fig. 5c, USDA limits (%)",
        ],
        &md_rows,
    ));
    md.push_str(&format!(
        "\nISSS limits: clay < 2 µm, silt 2–20 µm, sand 20 µm–2 mm; USDA: silt 2–50 µm, sand 50 µm–2 mm. \
         Table 3 is the Figure 5c distribution summed by ISSS limits. ISSS triangle: **{}** (the paper's \
         class). By USDA limits the same distribution is **{}** in the USDA triangle. Figure 5c is labelled \
         \"Quantity Percentage\"; the paper uses it as mass percentage (see docs/soil.md).\n\n",
        isss_texture_class(&paper),
        usda_texture_class(&usda),
    ));
    let dem = dem_size_distribution()?;
    let dem_text: Vec<String> = dem
        .iter()
        .map(|(d, w)| format!("{:.0} mm: {:.2} %", d * 1e3, w * 100.0))
        .collect();
    md.push_str(&format!(
        "DEM mixture (clay → 1 mm, silt → 2 mm, sand → 3 mm diameter, by mass): {}.\n\n",
        dem_text.join(", ")
    ));
    files.push((
        "table3_recomputed.csv".to_string(),
        csv_text(
            "class,paper_percent,fig5c_isss_percent,difference_percent,fig5c_usda_percent",
            &csv_rows,
        ),
    ));
    Ok(())
}

fn pick_row(t3: &[crate::study::paper::soil_tables::TextureRow], class: &str) -> Result<f64> {
    t3.iter()
        .find(|r| r.class == class)
        .map(|r| r.mass_percent)
        .ok_or_else(|| SandfishError::Format {
            path: "paper_data/table3_texture.csv".into(),
            message: format!("missing class `{class}`"),
        })
}

/// Wedge balance per unit element weight (G = 1 N) with inter-particle shear τ s = G, for the face
/// angle read as α (Fig. 13b) and as α/2 (α the included angle of a symmetric two-sided wedge).
fn wedge_theory_tables() -> Result<(String, String)> {
    let mu = table9_calibrated_parameters()?
        .iter()
        .find(|r| r.group == "particle-steel" && r.parameter == "coefficient_of_static_friction")
        .map(|r| r.value_si)
        .ok_or_else(|| SandfishError::Format {
            path: "paper_data/table9_calibrated_parameters.csv".into(),
            message: "missing particle-steel coefficient_of_static_friction".into(),
        })?;
    let phi_deg = friction_angle_rad(mu)?.to_degrees();
    let (g, tau, s) = (1.0, 1.0, 1.0);
    let full = resistance_curve(&WEDGE_ANGLES_DEG, phi_deg, g, tau, s)?;
    let halves: Vec<f64> = WEDGE_ANGLES_DEG.iter().map(|a| a / 2.0).collect();
    let half = resistance_curve(&halves, phi_deg, g, tau, s)?;
    let cell =
        |b: &Option<WedgeForceBalance>, f: &dyn Fn(&WedgeForceBalance) -> f64, digits: usize| {
            b.as_ref().map_or(("—".to_string(), String::new()), |b| {
                (format!("{:.*}", digits, f(b)), f(b).to_string())
            })
        };
    let beta = |b: &WedgeForceBalance| b.slip_angle_rad.to_degrees();
    let lift = |b: &WedgeForceBalance| b.lifting_force_n;
    let normal = |b: &WedgeForceBalance| b.normal_force_n;
    let friction = |b: &WedgeForceBalance| b.friction_force_n;
    let horizontal = |b: &WedgeForceBalance| b.horizontal_force_n();
    let work = |b: &WedgeForceBalance| b.lifting_work_per_height_n;
    let mut md_rows = Vec::new();
    let mut csv_rows = Vec::new();
    for (p, h) in full.iter().zip(&half) {
        let cells = [
            cell(&p.balance, &beta, 2),
            cell(&p.balance, &lift, 4),
            cell(&p.balance, &normal, 4),
            cell(&p.balance, &friction, 4),
            cell(&p.balance, &horizontal, 4),
            cell(&p.balance, &work, 4),
            cell(&h.balance, &beta, 2),
            cell(&h.balance, &work, 4),
        ];
        let mut md_row = vec![format!("{}", p.wedge_angle_deg)];
        md_row.extend(cells.iter().map(|c| c.0.clone()));
        if p.balance.is_none() {
            md_row[1] = "β ≤ 0".to_string();
        }
        let mut csv_row = vec![p.wedge_angle_deg.to_string()];
        csv_row.extend(cells.iter().map(|c| c.1.clone()));
        md_rows.push(md_row);
        csv_rows.push(csv_row);
    }
    let mut md = format!(
        "### Wedge force balance, eqs (6)–(10)\n\n\
         φ = atan({mu}) = {phi_deg:.2}° (Table 9 particle–steel static friction), forces per unit element \
         weight G = 1 N with inter-particle shear τ·s = G. β = 90° − α − φ; F = G sin β + τ s; \
         F_N = F cos φ; F_f = F sin φ; H = horizontal component of F_1; W/h = work per unit lift height \
         (∝ mean resistance). Columns \"face α/2\" read the wedge angle as the included angle of the \
         two-sided wedge. Derivation and limits: docs/wedge-theory.md.\n\n"
    );
    md.push_str(&markdown_table(
        &[
            "α (°)",
            "β (°)",
            "F/G",
            "F_N/G",
            "F_f/G",
            "H/G",
            "(W/h)/G",
            "β, face α/2 (°)",
            "(W/h)/G, face α/2",
        ],
        &md_rows,
    ));
    md.push_str(
        "\n\"β ≤ 0\" (— in the other columns): α + φ ≥ 90°, the element is not lifted along the face (bulldozing); the model has no solution there.\n",
    );
    let csv = csv_text(
        "wedge_angle_deg,slip_angle_deg,lifting_force_over_g,normal_force_over_g,friction_force_over_g,horizontal_force_over_g,work_per_height_over_g,slip_angle_half_face_deg,work_per_height_half_face_over_g",
        &csv_rows,
    );
    Ok((md, csv))
}
