//! What the reader collects from the sections (nodes, tets, the report),
//! and the records both formats share: a node, an element.

use std::collections::HashMap;

use super::ReadReport;
use super::lexer::{Lexer, clip};
use crate::Error;

/// Gmsh's linear tetrahedron.
const TET4: u32 = 4;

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

/// The MSH format version.
#[derive(Clone, Copy, PartialEq)]
pub(super) enum Version {
    V2,
    V41,
}

/// What has been read so far.
#[derive(Default)]
pub(super) struct Parser {
    pub(super) version: Option<Version>,
    pub(super) report: ReadReport,
    /// File node tag -> (index, line defined).
    pub(super) node_index: HashMap<u64, u32>,
    pub(super) node_tags: Vec<u64>,
    pub(super) node_line: Vec<usize>,
    pub(super) coords: Vec<[f64; 3]>,
    pub(super) used: Vec<bool>,
    /// Volume entity tag -> physical tag (MSH 4.1).
    pub(super) volume_physical: HashMap<i32, i32>,
    /// (element tag, line, nodes, entity or physical tag, is_v41_entity).
    pub(super) tets: Vec<(u64, usize, [u32; 4], i32)>,
    pub(super) seen_nodes: bool,
    pub(super) seen_elements: bool,
}

/// Capacity hint from an untrusted count.
pub(super) fn cap(n: usize) -> usize {
    n.min(1 << 16)
}

impl Parser {
    pub(super) fn add_node(&mut self, lx: &Lexer, tag: u64, line: usize) -> Result<(), Error> {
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

    /// Records one element given its type, tag, node tags and group.
    pub(super) fn element(
        &mut self,
        lx: &Lexer,
        ty: u32,
        tag: u64,
        nodes: &[&str],
        group: i32,
    ) -> Result<(), Error> {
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
}
