//! The error measures of a run against the reference run with the same
//! seed: relative errors and the distance of the stress-strain curves.

use crate::study::record::Record;

/// The four error measures of each seed of a setting (against the
/// reference run with the same seed).
#[derive(Debug, Default)]
pub(super) struct Errors {
    values: [Vec<f64>; 4],
}

impl Errors {
    pub(super) fn add(&mut self, r: &Record, reference: &Record) {
        let (Some(m), Some(rf)) = (&r.measures, &reference.measures) else {
            return;
        };
        let rel = |x: f64, y: f64| (y != 0.0).then(|| ((x - y) / y).abs());
        let values = [
            rel(m.strength, rf.strength),
            m.modulus.zip(rf.modulus).and_then(|(a, b)| rel(a, b)),
            rel(m.dissipated, rf.dissipated),
            curve_distance(&r.curve, &reference.curve),
        ];
        for (v, store) in values.into_iter().zip(&mut self.values) {
            if let Some(v) = v {
                store.push(v);
            }
        }
    }

    pub(super) fn mean(&self, k: usize) -> Option<f64> {
        let v = &self.values[k];
        (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
    }

    pub(super) fn max(&self, k: usize) -> Option<f64> {
        self.values[k].iter().copied().reduce(f64::max)
    }
}

/// Linear interpolation of a curve of (strain, stress) at `x`, held
/// constant outside its strain range.
fn interpolate(curve: &[[f64; 2]], x: f64) -> f64 {
    let k = curve.partition_point(|p| p[0] < x);
    match (k.checked_sub(1).and_then(|i| curve.get(i)), curve.get(k)) {
        (Some(a), Some(b)) if b[0] > a[0] => a[1] + (b[1] - a[1]) * (x - a[0]) / (b[0] - a[0]),
        (_, Some(b)) => b[1],
        (Some(a), None) => a[1],
        (None, None) => f64::NAN,
    }
}

/// Relative L2 distance between two stress-strain curves over strains from
/// 0 to the earlier of their two peaks, on 200 uniform strain points:
/// sqrt(sum (s - s_ref)^2 / sum s_ref^2). Up to the earlier peak, because
/// the stress of a brittle specimen falls by hundreds of MPa within a
/// strain of 1e-5 after its peak: a curve peaking 0.3 % earlier would
/// otherwise be compared post-peak and score 14 %, a figure about the
/// peak strain rather than the curve. `None` if either curve is empty.
pub fn curve_distance(curve: &[[f64; 2]], reference: &[[f64; 2]]) -> Option<f64> {
    let peak_of = |c: &[[f64; 2]]| c.iter().copied().max_by(|a, b| a[1].total_cmp(&b[1]));
    let end = peak_of(reference)?[0].min(peak_of(curve)?[0]);
    if !(end > 0.0) {
        return None;
    }
    let n = 200;
    let (mut num, mut den) = (0.0, 0.0);
    for i in 1..=n {
        let x = end * i as f64 / n as f64;
        let r = interpolate(reference, x);
        let d = interpolate(curve, x) - r;
        num += d * d;
        den += r * r;
    }
    (den > 0.0).then(|| (num / den).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn curve_distance_works() {
        let a: Vec<[f64; 2]> = (0..=10).map(|i| [i as f64 * 1e-4, i as f64 * 30.0]).collect();
        assert_eq!(curve_distance(&a, &a), Some(0.0));
        let b: Vec<[f64; 2]> = a.iter().map(|p| [p[0], 1.1 * p[1]]).collect();
        assert!((curve_distance(&b, &a).unwrap() - 0.1).abs() < 1e-12);
        assert!(curve_distance(&[], &a).is_none());
        assert_eq!(interpolate(&a, 0.5e-4), 15.0);
        // A curve that peaks earlier and drops is compared up to its peak.
        let mut c = a[..8].to_vec();
        c.push([8e-4, 0.0]);
        assert_eq!(curve_distance(&c, &a), Some(0.0));
    }
}
