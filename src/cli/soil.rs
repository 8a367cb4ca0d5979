//! `sandfish soil ...`: the closed-form soil calculators and the wedge force balance.

use super::checks::{in_range, positive};
use clap::Subcommand;
use sandfish::study::paper::soil_tables::fig5c_particle_sizes;
use sandfish::study::theory::soil::{
    ISSS_LIMITS, USDA_LIMITS, bulk_density_kg_m3, dry_basis_moisture_percent, isss_texture_class,
    texture_fractions_from_distribution, usda_texture_class,
};
use sandfish::study::theory::wedge_balance::{WedgeSoilInputs, wedge_force_balance};
use sandfish::{Result, SandfishError};

#[derive(Subcommand)]
pub enum SoilCommand {
    /// Dry-basis moisture content, eq. (3): ω0 = (m0/md − 1)·100 %.
    Moisture {
        /// Wet soil mass m0, g.
        #[arg(long)]
        wet_g: f64,
        /// Oven-dry soil mass md, g.
        #[arg(long)]
        dry_g: f64,
    },
    /// Bulk density by the cutting ring method, eq. (4): ρ = m/V.
    Density {
        /// Soil mass in the ring, kg.
        #[arg(long)]
        mass_kg: f64,
        /// Inner volume of the cutting ring, m³ (the paper's ring: 9.8e-5).
        #[arg(long)]
        volume_m3: f64,
    },
    /// Sand/silt/clay fractions of the Figure 5c distribution (ISSS and USDA limits) and their class.
    Texture,
    /// Wedge–soil force balance, eqs (6)–(10), for one soil element on the wedge face.
    Wedge {
        /// Wedge angle α: inclination of the face to the direction of travel, degrees (0, 90].
        #[arg(long)]
        alpha_deg: f64,
        /// Soil–tool friction angle φ (μ = tan φ), degrees [0, 90); Table 9's μ = 0.7 is 34.99°.
        #[arg(long)]
        phi_deg: f64,
        /// Weight G of the soil element, N.
        #[arg(long, default_value_t = 1.0)]
        weight_n: f64,
        /// Shear stress τ between soil particles on the slip surface, Pa.
        #[arg(long, default_value_t = 0.0)]
        shear_stress_pa: f64,
        /// Stressed area s of the element on the slip surface, m².
        #[arg(long, default_value_t = 0.0)]
        area_m2: f64,
    },
}

pub fn run(cmd: SoilCommand) -> Result<()> {
    match cmd {
        SoilCommand::Moisture { wet_g, dry_g } => {
            check_masses(wet_g, dry_g)?;
            let omega = dry_basis_moisture_percent(wet_g / 1000.0, dry_g / 1000.0)?;
            println!("dry-basis moisture content omega0 = {omega:.4} %");
        }
        SoilCommand::Density { mass_kg, volume_m3 } => {
            positive("--mass-kg", mass_kg, "kg")?;
            positive("--volume-m3", volume_m3, "m^3")?;
            let rho = bulk_density_kg_m3(mass_kg, volume_m3)?;
            println!("density rho = {rho:.3} kg/m^3");
        }
        SoilCommand::Texture => {
            let bins = fig5c_particle_sizes()?;
            let isss = texture_fractions_from_distribution(&bins, ISSS_LIMITS)?;
            let usda = texture_fractions_from_distribution(&bins, USDA_LIMITS)?;
            println!(
                "Figure 5c distribution (percentages as printed, basis: the paper's \"quantity\")"
            );
            println!(
                "ISSS limits (sand 20 um-2 mm, silt 2-20 um, clay < 2 um): sand {:.2} %, silt {:.2} %, clay {:.2} % -> ISSS class: {}",
                isss.sand_percent,
                isss.silt_percent,
                isss.clay_percent,
                isss_texture_class(&isss)
            );
            println!(
                "USDA limits (sand 50 um-2 mm, silt 2-50 um, clay < 2 um): sand {:.2} %, silt {:.2} %, clay {:.2} % -> USDA class: {}",
                usda.sand_percent,
                usda.silt_percent,
                usda.clay_percent,
                usda_texture_class(&usda)
            );
        }
        SoilCommand::Wedge {
            alpha_deg,
            phi_deg,
            weight_n,
            shear_stress_pa,
            area_m2,
        } => {
            check_wedge(alpha_deg, phi_deg, [weight_n, shear_stress_pa, area_m2])?;
            let inputs = WedgeSoilInputs::from_degrees(
                alpha_deg,
                phi_deg,
                weight_n,
                shear_stress_pa,
                area_m2,
            );
            let b = wedge_force_balance(&inputs)?;
            println!(
                "slip angle beta = 90 - alpha - phi = {:.4} deg",
                b.slip_angle_rad.to_degrees()
            );
            println!(
                "lifting force F = G sin(beta) + tau s = {:.6} N",
                b.lifting_force_n
            );
            println!("normal load F_N = F cos(phi) = {:.6} N", b.normal_force_n);
            println!("friction F_f = tan(phi) F_N = {:.6} N", b.friction_force_n);
            println!(
                "resultant F_1 on soil = ({:.6}, {:.6}) N (horizontal, vertical)",
                b.horizontal_force_n(),
                b.vertical_force_n()
            );
            println!(
                "slip-surface reaction G cos(beta) = {:.6} N",
                b.slip_surface_reaction_n
            );
            println!(
                "work per unit lift height = {:.6} N (J/m)",
                b.lifting_work_per_height_n
            );
        }
    }
    Ok(())
}

/// `--wet-g` and `--dry-g` in grams: both > 0, the dry mass at most the wet one.
fn check_masses(wet_g: f64, dry_g: f64) -> Result<()> {
    positive("--wet-g", wet_g, "g")?;
    positive("--dry-g", dry_g, "g")?;
    if dry_g > wet_g {
        return Err(SandfishError::invalid(
            "--dry-g",
            format!("{dry_g} g"),
            format!("at most --wet-g ({wet_g} g): drying only removes water"),
        ));
    }
    Ok(())
}

/// The wedge inputs in the units of their flags: α in (0, 90] degrees, φ in [0, 90) degrees,
/// α + φ < 90 degrees, weight, stress and area finite and ≥ 0.
fn check_wedge(alpha_deg: f64, phi_deg: f64, rest: [f64; 3]) -> Result<()> {
    in_range("--alpha-deg", alpha_deg, "degrees", 0.0, 90.0, true)?;
    if !(phi_deg.is_finite() && (0.0..90.0).contains(&phi_deg)) {
        return Err(SandfishError::invalid(
            "--phi-deg",
            format!("{phi_deg} degrees"),
            "in [0, 90) degrees",
        ));
    }
    if alpha_deg + phi_deg >= 90.0 {
        return Err(SandfishError::invalid(
            "--alpha-deg + --phi-deg",
            format!("{} degrees", alpha_deg + phi_deg),
            "< 90 degrees, so that the slip angle beta = 90 - alpha - phi is positive \
             (at or above it the wedge bulldozes the soil, which this balance does not describe)",
        ));
    }
    for (flag, v, unit) in [
        ("--weight-n", rest[0], "N"),
        ("--shear-stress-pa", rest[1], "Pa"),
        ("--area-m2", rest[2], "m^2"),
    ] {
        if !(v.is_finite() && v >= 0.0) {
            return Err(SandfishError::invalid(
                flag,
                format!("{v} {unit}"),
                format!("finite and >= 0 {unit}"),
            ));
        }
    }
    Ok(())
}
