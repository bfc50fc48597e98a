//! The insertion study's figures: strength and modulus per case and
//! series, and each case's stress-strain curves.

use std::path::Path;

use super::plan::{InsertionStudy, Series};
use crate::Error;
use crate::study::figures::{Chart, Kind, Series as Line, mean_and_spread, plot};
use crate::study::record::{Measures, Record};
use crate::study::spec::RunSpec;

impl InsertionStudy {
    /// `fig_strength`, `fig_modulus` and `fig_stress_strain_case<N>`.
    pub(super) fn figures(
        &self,
        dir: &Path,
        specs: &[RunSpec],
        records: &[Option<Record>],
    ) -> Result<(), Error> {
        let done = || {
            specs
                .iter()
                .zip(records)
                .filter_map(|(s, r)| Some((s, r.as_ref()?)))
        };
        let lo = f64::from(*self.cases.iter().min().unwrap_or(&1)) - 0.5;
        let hi = f64::from(*self.cases.iter().max().unwrap_or(&4)) + 0.5;
        type Measure = dyn Fn(&Measures) -> Option<f64>;
        let panels: [(&str, &str, &str, &[Series], &Measure); 2] = [
            (
                "fig_strength",
                "tensile strength",
                "MPa",
                &[Series::Intrinsic, Series::Extrinsic],
                &|m| Some(m.strength),
            ),
            ("fig_modulus", "elastic modulus", "GPa", &Series::ALL, &|m| {
                m.modulus.map(|e| e / 1e3)
            }),
        ];
        for (stem, what, unit, series, measure) in panels {
            let mut lines = Vec::new();
            for (k, s) in Series::ALL.iter().enumerate() {
                if !series.contains(s) {
                    continue;
                }
                let offset = 0.08 * (k as f64 - 1.0);
                let groups: Vec<(f64, Vec<f64>)> = self
                    .cases
                    .iter()
                    .map(|&case| {
                        let v = done()
                            .filter(|(spec, _)| spec.series == s.name() && spec.scene.mesh.case == case)
                            .filter_map(|(_, r)| measure(r.measures.as_ref()?))
                            .collect();
                        (f64::from(case) + offset, v)
                    })
                    .collect();
                lines.push(Line {
                    label: format!("{} runs", s.name()),
                    color: k,
                    kind: Kind::Markers,
                    points: groups
                        .iter()
                        .flat_map(|(x, v)| v.iter().map(move |y| (*x, *y)))
                        .collect(),
                });
                lines.extend(mean_and_spread(s.name(), k, &groups));
            }
            let title = format!("{what} per mesh: intrinsic, extrinsic, conforming (mean ± 1 std)");
            let y = format!("{what} ({unit})");
            plot(
                dir,
                stem,
                &Chart {
                    title: &title,
                    x_label: "Table 2 mesh case (1: h = 0.25 mm ... 4: h = 0.075 mm)",
                    y_label: &y,
                    log_x: false,
                    log_y: false,
                    y_from_zero: false,
                    x_range: Some((lo, hi)),
                },
                &lines,
            )?;
        }
        for &case in &self.cases {
            let curves: Vec<Line> = done()
                .filter(|(s, _)| s.scene.mesh.case == case)
                .map(|(s, r)| {
                    let k = Series::ALL.iter().position(|x| x.name() == s.series).unwrap_or(0);
                    r.curve_series(format!("{} seed {}", s.series, s.seed), k)
                })
                .collect();
            if curves.is_empty() {
                continue;
            }
            let title = format!("Direct tension, case {case}: intrinsic, extrinsic, conforming");
            plot(
                dir,
                &format!("fig_stress_strain_case{case}"),
                &Chart {
                    title: &title,
                    x_label: "engineering strain (10^-3)",
                    y_label: "engineering stress (MPa)",
                    log_x: false,
                    log_y: false,
                    y_from_zero: true,
                    x_range: None,
                },
                &curves,
            )?;
        }
        Ok(())
    }
}
