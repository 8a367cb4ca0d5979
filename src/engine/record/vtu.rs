//! VTK XML UnstructuredGrid (`.vtu`) in binary: the same particle clouds and triangle meshes as
//! [`super::vtk`], for ParaView's XML readers and collections ([`super::pvd`]) and for meshio
//! (which reads `.vtu` but no PolyData, legacy or XML).
//!
//! Format (VTK User's Guide, "VTK File Formats", XML section): `VTKFile type="UnstructuredGrid"
//! version="1.0" byte_order="LittleEndian" header_type="UInt64"`, every array
//! `format="appended"` into one `AppendedData encoding="raw"` block. After its `_` marker each
//! array is a UInt64 byte count followed by the little-endian values; an array's `offset`
//! attribute counts bytes from the byte after `_`. Values are `Float64` (coordinates, data),
//! `Int64` (cell connectivity and offsets) and `UInt8` (cell types: 1 vertex, 5 triangle), so the
//! file holds the same `f64` bits as the state. The time of the snapshot is field data
//! `TimeValue`, which ParaView shows as the data set's time.

use super::vtk::{DataArray, check_arrays, check_points};
use crate::{Result, SandfishError};
use nalgebra::Vector3;
use std::fmt::Write;

/// Binary `.vtu` of a particle snapshot at `time_s`: points at the centres, one vertex cell per
/// particle, and point data `radius_m` followed by `arrays`. `Err` as
/// [`super::vtk::particles_vtk`].
pub fn particles_vtu(
    time_s: f64,
    positions: &[Vector3<f64>],
    radii_m: &[f64],
    arrays: &[DataArray<'_>],
) -> Result<Vec<u8>> {
    let n = positions.len();
    let mut all = vec![DataArray::Scalars("radius_m", radii_m)];
    all.extend_from_slice(arrays);
    check_arrays("vtk.point_data", n, &all)?;
    check_points("vtk.points", positions)?;
    let mut doc = Document::new(time_s, n, n);
    doc.data_section("PointData", &all);
    doc.points(positions);
    let connectivity: Vec<i64> = (0..n as i64).collect();
    let offsets: Vec<i64> = (1..=n as i64).collect();
    doc.cells(&connectivity, &offsets, VTK_VERTEX);
    Ok(doc.finish())
}

/// Binary `.vtu` of a triangle mesh at `time_s`: points at the vertices, one polygon per
/// triangle, and cell data `cell_arrays`. `Err` as [`super::vtk::triangle_mesh_vtk`].
pub fn triangle_mesh_vtu(
    time_s: f64,
    vertices: &[Vector3<f64>],
    triangles: &[[usize; 3]],
    cell_arrays: &[DataArray<'_>],
) -> Result<Vec<u8>> {
    let nt = triangles.len();
    check_arrays("vtk.cell_data", nt, cell_arrays)?;
    check_points("vtk.vertices", vertices)?;
    if let Some(t) = triangles
        .iter()
        .position(|tri| tri.iter().any(|&v| v >= vertices.len()))
    {
        return Err(SandfishError::invalid(
            format!("vtk.triangles[{t}]"),
            format!("{:?}", triangles[t]),
            format!("vertex indices < {}", vertices.len()),
        ));
    }
    let mut doc = Document::new(time_s, vertices.len(), nt);
    doc.data_section("CellData", cell_arrays);
    doc.points(vertices);
    let connectivity: Vec<i64> = triangles.iter().flatten().map(|&v| v as i64).collect();
    let offsets: Vec<i64> = (1..=nt as i64).map(|k| 3 * k).collect();
    doc.cells(&connectivity, &offsets, VTK_TRIANGLE);
    Ok(doc.finish())
}

/// VTK cell type of a vertex.
const VTK_VERTEX: u8 = 1;
/// VTK cell type of a triangle.
const VTK_TRIANGLE: u8 = 5;

/// An XML UnstructuredGrid document being assembled: the XML head and the appended binary block.
struct Document {
    xml: String,
    appended: Vec<u8>,
}

impl Document {
    /// The head up to the opened `Piece`, with `TimeValue` field data.
    fn new(time_s: f64, points: usize, cells: usize) -> Document {
        let mut doc = Document {
            xml: String::from(
                "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" \
                 byte_order=\"LittleEndian\" header_type=\"UInt64\">\n<UnstructuredGrid>\n\
                 <FieldData>\n",
            ),
            appended: Vec::new(),
        };
        doc.array_f64("TimeValue", 1, &[time_s], " NumberOfTuples=\"1\"");
        doc.xml.push_str("</FieldData>\n");
        let _ = writeln!(
            doc.xml,
            "<Piece NumberOfPoints=\"{points}\" NumberOfCells=\"{cells}\">"
        );
        doc
    }

    /// A `PointData` or `CellData` section holding `arrays`.
    fn data_section(&mut self, tag: &str, arrays: &[DataArray<'_>]) {
        let _ = writeln!(self.xml, "<{tag}>");
        for a in arrays {
            match a {
                DataArray::Scalars(name, v) => self.array_f64(name, 1, v, ""),
                DataArray::Vectors(name, v) => {
                    let flat: Vec<f64> = v.iter().flat_map(|p| [p.x, p.y, p.z]).collect();
                    self.array_f64(name, 3, &flat, "");
                }
            }
        }
        let _ = writeln!(self.xml, "</{tag}>");
    }

    fn points(&mut self, points: &[Vector3<f64>]) {
        self.xml.push_str("<Points>\n");
        let flat: Vec<f64> = points.iter().flat_map(|p| [p.x, p.y, p.z]).collect();
        self.array_f64("Points", 3, &flat, "");
        self.xml.push_str("</Points>\n");
    }

    /// The `Cells` section: connectivity, end offsets, and one `cell_type` per cell.
    fn cells(&mut self, connectivity: &[i64], offsets: &[i64], cell_type: u8) {
        self.xml.push_str("<Cells>\n");
        for (name, values) in [("connectivity", connectivity), ("offsets", offsets)] {
            self.open_array("Int64", name, 1, "");
            self.block(values.iter().flat_map(|v| v.to_le_bytes()).collect());
        }
        self.open_array("UInt8", "types", 1, "");
        self.block(vec![cell_type; offsets.len()]);
        self.xml.push_str("</Cells>\n");
    }

    fn array_f64(&mut self, name: &str, components: usize, values: &[f64], extra: &str) {
        self.open_array("Float64", name, components, extra);
        self.block(values.iter().flat_map(|v| v.to_le_bytes()).collect());
    }

    fn open_array(&mut self, ty: &str, name: &str, components: usize, extra: &str) {
        let _ = writeln!(
            self.xml,
            "<DataArray type=\"{ty}\" Name=\"{name}\" NumberOfComponents=\"{components}\"{extra} \
             format=\"appended\" offset=\"{}\"/>",
            self.appended.len()
        );
    }

    /// Appends one block: its UInt64 byte count, then the bytes.
    fn block(&mut self, bytes: Vec<u8>) {
        self.appended
            .extend_from_slice(&(bytes.len() as u64).to_le_bytes());
        self.appended.extend(bytes);
    }

    fn finish(mut self) -> Vec<u8> {
        self.xml
            .push_str("</Piece>\n</UnstructuredGrid>\n<AppendedData encoding=\"raw\">\n_");
        let mut out = self.xml.into_bytes();
        out.append(&mut self.appended);
        out.extend_from_slice(b"\n</AppendedData>\n</VTKFile>\n");
        out
    }
}
