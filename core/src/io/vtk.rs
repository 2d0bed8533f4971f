//! VTK XML unstructured grid (`.vtu`) through vtkio, after the recipe in DEPENDENCIES.md:
//! inline base64 binary, zlib compression, points with 3 components (z = 0 in 2D), one
//! VTK_VERTEX cell per particle, point data as named arrays.

use super::atomic::write_atomic;
use std::io;
use std::path::Path;
use vtkio::model::{
    Attribute, Attributes, ByteOrder, CellType, Cells, DataSet, IOBuffer, Piece,
    UnstructuredGridPiece, Version, VertexNumbers, Vtk,
};
use vtkio::xml::Compressor;

/// One point-data array: name and values, 1 or 3 components per point.
#[derive(Clone, Debug)]
pub struct PointField {
    /// Array name as ParaView shows it.
    pub name: String,
    /// Components per point (1 or 3).
    pub components: u32,
    /// Values, `components` per point.
    pub values: FieldValues,
}

/// Values in the simulation's precision.
#[derive(Clone, Debug)]
pub enum FieldValues {
    /// Float32 array.
    F32(Vec<f32>),
    /// Float64 array.
    F64(Vec<f64>),
    /// Int32 array (ids, materials).
    I32(Vec<i32>),
}

impl FieldValues {
    fn into_buffer(self) -> IOBuffer {
        match self {
            FieldValues::F32(v) => v.into(),
            FieldValues::F64(v) => v.into(),
            FieldValues::I32(v) => v.into(),
        }
    }
}

/// Writes points (3 components each) and fields as a `.vtu` file, atomically.
pub fn write_vtu(path: &Path, points: FieldValues, fields: Vec<PointField>) -> io::Result<()> {
    let n = match &points {
        FieldValues::F32(v) => v.len() / 3,
        FieldValues::F64(v) => v.len() / 3,
        FieldValues::I32(v) => v.len() / 3,
    };
    let point = fields
        .into_iter()
        .map(|f| {
            let attr = if f.components == 3 {
                Attribute::vectors(f.name)
            } else {
                Attribute::scalars(f.name, f.components)
            };
            attr.with_data(f.values.into_buffer())
        })
        .collect();
    let piece = UnstructuredGridPiece {
        points: points.into_buffer(),
        cells: Cells {
            cell_verts: VertexNumbers::XML {
                connectivity: (0..n as u64).collect(),
                offsets: (1..=n as u64).collect(),
            },
            types: vec![CellType::Vertex; n],
        },
        data: Attributes {
            point,
            cell: Vec::new(),
        },
    };
    let vtk = Vtk {
        version: Version::new_xml(1, 0),
        title: String::new(),
        byte_order: ByteOrder::LittleEndian,
        data: DataSet::UnstructuredGrid {
            meta: None,
            pieces: vec![Piece::Inline(Box::new(piece))],
        },
        file_path: None,
    };
    let xml = vtk
        .try_into_xml_format(Compressor::ZLib, 5)
        .map_err(|e| io::Error::other(format!("VTK conversion failed: {e}")))?;
    write_atomic(path, |w| {
        xml.write(w)
            .map_err(|e| io::Error::other(format!("VTK write failed: {e}")))
    })
}

/// A `.vtu` read back: its points and its point-data arrays, widened to f64.
#[derive(Clone, Debug, Default)]
pub struct PointSet {
    /// Points, 3 components each (z = 0 in 2D).
    pub points: Vec<[f64; 3]>,
    /// Point-data arrays: name, components per point, values.
    pub fields: Vec<(String, usize, Vec<f64>)>,
}

impl PointSet {
    /// The array called `name` with its components per point.
    pub fn field(&self, name: &str) -> Option<(usize, &[f64])> {
        self.fields
            .iter()
            .find(|f| f.0 == name)
            .map(|f| (f.1, f.2.as_slice()))
    }
}

/// Reads a `.vtu` of one inline piece (what [`write_vtu`] writes) back.
pub fn read_vtu(path: &Path) -> io::Result<PointSet> {
    let bad = |why: String| io::Error::new(io::ErrorKind::InvalidData, why);
    let vtk = Vtk::import(path).map_err(|e| bad(format!("{}: {e}", path.display())))?;
    let DataSet::UnstructuredGrid { pieces, .. } = vtk.data else {
        return Err(bad(format!("{}: not an unstructured grid", path.display())));
    };
    let Some(Piece::Inline(piece)) = pieces.into_iter().next() else {
        return Err(bad(format!("{}: no inline piece", path.display())));
    };
    let coords: Vec<f64> = piece
        .points
        .cast_into()
        .ok_or_else(|| bad(format!("{}: points are not numbers", path.display())))?;
    let points = coords.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
    let mut fields = Vec::new();
    for a in piece.data.point {
        if let Attribute::DataArray(d) = a {
            let comps = d.elem.num_comp() as usize;
            if let Some(v) = d.data.cast_into::<f64>() {
                fields.push((d.name, comps.max(1), v));
            }
        }
    }
    Ok(PointSet { points, fields })
}
