//! Why the mesh study's strengths differ between meshes and between
//! series, and how its moduli change: every sentence computed from the
//! results.

use std::fmt::Write as _;

use super::plan::TABLE2_SIZE_MM;
use super::points::{Context, MeshPoint, SeriesPoints, area_factor};
use crate::study::report::signed_percent;
use crate::study::statistics::Change;

/// Why the strengths differ between meshes and between series: every
/// sentence computed from `series`, every explanation included only when
/// the numbers satisfy its premise.
pub(super) fn explanation(series: &[SeriesPoints], ctx: &Context) -> String {
    let mut out = String::from(
        "Eq. (8) multiplies the strength scale of a facet of area A by (A/A0)^(-1/m_a). Each line compares that factor at the meshes' measured mean facet areas with the measured strengths. A change within twice its standard error (that of two independent means: runs that share a seed are correlated, so it overstates the scatter) is called not resolved and explained by nothing.\n\n",
    );
    for s in series {
        let Some((first, last)) = s.ends() else {
            continue;
        };
        let f1 = area_factor(first.facet_area, ctx.ref_area, s.area_modulus);
        let f2 = area_factor(last.facet_area, ctx.ref_area, s.area_modulus);
        let predicted = f2 / f1 - 1.0;
        let c = Change::between(&first.strength, &last.strength);
        let measured = c.relative();
        let _ = write!(
            out,
            "- {} (m_a = {}, so a larger facet is {}): from case {} to case {} the mean facet area goes from {:.5} to {:.5} mm^2 and the factor from {:.3} to {:.3}, {}. The mean tensile strength changes by {} ({}).",
            s.name,
            s.area_modulus,
            if s.area_modulus < 0.0 {
                "stronger"
            } else {
                "weaker"
            },
            first.case,
            last.case,
            first.facet_area,
            last.facet_area,
            f1,
            f2,
            signed_percent(predicted),
            signed_percent(measured),
            c.resolution("MPa"),
        );
        if c.resolved() == Some(false) {
            out.push_str(" No explanation is drawn from it.\n");
            continue;
        }
        if predicted * measured > 0.0 {
            out.push_str(
                " It moves the way the facet strengths do: the specimen strength follows the facet strengths at the mesh's own facet size (a crack has to break every facet across the section).",
            );
            let rest = measured - predicted;
            let two_se = c.two_se.map(|e| e / c.from);
            match two_se {
                Some(e) if rest.abs() <= e => {
                    let _ = write!(
                        out,
                        " The remainder, {:+.1} points, is within twice the standard error ({:.1} points): the area scaling accounts for the change.",
                        100.0 * rest,
                        100.0 * e
                    );
                }
                _ if rest < 0.0 => {
                    let _ = write!(
                        out,
                        " Beyond the area scaling the finer mesh is weaker by {:.1} points, as the other mesh effects make it: more facets to choose a weakest path from, stress concentrations of smaller elements.",
                        -100.0 * rest
                    );
                }
                _ => {
                    let _ = write!(
                        out,
                        " Beyond the area scaling the finer mesh is stronger by {:.1} points; the weakest-path effect of a finer mesh acts the other way, so this remainder is not explained here.",
                        100.0 * rest
                    );
                }
            }
        } else if measured < 0.0 {
            out.push_str(
                " It moves against the facet strengths: the finer mesh is weaker although its facets are not, so other mesh effects outweigh the area scaling (more facets to choose a weakest path from, stress concentrations of smaller elements).",
            );
        } else if measured > 0.0 {
            out.push_str(
                " It moves against the facet strengths: the finer mesh is stronger although its facets are not. Neither the area scaling nor the weakest-path effect (which weakens a finer mesh) explains that; it is not explained here.",
            );
        }
        out.push('\n');
    }
    between_series(&mut out, series, ctx);
    for s in series.iter().filter(|s| s.area_modulus == ctx.weibull_modulus) {
        let _ = write!(
            out,
            "- Weakest-link scaling ({}: m_a = m0 = {}): the survival probability of an area is the product of its facets' and depends only on the total area, so the strength distribution of a given area does not depend on how it is cut into facets, nor does its weakest facet.",
            s.name, ctx.weibull_modulus
        );
        if let Some((first, last)) = s.ends() {
            let c = Change::between(&first.strength, &last.strength);
            let _ = write!(
                out,
                " The specimen strength {} from case {} to case {} ({}, {}).",
                if c.resolved() == Some(false) {
                    "does not change beyond its scatter"
                } else {
                    "is not mesh-independent: it changes"
                },
                first.case,
                last.case,
                signed_percent(c.relative()),
                c.resolution("MPa"),
            );
        }
        out.push('\n');
    }
    moduli(&mut out, series, ctx);
    out
}

/// The difference between the first two series at each shared mesh
/// against Eq. (8)'s ratio of their facet strengths.
fn between_series(out: &mut String, series: &[SeriesPoints], ctx: &Context) {
    let [a, b, ..] = series else { return };
    let shared: Vec<(&MeshPoint, &MeshPoint)> = a
        .meshes
        .iter()
        .filter_map(|m| Some((m, b.meshes.iter().find(|n| n.case == m.case)?)))
        .collect();
    if shared.is_empty() {
        return;
    }
    let _ = write!(
        out,
        "- {} against {} at equal mesh (same facets; Eq. (8) puts the ratio of their facet strengths at (A/A0)^(1/m_b - 1/m_a)):",
        a.name, b.name
    );
    let (mut resolved, mut sign_off, mut size_off) = (0, Vec::new(), Vec::new());
    let mut signs = Vec::new();
    for (i, (ma, mb)) in shared.iter().enumerate() {
        let predicted = area_factor(ma.facet_area, ctx.ref_area, a.area_modulus)
            / area_factor(mb.facet_area, ctx.ref_area, b.area_modulus)
            - 1.0;
        let c = Change::between(&mb.strength, &ma.strength);
        let _ = write!(
            out,
            "{} case {} (A/A0 = {:.2}): {} measured, {} from Eq. (8){}",
            if i == 0 { "" } else { ";" },
            ma.case,
            ma.facet_area / ctx.ref_area,
            signed_percent(c.relative()),
            signed_percent(predicted),
            if c.resolved() == Some(false) {
                " (not resolved)"
            } else {
                ""
            }
        );
        signs.push(predicted > 0.0);
        if c.resolved() == Some(false) {
            continue;
        }
        resolved += 1;
        if c.relative() * predicted <= 0.0 {
            sign_off.push(ma.case.to_string());
        } else if c
            .two_se
            .is_some_and(|e| (c.relative() - predicted).abs() > e / c.from)
        {
            size_off.push(ma.case.to_string());
        }
    }
    let _ = write!(
        out,
        ". Of {resolved} resolved meshes, {} have the sign of Eq. (8) and {} its size within twice the standard error",
        resolved - sign_off.len(),
        resolved - sign_off.len() - size_off.len()
    );
    if resolved == 0 {
        out.push_str(": no difference between the series is resolved.\n");
        return;
    }
    if sign_off.is_empty() && size_off.is_empty() {
        out.push_str(": the difference between the series is the area scaling of Eq. (8)");
    } else if sign_off.is_empty() {
        let _ = write!(
            out,
            ": the difference between the series has the sign of the area scaling of Eq. (8), not its size at case {}",
            size_off.join(", ")
        );
    } else {
        let _ = write!(
            out,
            "; at case {} the sign differs, so there the difference is not the area scaling of Eq. (8)",
            sign_off.join(", ")
        );
    }
    if sign_off.is_empty() && signs.iter().any(|s| *s) && signs.iter().any(|s| !*s) {
        out.push_str(", which changes sign where the facet area crosses A0");
    }
    out.push_str(".\n");
}

/// The modulus from the coarsest to the finest mesh; the penalty-spring
/// compliance named only if the modulus falls with refinement.
fn moduli(out: &mut String, series: &[SeriesPoints], ctx: &Context) {
    let mut parts = Vec::new();
    let mut falls = true;
    let mut ends = None;
    for s in series {
        let Some((first, last)) = s.ends() else {
            continue;
        };
        if !(first.modulus_gpa.n > 0 && last.modulus_gpa.n > 0) {
            continue;
        }
        let c = Change::between(&first.modulus_gpa, &last.modulus_gpa);
        falls &= c.diff() < 0.0 && c.resolved() != Some(false);
        ends = Some((first.case, last.case));
        parts.push(format!(
            "{}: {:.1} to {:.1} GPa, {}",
            s.name,
            c.from,
            c.to,
            signed_percent(c.relative())
        ));
    }
    let Some((c1, c2)) = ends else { return };
    let kh = |case: u8| {
        TABLE2_SIZE_MM
            .get(usize::from(case).wrapping_sub(1))
            .map_or(f64::NAN, |h| ctx.stiffness_over_youngs * h)
    };
    if falls {
        let _ = writeln!(
            out,
            "- The elastic modulus falls with refinement in every series ({}): a mesh effect apart from the strengths, the compliance of the penalty springs, with more interfaces per unit length in a finer mesh (K1 h / E from {:.1} at case {c1} to {:.1} at case {c2}).",
            parts.join("; "),
            kh(c1),
            kh(c2)
        );
    } else {
        let _ = writeln!(
            out,
            "- The elastic modulus does not fall with refinement in every series ({}), so the compliance of the penalty springs, which grows as the mesh is refined, is not what the table shows.",
            parts.join("; ")
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::mesh::comparison::comparison;
    use crate::study::mesh::plan::{PAPER, TABLE2_FACET_AREA_MM2, WEAKEST_LINK};
    use crate::study::statistics::Moments;

    fn point(case: u8, strengths: &[f64], modulus: f64) -> MeshPoint {
        MeshPoint {
            case,
            facet_area: TABLE2_FACET_AREA_MM2[usize::from(case) - 1],
            strength: Moments::of(strengths),
            modulus_gpa: Moments::of(&[modulus, modulus + 0.1, modulus - 0.1]),
        }
    }

    fn series(name: &str, area_modulus: f64, strengths: [[f64; 3]; 4]) -> SeriesPoints {
        SeriesPoints {
            name: name.into(),
            area_modulus,
            meshes: (1..=4u8)
                .map(|c| point(c, &strengths[usize::from(c) - 1], 320.0 - 14.0 * f64::from(c)))
                .collect(),
        }
    }

    const CTX: Context = Context {
        weibull_modulus: 11.0,
        ref_area: 0.013,
        stiffness_over_youngs: 4.6e7 / 335e3,
    };

    /// The stored mesh study's strengths: the paper series falls, the
    /// weakest-link series rises with refinement.
    fn measured() -> Vec<SeriesPoints> {
        vec![
            series(
                PAPER,
                -11.0,
                [
                    [400.0, 414.0, 428.0],
                    [343.0, 360.0, 377.0],
                    [343.0, 355.0, 367.0],
                    [333.0, 344.0, 355.0],
                ],
            ),
            series(
                WEAKEST_LINK,
                11.0,
                [
                    [320.0, 337.0, 354.0],
                    [338.0, 355.0, 372.0],
                    [392.0, 400.0, 408.0],
                    [392.0, 402.0, 412.0],
                ],
            ),
        ]
    }

    #[test]
    fn explanation_follows_the_measured_trends_works() {
        let text = explanation(&measured(), &CTX);
        // The paper series falls by 16.9 %, the weakest-link series rises by 19.3 %.
        assert!(
            text.contains("The mean tensile strength changes by -16.9 %"),
            "{text}"
        );
        assert!(
            text.contains("The mean tensile strength changes by +19.3 %"),
            "{text}"
        );
        assert_eq!(
            text.matches("It moves the way the facet strengths do").count(),
            2,
            "{text}"
        );
        assert!(!text.contains("It moves against"), "{text}");
        assert!(
            text.contains("changes sign where the facet area crosses A0"),
            "{text}"
        );
        assert!(
            text.contains("The elastic modulus falls with refinement in every series"),
            "{text}"
        );
        assert!(text.contains("is not mesh-independent"), "{text}");
        let cmp = comparison(&measured());
        assert!(
            cmp.contains("paper (m_a = -11): the mean tensile strength falls at every refinement"),
            "{cmp}"
        );
        assert!(
            cmp.contains("weakest-link (m_a = 11): the mean tensile strength rises at every refinement"),
            "{cmp}"
        );
    }

    #[test]
    fn explanation_opposite_trends_fails() {
        // The same numbers with the meshes' strengths reversed: each series
        // now moves against its facet strengths, and the paragraph says so.
        let reversed: Vec<SeriesPoints> = measured()
            .into_iter()
            .map(|mut s| {
                let strengths: Vec<Moments> = s.meshes.iter().rev().map(|m| m.strength).collect();
                for (m, st) in s.meshes.iter_mut().zip(strengths) {
                    m.strength = st;
                }
                s
            })
            .collect();
        let (before, after) = (explanation(&measured(), &CTX), explanation(&reversed, &CTX));
        assert_ne!(before, after);
        assert!(
            !after.contains("It moves the way the facet strengths do"),
            "{after}"
        );
        assert!(
            after.contains("the finer mesh is stronger although its facets are not"),
            "{after}"
        );
        assert!(
            after.contains("the finer mesh is weaker although its facets are not"),
            "{after}"
        );
        assert!(
            after.contains("the sign differs, so there the difference is not the area scaling"),
            "{after}"
        );
        let cmp = comparison(&reversed);
        assert!(
            cmp.contains("paper (m_a = -11): the mean tensile strength rises at every refinement"),
            "{cmp}"
        );
    }

    #[test]
    fn explanation_unresolved_change_fails() {
        // Equal means within the scatter: no explanation is drawn.
        let flat = series(PAPER, -11.0, [[350.0, 360.0, 370.0]; 4]);
        let text = explanation(std::slice::from_ref(&flat), &CTX);
        assert!(
            text.contains("not resolved). No explanation is drawn from it."),
            "{text}"
        );
        assert!(!text.contains("It moves"), "{text}");
        let mut stiff = flat;
        for m in &mut stiff.meshes {
            m.modulus_gpa = Moments::of(&[300.0, 300.1, 299.9]);
        }
        let text = explanation(&[stiff], &CTX);
        assert!(
            text.contains("The elastic modulus does not fall with refinement"),
            "{text}"
        );
    }
}
