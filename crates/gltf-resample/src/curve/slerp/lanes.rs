//! The slerp of [`super`] run fast, for the bakes: the recurrence of sines (a ΔU block's
//! points at one multiply and one subtraction a component), four arcs' recurrences side by
//! side in lanes the compiler runs as vectors, and the branch-free series form. The tests
//! in `curve` check each against the plain form.

use super::*;

impl SlerpArc {
    /// Calls `put` with [`SlerpArc::combination`] at u = du, 2·du, …, n·du in turn, by the
    /// recurrence of sines rather than two sines a point.
    ///
    /// Written as a turn in the arc's plane, w0(u)·q0 + w1(u)·q1 = cos(u·a)·q0 + sin(u·a)·r
    /// with r = (±q1 − cos a·q0)/sin a (sin((1-u)a) = sin a·cos(ua) − cos a·sin(ua)), so
    /// each component is A·sin(u·a) + B·cos(u·a) and at equal steps
    /// p_{j+1} = 2cos(du·a)·p_j − p_{j−1}: one multiply and one subtraction a component.
    /// (On the lerp limit, p_j = q0 + j·d, the same with 2cos(du·a) = 2.) It starts from
    /// p_0 = q0 and p_1 = cos(du·a)·q0 + sin(du·a)·r, and its rounding, growing as j², is
    /// cut off by restarting from points computed directly every [`RESTART`] steps: under
    /// 10⁻¹² of the result, far below the f32 it is written in.
    #[inline(always)]
    pub fn run<const D: usize>(
        &self,
        q0: &[f64; D],
        q1: &[f64; D],
        du: f64,
        n: usize,
        mut put: impl FnMut([f64; D]),
    ) {
        if n == 0 {
            return;
        }
        // cos(du·a) as 1 - 2·sin²(du·a/2), exact to f64 however small the step.
        let half = sin(0.5 * du * self.angle);
        let cos_step = 1.0 - 2.0 * half * half;
        let factor = 2.0 * cos_step;
        let mut before = *q0;
        // The first point after q0.
        let mut at = if self.angle == 0.0 {
            // (nearly) equal ends: weights linear in u
            self.combination(q0, q1, du)
        } else {
            let k = sin(du * self.angle) * self.inv_sin;
            // cos(du·a)·q0 + sin(du·a)·r.
            std::array::from_fn(|c| cos_step * q0[c] + k * (self.sign * q1[c] - self.cos * q0[c]))
        };
        // Two chains, odd and even steps, each by the recurrence at twice the step
        // (2cos(2·du·a) = factor² − 2): independent, so a core runs them side by side
        // instead of waiting on one multiply and subtraction after another.
        let factor2 = factor * factor - 2.0;
        let mut j = 0;
        loop {
            // From p_j (`before`) and p_{j+1} (`at`): the odd chain p_{j−1}, p_{j+1} and
            // the even chain p_j, p_{j+2}.
            let behind: [f64; D] = std::array::from_fn(|c| factor * before[c] - at[c]);
            let ahead: [f64; D] = std::array::from_fn(|c| factor * at[c] - before[c]);
            let mut odd = (behind, at);
            let mut even = (before, ahead);
            let stop = (j + RESTART).min(n);
            while j + 2 <= stop {
                put(odd.1);
                put(even.1);
                odd = (
                    odd.1,
                    std::array::from_fn(|c| factor2 * odd.1[c] - odd.0[c]),
                );
                even = (
                    even.1,
                    std::array::from_fn(|c| factor2 * even.1[c] - even.0[c]),
                );
                j += 2;
            }
            if j < stop {
                // The last of an odd count (a restart follows only after an even one).
                put(odd.1);
                j += 1;
            }
            if j == n {
                return;
            }
            // Restart from two points computed directly.
            before = self.combination(q0, q1, j as f64 * du);
            at = self.combination(q0, q1, (j + 1) as f64 * du);
        }
    }

    /// [`SlerpArc::run`] on `L` arcs side by side, `arcs[l]` from `q0[·][l]` to `q1[·][l]` (the
    /// keys component by component, each a row of lanes), each at the same `n` steps of
    /// `du`: the same operations in the same order in every lane, so the same points, bit
    /// for bit, but in lanes the compiler runs as vectors. One arc's recurrence is a chain
    /// of steps each waiting on the one before; the chains of four arcs side by side fill
    /// the vector units one chain leaves idle.
    ///
    /// `put(j, points)` takes every lane's point j (at u = (j + 1)·du), component by
    /// component. Returns false, putting nothing, if an arc is on the lerp limit (which
    /// [`SlerpArc::run`] handles apart).
    #[inline(always)]
    pub fn run_lanes<const D: usize, const L: usize>(
        arcs: &[SlerpArc; L],
        p0: &[[f64; L]; D],
        p1: &[[f64; L]; D],
        du: f64,
        n: usize,
        mut put: impl FnMut(usize, &[[f64; L]; D]),
    ) -> bool {
        if arcs.iter().any(|arc| arc.angle == 0.0) {
            return false;
        }
        if n == 0 {
            return true;
        }
        // (Plain loops throughout: `map` on arrays is not inlined, and would keep the lanes
        // from running as vectors.)
        let (mut angle, mut inv_sin, mut cos, mut sign) = ([0.0; L], [0.0; L], [0.0; L], [0.0; L]);
        for l in 0..L {
            (angle[l], inv_sin[l]) = (arcs[l].angle, arcs[l].inv_sin);
            (cos[l], sign[l]) = (arcs[l].cos, arcs[l].sign);
        }
        let (mut half, mut sin_step) = ([0.0; L], [0.0; L]);
        if angle.iter().all(|&a| du * a <= SMALL_ANGLE) {
            // `sin` takes its first tier in every lane: the same, free of branches. (One
            // call a loop, so that each runs as vectors.)
            for l in 0..L {
                half[l] = sin_small(0.5 * du * angle[l]);
            }
            for l in 0..L {
                sin_step[l] = sin_small(du * angle[l]);
            }
        } else {
            for l in 0..L {
                half[l] = sin(0.5 * du * angle[l]);
                sin_step[l] = sin(du * angle[l]);
            }
        }
        // As in `run`, lane by lane.
        let (mut factor, mut factor2) = ([0.0; L], [0.0; L]);
        let mut at = [[0.0; L]; D];
        for l in 0..L {
            let cos_step = 1.0 - 2.0 * half[l] * half[l];
            factor[l] = 2.0 * cos_step;
            factor2[l] = factor[l] * factor[l] - 2.0;
            let k = sin_step[l] * inv_sin[l];
            for c in 0..D {
                let toward = sign[l] * p1[c][l] - cos[l] * p0[c][l];
                at[c][l] = cos_step * p0[c][l] + k * toward;
            }
        }
        /// p_{j+1}[c] = f·p_j[c] − p_{j−1}[c], every lane.
        #[inline(always)]
        fn step<const D: usize, const L: usize>(
            f: &[f64; L],
            p: &[[f64; L]; D],
            before: &[[f64; L]; D],
        ) -> [[f64; L]; D] {
            let mut next = [[0.0; L]; D];
            for c in 0..D {
                for l in 0..L {
                    next[c][l] = f[l] * p[c][l] - before[c][l];
                }
            }
            next
        }
        let mut before = *p0;
        let mut j = 0;
        loop {
            let behind = step(&factor, &before, &at);
            let ahead = step(&factor, &at, &before);
            let (mut odd, mut even) = ((behind, at), (before, ahead));
            let stop = (j + RESTART).min(n);
            while j + 2 <= stop {
                put(j, &odd.1);
                put(j + 1, &even.1);
                odd = (odd.1, step(&factor2, &odd.1, &odd.0));
                even = (even.1, step(&factor2, &even.1, &even.0));
                j += 2;
            }
            if j < stop {
                put(j, &odd.1);
                j += 1;
            }
            if j == n {
                return true;
            }
            for l in 0..L {
                let q0: [f64; D] = std::array::from_fn(|c| p0[c][l]);
                let q1: [f64; D] = std::array::from_fn(|c| p1[c][l]);
                let b = arcs[l].combination(&q0, &q1, j as f64 * du);
                let a = arcs[l].combination(&q0, &q1, (j + 1) as f64 * du);
                for c in 0..D {
                    before[c][l] = b[c];
                    at[c][l] = a[c];
                }
            }
        }
    }
}

/// Steps of [`SlerpArc::run`]'s recurrence between two points computed directly.
pub(crate) const RESTART: usize = 64;

/// The largest `1 - |q0·q1|` for which [`slerp_by_series`] holds: arcs up to about 2.5°
/// (consecutive samples of a bake by frame rate are rarely further apart).
pub(crate) const SERIES_ARC: f64 = 1.0 / 1024.0;

/// [`SlerpArc::eval_fixed`] with no branch, for the loops that run four slerps a vector, and
/// whether it holds: for arcs with y = 1 - |q0·q1| up to [`SERIES_ARC`] (elsewhere the point
/// is meaningless). With a = acos(1 - y), the weights are
/// `sin(u·a)/sin(a) = u·S(u²a²)/S(a²)`, S(z) = sin(√z)/√z, by series in y alone: no inverse
/// cosine, root or sine, and at a = 0 the lerp limit itself. The normalization is
/// [`normalize`]'s ([`unit_scale`]; the points of such short arcs are never zero).
#[inline(always)]
pub(crate) fn slerp_by_series<const D: usize>(
    q0: &[f64; D],
    q1: &[f64; D],
    u: f64,
) -> ([f64; D], bool) {
    let mut d = 0.0;
    for c in 0..D {
        d += q0[c] * q1[c];
    }
    let sign = if d < 0.0 { -1.0 } else { 1.0 };
    let y = 1.0 - d.abs().min(1.0);
    // acos(1 - y)² = 2·Σ (2y)ⁿ / (n²·C(2n, n)), through y⁵: each term is under y/2 of the
    // one before, so the first left out is below 3e-17 of the sum for y <= 2⁻¹⁰.
    let a_sq =
        y * (2.0 + y * (1.0 / 3.0 + y * (4.0 / 45.0 + y * (1.0 / 35.0 + y * (16.0 / 1575.0)))));
    let inv = 1.0 / sinc_of_squared(a_sq);
    let v = 1.0 - u;
    let w0 = v * sinc_of_squared(v * v * a_sq) * inv;
    let w1 = sign * u * sinc_of_squared(u * u * a_sq) * inv;
    let p: [f64; D] = std::array::from_fn(|c| w0 * q0[c] + w1 * q1[c]);
    let mut len_sq = 0.0;
    for x in &p {
        len_sq += x * x;
    }
    // Normalized only as `SlerpArc::between` would have it (a select, not a branch).
    let scale = if both_unit_to_f32(q0, q1) {
        1.0
    } else {
        unit_scale(len_sq)
    };
    (p.map(|x| x * scale), y <= SERIES_ARC)
}

/// sin(√z)/√z for 0 <= z <= 2·[`SERIES_ARC`]: through z⁴, the first term left out below
/// 1e-21.
#[inline(always)]
fn sinc_of_squared(z: f64) -> f64 {
    1.0 - z * (1.0 / 6.0 - z * (1.0 / 120.0 - z * (1.0 / 5_040.0 - z * (1.0 / 362_880.0))))
}
