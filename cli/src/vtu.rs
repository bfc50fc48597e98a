//! VTK unstructured-grid (`.vtu`) and collection (`.pvd`) writers for
//! ParaView: linear tetrahedra with any number of named point fields
//! (scalars or 3-vectors, e.g. displacement) and cell fields (e.g. damage,
//! fragment id, physical tag).
//!
//! ```no_run
//! # use hfdem::vtu::{Vtu, Field, Encoding};
//! # let (nodes, tets, u, d) = (vec![[0.0; 3]; 4], vec![[0u32, 1, 2, 3]], vec![[0.0; 3]; 4], vec![0.0]);
//! Vtu::new(&nodes, &tets)
//!     .point("displacement", Field::Vector(&u))
//!     .cell("damage", Field::Scalar(&d))
//!     .write("out_0001.vtu".as_ref(), Encoding::Base64)?;
//! # Ok::<(), hfdem::Error>(())
//! ```

use std::fmt::Write as _;
use std::path::Path;

use crate::Error;

/// One named data array: one value per point or per cell.
#[derive(Debug, Clone, Copy)]
pub enum Field<'a> {
    /// One `f64` per entity.
    Scalar(&'a [f64]),
    /// One 3-vector per entity.
    Vector(&'a [[f64; 3]]),
    /// One `i32` per entity (tags, ids).
    Int(&'a [i32]),
}

impl Field<'_> {
    fn len(&self) -> usize {
        match self {
            Field::Scalar(v) => v.len(),
            Field::Vector(v) => v.len(),
            Field::Int(v) => v.len(),
        }
    }
}

/// How the data arrays are written.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Encoding {
    /// Human-readable text.
    Ascii,
    /// Inline base64 of little-endian binary (smaller, exact).
    #[default]
    Base64,
}

/// A tetrahedral grid and its fields, ready to write.
#[derive(Debug, Clone)]
pub struct Vtu<'a> {
    points: &'a [[f64; 3]],
    tets: &'a [[u32; 4]],
    point_data: Vec<(&'a str, Field<'a>)>,
    cell_data: Vec<(&'a str, Field<'a>)>,
}

fn b64(bytes: &[u8], out: &mut String) {
    const T: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    for c in bytes.chunks(3) {
        let n = (u32::from(c[0]) << 16)
            | (u32::from(*c.get(1).unwrap_or(&0)) << 8)
            | u32::from(*c.get(2).unwrap_or(&0));
        out.push(T[(n >> 18) as usize & 63] as char);
        out.push(T[(n >> 12) as usize & 63] as char);
        out.push(if c.len() > 1 {
            T[(n >> 6) as usize & 63] as char
        } else {
            '='
        });
        out.push(if c.len() > 2 {
            T[n as usize & 63] as char
        } else {
            '='
        });
    }
}

/// Values of one data array, as text or little-endian bytes.
trait Values {
    const TYPE: &'static str;
    fn ascii(&self, s: &mut String);
    fn bytes(&self, b: &mut Vec<u8>);
}

macro_rules! values {
    ($t:ty, $name:literal) => {
        impl Values for $t {
            const TYPE: &'static str = $name;
            fn ascii(&self, s: &mut String) {
                let _ = write!(s, "{} ", self);
            }
            fn bytes(&self, b: &mut Vec<u8>) {
                b.extend_from_slice(&self.to_le_bytes());
            }
        }
    };
}
values!(f64, "Float64");
values!(i32, "Int32");
values!(i64, "Int64");
values!(u8, "UInt8");

fn array<T: Values>(s: &mut String, name: &str, comps: usize, vals: impl Iterator<Item = T>, enc: Encoding) {
    let fmt = match enc {
        Encoding::Ascii => "ascii",
        Encoding::Base64 => "binary",
    };
    let _ = write!(
        s,
        "        <DataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{comps}\" format=\"{fmt}\">\n          ",
        T::TYPE,
        xml_escape(name)
    );
    match enc {
        Encoding::Ascii => {
            for v in vals {
                v.ascii(s);
            }
        }
        Encoding::Base64 => {
            let mut data = Vec::new();
            for v in vals {
                v.bytes(&mut data);
            }
            let mut all = (data.len() as u64).to_le_bytes().to_vec();
            all.extend_from_slice(&data);
            b64(&all, s);
        }
    }
    s.push_str("\n        </DataArray>\n");
}

fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn field(s: &mut String, name: &str, f: &Field, enc: Encoding) {
    match f {
        Field::Scalar(v) => array(s, name, 1, v.iter().copied(), enc),
        Field::Vector(v) => array(s, name, 3, v.iter().flatten().copied(), enc),
        Field::Int(v) => array(s, name, 1, v.iter().copied(), enc),
    }
}

impl<'a> Vtu<'a> {
    /// A grid of `points` (mm) and tetrahedra (indices into `points`).
    pub fn new(points: &'a [[f64; 3]], tets: &'a [[u32; 4]]) -> Self {
        Vtu {
            points,
            tets,
            point_data: Vec::new(),
            cell_data: Vec::new(),
        }
    }

    /// Adds a point field (one value per point).
    pub fn point(mut self, name: &'a str, f: Field<'a>) -> Self {
        self.point_data.push((name, f));
        self
    }

    /// Adds a cell field (one value per tet).
    pub fn cell(mut self, name: &'a str, f: Field<'a>) -> Self {
        self.cell_data.push((name, f));
        self
    }

    fn check(&self) -> Result<(), Error> {
        let n = self.points.len();
        if let Some(t) = self.tets.iter().position(|t| t.iter().any(|&v| v as usize >= n)) {
            return Err(Error::InvalidValue {
                field: "vtu".into(),
                reason: format!("tet {t} refers to a point beyond the {n} points"),
            });
        }
        for (what, list, len) in [
            ("point", &self.point_data, n),
            ("cell", &self.cell_data, self.tets.len()),
        ] {
            for (name, f) in list {
                if f.len() != len {
                    return Err(Error::InvalidValue {
                        field: format!("vtu {what} field `{name}`"),
                        reason: format!("{} values for {len} {what}s", f.len()),
                    });
                }
            }
        }
        Ok(())
    }

    /// The whole file as a string.
    pub fn to_xml(&self, enc: Encoding) -> Result<String, Error> {
        self.check()?;
        let mut s = String::with_capacity(64 * (self.points.len() + self.tets.len()) + 1024);
        s.push_str("<?xml version=\"1.0\"?>\n");
        s.push_str("<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n");
        s.push_str("  <UnstructuredGrid>\n");
        let _ = writeln!(
            s,
            "    <Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">",
            self.points.len(),
            self.tets.len()
        );
        s.push_str("      <PointData>\n");
        for (name, f) in &self.point_data {
            field(&mut s, name, f, enc);
        }
        s.push_str("      </PointData>\n      <CellData>\n");
        for (name, f) in &self.cell_data {
            field(&mut s, name, f, enc);
        }
        s.push_str("      </CellData>\n      <Points>\n");
        array(&mut s, "Points", 3, self.points.iter().flatten().copied(), enc);
        s.push_str("      </Points>\n      <Cells>\n");
        array(
            &mut s,
            "connectivity",
            1,
            self.tets.iter().flatten().map(|&v| i64::from(v)),
            enc,
        );
        array(
            &mut s,
            "offsets",
            1,
            (1..=self.tets.len() as i64).map(|i| 4 * i),
            enc,
        );
        // 10 = VTK_TETRA.
        array(&mut s, "types", 1, self.tets.iter().map(|_| 10u8), enc);
        s.push_str("      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n");
        Ok(s)
    }

    /// Writes the grid to `path`.
    pub fn write(&self, path: &Path, enc: Encoding) -> Result<(), Error> {
        let s = self.to_xml(enc)?;
        crate::output::write_atomic(path, s.as_bytes())
    }
}

/// Writes a ParaView collection `path` listing `(time in s, vtu file)`
/// snapshots; file names are written as given (relative to the .pvd).
pub fn write_pvd(path: &Path, snapshots: &[(f64, &str)]) -> Result<(), Error> {
    let mut s = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"LittleEndian\">\n  <Collection>\n",
    );
    for (t, f) in snapshots {
        let _ = writeln!(
            s,
            "    <DataSet timestep=\"{t:e}\" group=\"\" part=\"0\" file=\"{}\"/>",
            xml_escape(f)
        );
    }
    s.push_str("  </Collection>\n</VTKFile>\n");
    crate::output::write_atomic(path, s.as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_works() {
        let mut s = String::new();
        b64(b"Man", &mut s);
        b64(b"Ma", &mut s);
        b64(b"M", &mut s);
        assert_eq!(s, "TWFuTWE=TQ==");
    }

    #[test]
    fn ascii_vtu_works() {
        let p = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        let t = [[0u32, 1, 2, 3]];
        let d = [0.5];
        let x = Vtu::new(&p, &t)
            .point("u", Field::Vector(&p))
            .cell("damage", Field::Scalar(&d))
            .to_xml(Encoding::Ascii)
            .unwrap();
        assert!(x.contains("NumberOfPoints=\"4\" NumberOfCells=\"1\""));
        assert!(x.contains("Name=\"damage\""));
        assert!(x.contains("0 1 2 3 "));
        assert!(x.contains("\n          10 \n"));
    }

    #[test]
    fn vtu_wrong_length_fails() {
        let p = [[0.0; 3]; 4];
        let t = [[0u32, 1, 2, 3]];
        let d = [0.5, 1.0];
        assert!(
            Vtu::new(&p, &t)
                .cell("d", Field::Scalar(&d))
                .to_xml(Encoding::Ascii)
                .is_err()
        );
        let t = [[0u32, 1, 2, 4]];
        assert!(Vtu::new(&p, &t).to_xml(Encoding::Base64).is_err());
    }
}
