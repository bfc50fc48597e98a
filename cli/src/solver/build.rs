//! The model of a cohesive mesh, built in named steps: [`geometry`] (tet
//! geometry and lumped masses), [`supports`] (the paper's boundary
//! conditions), [`partition`] (the parallel parts), [`group_cohesive`]
//! (the cohesive elements grouped by part), [`slots`] (what the elements
//! crossing parts write and each part gathers), and the face assembly
//! where it applies ([`Faces::build`]).

use hfdem_kernel::CohesiveLaw;

use super::cohesive::{Cohesive, POINTS, Rule};
use super::constraints::{Constraints, bc};
use super::contributor::Contributors;
use super::faces::Faces;
use super::lanes::LANES;
use super::layout::{PART_TETS, Part};
use super::model::Model;
use super::solid::{Elastic, TetGeometry};
use super::team::TeamSlot;
use crate::Error;
use crate::insertion::{CohesiveElement, CohesiveMesh};

/// Inputs of [`Model::new`] besides the mesh.
#[derive(Debug, Clone, Copy)]
pub struct ModelSpec<'a> {
    /// Bulk material.
    pub elastic: Elastic,
    /// Point law.
    pub law: CohesiveLaw<f64>,
    /// Normal strength of each cohesive element (MPa), already capped to the law's limit.
    pub strength: &'a [f64],
    /// Facet rule.
    pub integration: Rule,
    /// Penalty scale of each cohesive element (the size-scaled penalty,
    /// docs/theory.md#size-scaled-penalty), or empty for the law's own.
    pub scale: &'a [f64],
}

impl Model<f64> {
    /// Builds the model of `mesh`: geometry, lumped masses, boundary
    /// conditions of Section 3.1 (bottom u_z = 0; the bottom node nearest
    /// the origin pinned in x and y and the one nearest (Lx, 0, 0) in y,
    /// the fewest constraints that remove the rigid-body modes; top v_z
    /// prescribed), and the parallel parts.
    pub fn new(mesh: &CohesiveMesh, spec: ModelSpec<'_>) -> Result<Self, Error> {
        Self::with_part_tets(mesh, spec, PART_TETS)
    }

    /// [`Model::new`] with parts of about `part_tets` tets instead of
    /// [`PART_TETS`] (`usize::MAX`: one part, nothing crosses; for
    /// checking the part assembly against a single part).
    pub fn with_part_tets(mesh: &CohesiveMesh, spec: ModelSpec<'_>, part_tets: usize) -> Result<Self, Error> {
        if !spec.scale.is_empty() && spec.scale.len() != mesh.cohesive.len() {
            return Err(Error::InvalidValue {
                field: "penalty scales".into(),
                reason: format!(
                    "{} scales for {} cohesive elements",
                    spec.scale.len(),
                    mesh.cohesive.len()
                ),
            });
        }
        if spec.strength.len() != mesh.cohesive.len() {
            return Err(Error::InvalidValue {
                field: "strengths".into(),
                reason: format!(
                    "{} strengths for {} cohesive elements",
                    spec.strength.len(),
                    mesh.cohesive.len()
                ),
            });
        }
        let n = mesh.nodes.len();
        let (geo, mass) = geometry(mesh, &spec.elastic)?;
        let inv_mass: Vec<f64> = mass
            .iter()
            .map(|m| if *m > 0.0 { 1.0 / m } else { 0.0 })
            .collect();
        let supports = supports(mesh)?;
        let Partition {
            mut parts,
            owner,
            cross_tets,
        } = partition(mesh, part_tets)?;
        let (cohesive, cross_cohesive) = group_cohesive(mesh, &spec, &owner, &mut parts);
        let (n_slots, gather) = slots(mesh, &cohesive, &owner, &cross_tets, &mut parts);
        let reported = [supports.top.as_slice(), supports.bottom.as_slice()].concat();
        let faces = Faces::build(n, &reported, &mesh.tets, &geo, &parts, &cohesive, &spec.law);
        Ok(Model {
            x0: mesh.nodes.clone(),
            mass,
            inv_mass,
            constraints: Constraints::new(&supports.flags),
            bc: supports.flags,
            u: vec![[0.0; 3]; n],
            v: vec![[0.0; 3]; n],
            tets: mesh.tets.clone(),
            geo,
            elastic: spec.elastic,
            cohesive,
            law: spec.law,
            extrinsic: None,
            shifted: false,
            inserted_energy: 0.0,
            force: vec![[0.0; 3]; n],
            parts,
            cross_tets,
            cross_cohesive,
            slots: vec![[0.0; 3]; n_slots],
            gather,
            top: supports.top,
            bottom: supports.bottom,
            size: supports.size,
            faces,
            contributors: Contributors::default(),
            team: TeamSlot::default(),
        })
    }
}

/// The geometry of every tet (failing on a flat or inverted one, named)
/// and the lumped masses: a quarter of each tet's mass at each corner.
pub fn geometry(mesh: &CohesiveMesh, elastic: &Elastic) -> Result<(Vec<TetGeometry>, Vec<f64>), Error> {
    let mut geo = Vec::with_capacity(mesh.tets.len());
    let mut mass = vec![0.0; mesh.nodes.len()];
    for (t, tet) in mesh.tets.iter().enumerate() {
        let g = TetGeometry::new(t, tet.map(|v| mesh.nodes[v as usize]))?;
        for v in tet {
            mass[*v as usize] += elastic.density * g.volume / 4.0;
        }
        geo.push(g);
    }
    Ok((geo, mass))
}

/// The supports and the loaded face of Section 3.1.
#[derive(Debug, Clone, PartialEq)]
pub struct Supports {
    /// Boundary-condition flags of every node ([`bc`]).
    pub flags: Vec<u8>,
    /// Nodes of the loaded top face (z = Lz).
    pub top: Vec<u32>,
    /// Nodes of the supported bottom face (z = 0).
    pub bottom: Vec<u32>,
    /// Size of the bounding box (mm).
    pub size: [f64; 3],
}

/// Bottom u_z = 0, top v_z driven, and the fewest lateral constraints
/// that remove the rigid-body modes: the bottom node nearest the origin
/// pinned in x and y, the one nearest (Lx, 0, 0) in y.
pub fn supports(mesh: &CohesiveMesh) -> Result<Supports, Error> {
    let (lo, hi) = crate::mesh::bounding_box(&mesh.nodes);
    let size = [0, 1, 2].map(|i| hi[i] - lo[i]);
    let tol = 1e-9 * size.iter().fold(0.0f64, |a, b| a.max(*b));
    let mut flags = vec![0u8; mesh.nodes.len()];
    let mut top = Vec::new();
    let mut bottom = Vec::new();
    for (i, p) in mesh.nodes.iter().enumerate() {
        if (p[2] - lo[2]).abs() <= tol {
            flags[i] |= bc::FIX_Z;
            bottom.push(i as u32);
        } else if (p[2] - hi[2]).abs() <= tol {
            flags[i] |= bc::DRIVE_Z;
            top.push(i as u32);
        }
    }
    if bottom.is_empty() || top.is_empty() {
        return Err(Error::Mesh {
            element: "mesh".into(),
            reason: "no nodes on the bottom or top face".into(),
        });
    }
    let nearest = |target: [f64; 3]| {
        bottom
            .iter()
            .copied()
            .min_by(|a, b| {
                let d = |v: u32| {
                    let p = mesh.nodes[v as usize];
                    (p[0] - target[0]).powi(2) + (p[1] - target[1]).powi(2)
                };
                d(*a).total_cmp(&d(*b)).then(a.cmp(b))
            })
            .unwrap_or(0)
    };
    let pin = nearest(lo);
    let roller = nearest([hi[0], lo[1], lo[2]]);
    flags[pin as usize] |= bc::FIX_X | bc::FIX_Y;
    flags[roller as usize] |= bc::FIX_Y;
    Ok(Supports {
        flags,
        top,
        bottom,
        size,
    })
}

/// The parallel parts of a mesh (their cohesive ranges, slots and
/// gathers still empty), the part owning each node, and the tets that use
/// nodes of another part.
#[derive(Debug, Clone)]
pub struct Partition {
    /// The parts.
    pub parts: Vec<Part>,
    /// Part of each node.
    pub owner: Vec<u32>,
    /// Tets using nodes of another part, in tet order.
    pub cross_tets: Vec<u32>,
}

/// Contiguous tet ranges of about `part_tets` tets, starting at
/// multiples of [`LANES`] tets (the blocks of the face assembly); node i
/// belongs to the part of the first tet that uses it (insertion numbers
/// nodes by first use, so these are contiguous ranges, checked).
pub fn partition(mesh: &CohesiveMesh, part_tets: usize) -> Result<Partition, Error> {
    let n = mesh.nodes.len();
    let n_tets = mesh.tets.len();
    let n_parts = n_tets.div_ceil(part_tets.max(1)).max(1);
    let mut owner = vec![u32::MAX; n];
    let mut parts = Vec::with_capacity(n_parts);
    let mut cross_tets = Vec::new();
    let mut node_start = 0;
    let boundary = |p: usize| {
        if p == n_parts {
            n_tets
        } else {
            p * n_tets / n_parts / LANES * LANES
        }
    };
    for p in 0..n_parts {
        let tets = boundary(p)..boundary(p + 1);
        for t in tets.clone() {
            let mut own = true;
            for v in mesh.tets[t] {
                let o = &mut owner[v as usize];
                if *o == u32::MAX {
                    *o = p as u32;
                }
                own &= *o == p as u32;
            }
            if !own {
                cross_tets.push(t as u32);
            }
        }
        let node_end = (node_start..n).find(|i| owner[*i] != p as u32).unwrap_or(n);
        parts.push(Part {
            tets,
            nodes: node_start..node_end,
            cohesive: 0..0,
            cross_tets: 0..0,
            cross_cohesive: 0..0,
            slots: 0..0,
            gather: 0..0,
        });
        node_start = node_end;
    }
    if node_start != n || owner.contains(&u32::MAX) {
        return Err(Error::Mesh {
            element: "mesh".into(),
            reason: "nodes are not numbered by first use in tet order (or some are unused)".into(),
        });
    }
    Ok(Partition {
        parts,
        owner,
        cross_tets,
    })
}

/// The cohesive elements in structure-of-arrays form, grouped by the part
/// that owns all their nodes, then the crossing ones grouped by the
/// lowest part they touch, mesh order within a group; sets the parts'
/// `cohesive` and `cross_cohesive` ranges and returns the first crossing
/// element.
pub fn group_cohesive(
    mesh: &CohesiveMesh,
    spec: &ModelSpec<'_>,
    owner: &[u32],
    parts: &mut [Part],
) -> (Cohesive, usize) {
    let n_parts = parts.len();
    let m = mesh.cohesive.len();
    let group = |c: &CohesiveElement| {
        let mut lo = u32::MAX;
        let mut hi = 0;
        for v in c.nodes_a.iter().chain(&c.nodes_b) {
            lo = lo.min(owner[*v as usize]);
            hi = hi.max(owner[*v as usize]);
        }
        if lo == hi {
            lo as usize
        } else {
            n_parts + lo as usize
        }
    };
    let mut order: Vec<u32> = (0..m as u32).collect();
    order.sort_by_key(|e| (group(&mesh.cohesive[*e as usize]), *e));
    let mut cohesive = Cohesive {
        nodes: Vec::with_capacity(m),
        x0: Vec::with_capacity(m),
        weight: Vec::with_capacity(m),
        strength: Vec::with_capacity(POINTS * m),
        state: vec![Default::default(); POINTS * m],
        elastic: vec![true; m],
        limit2: Vec::with_capacity(m),
        source: order.clone(),
        initial: Vec::new(),
        offset: Vec::new(),
        scale: Vec::with_capacity(if spec.scale.is_empty() { 0 } else { m }),
        integration: spec.integration,
    };
    let mut counts = vec![0usize; 2 * n_parts];
    for e in &order {
        let c = &mesh.cohesive[*e as usize];
        counts[group(c)] += 1;
        let a = c.nodes_a;
        let b = c.nodes_b;
        cohesive.nodes.push([a[0], a[1], a[2], b[0], b[1], b[2]]);
        cohesive.x0.push(a.map(|v| mesh.nodes[v as usize]));
        cohesive.weight.push(c.area / 3.0);
        let s = spec.strength[*e as usize];
        cohesive.strength.extend([s; POINTS]);
        let c = spec.scale.get(*e as usize).copied();
        // Eq. (4) at the element's penalty: delta^0 = s / (c K).
        let (d1, ds) = spec.law.pure_onsets(s / c.unwrap_or(1.0));
        cohesive.limit2.push(d1.min(ds).powi(2));
        cohesive.scale.extend(c);
    }
    let mut start = 0;
    for (part, count) in parts.iter_mut().zip(&counts) {
        part.cohesive = start..start + count;
        start += count;
    }
    let cross_cohesive = start;
    for (part, count) in parts.iter_mut().zip(&counts[n_parts..]) {
        part.cross_cohesive = start..start + count;
        start += count;
    }
    (cohesive, cross_cohesive)
}

/// The slots of the elements crossing parts (4 per crossing tet, then 6
/// per crossing cohesive element, part by part) and what each part's
/// nodes gather, `[node - part's first node, slot]` in slot order; sets
/// the parts' `cross_tets`, `slots` and `gather` ranges and returns the
/// number of slots.
pub fn slots(
    mesh: &CohesiveMesh,
    cohesive: &Cohesive,
    owner: &[u32],
    cross_tets: &[u32],
    parts: &mut [Part],
) -> (usize, Vec<[u32; 2]>) {
    let node_starts: Vec<u32> = parts.iter().map(|p| p.nodes.start as u32).collect();
    let mut slot = 0;
    let mut gathers: Vec<Vec<[u32; 2]>> = vec![Vec::new(); parts.len()];
    let mut take = |nodes: &[u32], slot: &mut usize| {
        for v in nodes {
            let q = owner[*v as usize] as usize;
            gathers[q].push([*v - node_starts[q], *slot as u32]);
            *slot += 1;
        }
    };
    for part in parts.iter_mut() {
        let first = slot;
        part.cross_tets = cross_tets.partition_point(|t| (*t as usize) < part.tets.start)
            ..cross_tets.partition_point(|t| (*t as usize) < part.tets.end);
        for t in &cross_tets[part.cross_tets.clone()] {
            take(&mesh.tets[*t as usize], &mut slot);
        }
        for e in part.cross_cohesive.clone() {
            take(&cohesive.nodes[e], &mut slot);
        }
        part.slots = first..slot;
    }
    let mut gather = Vec::with_capacity(slot);
    for (part, g) in parts.iter_mut().zip(gathers) {
        part.gather = gather.len()..gather.len() + g.len();
        gather.extend(g);
    }
    (slot, gather)
}
