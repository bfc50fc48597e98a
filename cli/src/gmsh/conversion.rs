//! From what was read to the [`GmshMesh`]: dangling and coincident nodes,
//! compact node numbering, reoriented and flat tets, facet checks, each
//! error naming the file's line and element or node tags.

use std::path::{Path, PathBuf};

use super::GmshMesh;
use super::parser::Parser;
use crate::Error;
use crate::mesh::{TetMesh, check_tet_volume, find_coincident, tet_volume};

impl Parser {
    pub(super) fn finish(mut self, path: &Path) -> Result<GmshMesh, Error> {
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
