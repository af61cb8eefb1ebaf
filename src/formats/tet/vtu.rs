//! Tetrahedra written as VTK XML (`.vtu`): [`write_tet_vtu`], its data arrays
//! ASCII or binary (base64, raw or zlib) through the triangle writer's
//! encoder (`formats::vtk`).

use super::vtk::{VTK_TETRA, VTK_TRIANGLE};
use super::{TetFields, TetFile};
use crate::formats::vtk::{binary_body, finite};
use crate::formats::VtkEncoding;
use std::io::Write;

/// The values of a data array, by VTK type.
enum Values {
    Int32(Vec<i32>),
    Int64(Vec<i64>),
    UInt8(Vec<u8>),
    Float64(Vec<f64>),
}

impl Values {
    fn kind(&self) -> &'static str {
        match self {
            Values::Int32(_) => "Int32",
            Values::Int64(_) => "Int64",
            Values::UInt8(_) => "UInt8",
            Values::Float64(_) => "Float64",
        }
    }

    /// Little-endian bytes, for a binary array.
    fn bytes(&self) -> Vec<u8> {
        match self {
            Values::Int32(v) => v.iter().flat_map(|x| x.to_le_bytes()).collect(),
            Values::Int64(v) => v.iter().flat_map(|x| x.to_le_bytes()).collect(),
            Values::UInt8(v) => v.clone(),
            Values::Float64(v) => v.iter().flat_map(|x| finite(*x).to_le_bytes()).collect(),
        }
    }

    /// As text, `comps` values a line; reals in the shortest form that reads
    /// back exactly.
    fn text(&self, comps: usize) -> String {
        let words: Vec<String> = match self {
            Values::Int32(v) => v.iter().map(i32::to_string).collect(),
            Values::Int64(v) => v.iter().map(i64::to_string).collect(),
            Values::UInt8(v) => v.iter().map(u8::to_string).collect(),
            Values::Float64(v) => v.iter().map(|x| format!("{:?}", finite(*x))).collect(),
        };
        words.chunks(comps.max(1)).map(|c| c.join(" ") + "\n").collect()
    }
}

/// `name` as an XML attribute value.
fn escape(name: &str) -> String {
    name.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// One `<DataArray>` in `encoding`.
fn array(w: &mut impl Write, encoding: VtkEncoding, name: &str, comps: usize, values: &Values) -> std::io::Result<()> {
    let format = if encoding == VtkEncoding::Ascii { "ascii" } else { "binary" };
    let (kind, name) = (values.kind(), escape(name));
    writeln!(w, r#"<DataArray type="{kind}" Name="{name}" NumberOfComponents="{comps}" format="{format}">"#)?;
    match encoding {
        VtkEncoding::Ascii => write!(w, "{}", values.text(comps))?,
        _ => writeln!(w, "{}", binary_body(&values.bytes(), encoding == VtkEncoding::Zlib)?)?,
    }
    writeln!(w, "</DataArray>")
}

/// Writes `file` as a VTK XML UnstructuredGrid (`.vtu`), data arrays in
/// `encoding`: Float64 points, the tetrahedra (type 10) then the marked faces
/// (type 5); cell data `region` (regions, then face markers) and the cell
/// fields (0 on faces, Float64), point data the point fields. A binary file
/// reads back bit-exact, as an ASCII one does.
pub fn write_tet_vtu(
    file: &TetFile,
    fields: &TetFields,
    encoding: VtkEncoding,
    out: &mut impl Write,
) -> std::io::Result<()> {
    let (np, nt, nf) = (file.points.len(), file.tetrahedra.len(), file.faces.len());
    let mut w = std::io::BufWriter::new(out);
    let compressor = if encoding == VtkEncoding::Zlib { r#" compressor="vtkZLibDataCompressor""# } else { "" };
    writeln!(w, r#"<?xml version="1.0"?>"#)?;
    writeln!(
        w,
        r#"<VTKFile type="UnstructuredGrid" version="1.0" byte_order="LittleEndian" header_type="UInt64"{compressor}>"#
    )?;
    writeln!(w, "<UnstructuredGrid>\n<Piece NumberOfPoints=\"{np}\" NumberOfCells=\"{}\">", nt + nf)?;
    writeln!(w, "<PointData>")?;
    for (name, values) in fields.points {
        array(&mut w, encoding, name, 1, &Values::Float64(values.to_vec()))?;
    }
    writeln!(w, "</PointData>\n<CellData Scalars=\"region\">")?;
    let regions = file.regions.iter().copied().chain(file.faces.iter().map(|f| f.1));
    array(&mut w, encoding, "region", 1, &Values::Int32(regions.collect()))?;
    for (name, values) in fields.cells {
        let padded = values.iter().copied().chain(std::iter::repeat(0.0).take(nf));
        array(&mut w, encoding, name, 1, &Values::Float64(padded.collect()))?;
    }
    writeln!(w, "</CellData>\n<Points>")?;
    array(&mut w, encoding, "Points", 3, &Values::Float64(file.points.iter().flatten().copied().collect()))?;
    writeln!(w, "</Points>\n<Cells>")?;
    let tets = file.tetrahedra.iter().flatten();
    let conn = tets.chain(file.faces.iter().flat_map(|f| &f.0)).map(|&v| i64::from(v));
    array(&mut w, encoding, "connectivity", 1, &Values::Int64(conn.collect()))?;
    let ends = (1..=nt as i64).map(|t| 4 * t).chain((1..=nf as i64).map(|f| 4 * nt as i64 + 3 * f));
    array(&mut w, encoding, "offsets", 1, &Values::Int64(ends.collect()))?;
    let types = std::iter::repeat(VTK_TETRA).take(nt).chain(std::iter::repeat(VTK_TRIANGLE).take(nf));
    array(&mut w, encoding, "types", 1, &Values::UInt8(types.collect()))?;
    writeln!(w, "</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>")?;
    w.flush()
}
