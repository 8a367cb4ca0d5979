//! Soil calculators of §3.2.1: dry-basis moisture (eq. 3), density (eq. 4), texture fractions from a
//! particle size distribution, texture classes (ISSS and USDA), and the three-size DEM mixture.
//! Derivations and the checks against Tables 1–3: `docs/soil.md`.

use crate::engine::factory::SizeDistribution;
use crate::study::paper::soil_tables::{ParticleSizeRow, table3_texture};
use crate::{Result, SandfishError};
use std::fmt;

fn require_positive(field: &str, value: f64) -> Result<()> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(SandfishError::invalid(field, value, "finite and > 0"))
    }
}

/// Eq. (3): dry-basis moisture content ω0 = (m0/md − 1)·100 %, from the wet mass `wet_mass_kg` (m0)
/// and the oven-dry mass `dry_mass_kg` (md). Any mass unit works as long as both agree.
///
/// Errors: non-positive or non-finite masses, or a dry mass above the wet mass (drying only removes water).
pub fn dry_basis_moisture_percent(wet_mass_kg: f64, dry_mass_kg: f64) -> Result<f64> {
    require_positive("wet_mass_kg", wet_mass_kg)?;
    require_positive("dry_mass_kg", dry_mass_kg)?;
    if dry_mass_kg > wet_mass_kg {
        return Err(SandfishError::invalid(
            "dry_mass_kg",
            dry_mass_kg,
            format!("<= wet_mass_kg ({wet_mass_kg})"),
        ));
    }
    Ok((wet_mass_kg / dry_mass_kg - 1.0) * 100.0)
}

/// Eq. (4): bulk (wet) density ρ = m/V of the soil filling a cutting ring of inner volume `volume_m3`.
pub fn bulk_density_kg_m3(mass_kg: f64, volume_m3: f64) -> Result<f64> {
    require_positive("mass_kg", mass_kg)?;
    require_positive("volume_m3", volume_m3)?;
    Ok(mass_kg / volume_m3)
}

/// Sand, silt and clay contents of a soil, % (they sum to 100 within rounding).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TextureFractions {
    pub sand_percent: f64,
    pub silt_percent: f64,
    pub clay_percent: f64,
}

/// Largest tolerated |sand + silt + clay − 100| in %: three contents printed to 0.01 % carry at
/// most 3 × 0.005 = 0.015 % of rounding; 0.1 % also admits hand-entered one-decimal values.
pub const FRACTION_SUM_TOLERANCE_PERCENT: f64 = 0.1;

impl TextureFractions {
    /// Validated fractions: each in [0, 100] and summing to 100 within
    /// [`FRACTION_SUM_TOLERANCE_PERCENT`].
    pub fn new(sand_percent: f64, silt_percent: f64, clay_percent: f64) -> Result<Self> {
        for (field, v) in [
            ("sand_percent", sand_percent),
            ("silt_percent", silt_percent),
            ("clay_percent", clay_percent),
        ] {
            if !(v.is_finite() && (0.0..=100.0).contains(&v)) {
                return Err(SandfishError::invalid(field, v, "in [0, 100]"));
            }
        }
        let sum = sand_percent + silt_percent + clay_percent;
        if (sum - 100.0).abs() > FRACTION_SUM_TOLERANCE_PERCENT {
            return Err(SandfishError::invalid(
                "sand_percent + silt_percent + clay_percent",
                sum,
                format!("100 ± {FRACTION_SUM_TOLERANCE_PERCENT}"),
            ));
        }
        Ok(TextureFractions {
            sand_percent,
            silt_percent,
            clay_percent,
        })
    }
}

/// Particle-size class limits of a texture system, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClassLimits {
    /// Clay/silt boundary, m.
    pub clay_silt_m: f64,
    /// Silt/sand boundary, m.
    pub silt_sand_m: f64,
    /// Upper limit of sand (gravel above), m.
    pub sand_gravel_m: f64,
}

/// International (Atterberg / ISSS) limits used by the paper: clay < 2 µm, silt 2–20 µm, sand 20 µm–2 mm.
pub const ISSS_LIMITS: ClassLimits = ClassLimits {
    clay_silt_m: 2e-6,
    silt_sand_m: 20e-6,
    sand_gravel_m: 2e-3,
};

/// USDA limits: clay < 2 µm, silt 2–50 µm, sand 50 µm–2 mm.
pub const USDA_LIMITS: ClassLimits = ClassLimits {
    clay_silt_m: 2e-6,
    silt_sand_m: 50e-6,
    sand_gravel_m: 2e-3,
};

/// Sum the bin contents of a size distribution (Figure 5c layout, sizes in µm) into sand, silt and
/// clay by `limits`. The clay/silt and silt/sand limits must be bin edges (no interpolation inside a
/// bin is attempted), the bins must be sorted and contiguous, and no material may lie above the
/// sand/gravel limit. The fractions are in the
/// distribution's own basis (the paper's "Quantity Percentage"; see `docs/soil.md`).
pub fn texture_fractions_from_distribution(
    bins: &[ParticleSizeRow],
    limits: ClassLimits,
) -> Result<TextureFractions> {
    if bins.is_empty() {
        return Err(SandfishError::invalid(
            "bins",
            "[]",
            "at least one size bin",
        ));
    }
    let um = 1e-6;
    let is_edge = |limit_m: f64| {
        // Edges are compared in µm after the m→µm scaling; 1e-9 µm absorbs that round-off only.
        bins.iter().any(|b| {
            (b.size_lo_um - limit_m / um).abs() < 1e-9 || (b.size_hi_um - limit_m / um).abs() < 1e-9
        })
    };
    for (field, limit) in [
        ("limits.clay_silt_m", limits.clay_silt_m),
        ("limits.silt_sand_m", limits.silt_sand_m),
    ] {
        if !is_edge(limit) {
            return Err(SandfishError::invalid(
                field,
                limit,
                "a bin edge of the distribution",
            ));
        }
    }
    for pair in bins.windows(2) {
        if pair[1].size_lo_um != pair[0].size_hi_um {
            return Err(SandfishError::invalid(
                "bins",
                format!(
                    "{} µm followed by {} µm",
                    pair[0].size_hi_um, pair[1].size_lo_um
                ),
                "sorted, contiguous bins (each lower edge equal to the previous upper edge)",
            ));
        }
    }
    let (mut sand, mut silt, mut clay) = (0.0, 0.0, 0.0);
    for b in bins {
        if !(b.size_hi_um > b.size_lo_um && b.content_percent >= 0.0) {
            return Err(SandfishError::invalid(
                "bins",
                format!(
                    "{}–{} µm: {} %",
                    b.size_lo_um, b.size_hi_um, b.content_percent
                ),
                "size_hi_um > size_lo_um and content_percent >= 0",
            ));
        }
        let hi_m = b.size_hi_um * um;
        // Relative 1e-12 only absorbs the µm→m scaling round-off of a bin edge at exactly 2 mm.
        if hi_m > limits.sand_gravel_m * (1.0 + 1e-12) && b.content_percent > 0.0 {
            return Err(SandfishError::invalid(
                "bins",
                format!("{}–{} µm", b.size_lo_um, b.size_hi_um),
                "no material above the sand/gravel limit",
            ));
        }
        // A bin lies wholly within one class because the limits are bin edges; classify by its midpoint.
        let mid_m = 0.5 * (b.size_lo_um + b.size_hi_um) * um;
        if mid_m < limits.clay_silt_m {
            clay += b.content_percent;
        } else if mid_m < limits.silt_sand_m {
            silt += b.content_percent;
        } else {
            sand += b.content_percent;
        }
    }
    TextureFractions::new(sand, silt, clay)
}

/// Texture classes of the international (ISSS, Atterberg) triangle.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum IsssTextureClass {
    SandAndLoamySand,
    SandyLoam,
    Loam,
    SiltyLoam,
    SandyClayLoam,
    ClayLoam,
    SiltyClayLoam,
    SandyClay,
    LoamyClay,
    SiltyClay,
    Clay,
    HeavyClay,
}

impl fmt::Display for IsssTextureClass {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use IsssTextureClass::*;
        f.write_str(match self {
            SandAndLoamySand => "sand and loamy sand",
            SandyLoam => "sandy loam",
            Loam => "loam",
            SiltyLoam => "silty loam",
            SandyClayLoam => "sandy clay loam",
            ClayLoam => "clay loam",
            SiltyClayLoam => "silty clay loam",
            SandyClay => "sandy clay",
            LoamyClay => "loamy clay",
            SiltyClay => "silty clay",
            Clay => "clay",
            HeavyClay => "heavy clay",
        })
    }
}

/// Texture class in the international (ISSS) triangle, fractions by ISSS limits ([`ISSS_LIMITS`]).
/// Clay < 15 %: sand ≥ 85 sand/loamy sand, silt ≥ 45 silty loam, sand ≥ 55 sandy loam, else loam;
/// clay 15–25 %: silt ≥ 45 silty clay loam, sand ≥ 55 sandy clay loam, else clay loam; clay 25–45 %:
/// silt ≥ 45 silty clay, sand ≥ 55 sandy clay, else loamy clay; clay 45–65 % clay; ≥ 65 % heavy clay.
/// Boundaries belong to the class above them. Table: `docs/soil.md`.
pub fn isss_texture_class(f: &TextureFractions) -> IsssTextureClass {
    use IsssTextureClass::*;
    let (sand, silt, clay) = (f.sand_percent, f.silt_percent, f.clay_percent);
    if clay < 15.0 {
        if sand >= 85.0 {
            SandAndLoamySand
        } else if silt >= 45.0 {
            SiltyLoam
        } else if sand >= 55.0 {
            SandyLoam
        } else {
            Loam
        }
    } else if clay < 25.0 {
        if silt >= 45.0 {
            SiltyClayLoam
        } else if sand >= 55.0 {
            SandyClayLoam
        } else {
            ClayLoam
        }
    } else if clay < 45.0 {
        if silt >= 45.0 {
            SiltyClay
        } else if sand >= 55.0 {
            SandyClay
        } else {
            LoamyClay
        }
    } else if clay < 65.0 {
        Clay
    } else {
        HeavyClay
    }
}

/// The twelve classes of the USDA texture triangle.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum UsdaTextureClass {
    Sand,
    LoamySand,
    SandyLoam,
    Loam,
    SiltLoam,
    Silt,
    SandyClayLoam,
    ClayLoam,
    SiltyClayLoam,
    SandyClay,
    SiltyClay,
    Clay,
}

impl fmt::Display for UsdaTextureClass {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use UsdaTextureClass::*;
        f.write_str(match self {
            Sand => "sand",
            LoamySand => "loamy sand",
            SandyLoam => "sandy loam",
            Loam => "loam",
            SiltLoam => "silt loam",
            Silt => "silt",
            SandyClayLoam => "sandy clay loam",
            ClayLoam => "clay loam",
            SiltyClayLoam => "silty clay loam",
            SandyClay => "sandy clay",
            SiltyClay => "silty clay",
            Clay => "clay",
        })
    }
}

/// Texture class in the USDA triangle (USDA Soil Survey Manual), fractions by USDA limits
/// ([`USDA_LIMITS`]), using the standard boundary inequalities (listed in `docs/soil.md`).
pub fn usda_texture_class(f: &TextureFractions) -> UsdaTextureClass {
    use UsdaTextureClass::*;
    let (sand, silt, clay) = (f.sand_percent, f.silt_percent, f.clay_percent);
    if silt + 1.5 * clay < 15.0 {
        Sand
    } else if silt + 2.0 * clay < 30.0 {
        LoamySand
    } else if clay < 20.0 && sand > 52.0 || clay < 7.0 && silt < 50.0 {
        SandyLoam
    } else if clay >= 40.0 {
        if sand > 45.0 {
            SandyClay
        } else if silt >= 40.0 {
            SiltyClay
        } else {
            Clay
        }
    } else if clay >= 35.0 && sand > 45.0 {
        SandyClay
    } else if clay >= 27.0 {
        if sand > 45.0 {
            SandyClayLoam
        } else if sand > 20.0 {
            ClayLoam
        } else {
            SiltyClayLoam
        }
    } else if clay >= 20.0 && silt < 28.0 && sand > 45.0 {
        SandyClayLoam
    } else if silt >= 80.0 && clay < 12.0 {
        Silt
    } else if silt >= 50.0 {
        SiltLoam
    } else {
        Loam
    }
}

/// Particle diameters of the paper's three-size DEM mixture (§3.2.2), m: clay → 1 mm, silt → 2 mm,
/// sand → 3 mm.
pub const DEM_DIAMETER_CLAY_M: f64 = 1e-3;
/// See [`DEM_DIAMETER_CLAY_M`].
pub const DEM_DIAMETER_SILT_M: f64 = 2e-3;
/// See [`DEM_DIAMETER_CLAY_M`].
pub const DEM_DIAMETER_SAND_M: f64 = 3e-3;

/// The DEM particle size distribution of §3.2.2 as `(diameter_m, mass_fraction)` pairs, smallest
/// first: each texture class of Table 3 becomes one sphere size (clay 1 mm at 8.65 %, silt 2 mm at
/// 34.09 %, sand 3 mm at 57.26 % by mass). Mass fractions are in [0, 1] and sum to 1 (to rounding
/// of the printed percentages, which here sum to exactly 100.00).
pub fn dem_size_distribution() -> Result<Vec<(f64, f64)>> {
    let table = table3_texture()?;
    let percent_of = |class: &str| {
        table
            .iter()
            .find(|r| r.class == class)
            .map(|r| r.mass_percent)
            .ok_or_else(|| SandfishError::Format {
                path: "paper_data/table3_texture.csv".into(),
                message: format!("missing class `{class}`"),
            })
    };
    let fractions = TextureFractions::new(
        percent_of("sand")?,
        percent_of("silt")?,
        percent_of("clay")?,
    )?;
    Ok(vec![
        (DEM_DIAMETER_CLAY_M, fractions.clay_percent / 100.0),
        (DEM_DIAMETER_SILT_M, fractions.silt_percent / 100.0),
        (DEM_DIAMETER_SAND_M, fractions.sand_percent / 100.0),
    ])
}

/// The paper's sandy loam as the engine's size distribution: [`dem_size_distribution`]'s three
/// classes (1 mm at 8.65 %, 2 mm at 34.09 % and 3 mm at 57.26 % of the mass).
pub fn paper_sandy_loam() -> Result<SizeDistribution> {
    SizeDistribution::from_pairs(&dem_size_distribution()?)
}
