//! `diff A B`: what another tool (or a run of this one) did to an animation. Each node
//! channel of A is matched with the channel of B that animates the same property of the
//! same node in the same animation, both are played as the glTF specification plays them,
//! and B is measured against A over the time both span: max and rms, in each path's units.

use std::collections::BTreeMap;

use serde::Serialize;

use crate::asset::load::Asset;
use crate::asset::track::{self, Interpolation, Location, TargetPath, Track};
use crate::bake::SampleView;
use crate::curve::methods::{Ends, Input, Method, SourceInterpolation};
use crate::curve::Curve;
use crate::error::{printable_lines, Result};
use crate::measure::{self, ErrorStats};
use crate::run::report::{combine, units, ChannelId};

/// One channel of A and its match in B.
#[derive(Clone, Debug, Serialize)]
pub struct DiffRow {
    /// Which channel of A (its interpolation is A's).
    #[serde(flatten)]
    pub id: ChannelId,
    /// Keys in A.
    pub keys_a: usize,
    /// Keys in B.
    pub keys_b: usize,
    /// B's sampler interpolation.
    pub interpolation_b: Interpolation,
    /// The time both span, seconds: where they were compared.
    pub start: f64,
    /// The end of the time both span.
    pub end: f64,
    /// How much longer (positive) or shorter B's time range is than A's, seconds.
    pub duration_difference: f64,
    /// Units of the error.
    pub units: &'static str,
    /// B against A over `start..end`.
    pub error: ErrorStats,
    /// Whether the error is exact (both LINEAR over the same span) or sampled densely and
    /// refined.
    pub exact: bool,
}

/// Errors of all channels of one path: the largest max, and the rms weighted by duration.
#[derive(Clone, Debug, Serialize)]
pub struct DiffTotals {
    /// Channels compared.
    pub channels: usize,
    /// Units of the error.
    pub units: &'static str,
    /// Combined.
    pub error: ErrorStats,
}

/// What `diff` found.
#[derive(Clone, Debug, Serialize)]
pub struct Diff {
    /// The two files.
    pub a: String,
    /// The file compared against A.
    pub b: String,
    /// One row per matched channel, in A's document order.
    pub channels: Vec<DiffRow>,
    /// A's channels with no match in B (and why), and B's left over.
    pub unmatched: Vec<String>,
    /// The errors combined per path.
    pub by_path: BTreeMap<TargetPath, DiffTotals>,
    /// Each node's world-space error, where asked ([`Diff::measure_world`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub world: Option<crate::run::world::WorldReport>,
}

/// Compares the node channels of `b` with those of `a` whose path is in `paths`.
///
/// Animations match by name where both have one, else by index; nodes by name, else as the
/// same joint of the same skin, else by index, so that a tool that renumbers nodes
/// (gltfpack prunes them) is still followed.
pub fn diff(a: &Asset, b: &Asset, paths: &[TargetPath]) -> Result<Diff> {
    let Matched { pairs, unmatched } = matched_tracks(a, b, paths)?;
    let rows = rows(&pairs)?;
    let mut by_path = BTreeMap::new();
    for path in TargetPath::ALL {
        let of_path: Vec<&DiffRow> = rows.iter().filter(|r| r.id.path == path).collect();
        if of_path.is_empty() {
            continue;
        }
        let error = combine(of_path.iter().map(|r| (r.error, r.end - r.start)));
        by_path.insert(
            path,
            DiffTotals {
                channels: of_path.len(),
                units: units(path),
                error,
            },
        );
    }
    Ok(Diff {
        a: a.path.display().to_string(),
        b: b.path.display().to_string(),
        channels: rows,
        unmatched,
        by_path,
        world: None,
    })
}

/// A's channels read with their matches in B.
pub(crate) struct Matched {
    /// A's track and B's, in A's document order.
    pub(crate) pairs: Vec<(Track, Track)>,
    /// What matched nothing, with the reason.
    pub(crate) unmatched: Vec<String>,
}

/// The channels of `a` whose path is in `paths`, each read with its match in `b`.
pub(crate) fn matched_tracks(a: &Asset, b: &Asset, paths: &[TargetPath]) -> Result<Matched> {
    let matcher = Matcher::new(a, b);
    let mut used = vec![false; matcher.b_channels.len()];
    let mut pairs = Vec::new();
    let mut unmatched = Vec::new();
    for location in track::channels(a).filter(|l| paths.contains(&l.path)) {
        let Some(i) = matcher.first(&location, |i| !used[i]) else {
            unmatched.push(format!("{location}: no channel of B animates it"));
            continue;
        };
        used[i] = true;
        let other = matcher.b_channels[i].clone();
        let ta = track::read(a, location.clone()).map_err(|e| e.in_file(&a.path))?;
        let tb = track::read(b, other).map_err(|e| e.in_file(&b.path))?;
        pairs.push((ta, tb));
    }
    for (other, _) in matcher
        .b_channels
        .iter()
        .zip(&used)
        .filter(|(l, u)| !**u && paths.contains(&l.path))
    {
        unmatched.push(format!("B's {other}: no channel of A animates it"));
    }
    Ok(Matched { pairs, unmatched })
}

/// A part of what a channel animates, as the matching rule compares it.
#[derive(Clone, PartialEq, Eq, Hash)]
enum Part {
    Name(String),
    Index(usize),
    Joint(usize, usize),
    Pointer(String),
}

/// Finds, for a channel of A, the channels of B that animate the same thing
/// ([`Matcher::same_target`]), through an index of B's channels by every part the rule may
/// compare, so that matching takes time in proportion to the channels, not their square.
struct Matcher<'f> {
    a: &'f Asset,
    b: &'f Asset,
    /// B's channels, in document order.
    b_channels: Vec<Location>,
    /// Each node's first place in a skin, per file.
    joints: [std::collections::HashMap<usize, (usize, usize)>; 2],
    /// B's channels (indices, increasing) by path, animation part and node part.
    by_key: std::collections::HashMap<(TargetPath, Part, Part), Vec<usize>>,
}

impl<'f> Matcher<'f> {
    fn new(a: &'f Asset, b: &'f Asset) -> Self {
        let joints_of = |asset: &Asset| {
            let mut joints = std::collections::HashMap::new();
            for (s, skin) in asset.root.skins.iter().enumerate() {
                for (k, j) in skin.joints.iter().enumerate() {
                    joints.entry(j.value()).or_insert((s, k));
                }
            }
            joints
        };
        let mut matcher = Matcher {
            a,
            b,
            b_channels: track::channels(b).collect(),
            joints: [joints_of(a), joints_of(b)],
            by_key: std::collections::HashMap::new(),
        };
        for (i, l) in matcher.b_channels.iter().enumerate() {
            for key in matcher.keys(1, l) {
                matcher.by_key.entry(key).or_default().push(i);
            }
        }
        matcher
    }

    /// Every key a channel of file `side` (0 for A, 1 for B) may be found by: its path with
    /// each part of its animation (its index, its name) and of its node (index, name,
    /// joint), or its pointer.
    fn keys(&self, side: usize, l: &Location) -> Vec<(TargetPath, Part, Part)> {
        let asset = [self.a, self.b][side];
        let mut animation = vec![Part::Index(l.animation)];
        animation.extend(
            asset
                .names
                .animation(l.animation)
                .map(|n| Part::Name(n.to_string())),
        );
        let node = match (l.path, &l.pointer) {
            (TargetPath::Pointer, Some(p)) => vec![Part::Pointer(p.clone())],
            _ => {
                let mut parts = vec![Part::Index(l.node)];
                parts.extend(l.node_name.as_deref().map(|n| Part::Name(n.to_string())));
                parts.extend(
                    self.joints[side]
                        .get(&l.node)
                        .map(|&(s, k)| Part::Joint(s, k)),
                );
                parts
            }
        };
        animation
            .iter()
            .flat_map(|an| node.iter().map(move |n| (l.path, an.clone(), n.clone())))
            .collect()
    }

    /// The first channel of B (in document order) that `usable` allows and that animates
    /// what `la` animates in A.
    fn first(&self, la: &Location, usable: impl Fn(usize) -> bool) -> Option<usize> {
        self.keys(0, la)
            .iter()
            .filter_map(|key| self.by_key.get(key))
            .flat_map(|list| list.iter().copied())
            .filter(|&i| usable(i) && self.same_target(la, &self.b_channels[i]))
            .min()
    }

    /// Whether `lb` in B animates what `la` animates in A: the same path, of animations
    /// named alike (else at the same index), of nodes named alike, else the same joint of
    /// the same skin (a tool that renumbers unnamed nodes keeps a skeleton's joint order),
    /// else at the same index; for a pointer, the same pointer.
    fn same_target(&self, la: &Location, lb: &Location) -> bool {
        let named_alike = |x: Option<&std::sync::Arc<str>>,
                           y: Option<&std::sync::Arc<str>>,
                           i: usize,
                           j: usize| match (x, y) {
            (Some(x), Some(y)) => x == y,
            _ => i == j,
        };
        let (aa, ab) = (
            self.a.names.animation(la.animation),
            self.b.names.animation(lb.animation),
        );
        let same_property = match la.path {
            TargetPath::Pointer => la.pointer == lb.pointer,
            _ => self.same_node(la.node, lb.node),
        };
        la.path == lb.path && named_alike(aa, ab, la.animation, lb.animation) && same_property
    }

    /// Whether node `nb` of B is node `na` of A: named alike, else the same joint of the
    /// same skin, else at the same index.
    fn same_node(&self, na: usize, nb: usize) -> bool {
        match (self.a.names.node(na), self.b.names.node(nb)) {
            (Some(x), Some(y)) => x == y,
            _ => match (self.joints[0].get(&na), self.joints[1].get(&nb)) {
                (Some(x), Some(y)) => x == y,
                _ => na == nb,
            },
        }
    }

    /// The node of B that is node `na` of A, if any: found, as channels are, among B's
    /// nodes of the same name, joint or index.
    fn node_in_b(
        &self,
        na: usize,
        b_nodes: &std::collections::HashMap<Part, Vec<usize>>,
    ) -> Option<usize> {
        let mut parts = vec![Part::Index(na)];
        parts.extend(self.a.names.node(na).map(|n| Part::Name(n.to_string())));
        parts.extend(self.joints[0].get(&na).map(|&(s, k)| Part::Joint(s, k)));
        parts
            .iter()
            .filter_map(|p| b_nodes.get(p))
            .flat_map(|list| list.iter().copied())
            .filter(|&nb| self.same_node(na, nb))
            .min()
    }

    /// B's nodes by each part they may be found by.
    fn b_nodes(&self) -> std::collections::HashMap<Part, Vec<usize>> {
        let mut nodes: std::collections::HashMap<Part, Vec<usize>> =
            std::collections::HashMap::new();
        for nb in 0..self.b.root.nodes.len() {
            nodes.entry(Part::Index(nb)).or_default().push(nb);
            if let Some(name) = self.b.names.node(nb) {
                nodes
                    .entry(Part::Name(name.to_string()))
                    .or_default()
                    .push(nb);
            }
            if let Some(&(s, k)) = self.joints[1].get(&nb) {
                nodes.entry(Part::Joint(s, k)).or_default().push(nb);
            }
        }
        nodes
    }
}

/// One row per matched pair: B's track against A's.
pub(crate) fn rows(pairs: &[(Track, Track)]) -> Result<Vec<DiffRow>> {
    pairs.iter().map(|(ta, tb)| compare(ta, tb)).collect()
}

impl Diff {
    /// Adds B's world-space error against A ([`Diff::world`]) at shell distance `shell`
    /// (default: 1 % of A's skeleton's extent): channels and nodes matched as the rows
    /// match them.
    pub fn measure_world(&mut self, a: &Asset, b: &Asset, shell: Option<f64>) -> Result<()> {
        let matcher = Matcher::new(a, b);
        let matching = |l: &Location| {
            matcher
                .first(l, |_| true)
                .map(|i| matcher.b_channels[i].clone())
        };
        let b_nodes = matcher.b_nodes();
        let node_in_b: Vec<Option<usize>> = (0..a.root.nodes.len())
            .map(|na| matcher.node_in_b(na, &b_nodes))
            .collect();
        self.world = Some(crate::run::world::diff_world(
            a, b, &matching, &node_in_b, shell,
        )?);
        Ok(())
    }
}

/// Calls `f` with A's and B's tracks played as glTF plays them, and the time both span.
fn played<R>(
    ta: &Track,
    tb: &Track,
    f: impl FnOnce(&Curve<'_>, &Curve<'_>, f64, f64) -> R,
) -> Result<R> {
    let input = |t| Input::from_track(t, Ends::Paper);
    let (ia, ib) = (input(ta), input(tb));
    let (ca, cb) = (SourceInterpolation.fit(&ia)?, SourceInterpolation.fit(&ib)?);
    let start = ta.times[0].max(tb.times[0]);
    let end = ta.times[ta.len() - 1].min(tb.times[tb.len() - 1]);
    Ok(f(&ca, &cb, start, end))
}

/// B's error against A over the time both span, as `(time, error)` points in time order:
/// the points [`compare`]'s measure looks at, whose largest is the row's maximum.
#[cfg(feature = "view")]
pub(crate) fn error_over_time(ta: &Track, tb: &Track) -> Result<Vec<(f64, f64)>> {
    played(ta, tb, |ca, cb, start, end| {
        if end <= start {
            Vec::new()
        } else {
            measure::error_over_time(cb, ca, ta.location.path, start, end)
        }
    })
}

/// B's track against A's, over the time both span.
fn compare(ta: &Track, tb: &Track) -> Result<DiffRow> {
    let path = ta.location.path;
    let (sa, ea) = (ta.times[0], ta.times[ta.len() - 1]);
    let (sb, eb) = (tb.times[0], tb.times[tb.len() - 1]);
    let same_span = (sa as f32, ea as f32) == (sb as f32, eb as f32);
    // B played as LINEAR over the same span: the exact measure of a bake, with B's keys as
    // the samples.
    let exact = same_span && tb.interpolation == Interpolation::Linear;
    let (start, end, error) = played(ta, tb, |ca, cb, start, end| {
        let error = if end <= start {
            ErrorStats::default()
        } else if exact {
            let times: Vec<f32> = tb.times.iter().map(|&t| t as f32).collect();
            let values: Vec<f32> = tb.values.iter().map(|&v| v as f32).collect();
            let samples = SampleView {
                times: &times,
                values: &values,
                dim: tb.dim,
            };
            measure::baking_error(ca, samples, path, None)
        } else {
            measure::between(cb, ca, path, start, end)
        };
        (start, end, error)
    })?;
    Ok(DiffRow {
        id: ChannelId::new(&ta.location, ta.interpolation),
        keys_a: ta.len(),
        keys_b: tb.len(),
        interpolation_b: tb.interpolation,
        start,
        end,
        duration_difference: (eb - sb) - (ea - sa),
        units: units(path),
        error,
        exact,
    })
}

impl Diff {
    /// A table for people: the channels B changes most, and the totals per path.
    pub fn table(&self) -> String {
        use std::fmt::Write as _;
        let mut s = String::new();
        let _ = writeln!(
            s,
            "{} -> {}: {} channels compared",
            self.a,
            self.b,
            self.channels.len()
        );
        let mut rows: Vec<&DiffRow> = self.channels.iter().collect();
        rows.sort_by(|x, y| y.error.max.total_cmp(&x.error.max));
        let shown = rows.len().min(20);
        if shown < rows.len() {
            let _ = writeln!(s, "the {shown} that differ most:");
        }
        if shown > 0 {
            let _ = writeln!(
                s,
                "  {:<24} {:<11} {:>11} {:>10} {:>10}  units",
                "node", "path", "keys a>b", "max", "rms"
            );
        }
        for r in &rows[..shown] {
            let node = r.id.target();
            let node: String = node.chars().take(24).collect();
            let _ = writeln!(
                s,
                "  {node:<24} {:<11} {:>11} {:>10.3e} {:>10.3e}  {}",
                r.id.path.name(),
                format!("{}>{}", r.keys_a, r.keys_b),
                r.error.max,
                r.error.rms,
                r.units
            );
        }
        for (path, t) in &self.by_path {
            let _ = writeln!(
                s,
                "{path}: {} channels, max {:.3e} rms {:.3e} ({})",
                t.channels, t.error.max, t.error.rms, t.units
            );
        }
        let longer = self
            .channels
            .iter()
            .filter(|r| r.duration_difference.abs() > 1e-6)
            .count();
        if longer > 0 {
            let _ = writeln!(
                s,
                "{longer} channels span another time range in B: compared over the time both span"
            );
        }
        if let Some(w) = &self.world {
            let worst = w
                .nodes
                .iter()
                .max_by(|x, y| x.error.max.total_cmp(&y.error.max));
            let _ = write!(
                s,
                "world (shell {:.4}): {} nodes, max {:.3e} rms {:.3e} (scene units)",
                w.shell,
                w.nodes.len(),
                w.error.max,
                w.error.rms
            );
            if let Some(n) = worst {
                let name = n
                    .node_name
                    .as_deref()
                    .map(|x| format!(" {x}"))
                    .unwrap_or_default();
                let _ = write!(s, ", the most at node {}{name}", n.node);
            }
            let _ = writeln!(s);
        }
        for u in &self.unmatched {
            let _ = writeln!(s, "unmatched: {u}");
        }
        printable_lines(&s)
    }
}
