//! The error over time that the page plots: a clip's points of one path, all channels
//! together, cut to [`BUCKETS`] stretches of time, each drawn at its largest error.

use serde::Serialize;

use crate::asset::track::TargetPath;
use crate::run::report::units;

/// Stretches of a clip the plot of one path has at most one point in: about one a pixel of
/// a wide plot, whatever the number of channels and keys.
pub(crate) const BUCKETS: usize = 800;

/// The error of one path in one clip over time.
#[derive(Clone, Debug, Serialize)]
pub(crate) struct Series {
    /// Units of the error.
    pub(crate) units: &'static str,
    /// Times, seconds, increasing.
    pub(crate) t: Vec<f64>,
    /// The largest error of any channel at each time.
    pub(crate) e: Vec<f64>,
    /// The largest of `e`.
    pub(crate) max: f64,
    /// Where it is.
    pub(crate) at: f64,
}

/// A [`Series`] being gathered: the largest point so far in each stretch of `start..=end`.
pub(crate) struct SeriesBuilder {
    start: f64,
    end: f64,
    best: Vec<Option<(f64, f64)>>,
}

impl SeriesBuilder {
    /// A series over the times from `start` to `end`, which every point added lies in.
    pub(crate) fn new(start: f64, end: f64) -> Self {
        SeriesBuilder {
            start,
            end,
            best: vec![None; BUCKETS],
        }
    }

    /// The times it spans.
    pub(crate) fn span(&self) -> (f64, f64) {
        (self.start, self.end)
    }

    /// Adds (time, error) points of one channel.
    pub(crate) fn add(&mut self, points: impl IntoIterator<Item = (f64, f64)>) {
        let span = self.end - self.start;
        for (t, e) in points {
            let k = if span > 0.0 {
                (((t - self.start) / span * BUCKETS as f64).max(0.0) as usize).min(BUCKETS - 1)
            } else {
                0
            };
            if self.best[k].is_none_or(|b| e > b.1) {
                self.best[k] = Some((t, e));
            }
        }
    }

    /// An empty builder over the same times, to gather one channel apart.
    pub(crate) fn empty_like(&self) -> Self {
        SeriesBuilder::new(self.start, self.end)
    }

    /// Adds what `other`, gathered over the same times, holds.
    pub(crate) fn absorb(&mut self, other: SeriesBuilder) {
        for (mine, theirs) in self.best.iter_mut().zip(other.best) {
            if let Some(p) = theirs {
                if mine.is_none_or(|b| p.1 > b.1) {
                    *mine = Some(p);
                }
            }
        }
    }

    /// The series of `path`: in each stretch that holds a point, its largest, in time order.
    pub(crate) fn finish(self, path: TargetPath) -> Series {
        let kept: Vec<(f64, f64)> = self.best.into_iter().flatten().collect();
        let (at, max) = kept
            .iter()
            .copied()
            .fold((self.start, 0.0), |b, p| if p.1 > b.1 { p } else { b });
        Series {
            units: units(path),
            t: kept.iter().map(|p| p.0).collect(),
            e: kept.iter().map(|p| p.1).collect(),
            max,
            at,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn series_of(path: TargetPath, points: Vec<(f64, f64)>) -> Series {
        let start = points.iter().map(|p| p.0).fold(f64::INFINITY, f64::min);
        let end = points.iter().map(|p| p.0).fold(f64::NEG_INFINITY, f64::max);
        let mut b = SeriesBuilder::new(start, end);
        b.add(points);
        b.finish(path)
    }

    #[test]
    fn keeps_the_largest_point_of_each_stretch_and_of_all() {
        // 10 000 points of a ramp with one spike: 800 points kept, the spike among them.
        let mut points: Vec<(f64, f64)> = (0..10_000)
            .map(|i| (i as f64 * 1e-3, i as f64 * 1e-4))
            .collect();
        points[1234].1 = 7.0;
        let s = series_of(TargetPath::Translation, points);
        assert_eq!(s.t.len(), BUCKETS);
        assert_eq!((s.max, s.at), (7.0, 1.234));
        assert!(s.t.windows(2).all(|w| w[0] < w[1]));
        // The last stretch keeps its largest: the ramp's end.
        assert_eq!(*s.e.last().unwrap(), 0.9999);
    }

    #[test]
    fn fewer_points_than_stretches_are_all_kept() {
        let points = vec![(0.0, 1.0), (0.5, 3.0), (1.0, 2.0)];
        let s = series_of(TargetPath::Rotation, points);
        assert_eq!((s.t, s.e), (vec![0.0, 0.5, 1.0], vec![1.0, 3.0, 2.0]));
        assert_eq!(s.units, "degrees");
    }
}
