//! `hfdem mesh`: makes (or reads) a mesh, inserts cohesive elements
//! everywhere and reports what Table 2 reports and more; optionally writes
//! the mesh as VTU for ParaView.

use std::path::PathBuf;
use std::time::Instant;

use serde::Serialize;

use crate::Error;
use crate::gmsh::{ReadReport, read_msh};
use crate::insertion::{Region, insert};
use crate::mesh::{
    BoxMethod, BoxSpec, DiskSpec, MeshStats, PAPER_CASES, TetMesh, box_mesh, disk_mesh, paper_case,
};
use crate::vtu::{Encoding, Field, Vtu};

/// Arguments of `hfdem mesh`.
#[derive(Debug, Clone, clap::Args)]
pub struct MeshArgs {
    /// Table 2 case 1..4: the 1.5 x 0.5 x 2.5 mm specimen at that case's
    /// average facet area.
    #[arg(long, value_parser = clap::value_parser!(u8).range(1..=4), conflicts_with_all = ["mesh", "h"])]
    pub case: Option<u8>,
    /// Box size along x (mm).
    #[arg(long, default_value_t = 1.5)]
    pub lx: f64,
    /// Box size along y (mm).
    #[arg(long, default_value_t = 0.5)]
    pub ly: f64,
    /// Box size along z (mm).
    #[arg(long, default_value_t = 2.5)]
    pub lz: f64,
    /// Target cell size of the box mesher (mm).
    #[arg(long)]
    pub h: Option<f64>,
    /// Seed of the box mesher.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Cubes split into six tets instead of the unstructured mesh.
    #[arg(long)]
    pub structured: bool,
    /// Mesh a Brazilian disk of this diameter (mm; axis y, loaded
    /// diameter z) instead of a box; default `--h` D/16.
    #[arg(long, value_name = "D", requires = "disk_thickness", conflicts_with_all = ["case", "mesh", "structured"])]
    pub disk_diameter: Option<f64>,
    /// Thickness of the Brazilian disk (mm).
    #[arg(long, value_name = "T", requires = "disk_diameter")]
    pub disk_thickness: Option<f64>,
    /// Read this Gmsh file (MSH 4.1 or 2.2, ASCII) instead of meshing a box.
    #[arg(long, value_name = "FILE.msh")]
    pub mesh: Option<PathBuf>,
    /// Write the mesh (with the physical tag and radius ratio per tet) as VTU.
    #[arg(long, value_name = "OUT.vtu")]
    pub vtu: Option<PathBuf>,
    /// Print the report as JSON.
    #[arg(long)]
    pub json: bool,
}

/// What `hfdem mesh` reports.
#[derive(Debug, Clone, Serialize)]
pub struct MeshReport {
    /// Where the mesh came from.
    pub source: String,
    /// The box spec, if the box mesher made it.
    pub spec: Option<BoxSpec>,
    /// The disk spec, if the disk mesher made it.
    pub disk: Option<DiskSpec>,
    /// The Table 2 case, if one was asked for.
    pub case: Option<u8>,
    /// The Table 2 target average facet area (mm^2), for `--case`.
    pub target_facet_area: Option<f64>,
    /// Mesh statistics.
    pub stats: MeshStats,
    /// Cohesive elements under full insertion.
    pub cohesive: usize,
    /// Nodes after splitting.
    pub split_nodes: usize,
    /// Gmsh reader report, for `--mesh`.
    pub gmsh: Option<ReadReport>,
    /// Time to make or read the mesh (s).
    pub mesh_seconds: f64,
    /// Time for the cohesive insertion (s).
    pub insert_seconds: f64,
}

/// Makes the mesh the arguments ask for.
pub fn build(args: &MeshArgs) -> Result<(TetMesh, MeshReport), Error> {
    let t0 = Instant::now();
    let mut disk = None;
    let (mesh, spec, gmsh, source) = if let Some(path) = &args.mesh {
        let g = read_msh(path)?;
        (g.mesh, None, Some(g.report), path.display().to_string())
    } else if let (Some(d), Some(t)) = (args.disk_diameter, args.disk_thickness) {
        let spec = DiskSpec {
            diameter: d,
            thickness: t,
            h: args.h.unwrap_or(d / 16.0),
            seed: args.seed,
        };
        disk = Some(spec);
        (disk_mesh(&spec)?, None, None, "disk mesher".to_string())
    } else {
        let mut spec = match args.case {
            Some(c) => paper_case(c, args.seed)?,
            None => BoxSpec {
                lx: args.lx,
                ly: args.ly,
                lz: args.lz,
                h: args.h.ok_or_else(|| Error::InvalidValue {
                    field: "h".into(),
                    reason: "give --case 1..4, --h SIZE or --mesh FILE.msh".into(),
                })?,
                seed: args.seed,
                method: BoxMethod::Unstructured,
            },
        };
        if args.structured {
            spec.method = BoxMethod::Structured;
        }
        (box_mesh(&spec)?, Some(spec), None, "box mesher".to_string())
    };
    mesh.validate()?;
    let mesh_seconds = t0.elapsed().as_secs_f64();
    let t1 = Instant::now();
    let coh = insert(&mesh, &Region::All)?;
    let insert_seconds = t1.elapsed().as_secs_f64();
    let stats = mesh.stats();
    let report = MeshReport {
        source,
        spec,
        disk,
        case: args.case,
        target_facet_area: args.case.and_then(|c| {
            PAPER_CASES
                .iter()
                .find(|p| p.case == c)
                .map(|p| p.mean_facet_area)
        }),
        stats,
        cohesive: coh.cohesive.len(),
        split_nodes: coh.nodes.len(),
        gmsh,
        mesh_seconds,
        insert_seconds,
    };
    Ok((mesh, report))
}

/// Human-readable report.
pub fn format_report(r: &MeshReport) -> String {
    use std::fmt::Write;
    let s = &r.stats;
    let mut o = String::new();
    let _ = writeln!(o, "mesh from {}", r.source);
    if let Some(spec) = &r.spec {
        let _ = writeln!(
            o,
            "  box {} x {} x {} mm, h = {} mm, seed {}, {:?}",
            spec.lx, spec.ly, spec.lz, spec.h, spec.seed, spec.method
        );
    }
    if let Some(d) = &r.disk {
        let _ = writeln!(
            o,
            "  disk D = {} mm, t = {} mm (axis y, loaded diameter z), h = {} mm, seed {}; volume {:+.2} % of pi D^2 t / 4",
            d.diameter,
            d.thickness,
            d.h,
            d.seed,
            100.0 * (s.volume / (std::f64::consts::PI * d.diameter * d.diameter * d.thickness / 4.0) - 1.0)
        );
    }
    if let Some(g) = &r.gmsh {
        let _ = writeln!(
            o,
            "  MSH {}: skipped {} non-tet elements {:?}, reoriented {} inverted tets, dropped {} nodes",
            g.version,
            g.skipped_total(),
            g.skipped,
            g.reoriented,
            g.dropped_nodes
        );
    }
    let _ = writeln!(o, "  nodes                {}", s.nodes);
    let _ = writeln!(o, "  tets                 {}", s.tets);
    let _ = writeln!(
        o,
        "  facets               {} ({} interior, {} boundary)",
        s.facets, s.interior_facets, s.boundary_facets
    );
    let _ = writeln!(
        o,
        "  cohesive elements    {} ({} split nodes)",
        r.cohesive, r.split_nodes
    );
    let _ = writeln!(o, "  volume               {:.6} mm^3", s.volume);
    let _ = writeln!(
        o,
        "  mean edge length     {:.5} mm (average mesh size)",
        s.mean_edge
    );
    let _ = writeln!(
        o,
        "  min / max edge       {:.5} / {:.5} mm",
        s.min_edge, s.max_edge
    );
    let _ = write!(
        o,
        "  mean facet area      {:.6} mm^2 (interior)",
        s.mean_facet_area
    );
    if let (Some(c), Some(t)) = (r.case, r.target_facet_area) {
        let _ = write!(
            o,
            "; Table 2 case {c}: {t} mm^2 ({:+.1} %)",
            100.0 * (s.mean_facet_area / t - 1.0)
        );
    }
    let _ = writeln!(o);
    let _ = writeln!(
        o,
        "  min / max facet area {:.3e} / {:.3e} mm^2",
        s.min_facet_area, s.max_facet_area
    );
    let _ = writeln!(
        o,
        "  dihedral angles      {:.2} .. {:.2} deg",
        s.min_dihedral_deg, s.max_dihedral_deg
    );
    let _ = writeln!(
        o,
        "  radius ratio         min {:.3}, mean {:.3}",
        s.min_radius_ratio, s.mean_radius_ratio
    );
    for (i, n) in s.radius_ratio_histogram.iter().enumerate() {
        let _ = writeln!(
            o,
            "    [{:.1}, {:.1}) {:>8}",
            i as f64 / 10.0,
            (i + 1) as f64 / 10.0,
            n
        );
    }
    let _ = writeln!(
        o,
        "  time: mesh {:.3} s, insertion {:.3} s",
        r.mesh_seconds, r.insert_seconds
    );
    o
}

/// Runs `hfdem mesh`.
pub fn run(args: &MeshArgs) -> Result<(), Error> {
    let (mesh, report) = build(args)?;
    if let Some(path) = &args.vtu {
        let rr: Vec<f64> = (0..mesh.tets.len())
            .map(|t| crate::mesh::radius_ratio(mesh.tet_points(t)))
            .collect();
        Vtu::new(&mesh.nodes, &mesh.tets)
            .cell("tag", Field::Int(&mesh.tags))
            .cell("radius_ratio", Field::Scalar(&rr))
            .write(path, Encoding::Base64)?;
    }
    if args.json {
        let s = serde_json::to_string_pretty(&report).map_err(|e| Error::InvalidValue {
            field: "json".into(),
            reason: e.to_string(),
        })?;
        println!("{s}");
    } else {
        print!("{}", format_report(&report));
        if let Some(path) = &args.vtu {
            println!("wrote {}", path.display());
        }
    }
    Ok(())
}
