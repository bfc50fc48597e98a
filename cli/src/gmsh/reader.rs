//! The reader: the file's bytes, the loop over its `$Sections` (with the
//! header sections `$MeshFormat` and `$PhysicalNames`), and the formats'
//! sections dispatched by version.

use std::path::Path;

use super::GmshMesh;
use super::lexer::{Lexer, clip};
use super::parser::{Parser, Version};
use crate::Error;

/// Reads a `.msh` file.
pub fn read_msh(path: &Path) -> Result<GmshMesh, Error> {
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    parse_msh(&bytes, path)
}

/// Parses the bytes of a `.msh` file; `path` is only used in error messages.
pub fn parse_msh(bytes: &[u8], path: &Path) -> Result<GmshMesh, Error> {
    // Past invalid UTF-8 nothing is ASCII MSH: read up to it, which ends in a
    // "truncated" or "garbled" error if the mesh is not complete by then.
    let text = match std::str::from_utf8(bytes) {
        Ok(t) => t,
        Err(e) => std::str::from_utf8(&bytes[..e.valid_up_to()]).unwrap_or(""),
    };
    let mut lx = Lexer {
        text,
        pos: 0,
        line: 1,
        path,
    };
    Parser::default().run(&mut lx)
}

impl Parser {
    fn run(mut self, lx: &mut Lexer) -> Result<GmshMesh, Error> {
        while let Some(t) = lx.try_token() {
            let Some(name) = t.strip_prefix('$') else {
                return Err(lx.err(format!("expected a `$Section`, found `{}`", clip(t))));
            };
            if self.version.is_none() && name != "MeshFormat" {
                return Err(lx.err(format!("expected `$MeshFormat` first, found `${}`", clip(name))));
            }
            match name {
                "MeshFormat" => self.mesh_format(lx)?,
                "PhysicalNames" => self.physical_names(lx)?,
                "Entities" if self.version == Some(Version::V41) => self.entities(lx)?,
                "Nodes" => {
                    if self.seen_nodes {
                        return Err(lx.err("a second `$Nodes` section"));
                    }
                    self.seen_nodes = true;
                    match self.version {
                        Some(Version::V41) => self.nodes41(lx)?,
                        _ => self.nodes2(lx)?,
                    }
                }
                "Elements" => {
                    if !self.seen_nodes {
                        return Err(lx.err("`$Elements` before `$Nodes`"));
                    }
                    if self.seen_elements {
                        return Err(lx.err("a second `$Elements` section"));
                    }
                    self.seen_elements = true;
                    match self.version {
                        Some(Version::V41) => self.elements41(lx)?,
                        _ => self.elements2(lx)?,
                    }
                }
                _ => {
                    // Skip an unknown section (e.g. $NodeData, $Periodic).
                    let end = format!("$End{name}");
                    loop {
                        let t = lx.token(&end)?;
                        if t == end {
                            break;
                        }
                    }
                    continue;
                }
            }
            lx.expect(&format!("$End{name}"))?;
        }
        if self.version.is_none() {
            return Err(lx.err("empty file: no `$MeshFormat`"));
        }
        if !self.seen_elements {
            return Err(lx.err("truncated: no `$Elements` section"));
        }
        self.finish(lx.path)
    }

    fn mesh_format(&mut self, lx: &mut Lexer) -> Result<(), Error> {
        if self.version.is_some() {
            return Err(lx.err("a second `$MeshFormat` section"));
        }
        let v = lx.token("the format version")?;
        let version = match v {
            "4.1" => Version::V41,
            "2" | "2.0" | "2.1" | "2.2" => Version::V2,
            _ => {
                return Err(lx.err(format!(
                    "unsupported MSH version `{}` (supported: 4.1, 2.2)",
                    clip(v)
                )));
            }
        };
        let file_type: i32 = lx.num("the file type (0 = ASCII)")?;
        if file_type != 0 {
            return Err(
                lx.err("binary MSH is not supported: save as ASCII (gmsh -format msh41, Mesh.Binary = 0)")
            );
        }
        let size: i32 = lx.num("the data size")?;
        if size != 8 && size != 4 {
            return Err(lx.err(format!("unsupported data size {size}")));
        }
        self.version = Some(version);
        self.report.version = v.to_string();
        Ok(())
    }

    fn physical_names(&mut self, lx: &mut Lexer) -> Result<(), Error> {
        let n: usize = lx.num("the number of physical names")?;
        for _ in 0..n {
            let dim: i32 = lx.num("a physical dimension")?;
            let tag: i32 = lx.num("a physical tag")?;
            let name = lx.rest_of_line().trim_matches('"').to_string();
            self.report.physical_names.push((dim, tag, name));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TWO_TETS_22: &str = "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n5\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n5 1 1 1\n$EndNodes\n$Elements\n3\n1 2 2 7 1 2 3 4\n2 4 2 5 1 1 2 3 4\n3 4 2 6 1 5 4 3 2\n$EndElements\n";

    #[test]
    fn parse_v22_works() {
        let m = parse_msh(TWO_TETS_22.as_bytes(), Path::new("t.msh")).unwrap();
        assert_eq!(m.mesh.tets.len(), 2);
        assert_eq!(m.mesh.tags, vec![5, 6]);
        assert_eq!(m.report.skipped_total(), 1);
        assert_eq!(m.report.element_tags, vec![2, 3]);
        m.mesh.validate().unwrap();
    }

    #[test]
    fn parse_truncated_fails() {
        for cut in 0..TWO_TETS_22.len() - 1 {
            let r = parse_msh(&TWO_TETS_22.as_bytes()[..cut], Path::new("t.msh"));
            assert!(r.is_err(), "cut at {cut} parsed");
        }
    }

    #[test]
    fn parse_binary_fails() {
        let e = parse_msh(b"$MeshFormat\n4.1 1 8\n", Path::new("b.msh")).unwrap_err();
        assert!(e.to_string().contains("binary"), "{e}");
    }
}
