//! Point series (`gltf-resample curve`): the paper's own setting, for any data series.
//!
//! Rows of comma-separated numbers, one point per row, any number of columns; the points are
//! taken as equally spaced in the parameter (u = 0, 1, 2, ... at the keys) and interpolated
//! at step ΔU with the chosen method. Blank lines and lines starting with `#` are ignored; a
//! first row that is not numeric is a header and is copied to the output.

use std::io::Write;

use crate::bake;
use crate::curve::methods::{Ends, Input, Method};
use crate::curve::Curve;
use crate::error::{Error, Result};

/// A parsed point series.
#[derive(Debug, PartialEq)]
pub struct Series {
    /// The first row, if it was not numbers.
    pub header: Option<String>,
    /// `len * dim` values, point after point.
    pub values: Vec<f64>,
    /// Components a point.
    pub dim: usize,
}

impl Series {
    /// The number of points.
    pub fn len(&self) -> usize {
        self.values.len().checked_div(self.dim).unwrap_or(0)
    }

    /// Whether there are no points.
    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }
}

/// Parses CSV text into a series; errors name the line and column.
pub fn parse(text: &str) -> Result<Series> {
    let mut header = None;
    let mut values = Vec::new();
    let mut dim = 0;
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        let parsed: Vec<Option<f64>> = fields
            .iter()
            .map(|f| f.parse::<f64>().ok().filter(|v| v.is_finite()))
            .collect();
        if dim == 0 && header.is_none() && parsed.iter().all(Option::is_none) {
            header = Some(line.to_string());
            continue;
        }
        if let Some(col) = parsed.iter().position(Option::is_none) {
            return Err(Error::invalid(format!(
                "line {}, column {}: {:?} is not a finite number",
                i + 1,
                col + 1,
                fields[col]
            )));
        }
        if dim == 0 {
            dim = fields.len();
        } else if fields.len() != dim {
            return Err(Error::invalid(format!(
                "line {}: {} columns, but the first row has {dim}",
                i + 1,
                fields.len()
            )));
        }
        values.extend(parsed.into_iter().flatten());
    }
    if values.is_empty() {
        return Err(Error::invalid("no data rows"));
    }
    Ok(Series {
        header,
        values,
        dim,
    })
}

/// Interpolates `series` with `method` at step ΔU and writes the points as CSV rows.
pub fn interpolate(
    series: &Series,
    method: &dyn Method,
    du: f64,
    ends: Ends,
    out: &mut dyn Write,
) -> Result<()> {
    if method.needs_source() {
        return Err(Error::method(format!(
            "method {} needs a glTF source's interpolation or tangents; a point series has \
             neither (use linear, cm, cmp or bp)",
            method.name()
        )));
    }
    let planned = bake::planned_samples(bake::Rule::Du(du), series.len(), 0.0, 0.0);
    if planned > bake::MAX_SAMPLES {
        return Err(Error::request(format!(
            "{planned} points exceed the limit of {}; use a larger --du",
            bake::MAX_SAMPLES
        )));
    }
    let times: Vec<f64> = (0..series.len()).map(|k| k as f64).collect();
    let input = Input::series(&times, &series.values, series.dim).with_ends(ends);
    let curve: Curve<'_> = method.fit(&input)?;
    let io = |e| Error::new(crate::ErrorKind::Io(e));
    let mut out = std::io::BufWriter::new(out);
    if let Some(h) = &series.header {
        writeln!(out, "{h}").map_err(io)?;
    }
    let mut result = Ok(());
    let mut row = String::new();
    bake::for_each_series_sample(&curve, du, |point| {
        if result.is_err() {
            return;
        }
        row.clear();
        for (c, v) in point.iter().enumerate() {
            if c > 0 {
                row.push(',');
            }
            row.push_str(&v.to_string());
        }
        row.push('\n');
        result = out.write_all(row.as_bytes());
    });
    result.and_then(|()| out.flush()).map_err(io)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::curve::methods::by_name;

    #[test]
    fn parses_headers_comments_and_reports_bad_cells() {
        let s = parse("x,y\n# note\n0, 1\n\n2,3\n").unwrap();
        assert_eq!(s.header.as_deref(), Some("x,y"));
        assert_eq!(s.values, vec![0.0, 1.0, 2.0, 3.0]);
        assert_eq!(s.dim, 2);
        let err = parse("1,2\n3,abc\n").unwrap_err().to_string();
        assert_eq!(err, "line 2, column 2: \"abc\" is not a finite number");
        assert!(parse("1,2\n3\n")
            .unwrap_err()
            .to_string()
            .contains("line 2: 1 columns"));
        assert!(parse("# only\n").is_err());
    }

    #[test]
    fn writes_one_plus_n_minus_one_times_steps_rows() {
        let s = parse("0\n1\n4\n9\n").unwrap();
        let mut out = Vec::new();
        interpolate(&s, by_name("linear").unwrap(), 0.25, Ends::Paper, &mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        let rows: Vec<f64> = text.lines().map(|l| l.parse().unwrap()).collect();
        assert_eq!(rows.len(), 1 + 3 * 4);
        assert_eq!(rows[..5], [0.0, 0.25, 0.5, 0.75, 1.0]);
        assert_eq!(rows[12], 9.0);
    }
}
