//! The paper's formulas under its own uniform parameterisation, written straight from the
//! text and docs/paper-notes.md and independently of the production code (no shared tangent helpers,
//! matrices multiplied out as printed). Tests compare every method against these.

use crate::curve::Curve;

fn point(p: &[f64], dim: usize, k: usize) -> &[f64] {
    &p[k * dim..(k + 1) * dim]
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// `[u³ u² u 1] · M · B` for a 4x4 M and a 4-row B of `dim` columns.
fn matrix_form(m: [[f64; 4]; 4], b: [&[f64]; 4], u: f64) -> Vec<f64> {
    let uv = [u * u * u, u * u, u, 1.0];
    let dim = b[0].len();
    (0..dim)
        .map(|c| {
            let mut s = 0.0;
            for (r, ur) in uv.iter().enumerate() {
                for (col, row) in b.iter().enumerate() {
                    s += ur * m[r][col] * row[c];
                }
            }
            s
        })
        .collect()
}

/// Eq. 6-8: Hermite with M of eq. 7 and B = [P_i, P_{i+1}, P'_i, P'_{i+1}].
pub(super) fn hermite(p0: &[f64], p1: &[f64], t0: &[f64], t1: &[f64], u: f64) -> Vec<f64> {
    let m = [
        [2.0, -2.0, 1.0, 1.0],
        [-3.0, 3.0, -2.0, -1.0],
        [0.0, 0.0, 1.0, 0.0],
        [1.0, 0.0, 0.0, 0.0],
    ];
    matrix_form(m, [p0, p1, t0, t1], u)
}

/// Eq. 1.
pub(super) fn linear(p: &[f64], seg: usize, u: f64) -> Vec<f64> {
    linear_dim(p, 1, seg, u)
}

pub(super) fn linear_dim(p: &[f64], dim: usize, seg: usize, u: f64) -> Vec<f64> {
    let (a, b) = (point(p, dim, seg), point(p, dim, seg + 1));
    a.iter()
        .zip(b)
        .map(|(a, b)| (1.0 - u) * a + u * b)
        .collect()
}

/// Eq. 10, T_0 = (P_1 - (P_2 - P_1) - P_0) / 2, and its mirror image (docs/paper-notes.md).
fn cm_end_tangents(p: &[f64], dim: usize) -> (Vec<f64>, Vec<f64>) {
    let n = p.len() / dim;
    let t_first = (0..dim)
        .map(|c| {
            let (p0, p1, p2) = (p[c], p[dim + c], p[2 * dim + c]);
            (p1 - (p2 - p1) - p0) / 2.0
        })
        .collect();
    let t_last = (0..dim)
        .map(|c| {
            let (a, b, z) = (
                p[(n - 3) * dim + c],
                p[(n - 2) * dim + c],
                p[(n - 1) * dim + c],
            );
            ((z - b) + (a - b)) / 2.0
        })
        .collect();
    (t_first, t_last)
}

/// CM1/2 (eq. 9-11). Interior segments use the Catmull-Rom matrix of eq. 11 on the four
/// points around the segment; the end segments are Hermite with eq. 10's end tangents.
pub(super) fn cm(p: &[f64], dim: usize, seg: usize, u: f64) -> Vec<f64> {
    let n = p.len() / dim;
    if n == 2 {
        return linear_dim(p, dim, seg, u);
    }
    if seg >= 1 && seg + 2 < n {
        let m = [
            [-0.5, 1.5, -1.5, 0.5],
            [1.0, -2.5, 2.0, -0.5],
            [-0.5, 0.0, 0.5, 0.0],
            [0.0, 1.0, 0.0, 0.0],
        ];
        let b = [
            point(p, dim, seg - 1),
            point(p, dim, seg),
            point(p, dim, seg + 1),
            point(p, dim, seg + 2),
        ];
        return matrix_form(m, b, u);
    }
    let (t_first, t_last) = cm_end_tangents(p, dim);
    let eq9 = |i: usize| -> Vec<f64> {
        (0..dim)
            .map(|c| (p[(i + 1) * dim + c] - p[(i - 1) * dim + c]) / 2.0)
            .collect()
    };
    let t0 = if seg == 0 { t_first.clone() } else { eq9(seg) };
    let t1 = if seg + 2 == n { t_last } else { eq9(seg + 1) };
    hermite(point(p, dim, seg), point(p, dim, seg + 1), &t0, &t1, u)
}

/// CMP (eq. 12-13), ends from eq. 10.
pub(super) fn cmp(p: &[f64], dim: usize, seg: usize, u: f64) -> Vec<f64> {
    let n = p.len() / dim;
    if n == 2 {
        return linear_dim(p, dim, seg, u);
    }
    let diff = |a: usize, b: usize| -> Vec<f64> {
        (0..dim).map(|c| p[a * dim + c] - p[b * dim + c]).collect()
    };
    // Eq. 12 (left side, ends segment i-1) and eq. 13 (right side, starts segment i).
    let tangent = |i: usize, right: bool| -> Vec<f64> {
        let chord = diff(i + 1, i - 1);
        let len = norm(&chord);
        if len == 0.0 {
            return vec![0.0; dim];
        }
        let side = if right {
            norm(&diff(i + 1, i))
        } else {
            norm(&diff(i, i - 1))
        };
        chord.iter().map(|c| side / len * c).collect()
    };
    let (t_first, t_last) = cm_end_tangents(p, dim);
    let t0 = if seg == 0 {
        t_first
    } else {
        tangent(seg, true)
    };
    let t1 = if seg + 2 == n {
        t_last
    } else {
        tangent(seg + 1, false)
    };
    hermite(point(p, dim, seg), point(p, dim, seg + 1), &t0, &t1, u)
}

/// The parabola R_j with R_j(0) = P_j, R_j(0.5) = P_{j+1}, R_j(1) = P_{j+2}, in Lagrange form.
fn parabola(p: &[f64], dim: usize, j: usize, w: f64) -> Vec<f64> {
    let l0 = (w - 0.5) * (w - 1.0) / ((0.0 - 0.5) * (0.0 - 1.0));
    let l1 = (w - 0.0) * (w - 1.0) / ((0.5 - 0.0) * (0.5 - 1.0));
    let l2 = (w - 0.0) * (w - 0.5) / ((1.0 - 0.0) * (1.0 - 0.5));
    (0..dim)
        .map(|c| l0 * p[j * dim + c] + l1 * p[(j + 1) * dim + c] + l2 * p[(j + 2) * dim + c])
        .collect()
}

/// BP (eq. 14) as docs/paper-notes.md reads it: interior segment i is
/// (1 - u) R_{i-1}(0.5 + u/2) + u R_i(u/2); the first R_0(u/2); the last R_{n-3}(0.5 + u/2).
pub(super) fn bp(p: &[f64], dim: usize, seg: usize, u: f64) -> Vec<f64> {
    let n = p.len() / dim;
    if n == 2 {
        return linear_dim(p, dim, seg, u);
    }
    if seg == 0 {
        return parabola(p, dim, 0, u / 2.0);
    }
    if seg == n - 2 {
        return parabola(p, dim, n - 3, 0.5 + u / 2.0);
    }
    let r = parabola(p, dim, seg - 1, 0.5 + u / 2.0);
    let s = parabola(p, dim, seg, u / 2.0);
    r.iter()
        .zip(s)
        .map(|(r, s)| (1.0 - u) * r + u * s)
        .collect()
}

/// Asserts that `curve` equals `reference(seg, u)` on every segment at u = 0, 0.05, ..., 1.
pub(super) fn assert_matches(
    curve: &Curve<'_>,
    values: &[f64],
    reference: impl Fn(usize, f64) -> Vec<f64>,
) {
    let dim = curve.dim();
    let scale = values.iter().fold(1.0f64, |m, v| m.max(v.abs()));
    let mut got = vec![0.0; dim];
    for seg in 0..curve.segments() {
        for k in 0..=20 {
            let u = k as f64 / 20.0;
            curve.eval_segment(seg, u, &mut got);
            let want = reference(seg, u);
            for c in 0..dim {
                assert!(
                    (got[c] - want[c]).abs() <= 1e-12 * scale,
                    "segment {seg}, u = {u}, component {c}: {} vs paper {}",
                    got[c],
                    want[c]
                );
            }
        }
    }
}
