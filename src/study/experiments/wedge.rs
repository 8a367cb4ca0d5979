//! Wedges pushed through the settled bed (`docs/tools-in-soil.md` §2–§6): the Figure 10 angle
//! sweep and the Table 11 serrated wedges. Resistance = mean of −F_x (the soil's force on the
//! tool against its travel) over the stable window, with its block-averaged standard error;
//! across packing seeds, means with Student-t 95 % intervals.

use nalgebra::Vector3;

use super::finished_runs::FinishedRuns;
use super::presets::ToolPreset;
use super::soil_bin::{SettledBed, SoilModel};
use super::tool_run::{ToolRunRecord, ToolRunSpec, VtkOutput, run_tool};
use crate::Result;
use crate::engine::geometry::TriangleMesh;
use crate::engine::geometry::motion::Motion;
use crate::engine::geometry::shapes::serrated::{
    SerratedWedgeParams, SerrationLevels, serrated_wedge,
};
use crate::engine::geometry::shapes::wedge::{
    DEFAULT_ELEMENT_M, DEFAULT_FACE_LENGTH_M, DEFAULT_WIDTH_M, FaceFrame, WedgeFace, WedgeParams,
    wedge,
};
use crate::study::analysis::window_stats::{BlockMean, WindowDrift, block_average, window_drift};
use crate::study::plot::svg::HeatMap;

/// A wedge to run: its label, included angle and mesh in the tool frame (tip edge on the y axis
/// at x = 0, faces towards −x).
#[derive(Debug, Clone)]
pub struct WedgeTool {
    pub label: String,
    pub alpha_deg: f64,
    pub params: WedgeParams,
    pub mesh: TriangleMesh,
}

/// The smooth wedge of included angle `alpha_deg` at `scale` × the paper size (equal face
/// area W·s for every angle).
pub fn smooth_wedge(alpha_deg: f64, scale: f64) -> Result<WedgeTool> {
    let params = WedgeParams {
        included_angle_rad: alpha_deg.to_radians(),
        width_m: DEFAULT_WIDTH_M * scale,
        face_length_m: DEFAULT_FACE_LENGTH_M * scale,
        element_m: DEFAULT_ELEMENT_M * scale,
    };
    Ok(WedgeTool {
        label: format!("{alpha_deg:.0}°"),
        alpha_deg,
        params,
        mesh: wedge(&params)?.mesh,
    })
}

/// Serrated 40° wedge `letter` (Figure 11) with every length of the documented levels × `scale`.
pub fn serrated_tool(letter: char, levels: SerrationLevels, scale: f64) -> Result<WedgeTool> {
    let mut p = SerratedWedgeParams::from_levels(levels);
    p.wedge.width_m *= scale;
    p.wedge.face_length_m *= scale;
    p.wedge.element_m *= scale;
    p.length_m *= scale;
    p.width_m *= scale;
    p.height_m *= scale;
    p.pitch_u_m *= scale;
    p.pitch_w_m *= scale;
    Ok(WedgeTool {
        label: letter.to_string(),
        alpha_deg: 40.0,
        params: p.wedge,
        mesh: serrated_wedge(&p)?.mesh,
    })
}

/// Resistance of one wedge in one bed.
#[derive(Debug, Clone)]
pub struct WedgeRun {
    pub label: String,
    pub seed: u64,
    /// Mean −F_x over the window with its block standard error (N).
    pub resistance: BlockMean,
    /// Drift of −F_x across the window (line through the block means): whether the window is
    /// a steady state or a mean over a ramp (`docs/tools-in-soil.md` §4).
    pub drift: WindowDrift,
    /// Mean vertical force on the tool over the window (N, +z up).
    pub vertical_force_n: f64,
    /// Time series (every step): time (s), −F_x (N).
    pub series: Vec<(f64, f64)>,
    /// Mean normal pressure (Pa) of each triangle over the window, if recorded.
    pub triangle_pressure_pa: Option<Vec<f64>>,
    pub removed_grains: usize,
    pub grains: usize,
    pub steps: u64,
    pub tool: WedgeTool,
}

/// Where a wedge starts: back face `start_clearance_m` from the front wall, tip edge at
/// `tool_depth_m` below the bed surface, centred across the bin.
pub fn wedge_start(preset: &ToolPreset, bed: &SettledBed, tool: &WedgeTool) -> Vector3<f64> {
    Vector3::new(
        preset.start_clearance_m + tool.params.length_m(),
        0.5 * bed.width_m,
        bed.surface_z_m - preset.tool_depth_m,
    )
}

/// Optional outputs of a wedge run.
#[derive(Debug, Clone, Default)]
pub struct WedgeOutputs {
    /// Sum per-triangle forces over the window (every 2nd step) for a pressure map.
    pub pressure: bool,
    /// VTK snapshots.
    pub vtk: Option<VtkOutput>,
    /// Where finished runs are kept and read back.
    pub finished: Option<FinishedRuns>,
}

/// Run `tool` through `bed` (packing seed `seed`) at the preset's speed.
pub fn run_wedge(
    preset: &ToolPreset,
    bed: &SettledBed,
    model: &SoilModel,
    tool: &WedgeTool,
    seed: u64,
    outputs: WedgeOutputs,
    progress: &mut dyn FnMut(f64, f64),
) -> Result<WedgeRun> {
    let WedgeOutputs {
        pressure,
        vtk,
        finished,
    } = outputs;
    let spec = ToolRunSpec {
        start_offset_m: wedge_start(preset, bed, tool),
        velocity_m_s: Vector3::new(preset.speed_m_s, 0.0, 0.0),
        deformation: Motion::Fixed,
        duration_s: preset.duration_s,
        max_overlap_fraction: preset.max_overlap_fraction,
        window_s: preset.window_s,
        triangle_every: if pressure { 2 } else { 0 },
        keep_triangle_rows: false,
        vtk,
        finished,
    };
    let rec = run_tool(bed, model, &tool.mesh, &spec, progress)?;
    summarise(preset, tool, seed, &rec)
}

fn summarise(
    preset: &ToolPreset,
    tool: &WedgeTool,
    seed: u64,
    rec: &ToolRunRecord,
) -> Result<WedgeRun> {
    let (t0, t1) = preset.window_s;
    let half = 0.5 * rec.time_step_s;
    let in_window = |t: f64| t > t0 - half && t <= t1 + half;
    let window: Vec<f64> = rec
        .time_s
        .iter()
        .zip(&rec.force_n)
        .filter(|(t, _)| in_window(**t))
        .map(|(_, f)| -f.x)
        .collect();
    let vertical: Vec<f64> = rec
        .time_s
        .iter()
        .zip(&rec.force_n)
        .filter(|(t, _)| in_window(**t))
        .map(|(_, f)| f.z)
        .collect();
    let resistance = block_average(&window, preset.blocks)?;
    let drift = window_drift(&window, preset.blocks)?;
    // A rigid translation keeps every normal and area, so the start mesh serves for the window.
    let triangle_pressure_pa = if rec.triangle_samples == 0 {
        None
    } else {
        let n = rec.triangle_samples as f64;
        let mesh = &rec.start_mesh;
        Some(
            (0..mesh.triangles().len())
                .map(|t| {
                    -rec.triangle_force_sum[t].dot(&mesh.normal(t)) / (n * mesh.triangle_area(t))
                })
                .collect(),
        )
    };
    Ok(WedgeRun {
        label: tool.label.clone(),
        seed,
        resistance,
        drift,
        vertical_force_n: vertical.iter().sum::<f64>() / vertical.len().max(1) as f64,
        series: rec
            .time_s
            .iter()
            .zip(&rec.force_n)
            .map(|(t, f)| (*t, -f.x))
            .collect(),
        triangle_pressure_pa,
        removed_grains: rec.removed_grains,
        grains: rec.grains,
        steps: rec.steps,
        tool: tool.clone(),
    })
}

/// Heat map of the window-mean pressure on the upper working face (and the serrations on it),
/// in face coordinates: u along the slant from the tip (m), w across (m); each cell is the
/// area-weighted mean over the triangles whose centroid falls in it.
pub fn upper_face_pressure_map(run: &WedgeRun, cells_u: usize, cells_w: usize) -> Result<HeatMap> {
    let tool = &run.tool;
    let frame = FaceFrame::new(WedgeFace::Upper, tool.params.included_angle_rad);
    let s = tool.params.face_length_m;
    let w = tool.params.width_m;
    let pressure = run.triangle_pressure_pa.as_deref().unwrap_or(&[]);
    let mut sum = vec![0.0; cells_u * cells_w];
    let mut area = vec![0.0; cells_u * cells_w];
    for (t, p) in pressure.iter().enumerate() {
        let [a, b, c] = tool.mesh.triangle_vertices(t);
        let centroid = (a + b + c) / 3.0;
        let n = tool.mesh.normal(t);
        // Upper side, not the back face (n ≈ −x), not the sides (n ≈ ±y), not serration tails.
        if centroid.z <= 0.0 || n.x < -0.5 || n.y.abs() > 0.9 {
            continue;
        }
        let u = centroid.dot(&frame.e_u);
        let wc = centroid.y + 0.5 * w;
        let i = ((u / s * cells_u as f64).floor() as isize).clamp(0, cells_u as isize - 1) as usize;
        let j =
            ((wc / w * cells_w as f64).floor() as isize).clamp(0, cells_w as isize - 1) as usize;
        let at = tool.mesh.triangle_area(t);
        sum[j * cells_u + i] += p * at;
        area[j * cells_u + i] += at;
    }
    let values = sum
        .iter()
        .zip(&area)
        .map(|(s, a)| if *a > 0.0 { s / a } else { f64::NAN })
        .collect();
    let edges = |n: usize, len: f64, off: f64| {
        (0..=n)
            .map(|k| 1e3 * (len * k as f64 / n as f64 - off))
            .collect()
    };
    Ok(HeatMap {
        title: format!(
            "wedge {}: mean pressure on the upper face, stable window",
            tool.label
        ),
        x_label: "u along the face from the tip (mm)".into(),
        y_label: "w across the face (mm)".into(),
        value_label: "pressure (Pa)".into(),
        x_edges: edges(cells_u, s, 0.0),
        y_edges: edges(cells_w, w, 0.5 * w),
        values,
        width_px: 640.0,
        height_px: 480.0,
    })
}
