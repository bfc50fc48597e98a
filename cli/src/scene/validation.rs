//! The checks of a scene's values: impossible values are errors naming the
//! field.

use super::Scene;
use crate::Error;
use crate::insertion::Region;

fn invalid(field: &str, reason: impl Into<String>) -> Error {
    Error::InvalidValue {
        field: field.into(),
        reason: reason.into(),
    }
}

/// `x` as a message shows it: plain where that is short, else in
/// scientific notation (1e300, not three hundred digits).
fn show(x: f64) -> String {
    let plain = format!("{x}");
    if plain.len() > 12 { format!("{x:e}") } else { plain }
}

fn positive(field: &str, x: f64) -> Result<(), Error> {
    if x.is_finite() && x > 0.0 {
        Ok(())
    } else {
        Err(invalid(field, format!("{} must be finite and positive", show(x))))
    }
}

/// Finite `x` in `[lo, hi]` (`unit` for the message): the range of the
/// materials and specimens the code is for, so that absurd but finite
/// values are refused before they overflow or underflow in the set-up.
fn in_range(field: &str, x: f64, lo: f64, hi: f64, unit: &str) -> Result<(), Error> {
    if x.is_finite() && (lo..=hi).contains(&x) {
        Ok(())
    } else {
        Err(invalid(
            field,
            format!("{} {unit} is outside [{lo:e}, {hi:e}] {unit}", show(x)),
        ))
    }
}

/// Specimen sides (mm): 0.1 um to 10 m.
pub const LENGTH_RANGE: (f64, f64) = (1e-4, 1e4);
/// Young's modulus (MPa): 1 kPa to 10 TPa.
pub const MODULUS_RANGE: (f64, f64) = (1e-3, 1e7);
/// Density (t/mm^3): 1e-3 to 1e6 kg/m^3.
pub const DENSITY_RANGE: (f64, f64) = (1e-15, 1e-6);
/// Tets per mm^3 of an unstructured box mesh of cell size h: a regular
/// tet of edge h has volume h^3 / (6 sqrt 2), so about 8.5 / h^3.
pub const TETS_PER_CELL_VOLUME: f64 = 8.5;
/// Bytes per tet of a fully cohesive model and its set-up (measured:
/// 1.6 kB per tet for the model alone on Case 1; the mesher and the
/// insertion hold more while they run), for the up-front memory check.
pub const BYTES_PER_TET: f64 = 4096.0;

/// Available memory (bytes) as Linux reports it, if it does.
fn available_memory() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024.0)
}

/// The most flaws a specimen may expect (`lambda V`): beyond it the flaw
/// model's set-up would take minutes and memory for nothing a mesh can
/// resolve.
pub const MAX_EXPECTED_FLAWS: f64 = 1e7;

impl Scene {
    /// The flaw model's checks (docs/theory.md#flaw-model): `[flaws]`
    /// values finite and positive, only with `strength_model = "flaws"`,
    /// and a flaw count the set-up can afford.
    fn validate_flaws(&self) -> Result<(), Error> {
        positive("flaws.ref_volume", self.flaws.ref_volume)?;
        positive("flaws.intrinsic_ratio", self.flaws.intrinsic_ratio)?;
        if self.strength_model != super::StrengthModel::Flaws {
            if !self.flaws.is_default() {
                return Err(invalid(
                    "flaws",
                    "applies to strength_model = \"flaws\" only; set it or drop the [flaws] section",
                ));
            }
            return Ok(());
        }
        let p = self.flaw_params().validated()?;
        let s = &self.specimen;
        let n = p.expected_count([s.lx, s.ly, s.lz]);
        if !(n <= MAX_EXPECTED_FLAWS) {
            return Err(invalid(
                "flaws.intrinsic_ratio",
                format!(
                    "gives {n:.3e} expected flaws in the specimen (lambda V, docs/theory.md#flaw-model), \
                     more than {MAX_EXPECTED_FLAWS:e}; lower it or raise flaws.ref_volume"
                ),
            ));
        }
        Ok(())
    }

    /// Rejects impossible values, naming the field.
    pub fn validate(&self) -> Result<(), Error> {
        let s = &self.specimen;
        let (lo, hi) = LENGTH_RANGE;
        in_range("specimen.lx", s.lx, lo, hi, "mm")?;
        in_range("specimen.ly", s.ly, lo, hi, "mm")?;
        in_range("specimen.lz", s.lz, lo, hi, "mm")?;
        if self.mesh.file.is_none() {
            if let Some(h) = self.mesh.h {
                positive("mesh.h", h)?;
                if h > s.lx.min(s.ly).min(s.lz) {
                    return Err(invalid(
                        "mesh.h",
                        format!("{h} mm is larger than the specimen's smallest side"),
                    ));
                }
                let tets = TETS_PER_CELL_VOLUME * s.lx * s.ly * s.lz / (h * h * h);
                // Node ids are u32: each tet owns its 4 nodes once split.
                if tets * 4.0 > f64::from(u32::MAX) {
                    return Err(invalid(
                        "mesh.h",
                        format!("{h} mm gives about {tets:.3e} tets, beyond the 2^32 node ids of the model"),
                    ));
                }
                if let Some(free) = available_memory()
                    && tets * BYTES_PER_TET > free
                {
                    return Err(invalid(
                        "mesh.h",
                        format!(
                            "{h} mm gives about {tets:.3e} tets, about {:.1} GB at {BYTES_PER_TET} bytes per tet, \
                             more than the {:.1} GB available",
                            tets * BYTES_PER_TET / 1e9,
                            free / 1e9
                        ),
                    ));
                }
            } else if !(1..=4).contains(&self.mesh.case) {
                return Err(invalid(
                    "mesh.case",
                    format!("{} is not a Table 2 case (1..4)", self.mesh.case),
                ));
            }
        }
        let m = &self.material;
        in_range(
            "material.youngs_modulus",
            m.youngs_modulus,
            MODULUS_RANGE.0,
            MODULUS_RANGE.1,
            "MPa",
        )?;
        in_range(
            "material.density",
            m.density,
            DENSITY_RANGE.0,
            DENSITY_RANGE.1,
            "t/mm^3",
        )?;
        if !(m.poisson_ratio > -1.0 && m.poisson_ratio < 0.5) {
            return Err(invalid(
                "material.poisson_ratio",
                format!("{} must lie in (-1, 0.5)", m.poisson_ratio),
            ));
        }
        self.cohesive.law().map_err(|e| {
            use hfdem_kernel::LawError as L;
            let field = match e {
                L::NormalStiffness => "cohesive.normal_stiffness",
                L::ShearStiffness => "cohesive.shear_stiffness",
                L::NormalStrength => "cohesive.normal_strength",
                L::ShearStrength => "cohesive.shear_strength",
                L::NormalToughness => "cohesive.normal_toughness",
                L::ShearToughness => "cohesive.shear_toughness",
                L::Exponent => "cohesive.exponent",
                L::MixedMode => "cohesive.mixed_mode",
                L::ShearFriction => "cohesive.shear_friction",
                L::Range | L::SnapBack => "cohesive",
            };
            invalid(field, e.to_string())
        })?;
        hfdem_kernel::Weibull::new(self.weibull.params()).map_err(|e| invalid("weibull", e.to_string()))?;
        self.validate_flaws()?;
        let l = &self.loading;
        if !l.velocity.is_finite() || l.velocity == 0.0 {
            return Err(invalid(
                "loading.velocity",
                format!("{} must be finite and non-zero", l.velocity),
            ));
        }
        // A drive at a tenth of the bar wave speed c = sqrt(E / rho) sends a
        // stress wave of 0.1 E into the specimen (rho c v): no tension test,
        // and far above the rates any study here runs (2.5e5 mm/s at most,
        // 0.027 c with Table 1).
        let wave_speed = (m.youngs_modulus / m.density).sqrt();
        for (field, v) in [
            ("loading.velocity", l.velocity),
            ("loading.fast_velocity", l.fast_velocity),
        ] {
            if v.abs() >= 0.1 * wave_speed {
                return Err(invalid(
                    field,
                    format!(
                        "{} mm/s is not small against the bar wave speed sqrt(E / rho) = {wave_speed:.4e} mm/s: \
                         keep |v| below 0.1 x that, {:.4e} mm/s",
                        show(v),
                        0.1 * wave_speed
                    ),
                ));
            }
        }
        if !(l.ramp_time.is_finite() && l.ramp_time >= 0.0) {
            return Err(invalid("loading.ramp_time", "must be finite and >= 0"));
        }
        if !l.fast_velocity.is_finite() || (l.fast_velocity != 0.0 && l.fast_velocity * l.velocity < 0.0) {
            return Err(invalid(
                "loading.fast_velocity",
                format!(
                    "{} must be finite and 0 (off) or of the sign of loading.velocity",
                    l.fast_velocity
                ),
            ));
        }
        if l.initial == super::InitialVelocity::Linear && l.ramp_time > 0.0 {
            return Err(invalid(
                "loading.initial",
                "`linear` starts at the drive's velocity, which a ramp (loading.ramp_time > 0) sets to 0; use one or the other",
            ));
        }
        if !(l.slow_down_time.is_finite() && l.slow_down_time >= 0.0) {
            return Err(invalid("loading.slow_down_time", "must be finite and >= 0"));
        }
        if !(l.stop_fraction >= 0.0 && l.stop_fraction < 1.0) {
            return Err(invalid("loading.stop_fraction", "must lie in [0, 1)"));
        }
        positive("loading.end_strain", l.end_strain)?;
        if !(l.post_peak_strain.is_finite() && l.post_peak_strain >= 0.0) {
            return Err(invalid("loading.post_peak_strain", "must be finite and >= 0"));
        }
        if !(l.end_time.is_finite() && l.end_time >= 0.0) {
            return Err(invalid("loading.end_time", "must be finite and >= 0"));
        }
        let t = &self.time;
        if !(t.safety > 0.0 && t.safety <= 1.0) {
            return Err(invalid("time.safety", format!("{} must lie in (0, 1]", t.safety)));
        }
        positive("time.alpha", t.alpha)?;
        positive("time.mass_scaling", t.mass_scaling)?;
        if !(t.young_fraction > 0.0 && t.young_fraction <= 1.0) {
            return Err(invalid(
                "time.young_fraction",
                format!("{} must lie in (0, 1]", t.young_fraction),
            ));
        }
        if self.output.rows_per_onset_strain == 0 {
            return Err(invalid("output.rows_per_onset_strain", "must be at least 1"));
        }
        if self.output.energy_every == 0 {
            return Err(invalid("output.energy_every", "must be at least 1"));
        }
        if self.output.checkpoint_every.is_some() && self.cohesive.insertion == super::Insertion::Extrinsic {
            return Err(invalid(
                "output.checkpoint_every",
                "extrinsic insertion changes the mesh as it goes and its checkpoints are not \
                 written yet; drop checkpoint_every or use cohesive.insertion = \"intrinsic\"",
            ));
        }
        if self.cohesive.insertion == super::Insertion::Extrinsic {
            if self.cohesive.softening != super::SofteningScene::Linear {
                return Err(invalid(
                    "cohesive.softening",
                    "extrinsic insertion has linear softening only (its law starts at the strength \
                     and has no elastic branch to pair with Eq. (2) as printed); use \"linear\" \
                     or cohesive.insertion = \"intrinsic\"",
                ));
            }
            if self.cohesive.shear_friction != 0.0 {
                return Err(invalid(
                    "cohesive.shear_friction",
                    "the pressure-dependent shear onset is a property of the intrinsic law; drop \
                     shear_friction or use cohesive.insertion = \"intrinsic\"",
                ));
            }
            if self.cohesive.mixed_mode != super::MixedModeScene::PowerLaw {
                return Err(invalid(
                    "cohesive.mixed_mode",
                    "extrinsic insertion has the power law of Eq. (5) only; use \"power_law\" \
                     or cohesive.insertion = \"intrinsic\"",
                ));
            }
            hfdem_kernel::ExtrinsicLaw::new(self.cohesive.params()).map_err(|e| {
                invalid(
                    "cohesive.shear_strength",
                    format!("the extrinsic law refuses tau_0/sigma_0 of these parameters: {e}"),
                )
            })?;
        }
        if self.cohesive.inserted_law != super::InsertedLaw::Rigid
            && self.cohesive.insertion != super::Insertion::Extrinsic
        {
            return Err(invalid(
                "cohesive.inserted_law",
                "applies to extrinsic insertion only; set cohesive.insertion = \"extrinsic\" or drop it",
            ));
        }
        if self.cohesive.penalty == super::PenaltyModel::Scaled {
            if self.cohesive.insertion != super::Insertion::Intrinsic {
                return Err(invalid(
                    "cohesive.penalty",
                    "the scaled penalty applies to intrinsic insertion only (extrinsic elements \
                     enter with the traction of the bulk and add no compliance before); drop it or \
                     set cohesive.insertion = \"intrinsic\"",
                ));
            }
            let a = self.cohesive.penalty_alpha;
            if !(a.is_finite() && a > 0.0) {
                return Err(invalid(
                    "cohesive.penalty_alpha",
                    format!("must be finite and positive (got {a})"),
                ));
            }
        }
        if let Region::Slab { axis, .. } = self.cohesive.region
            && axis > 2
        {
            return Err(invalid("cohesive.region.axis", "must be 0, 1 or 2"));
        }
        self.validate_disk()
    }

    /// The `[disk]` checks (docs/theory.md#brazilian-disk): its values, and
    /// the refusal of what a disk run does not do (a box specimen's mesh,
    /// the top-face drive's options, extrinsic insertion, the flaw model
    /// of a box, f32, checkpoints).
    fn validate_disk(&self) -> Result<(), Error> {
        let Some(d) = &self.disk else { return Ok(()) };
        let (lo, hi) = LENGTH_RANGE;
        in_range("disk.diameter", d.diameter, lo, hi, "mm")?;
        in_range("disk.thickness", d.thickness, lo, hi, "mm")?;
        if let Some(h) = d.h {
            positive("disk.h", h)?;
        }
        let h = d.spacing();
        if h > d.thickness.min(d.diameter / 4.0) {
            return Err(invalid(
                "disk.h",
                format!("{} mm is larger than the thickness or D / 4", show(h)),
            ));
        }
        let tets = TETS_PER_CELL_VOLUME * std::f64::consts::PI * d.diameter * d.diameter * d.thickness
            / (4.0 * h * h * h);
        if tets * 4.0 > f64::from(u32::MAX)
            || available_memory().is_some_and(|free| tets * BYTES_PER_TET > free)
        {
            return Err(invalid(
                "disk.h",
                format!(
                    "{} mm gives about {tets:.3e} tets, more than this machine holds",
                    show(h)
                ),
            ));
        }
        positive("disk.velocity", d.velocity)?;
        let m = &self.material;
        let wave_speed = (m.youngs_modulus / m.density).sqrt();
        if d.velocity >= 0.1 * wave_speed {
            return Err(invalid(
                "disk.velocity",
                format!(
                    "{} mm/s is not small against the bar wave speed {wave_speed:.4e} mm/s",
                    show(d.velocity)
                ),
            ));
        }
        for (field, x) in [
            ("disk.friction", d.friction),
            ("disk.tangent_ratio", d.tangent_ratio),
        ] {
            if !(x.is_finite() && x >= 0.0) {
                return Err(invalid(field, format!("{} must be finite and >= 0", show(x))));
            }
        }
        positive("disk.stiffness_alpha", d.stiffness_alpha)?;
        if !(d.loading_arc_deg > 0.0 && d.loading_arc_deg <= 90.0) {
            return Err(invalid(
                "disk.loading_arc_deg",
                format!("{} must lie in (0, 90] degrees", show(d.loading_arc_deg)),
            ));
        }
        let refuse =
            |field: &str, why: &str| Err(invalid(field, format!("does not apply to a disk scene: {why}")));
        let l = &self.loading;
        let plain = super::Loading::default();
        if self.mesh.file.is_some() {
            return refuse("mesh.file", "the disk is meshed by the disk mesher (disk.h)");
        }
        if self.mesh.structured {
            return refuse("mesh.structured", "the disk mesher is unstructured");
        }
        if self.mesh.h.is_some() {
            return refuse("mesh.h", "the disk's spacing is disk.h");
        }
        if l.ends != plain.ends {
            return refuse("loading.ends", "the platens drive the disk (disk.velocity)");
        }
        if l.initial != plain.initial {
            return refuse("loading.initial", "the disk starts at rest");
        }
        if l.fast_velocity != 0.0 || l.slow_down_time != 0.0 {
            return refuse(
                "loading.fast_velocity",
                "the platens move at disk.velocity throughout",
            );
        }
        if l.ramp_time != 0.0 {
            return refuse(
                "loading.ramp_time",
                "the platens move at disk.velocity throughout",
            );
        }
        if l.velocity != plain.velocity {
            return refuse("loading.velocity", "the platens' speed is disk.velocity");
        }
        if l.post_peak_strain != 0.0 {
            return refuse("loading.post_peak_strain", "the disk stops at its post-peak drop");
        }
        if self.cohesive.insertion != super::Insertion::Intrinsic {
            return refuse("cohesive.insertion", "the disk runs with intrinsic insertion");
        }
        if self.strength_model != super::StrengthModel::Weibull {
            return refuse(
                "strength_model",
                "the flaw model draws its flaws in a box specimen",
            );
        }
        if self.precision != super::Precision::F64 {
            return refuse("precision", "the press loop runs in f64");
        }
        if self.output.checkpoint_every.is_some() {
            return refuse("output.checkpoint_every", "the disk run has no checkpoints");
        }
        Ok(())
    }
}
