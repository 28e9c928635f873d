//! World-space error, as the Animation Compression Library measures it: how far apart two
//! animations put points at a shell distance from each node, through the whole node
//! hierarchy (a parent's error carried down to its children).
//!
//! For node n with world matrices `W(t)` (one animation) and `V(t)` (the other), at shell
//! distance S the error at time t is
//!
//! `e_n(t) = max |W(t)·p - V(t)·p|` over p ∈ {0, S·x, S·y, S·z} (n's local origin and axes),
//!
//! with `W = W_parent · T·R·S` from the root down. Its max and rms over a clip are taken at
//! the given times (the trapezoid rule for the rms).

use glam::{DMat4, DQuat, DVec3};

use crate::asset::load::Asset;
use crate::asset::track::TargetPath;
use crate::curve::Curve;
use crate::measure::ErrorStats;

/// The node tree at rest: each node's parent and local translation, rotation and scale.
pub(crate) struct Hierarchy {
    parents: Vec<Option<usize>>,
    rest: Vec<(DVec3, DQuat, DVec3)>,
    /// Every node reachable from a root, parents before children.
    order: Vec<usize>,
}

/// What animates one property of one node: its curve over time.
pub(crate) struct Animated<'c> {
    /// The node.
    pub node: usize,
    /// Translation, rotation or scale (weights move no node).
    pub path: TargetPath,
    /// Its value over time.
    pub curve: &'c Curve<'c>,
}

/// The nodes reachable from a root (a node of no parent), parents before children.
fn top_down(parents: &[Option<usize>]) -> Vec<usize> {
    let mut children = vec![Vec::new(); parents.len()];
    for (c, p) in parents.iter().enumerate() {
        if let Some(p) = p {
            children[*p].push(c);
        }
    }
    let mut order: Vec<usize> = (0..parents.len())
        .filter(|&n| parents[n].is_none())
        .collect();
    let mut k = 0;
    while k < order.len() {
        let n = order[k];
        order.extend(&children[n]);
        k += 1;
    }
    order
}

impl Hierarchy {
    /// The tree of `asset`'s nodes (a node listed as a child twice counts under its first
    /// parent only; one in a cycle, or under one, as a root).
    pub(crate) fn of(asset: &Asset) -> Hierarchy {
        let nodes = &asset.root.nodes;
        let mut parents = vec![None; nodes.len()];
        for (p, node) in nodes.iter().enumerate() {
            for c in node.children.iter().flatten() {
                let c = c.value();
                if c < nodes.len() && parents[c].is_none() && c != p {
                    parents[c] = Some(p);
                }
            }
        }
        let rest = nodes
            .iter()
            .map(|n| match n.matrix {
                Some(m) => {
                    let m = DMat4::from_cols_array(&m.map(f64::from));
                    let (s, r, t) = m.to_scale_rotation_translation();
                    (t, r, s)
                }
                None => {
                    let t = n.translation.unwrap_or([0.0; 3]).map(f64::from);
                    let r = n
                        .rotation
                        .map_or([0.0, 0.0, 0.0, 1.0], |r| r.0)
                        .map(f64::from);
                    let s = n.scale.unwrap_or([1.0; 3]).map(f64::from);
                    (
                        DVec3::from(t),
                        DQuat::from_array(r).normalize(),
                        DVec3::from(s),
                    )
                }
            })
            .collect();
        let mut order = top_down(&parents);
        if order.len() < nodes.len() {
            // Nodes in a cycle (which the spec forbids), or under one, reach no root: each
            // counts as a root of its own, so that every walk up the tree ends.
            let mut reached = vec![false; nodes.len()];
            order.iter().for_each(|&n| reached[n] = true);
            for (n, parent) in parents.iter_mut().enumerate() {
                if !reached[n] {
                    *parent = None;
                }
            }
            order = top_down(&parents);
        }
        Hierarchy {
            parents,
            rest,
            order,
        }
    }

    /// Number of nodes.
    pub(crate) fn len(&self) -> usize {
        self.parents.len()
    }

    /// The parent of `node`.
    pub(crate) fn parent(&self, node: usize) -> Option<usize> {
        self.parents[node]
    }

    /// The world matrices at rest.
    pub(crate) fn rest_world(&self) -> Vec<DMat4> {
        self.world(&self.rest)
    }

    /// World matrices of the local transforms `local`.
    fn world(&self, local: &[(DVec3, DQuat, DVec3)]) -> Vec<DMat4> {
        let mut world = vec![DMat4::IDENTITY; self.len()];
        for &n in &self.order {
            let (t, r, s) = local[n];
            let m = DMat4::from_scale_rotation_translation(s, r, t);
            world[n] = match self.parents[n] {
                Some(p) => world[p] * m,
                None => m,
            };
        }
        world
    }

    /// The diagonal of the box around every node's origin at rest (1 where they all
    /// coincide): the scale of the scene's skeleton.
    pub(crate) fn extent(&self) -> f64 {
        let world = self.rest_world();
        let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
        for m in &world {
            let o = m.w_axis.truncate();
            lo = lo.min(o);
            hi = hi.max(o);
        }
        let d = (hi - lo).length();
        if d.is_finite() && d > 0.0 {
            d
        } else {
            1.0
        }
    }

    /// The local transforms at time `t`: at rest, but where `animated` sets them.
    fn pose(
        &self,
        animated: &[Animated<'_>],
        t: f64,
        value: &mut Vec<f64>,
    ) -> Vec<(DVec3, DQuat, DVec3)> {
        let mut local = self.rest.clone();
        for a in animated {
            value.resize(a.curve.dim(), 0.0);
            a.curve.eval(t, value);
            let (tr, r, s) = &mut local[a.node];
            match a.path {
                TargetPath::Translation => *tr = DVec3::new(value[0], value[1], value[2]),
                TargetPath::Rotation => {
                    let q = DQuat::from_xyzw(value[0], value[1], value[2], value[3]);
                    // A player normalizes what it plays; a zero quaternion stays at rest.
                    if q.length_squared() > 0.0 {
                        *r = q.normalize();
                    }
                }
                TargetPath::Scale => *s = DVec3::new(value[0], value[1], value[2]),
                TargetPath::Weights | TargetPath::Pointer => {}
            }
        }
        local
    }
}

/// Each node's world-space error between two animations, over `times` (increasing): max and
/// rms of `e_n(t)` (the module's formula) at shell distance `shell`, for each node n of
/// `ha` (played by `reference`) against node `node_in_b[n]` of `hb` (played by `played`);
/// zero for a node with no counterpart.
pub(crate) fn world_errors(
    ha: &Hierarchy,
    reference: &[Animated<'_>],
    hb: &Hierarchy,
    played: &[Animated<'_>],
    node_in_b: &[Option<usize>],
    times: &[f64],
    shell: f64,
) -> Vec<ErrorStats> {
    let n = ha.len();
    let points = [
        DVec3::ZERO,
        DVec3::X * shell,
        DVec3::Y * shell,
        DVec3::Z * shell,
    ];
    let (mut max, mut integral) = (vec![0.0f64; n], vec![0.0f64; n]);
    let mut last: Option<(f64, Vec<f64>)> = None;
    let mut value = Vec::new();
    for &t in times {
        let a = ha.world(&ha.pose(reference, t, &mut value));
        let b = hb.world(&hb.pose(played, t, &mut value));
        let errors: Vec<f64> = (0..n)
            .map(
                |k| match node_in_b.get(k).copied().flatten().filter(|&j| j < b.len()) {
                    Some(j) => points
                        .iter()
                        .map(|p| (a[k].transform_point3(*p) - b[j].transform_point3(*p)).length())
                        .fold(0.0, f64::max),
                    None => 0.0,
                },
            )
            .collect();
        for k in 0..n {
            max[k] = max[k].max(errors[k]);
        }
        if let Some((t0, e0)) = &last {
            let dt = t - t0;
            for k in 0..n {
                integral[k] += 0.5 * (e0[k] * e0[k] + errors[k] * errors[k]) * dt;
            }
        }
        last = Some((t, errors));
    }
    let duration = times.last().zip(times.first()).map_or(0.0, |(b, a)| b - a);
    (0..n)
        .map(|k| ErrorStats {
            max: max[k],
            rms: if duration > 0.0 {
                (integral[k] / duration).sqrt()
            } else {
                0.0
            },
        })
        .collect()
}

/// The times a clip's world error is looked at: every key of `curves` and `per_gap` - 1
/// points evenly between each two.
pub(crate) fn clip_times<'c>(
    curves: impl Iterator<Item = &'c Curve<'c>>,
    per_gap: usize,
) -> Vec<f64> {
    let mut keys: Vec<f64> = curves.flat_map(|c| c.keys.times.iter().copied()).collect();
    keys.sort_by(f64::total_cmp);
    keys.dedup();
    let mut times = Vec::with_capacity(keys.len() * per_gap);
    for w in keys.windows(2) {
        for j in 0..per_gap {
            times.push(w[0] + (w[1] - w[0]) * j as f64 / per_gap as f64);
        }
    }
    times.extend(keys.last());
    times
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::curve::{Keys, Shape, Space};

    #[test]
    fn a_parent_turn_moves_a_child_by_its_lever_arm() {
        // Root at the origin with a child 2 units along x. A rotation of the root by a
        // small angle a about z, against none, moves the child's origin by 2·2·sin(a/2)
        // and its shell points (at 0.5) by up to (2 + 0.5)·2·sin(a/2).
        let a = 0.01f64;
        let hierarchy = Hierarchy {
            parents: vec![None, Some(0)],
            rest: vec![
                (DVec3::ZERO, DQuat::IDENTITY, DVec3::ONE),
                (DVec3::new(2.0, 0.0, 0.0), DQuat::IDENTITY, DVec3::ONE),
            ],
            order: vec![0, 1],
        };
        let times = [0.0, 1.0];
        let turned = DQuat::from_rotation_z(a);
        let turned_values = [
            turned.x, turned.y, turned.z, turned.w, turned.x, turned.y, turned.z, turned.w,
        ];
        let still_values = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];
        let keys = |values| Keys {
            times: &[0.0, 1.0],
            values,
            dim: 4,
            space: Space::Quaternion,
        };
        let (c1, c2) = (
            Curve::new(keys(&turned_values), Shape::Linear),
            Curve::new(keys(&still_values), Shape::Linear),
        );
        let reference = [Animated {
            node: 0,
            path: TargetPath::Rotation,
            curve: &c1,
        }];
        let played = [Animated {
            node: 0,
            path: TargetPath::Rotation,
            curve: &c2,
        }];
        let e = world_errors(
            &hierarchy,
            &reference,
            &hierarchy,
            &played,
            &[Some(0), Some(1)],
            &times,
            0.5,
        );
        let chord = 2.0 * (a / 2.0).sin();
        assert!((e[0].max - 0.5 * chord).abs() < 1e-12, "{:?}", e[0]);
        assert!((e[1].max - 2.5 * chord).abs() < 1e-12, "{:?}", e[1]);
        assert!((e[1].rms - 2.5 * chord).abs() < 1e-12);
        assert_eq!(hierarchy.extent(), 2.0);
    }
}
