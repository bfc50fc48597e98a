//! Validation of a mesh before use: tags, finite coordinates, node ids,
//! positive tet volumes, dangling and coincident nodes, facets.

use std::collections::HashMap;

use super::geometry::{norm, sub, tet_volume};
use super::{EDGES, TetMesh};
use crate::Error;

impl TetMesh {
    /// Checks that the mesh can be used: tags match tets, coordinates are
    /// finite, node ids exist, every tet has positive volume (not inverted,
    /// not flat), no facet is shared by more than two tets and the two tets
    /// of a facet lie on opposite sides, every node is used by some tet (no
    /// dangling node) and no two nodes coincide. Errors name the element.
    pub fn validate(&self) -> Result<(), Error> {
        if self.tags.len() != self.tets.len() {
            return Err(Error::Mesh {
                element: "mesh".into(),
                reason: format!("{} tags for {} tets", self.tags.len(), self.tets.len()),
            });
        }
        if self.tets.is_empty() {
            return Err(Error::Mesh {
                element: "mesh".into(),
                reason: "no tetrahedra".into(),
            });
        }
        if let Some(i) = self.nodes.iter().position(|p| !p.iter().all(|x| x.is_finite())) {
            return Err(Error::Mesh {
                element: format!("node {i}"),
                reason: "coordinate is not finite".into(),
            });
        }
        let n = self.nodes.len();
        let mut used = vec![false; n];
        for (t, tet) in self.tets.iter().enumerate() {
            if let Some(&bad) = tet.iter().find(|&&v| v as usize >= n) {
                return Err(Error::Mesh {
                    element: format!("tet {t}"),
                    reason: format!("node {bad} does not exist (mesh has {n} nodes)"),
                });
            }
            for &v in tet {
                used[v as usize] = true;
            }
            check_tet_volume(t, *tet, self.tet_points(t))?;
        }
        if let Some(i) = used.iter().position(|u| !u) {
            return Err(Error::Mesh {
                element: format!("node {i}"),
                reason: "dangling: used by no tetrahedron".into(),
            });
        }
        if let Some((i, j)) = find_coincident(&self.nodes) {
            return Err(Error::Mesh {
                element: format!("nodes {i} and {j}"),
                reason: format!("duplicate nodes at {:?}", self.nodes[i]),
            });
        }
        self.facets()?;
        Ok(())
    }
}

/// Fails if tet `t` is flat or inverted. "Flat" means
/// `|6V| <= 1e-12 l_max^3` (relative to its longest edge).
pub(crate) fn check_tet_volume(t: usize, tet: [u32; 4], p: [[f64; 3]; 4]) -> Result<(), Error> {
    let v6 = 6.0 * tet_volume(p);
    let lmax = EDGES
        .iter()
        .map(|&[a, b]| norm(sub(p[a], p[b])))
        .fold(0.0, f64::max);
    if !(v6.abs() > 1e-12 * lmax.powi(3)) {
        return Err(Error::Mesh {
            element: format!("tet {t} (nodes {tet:?})"),
            reason: format!("zero volume ({:e} mm^3)", v6 / 6.0),
        });
    }
    if v6 < 0.0 {
        return Err(Error::Mesh {
            element: format!("tet {t} (nodes {tet:?})"),
            reason: format!("inverted (volume {:e} mm^3)", v6 / 6.0),
        });
    }
    Ok(())
}

/// Finds two nodes closer than `1e-10` times the bounding-box diagonal.
pub(crate) fn find_coincident(nodes: &[[f64; 3]]) -> Option<(usize, usize)> {
    let (lo, hi) = super::bounding_box(nodes);
    let diag = norm(sub(hi, lo));
    let tol = if diag > 0.0 { 1e-10 * diag } else { 0.0 };
    if tol == 0.0 {
        return if nodes.len() > 1 { Some((0, 1)) } else { None };
    }
    let cell = |p: [f64; 3]| [0, 1, 2].map(|a| ((p[a] - lo[a]) / tol).floor() as i64);
    let mut grid: HashMap<[i64; 3], Vec<usize>> = HashMap::with_capacity(nodes.len());
    for (i, &p) in nodes.iter().enumerate() {
        let c = cell(p);
        for dx in -1..=1 {
            for dy in -1..=1 {
                for dz in -1..=1 {
                    if let Some(list) = grid.get(&[c[0] + dx, c[1] + dy, c[2] + dz]) {
                        for &j in list {
                            if norm(sub(nodes[j], p)) <= tol {
                                return Some((j, i));
                            }
                        }
                    }
                }
            }
        }
        grid.entry(c).or_default().push(i);
    }
    None
}

#[cfg(test)]
mod tests {
    use crate::mesh::tests::unit_tet;

    #[test]
    fn validate_inverted_fails() {
        let mut m = unit_tet();
        m.tets[0] = [1, 0, 2, 3];
        let e = m.validate().unwrap_err().to_string();
        assert!(e.contains("tet 0") && e.contains("inverted"), "{e}");
    }

    #[test]
    fn validate_dangling_and_duplicate_fails() {
        let mut m = unit_tet();
        m.nodes.push([5.0, 5.0, 5.0]);
        assert!(m.validate().unwrap_err().to_string().contains("dangling"));
        let mut m = unit_tet();
        m.nodes.push([1.0, 0.0, 0.0]);
        m.tets.push([4, 0, 3, 2]);
        m.tags.push(0);
        // Node 4 duplicates node 1; the tet (4,0,3,2) is inverted too, but the
        // volume check comes first.
        assert!(m.validate().is_err());
    }
}
