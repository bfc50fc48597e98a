//! Python bindings of hfdem (module `hfdem._hfdem`, wrapped by the
//! `hfdem` package): the cohesive law as a vectorised call over numpy
//! arrays, the Eq. (8) facet-strength sampler, mesh statistics, and runs
//! of a scene. Every entry point validates its input once and raises
//! `hfdem.HfdemError` (a `ValueError`) with the message the CLI prints.

use std::path::{Path, PathBuf};

use hfdem::mesh_command::{MeshArgs, build as build_mesh};
use hfdem::run::{Progress, Quiet};
use hfdem::scene::Scene;
use hfdem_kernel::{
    CohesiveLaw, CohesiveState, LawParams, MixedMode, Opening, PointStatus, Softening, Weibull, WeibullParams,
};
use numpy::{
    IntoPyArray, PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2,
    PyUntypedArrayMethods,
};
use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

create_exception!(
    _hfdem,
    HfdemError,
    PyValueError,
    "An input hfdem refuses, or a run that failed."
);

fn error(message: impl std::fmt::Display) -> PyErr {
    HfdemError::new_err(message.to_string())
}

/// The cohesive law of Eqs. (1)-(6) (docs/theory.md), validated once.
#[pyclass(module = "hfdem._hfdem", frozen)]
struct Law {
    law: CohesiveLaw<f64>,
}

#[pymethods]
impl Law {
    /// Table 1 of the paper by default; `softening` is "linear" or
    /// "printed_eq2", `mixed_mode` "power_law" (Eq. 5, exponent gamma) or
    /// "benzeggagh_kenane" (exponent eta).
    #[new]
    #[pyo3(signature = (
        normal_stiffness = 4.6e7, shear_stiffness = 4.6e7, normal_strength = 440.0,
        shear_strength = 440.0, normal_toughness = 0.04, shear_toughness = 0.04,
        exponent = 2.0, softening = "linear", mixed_mode = "power_law"
    ))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        normal_stiffness: f64,
        shear_stiffness: f64,
        normal_strength: f64,
        shear_strength: f64,
        normal_toughness: f64,
        shear_toughness: f64,
        exponent: f64,
        softening: &str,
        mixed_mode: &str,
    ) -> PyResult<Self> {
        let softening = match softening {
            "linear" => Softening::Linear,
            "printed_eq2" => Softening::PrintedEq2,
            other => {
                return Err(error(format!(
                    "softening: `{other}`: expected \"linear\" or \"printed_eq2\""
                )));
            }
        };
        let mixed_mode = match mixed_mode {
            "power_law" => MixedMode::PowerLaw,
            "benzeggagh_kenane" => MixedMode::BenzeggaghKenane,
            other => {
                return Err(error(format!(
                    "mixed_mode: `{other}`: expected \"power_law\" or \"benzeggagh_kenane\""
                )));
            }
        };
        let params = LawParams {
            normal_stiffness,
            shear_stiffness,
            normal_strength,
            shear_strength,
            normal_toughness,
            shear_toughness,
            exponent,
            mixed_mode,
        };
        CohesiveLaw::new(params, softening)
            .map(|law| Law { law })
            .map_err(error)
    }

    /// The largest admissible facet normal strength (MPa).
    #[getter]
    fn strength_limit(&self) -> f64 {
        self.law.strength_limit()
    }

    /// Eqs. (1)-(6) at N points, bit for bit the Rust `integrate_block`:
    /// `opening` (N, 3) local openings (mm: normal, shear 1, shear 2),
    /// `strength` a float or (N,) facet normal strengths (MPa), `state`
    /// (N, 3) start-of-step states (delta_max in mm, D, G in N/mm; zeros
    /// if None). Returns (traction (N, 3) in MPa, new state (N, 3),
    /// status (N,) int32: 0 ok, 1 non-finite opening, 2 inadmissible
    /// strength; a rejected point keeps its state and has zero traction).
    /// The GIL is released while the points run.
    #[pyo3(signature = (opening, strength, state = None))]
    #[allow(clippy::type_complexity)]
    fn update<'py>(
        &self,
        py: Python<'py>,
        opening: PyReadonlyArray2<'py, f64>,
        strength: &Bound<'py, PyAny>,
        state: Option<PyReadonlyArray2<'py, f64>>,
    ) -> PyResult<(
        Bound<'py, PyArray2<f64>>,
        Bound<'py, PyArray2<f64>>,
        Bound<'py, PyArray1<i32>>,
    )> {
        let openings = Rows::of(&opening, "opening", None)?;
        let n = openings.len();
        let one = strength.extract::<f64>().ok();
        let many: Option<PyReadonlyArray1<'py, f64>> = match one {
            Some(_) => None,
            None => Some(
                strength
                    .extract()
                    .map_err(|_| error("strength: expected a float or a 1-D float array"))?,
            ),
        };
        let strengths: Strengths<'_> = match (&one, &many) {
            (Some(s), _) => Strengths::One(*s),
            (None, Some(a)) => {
                if a.len() != n {
                    return Err(error(format!("strength: {} values for {n} points", a.len())));
                }
                match a.as_slice() {
                    Ok(s) => Strengths::Many(std::borrow::Cow::Borrowed(s)),
                    Err(_) => Strengths::Many(std::borrow::Cow::Owned(a.as_array().to_vec())),
                }
            }
            (None, None) => unreachable!("strength extracted above"),
        };
        let old = match &state {
            None => None,
            Some(st) => Some(Rows::of(st, "state", Some(n))?),
        };
        let traction = PyArray2::<f64>::zeros(py, [n, 3], false);
        let new = PyArray2::<f64>::zeros(py, [n, 3], false);
        let status = PyArray1::<i32>::zeros(py, n, false);
        // SAFETY: the three arrays were just created here, C-contiguous,
        // and no other reference to them exists while these slices live.
        let (t_out, s_out, k_out) =
            unsafe { (traction.as_slice_mut(), new.as_slice_mut(), status.as_slice_mut()) };
        let (t_out, s_out, k_out) = (
            t_out.map_err(error)?,
            s_out.map_err(error)?,
            k_out.map_err(error)?,
        );
        let law = self.law;
        py.detach(|| {
            for p in 0..n {
                let o = openings.row(p);
                let opening = Opening {
                    normal: o[0],
                    shear1: o[1],
                    shear2: o[2],
                };
                let st = old.as_ref().map_or([0.0; 3], |r| r.row(p));
                let old = CohesiveState {
                    max_opening: st[0],
                    damage: st[1],
                    dissipated: st[2],
                };
                let up = law.update(strengths.at(p), &old, &opening);
                t_out[3 * p..3 * p + 3].copy_from_slice(&[
                    up.traction.normal,
                    up.traction.shear1,
                    up.traction.shear2,
                ]);
                s_out[3 * p..3 * p + 3].copy_from_slice(&[
                    up.state.max_opening,
                    up.state.damage,
                    up.state.dissipated,
                ]);
                k_out[p] = match up.status {
                    PointStatus::Ok => 0,
                    PointStatus::NonFinite => 1,
                    PointStatus::InvalidStrength => 2,
                };
            }
        });
        Ok((traction, new, status))
    }
}

/// The strengths of a call: one for every point, or one each.
enum Strengths<'a> {
    One(f64),
    Many(std::borrow::Cow<'a, [f64]>),
}

impl Strengths<'_> {
    fn at(&self, p: usize) -> f64 {
        match self {
            Strengths::One(s) => *s,
            Strengths::Many(v) => v[p],
        }
    }
}

/// The rows of an (N, 3) array: the caller's memory when C-contiguous,
/// else a copy.
struct Rows<'a> {
    data: std::borrow::Cow<'a, [f64]>,
}

impl<'a> Rows<'a> {
    fn of(a: &'a PyReadonlyArray2<'_, f64>, name: &str, n: Option<usize>) -> PyResult<Self> {
        let shape = a.shape();
        let ok = shape.len() == 2 && shape[1] == 3 && n.is_none_or(|n| shape[0] == n);
        if !ok {
            let want = n.map_or("(N, 3)".to_string(), |n| format!("({n}, 3)"));
            return Err(error(format!("{name}: shape {shape:?}, expected {want}")));
        }
        let data = match a.as_slice() {
            Ok(s) => std::borrow::Cow::Borrowed(s),
            Err(_) => std::borrow::Cow::Owned(a.as_array().iter().copied().collect()),
        };
        Ok(Rows { data })
    }

    fn len(&self) -> usize {
        self.data.len() / 3
    }

    fn row(&self, p: usize) -> [f64; 3] {
        [self.data[3 * p], self.data[3 * p + 1], self.data[3 * p + 2]]
    }
}

/// Eq. (8) strengths (MPa) of facets `first`, `first + 1`, ... with
/// reference areas `area` (mm^2): what `hfdem run` samples for its
/// cohesive elements with scene seed `seed` (before capping at the law's
/// limit). Table 1 defaults.
#[pyfunction]
#[pyo3(signature = (area, seed, first = 0, m0 = 11.0, sigma0 = 440.0, a0 = 0.013, ma = -11.0))]
#[allow(clippy::too_many_arguments)]
fn facet_strengths<'py>(
    py: Python<'py>,
    area: PyReadonlyArray1<'py, f64>,
    seed: u64,
    first: u64,
    m0: f64,
    sigma0: f64,
    a0: f64,
    ma: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let weibull = Weibull::new(WeibullParams {
        modulus: m0,
        scale: sigma0,
        ref_area: a0,
        area_modulus: ma,
    })
    .map_err(error)?;
    let areas = area.as_array().to_vec();
    let mut out = vec![0.0; areas.len()];
    if let Err(e) = weibull.facet_strengths(seed, first, &areas, &mut out) {
        let bad = areas.iter().position(|a| !(a.is_finite() && *a > 0.0));
        return Err(error(match bad {
            Some(i) => format!("area[{i}] = {}: {e}", areas[i]),
            None => e.to_string(),
        }));
    }
    Ok(out.into_pyarray(py))
}

/// Statistics of a mesh, as `hfdem mesh --json` prints them: a Table 2
/// case (1-4), a box of size `h` (mm), or a Gmsh file.
#[pyfunction]
#[pyo3(signature = (case = None, h = None, mesh = None, lx = 1.5, ly = 0.5, lz = 2.5, seed = 0, structured = false))]
#[allow(clippy::too_many_arguments)]
fn mesh_stats_json(
    py: Python<'_>,
    case: Option<u8>,
    h: Option<f64>,
    mesh: Option<PathBuf>,
    lx: f64,
    ly: f64,
    lz: f64,
    seed: u64,
    structured: bool,
) -> PyResult<String> {
    if case.is_some_and(|c| !(1..=4).contains(&c)) {
        return Err(error("case: expected 1, 2, 3 or 4 (Table 2)"));
    }
    let args = MeshArgs {
        case,
        lx,
        ly,
        lz,
        h,
        seed,
        structured,
        disk_diameter: None,
        disk_thickness: None,
        mesh,
        vtu: None,
        json: true,
    };
    let report = py
        .detach(move || build_mesh(&args).map(|(_, r)| r))
        .map_err(error)?;
    serde_json::to_string(&report).map_err(error)
}

/// Reports a run's progress on stderr now and then.
struct Stderr {
    last: std::time::Instant,
}

impl Progress for Stderr {
    fn update(&mut self, strain: f64, stress: f64, step: u64) {
        if self.last.elapsed().as_secs_f64() > 0.5 {
            eprintln!("hfdem: step {step}, strain {strain:.4e}, stress {stress:.2} MPa");
            self.last = std::time::Instant::now();
        }
    }
}

/// A scene from a TOML file (`path`) or from the JSON text of a dict
/// (`json`), through the CLI's reader and checks (the same messages).
fn scene_of(path: Option<&str>, json: Option<&str>) -> PyResult<Scene> {
    match (path, json) {
        (Some(p), None) => Scene::read(Path::new(p)).map_err(error),
        (None, Some(j)) => {
            let value: serde_json::Value = serde_json::from_str(j).map_err(error)?;
            let text = toml::to_string(&value).map_err(|e| error(format!("scene: {e}")))?;
            Scene::from_toml(&text, Path::new("<dict>")).map_err(error)
        }
        _ => Err(error("give a scene path or a dict")),
    }
}

/// Runs a scene (a TOML path, or a dict's JSON) to its end with the GIL
/// released; returns (the curve as a JSON object of columns, the
/// summary as JSON). `write` writes the run's own outputs to
/// `output.dir` as `hfdem run` does.
#[pyfunction]
#[pyo3(signature = (path = None, json = None, progress = false, write = false))]
fn run_json(
    py: Python<'_>,
    path: Option<&str>,
    json: Option<&str>,
    progress: bool,
    write: bool,
) -> PyResult<(String, String)> {
    let scene = scene_of(path, json)?;
    let result = py
        .detach(move || {
            if progress {
                let mut p = Stderr {
                    last: std::time::Instant::now(),
                };
                hfdem::run::run(&scene, &mut p, write)
            } else {
                hfdem::run::run(&scene, &mut Quiet, write)
            }
        })
        .map_err(error)?;
    let col = |f: fn(&hfdem::output::Row) -> f64| result.rows.iter().map(f).collect::<Vec<f64>>();
    let curve = serde_json::json!({
        "step": col(|r| r.step as f64),
        "time": col(|r| r.time),
        "strain": col(|r| r.strain),
        "stress": col(|r| r.stress),
        "bottom_stress": col(|r| r.bottom_stress),
        "damaged": col(|r| r.damaged as f64),
        "failed": col(|r| r.failed as f64),
    });
    let summary = serde_json::to_string(&result.summary).map_err(error)?;
    Ok((curve.to_string(), summary))
}

/// The extension module behind the `hfdem` package.
#[pymodule]
fn _hfdem(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Law>()?;
    m.add_function(wrap_pyfunction!(facet_strengths, m)?)?;
    m.add_function(wrap_pyfunction!(mesh_stats_json, m)?)?;
    m.add_function(wrap_pyfunction!(run_json, m)?)?;
    m.add("HfdemError", m.py().get_type::<HfdemError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
