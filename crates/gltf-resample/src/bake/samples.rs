//! The samples of one channel as they are written: `f32` times and values.

/// Samples of one glTF channel, as they are written: `f32` times and values.
#[derive(Clone, Debug, PartialEq)]
pub struct Samples {
    /// Sample times, seconds, increasing.
    pub times: Vec<f32>,
    /// `times.len() * dim` values, sample after sample.
    pub values: Vec<f32>,
    /// Components a sample.
    pub dim: usize,
}

/// Samples borrowed from wherever they are kept (times may be shared between channels).
#[derive(Clone, Copy, Debug)]
pub struct SampleView<'a> {
    /// Sample times, seconds, increasing.
    pub times: &'a [f32],
    /// `times.len() * dim` values, sample after sample.
    pub values: &'a [f32],
    /// Components a sample.
    pub dim: usize,
}

impl<'a> SampleView<'a> {
    /// The number of samples.
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// Whether there are no samples.
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    /// The value of sample `k`, `dim` components.
    pub fn value(&self, k: usize) -> &'a [f32] {
        &self.values[k * self.dim..(k + 1) * self.dim]
    }
}

impl Samples {
    /// The samples, borrowed.
    pub fn view(&self) -> SampleView<'_> {
        SampleView {
            times: &self.times,
            values: &self.values,
            dim: self.dim,
        }
    }

    pub(super) fn with_capacity(count: usize, dim: usize) -> Self {
        Samples {
            times: Vec::with_capacity(count),
            values: Vec::with_capacity(count * dim),
            dim,
        }
    }

    /// The number of samples.
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// Whether there are no samples.
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    /// The value of sample `k`, `dim` components.
    pub fn value(&self, k: usize) -> &[f32] {
        self.view().value(k)
    }

    pub(super) fn last_time(&self) -> f32 {
        *self.times.last().unwrap_or(&f32::NEG_INFINITY)
    }

    pub(super) fn push(&mut self, t: f32, value: &[f64]) {
        self.times.push(t);
        self.values.extend(value.iter().map(|&v| v as f32));
    }
}
