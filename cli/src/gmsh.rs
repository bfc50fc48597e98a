//! Reader for Gmsh MSH files, formats 4.1 and 2.2 (also 2.0/2.1), ASCII.
//!
//! Linear tetrahedra (element type 4) become the [`TetMesh`]; every other
//! element type is skipped and counted. The physical group of each tet is
//! kept as its tag (MSH 4.1: the first physical tag of its volume entity in
//! `$Entities`; MSH 2.2: the element's first tag), 0 if it has none.
//! Inverted tets are reoriented (swapping their first two nodes) and counted;
//! flat tets, duplicate node tags, coincident nodes, nodes used by no element
//! (dangling), unknown node references, facets shared by more than two tets,
//! unsupported versions or binary files and truncated or garbled input are
//! errors that name the line or the element. Nodes used only by skipped
//! elements are dropped and counted. The reader never panics, whatever the
//! input (it is fuzzed: `fuzz/fuzz_targets/gmsh_reader.rs`).

use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};
use std::str::FromStr;

use serde::Serialize;

use crate::Error;
use crate::mesh::{TetMesh, check_tet_volume, find_coincident, tet_volume};

/// Gmsh's linear tetrahedron.
const TET4: u32 = 4;

/// What the reader did besides building the mesh.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct ReadReport {
    /// The `$MeshFormat` version, e.g. "4.1".
    pub version: String,
    /// Skipped (non-tet) elements: count per Gmsh element type.
    pub skipped: BTreeMap<u32, usize>,
    /// Inverted tets that were reoriented.
    pub reoriented: usize,
    /// Nodes used only by skipped elements, dropped from the mesh.
    pub dropped_nodes: usize,
    /// `$PhysicalNames`: (dimension, tag, name).
    pub physical_names: Vec<(i32, i32, String)>,
    /// The file's element tag of each tet, in mesh order.
    pub element_tags: Vec<u64>,
    /// The file's node tag of each mesh node.
    pub node_tags: Vec<u64>,
}

impl ReadReport {
    /// Total number of skipped elements.
    pub fn skipped_total(&self) -> usize {
        self.skipped.values().sum()
    }
}

/// A mesh read from a Gmsh file.
#[derive(Debug, Clone, PartialEq)]
pub struct GmshMesh {
    /// The tetrahedra, validated.
    pub mesh: TetMesh,
    /// What was skipped, dropped or reoriented.
    pub report: ReadReport,
}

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

struct Lexer<'a> {
    text: &'a str,
    pos: usize,
    line: usize,
    path: &'a Path,
}

impl<'a> Lexer<'a> {
    fn err(&self, reason: impl Into<String>) -> Error {
        Error::MeshFile {
            path: self.path.to_path_buf(),
            line: self.line,
            reason: reason.into(),
        }
    }

    fn skip_space(&mut self) {
        let b = self.text.as_bytes();
        while self.pos < b.len() && b[self.pos].is_ascii_whitespace() {
            if b[self.pos] == b'\n' {
                self.line += 1;
            }
            self.pos += 1;
        }
    }

    fn try_token(&mut self) -> Option<&'a str> {
        self.skip_space();
        let b = self.text.as_bytes();
        let start = self.pos;
        while self.pos < b.len() && !b[self.pos].is_ascii_whitespace() {
            self.pos += 1;
        }
        (self.pos > start).then(|| &self.text[start..self.pos])
    }

    fn token(&mut self, what: &str) -> Result<&'a str, Error> {
        self.try_token()
            .ok_or_else(|| self.err(format!("truncated: end of file where {what} was expected")))
    }

    fn num<T: FromStr>(&mut self, what: &str) -> Result<T, Error> {
        let t = self.token(what)?;
        t.parse()
            .map_err(|_| self.err(format!("expected {what}, found `{}`", clip(t))))
    }

    fn coord(&mut self, what: &str) -> Result<f64, Error> {
        let x: f64 = self.num(what)?;
        if x.is_finite() {
            Ok(x)
        } else {
            Err(self.err(format!("{what} is not finite")))
        }
    }

    /// The tokens of the next non-blank line (the line counter is that line's).
    fn line_tokens(&mut self, what: &str) -> Result<Vec<&'a str>, Error> {
        self.skip_space();
        if self.pos >= self.text.len() {
            return Err(self.err(format!("truncated: end of file where {what} was expected")));
        }
        let rest = &self.text[self.pos..];
        let end = rest.find('\n').unwrap_or(rest.len());
        self.pos += end;
        Ok(rest[..end].split_ascii_whitespace().collect())
    }

    /// The rest of the current line, trimmed.
    fn rest_of_line(&mut self) -> &'a str {
        let rest = &self.text[self.pos..];
        let end = rest.find('\n').unwrap_or(rest.len());
        self.pos += end;
        rest[..end].trim()
    }

    fn expect(&mut self, want: &str) -> Result<(), Error> {
        let t = self.token(want)?;
        if t == want {
            Ok(())
        } else {
            Err(self.err(format!("expected `{want}`, found `{}`", clip(t))))
        }
    }
}

fn clip(s: &str) -> String {
    s.chars().take(40).collect()
}

fn parse_tok<T: FromStr>(lx: &Lexer, t: Option<&&str>, what: &str) -> Result<T, Error> {
    let t = t.ok_or_else(|| lx.err(format!("line too short: {what} missing")))?;
    t.parse()
        .map_err(|_| lx.err(format!("expected {what}, found `{}`", clip(t))))
}

/// Number of nodes of a Gmsh element type, where known.
fn nodes_of(ty: u32) -> Option<usize> {
    Some(match ty {
        1 => 2,
        2 => 3,
        3 | 4 => 4,
        5 => 8,
        6 => 6,
        7 => 5,
        8 => 3,
        9 => 6,
        10 => 9,
        11 => 10,
        12 => 27,
        13 => 18,
        14 => 14,
        15 => 1,
        16 => 8,
        17 => 20,
        18 => 15,
        19 => 13,
        20 => 9,
        21 => 10,
        22 => 12,
        23 | 24 => 15,
        25 => 21,
        26 => 4,
        27 => 5,
        28 => 6,
        29 => 20,
        30 => 35,
        31 => 56,
        92 => 64,
        93 => 125,
        _ => return None,
    })
}

#[derive(Clone, Copy, PartialEq)]
enum Version {
    V2,
    V41,
}

#[derive(Default)]
struct Parser {
    version: Option<Version>,
    report: ReadReport,
    /// File node tag -> (index, line defined).
    node_index: HashMap<u64, u32>,
    node_tags: Vec<u64>,
    node_line: Vec<usize>,
    coords: Vec<[f64; 3]>,
    used: Vec<bool>,
    /// Volume entity tag -> physical tag (MSH 4.1).
    volume_physical: HashMap<i32, i32>,
    /// (element tag, line, nodes, entity or physical tag, is_v41_entity).
    tets: Vec<(u64, usize, [u32; 4], i32)>,
    seen_nodes: bool,
    seen_elements: bool,
}

/// Capacity hint from an untrusted count.
fn cap(n: usize) -> usize {
    n.min(1 << 16)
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

    fn entities(&mut self, lx: &mut Lexer) -> Result<(), Error> {
        let counts: [usize; 4] = [
            lx.num("the number of points")?,
            lx.num("the number of curves")?,
            lx.num("the number of surfaces")?,
            lx.num("the number of volumes")?,
        ];
        for (dim, &count) in counts.iter().enumerate() {
            for _ in 0..count {
                let tag: i32 = lx.num("an entity tag")?;
                let nbox = if dim == 0 { 3 } else { 6 };
                for _ in 0..nbox {
                    lx.num::<f64>("an entity bounding box")?;
                }
                let nphys: usize = lx.num("the number of physical tags")?;
                let mut first = None;
                for _ in 0..nphys {
                    let p: i32 = lx.num("a physical tag")?;
                    first.get_or_insert(p);
                }
                if dim == 3 {
                    self.volume_physical.insert(tag, first.unwrap_or(0));
                }
                if dim > 0 {
                    let nb: usize = lx.num("the number of bounding entities")?;
                    for _ in 0..nb {
                        lx.num::<i32>("a bounding entity tag")?;
                    }
                }
            }
        }
        Ok(())
    }

    fn add_node(&mut self, lx: &Lexer, tag: u64, line: usize) -> Result<(), Error> {
        let idx = self.coords.len() as u32;
        if let Some(&old) = self.node_index.get(&tag) {
            return Err(lx.err(format!(
                "duplicate node tag {tag} (first defined on line {})",
                self.node_line[old as usize]
            )));
        }
        self.node_index.insert(tag, idx);
        self.node_tags.push(tag);
        self.node_line.push(line);
        self.coords.push([0.0; 3]);
        Ok(())
    }

    fn nodes2(&mut self, lx: &mut Lexer) -> Result<(), Error> {
        let n: usize = lx.num("the number of nodes")?;
        for _ in 0..n {
            let tag: u64 = lx.num("a node tag")?;
            let line = lx.line;
            self.add_node(lx, tag, line)?;
            let p = [lx.coord("x")?, lx.coord("y")?, lx.coord("z")?];
            if let Some(c) = self.coords.last_mut() {
                *c = p;
            }
        }
        Ok(())
    }

    fn nodes41(&mut self, lx: &mut Lexer) -> Result<(), Error> {
        let blocks: usize = lx.num("the number of node blocks")?;
        let total: usize = lx.num("the number of nodes")?;
        lx.num::<u64>("the minimum node tag")?;
        lx.num::<u64>("the maximum node tag")?;
        self.coords.reserve(cap(total));
        for _ in 0..blocks {
            let dim: usize = lx.num("an entity dimension")?;
            lx.num::<i32>("an entity tag")?;
            let parametric: u8 = lx.num("the parametric flag")?;
            let n: usize = lx.num("the number of nodes in the block")?;
            if dim > 3 || parametric > 1 {
                return Err(lx.err("bad node block header"));
            }
            let first = self.coords.len();
            for _ in 0..n {
                let tag: u64 = lx.num("a node tag")?;
                let line = lx.line;
                self.add_node(lx, tag, line)?;
            }
            for i in 0..n {
                let p = [lx.coord("x")?, lx.coord("y")?, lx.coord("z")?];
                if parametric == 1 {
                    for _ in 0..dim {
                        lx.num::<f64>("a parametric coordinate")?;
                    }
                }
                self.coords[first + i] = p;
                self.node_line[first + i] = lx.line;
            }
        }
        if self.coords.len() != total {
            return Err(lx.err(format!(
                "`$Nodes` announced {total} nodes but has {}",
                self.coords.len()
            )));
        }
        Ok(())
    }

    /// Records one element given its type, tag, node tags and group.
    fn element(&mut self, lx: &Lexer, ty: u32, tag: u64, nodes: &[&str], group: i32) -> Result<(), Error> {
        if let Some(k) = nodes_of(ty)
            && nodes.len() != k
        {
            return Err(lx.err(format!(
                "element {tag} of type {ty} has {} nodes, expected {k}",
                nodes.len()
            )));
        }
        let mut ids = Vec::with_capacity(nodes.len());
        for t in nodes {
            let nt: u64 = t
                .parse()
                .map_err(|_| lx.err(format!("element {tag}: bad node tag `{}`", clip(t))))?;
            let &i = self
                .node_index
                .get(&nt)
                .ok_or_else(|| lx.err(format!("element {tag} refers to undefined node {nt}")))?;
            ids.push(i);
        }
        if ty == TET4 {
            let tet = [ids[0], ids[1], ids[2], ids[3]];
            self.tets.push((tag, lx.line, tet, group));
        } else {
            *self.report.skipped.entry(ty).or_default() += 1;
            for &i in &ids {
                // Mark as used by a skipped element (kept apart from tets later).
                if self.used.len() < self.coords.len() {
                    self.used.resize(self.coords.len(), false);
                }
                self.used[i as usize] = true;
            }
        }
        Ok(())
    }

    fn elements2(&mut self, lx: &mut Lexer) -> Result<(), Error> {
        let n: usize = lx.num("the number of elements")?;
        self.tets.reserve(cap(n));
        for _ in 0..n {
            let tok = lx.line_tokens("an element")?;
            let tag: u64 = parse_tok(lx, tok.first(), "an element tag")?;
            let ty: u32 = parse_tok(lx, tok.get(1), "an element type")?;
            let ntags: usize = parse_tok(lx, tok.get(2), "the number of tags")?;
            let physical: i32 = if ntags > 0 {
                parse_tok(lx, tok.get(3), "a physical tag")?
            } else {
                0
            };
            let start = 3usize.saturating_add(ntags);
            if start > tok.len() {
                return Err(lx.err(format!("element {tag}: line too short for {ntags} tags")));
            }
            self.element(lx, ty, tag, &tok[start..], physical)?;
        }
        Ok(())
    }

    fn elements41(&mut self, lx: &mut Lexer) -> Result<(), Error> {
        let blocks: usize = lx.num("the number of element blocks")?;
        let total: usize = lx.num("the number of elements")?;
        lx.num::<u64>("the minimum element tag")?;
        lx.num::<u64>("the maximum element tag")?;
        self.tets.reserve(cap(total));
        let mut count = 0usize;
        for _ in 0..blocks {
            let head = lx.line_tokens("an element block header")?;
            let dim: i32 = parse_tok(lx, head.first(), "an entity dimension")?;
            let entity: i32 = parse_tok(lx, head.get(1), "an entity tag")?;
            let ty: u32 = parse_tok(lx, head.get(2), "an element type")?;
            let n: usize = parse_tok(lx, head.get(3), "the number of elements in the block")?;
            if head.len() != 4 {
                return Err(lx.err("element block header must have 4 numbers"));
            }
            let group = if dim == 3 {
                self.volume_physical.get(&entity).copied().unwrap_or(0)
            } else {
                0
            };
            for _ in 0..n {
                let tok = lx.line_tokens("an element")?;
                let tag: u64 = parse_tok(lx, tok.first(), "an element tag")?;
                self.element(lx, ty, tag, &tok[1..], group)?;
                count += 1;
            }
        }
        if count != total {
            return Err(lx.err(format!("`$Elements` announced {total} elements but has {count}")));
        }
        Ok(())
    }

    fn finish(mut self, path: &Path) -> Result<GmshMesh, Error> {
        let file_err = |line: usize, reason: String| Error::MeshFile {
            path: PathBuf::from(path),
            line,
            reason,
        };
        if self.tets.is_empty() {
            return Err(file_err(
                0,
                "no linear tetrahedra (element type 4) in the file".into(),
            ));
        }
        self.used.resize(self.coords.len(), false);
        let mut in_tet = vec![false; self.coords.len()];
        for (_, _, t, _) in &self.tets {
            for &v in t {
                in_tet[v as usize] = true;
            }
        }
        if let Some(i) = (0..self.coords.len()).find(|&i| !in_tet[i] && !self.used[i]) {
            return Err(file_err(
                self.node_line[i],
                format!("dangling node {}: used by no element", self.node_tags[i]),
            ));
        }
        // Compact numbering of the nodes used by tets, in file order.
        let mut new_id = vec![u32::MAX; self.coords.len()];
        let mut nodes = Vec::new();
        for i in 0..self.coords.len() {
            if in_tet[i] {
                new_id[i] = nodes.len() as u32;
                nodes.push(self.coords[i]);
                self.report.node_tags.push(self.node_tags[i]);
            } else {
                self.report.dropped_nodes += 1;
            }
        }
        let old_of: Vec<usize> = (0..self.coords.len()).filter(|&i| in_tet[i]).collect();
        if let Some((a, b)) = find_coincident(&nodes) {
            let (a, b) = (old_of[a], old_of[b]);
            return Err(file_err(
                self.node_line[b],
                format!(
                    "duplicate nodes {} and {} at {:?}",
                    self.node_tags[a], self.node_tags[b], self.coords[a]
                ),
            ));
        }
        let mut mesh = TetMesh {
            nodes,
            tets: Vec::with_capacity(self.tets.len()),
            tags: Vec::with_capacity(self.tets.len()),
        };
        for (i, &(tag, line, t, group)) in self.tets.iter().enumerate() {
            let mut t = t.map(|v| new_id[v as usize]);
            let p = t.map(|v| mesh.nodes[v as usize]);
            if tet_volume(p) < 0.0 {
                t.swap(0, 1);
            }
            let p = t.map(|v| mesh.nodes[v as usize]);
            if let Err(Error::Mesh { reason, .. }) = check_tet_volume(i, t, p) {
                return Err(file_err(line, format!("element {tag}: {reason}")));
            }
            if t != self.tets[i].2.map(|v| new_id[v as usize]) {
                self.report.reoriented += 1;
            }
            mesh.tets.push(t);
            mesh.tags.push(group);
            self.report.element_tags.push(tag);
        }
        let tags = &self.report.element_tags;
        let ntags = &self.report.node_tags;
        let lines: Vec<usize> = self.tets.iter().map(|t| t.1).collect();
        let tet_name = |t: u32| format!("element {}", tags[t as usize]);
        let node_name = |v: u32| ntags[v as usize].to_string();
        if let Err((t, e)) = mesh.facets_named(&tet_name, &node_name) {
            let line = lines.get(t as usize).copied().unwrap_or(0);
            return Err(file_err(line, e.to_string()));
        }
        Ok(GmshMesh {
            mesh,
            report: self.report,
        })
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
