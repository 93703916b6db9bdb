//! VTK output for ParaView: one compressed XML unstructured grid (`.vtu`) per
//! output, particles as vertex cells, and a `.pvd` collection for the series.

use std::path::Path;
use vtkio::model::{
    Attribute, Attributes, ByteOrder, CellType, Cells, DataArray, DataSet, UnstructuredGridPiece, Version, VertexNumbers, Vtk,
};
use vtkio::xml::Compressor;

/// A per-particle array to write.
pub enum Field {
    /// Scalars (f64 values, written as Float32 to halve the file size).
    Scalar(String, Vec<f64>),
    /// 3-component vectors (x, y, z).
    Vector(String, Vec<[f64; 3]>),
    /// Symmetric 3x3 tensors (full 9 components, row-major).
    Tensor(String, Vec<[f64; 9]>),
    /// Integer scalars.
    Int(String, Vec<i32>),
}

impl Field {
    /// The array name.
    pub fn name(&self) -> &str {
        match self {
            Field::Scalar(n, _) | Field::Vector(n, _) | Field::Tensor(n, _) | Field::Int(n, _) => n,
        }
    }
}

/// Writes particles at `points` with `fields` to a zlib-compressed `.vtu`
/// (each particle a vertex cell).
pub fn write_vtu(path: &Path, points: &[[f64; 3]], fields: Vec<Field>) -> Result<(), String> {
    let n = points.len() as u64;
    write_cells(path, points, (0..n).collect(), (1..=n).collect(), CellType::Vertex, fields)
}

/// Writes polylines of two points each (`points[2k]`-`points[2k+1]`) to a `.vtu`.
pub fn write_segments(path: &Path, points: &[[f64; 3]]) -> Result<(), String> {
    let n = points.len() as u64 / 2;
    write_cells(
        path,
        points,
        (0..2 * n).collect(),
        (1..=n).map(|k| 2 * k).collect(),
        CellType::Line,
        Vec::new(),
    )
}

/// Writes an unstructured grid of cells of one type, atomically.
fn write_cells(
    path: &Path,
    points: &[[f64; 3]],
    connectivity: Vec<u64>,
    offsets: Vec<u64>,
    cell: CellType,
    fields: Vec<Field>,
) -> Result<(), String> {
    let pts: Vec<f32> = points.iter().flat_map(|p| p.map(|x| x as f32)).collect();
    let point_data = fields
        .into_iter()
        .map(|f| {
            Attribute::DataArray(match f {
                Field::Scalar(name, v) => DataArray::scalars(name, 1).with_data(v.into_iter().map(|x| x as f32).collect::<Vec<f32>>()),
                Field::Vector(name, v) => {
                    DataArray::vectors(name).with_data(v.into_iter().flat_map(|x| x.map(|y| y as f32)).collect::<Vec<f32>>())
                }
                Field::Tensor(name, v) => {
                    DataArray::tensors(name).with_data(v.into_iter().flat_map(|x| x.map(|y| y as f32)).collect::<Vec<f32>>())
                }
                Field::Int(name, v) => DataArray::scalars(name, 1).with_data(v),
            })
        })
        .collect();
    let cells = offsets.len();
    let vtk = Vtk {
        version: Version::new_xml(1, 0),
        title: String::new(),
        byte_order: ByteOrder::LittleEndian,
        file_path: None,
        data: DataSet::inline(UnstructuredGridPiece {
            points: pts.into(),
            cells: Cells {
                cell_verts: VertexNumbers::XML { connectivity, offsets },
                types: vec![cell; cells],
            },
            data: Attributes {
                point: point_data,
                cell: Vec::new(),
            },
        }),
    };
    let file = vtk
        .try_into_xml_format(Compressor::ZLib, 2)
        .map_err(|e| format!("{}: VTK encoding failed: {e}", path.display()))?;
    let tmp = path.with_extension("vtu.tmp");
    let done = file
        .export(&tmp)
        .map_err(|e| format!("{}: cannot write VTK file: {e}", path.display()));
    if let Err(e) = done {
        let _ = std::fs::remove_file(&tmp);
        return Err(e);
    }
    std::fs::rename(&tmp, path).map_err(|e| format!("{}: cannot write VTK file: {e}", path.display()))
}

/// Writes a ParaView collection of `(time, relative file name)` entries.
pub fn write_pvd(path: &Path, entries: &[(f64, String)]) -> std::io::Result<()> {
    let mut s = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <Collection>\n",
    );
    for (t, f) in entries {
        s.push_str(&format!("    <DataSet timestep=\"{t:.9e}\" group=\"\" part=\"0\" file=\"{f}\"/>\n"));
    }
    s.push_str("  </Collection>\n</VTKFile>\n");
    super::write_atomic(path, s.as_bytes())
}
