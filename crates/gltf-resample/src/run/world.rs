//! World-space error: what an artist sees. `--tolerance world=D` finds per-channel local
//! tolerances under which every node's world-space error ([`crate::measure`]'s `world`
//! module: points at a shell distance from each node, through the hierarchy) stays within
//! D; `diff --shell S` measures it between any two files.
//!
//! The budgets start from each node's lever arm: a rotation or scale error of node n moves
//! the points of its subtree by up to `R_n` times it, where `R_n` is the farthest any node
//! below n (at rest), plus the shell, lies from n's origin; and errors add along a chain of
//! k animated nodes. So node n's m animated paths get `D / (k·m)` each, in scene units for
//! its translation, divided by `R_n` (in radians, or as a ratio) for its rotation and scale.
//! All budgets are then scaled by one factor: the largest, of a few tried, under which the
//! measured world error of every node stays within D.

use std::collections::{BTreeMap, HashSet};
use std::path::Path;

use serde::Serialize;

use crate::asset::load::Asset;
use crate::asset::track::{self, Location, TargetPath, Track};
use crate::curve::methods::{fitted_track, Ends, Input, Method, SourceInterpolation};
use crate::curve::Curve;
use crate::error::Result;
use crate::measure::world::{clip_times, world_errors, Animated, Hierarchy};
use crate::measure::ErrorStats;
use crate::run::options::Options;
use crate::run::plan::resample_asset;
use crate::run::report::combine;

/// Points looked at between two keys of a clip, besides the keys.
const PER_GAP: usize = 4;
/// Bakes tried at most while the budgets' factor is searched.
const TRIES: usize = 7;
/// The default shell distance, as a share of the skeleton's extent (the diagonal of the box
/// around its nodes at rest).
pub(crate) const SHELL_SHARE: f64 = 0.01;

/// One node's world-space error.
#[derive(Clone, Debug, Serialize)]
pub struct NodeWorldError {
    /// Index of the node.
    pub node: usize,
    /// Its name, if it has one.
    pub node_name: Option<String>,
    /// Max and rms over every clip that moves it, scene units.
    pub error: ErrorStats,
}

/// The world-space errors of a run or a diff.
#[derive(Clone, Debug, Serialize)]
pub struct WorldReport {
    /// The tolerance asked (`world=D`), if one was.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tolerance: Option<f64>,
    /// The shell distance, scene units.
    pub shell: f64,
    /// The largest over the nodes, and the rms over every node and clip.
    pub error: ErrorStats,
    /// Each node that an animation moves (itself or through an ancestor).
    pub nodes: Vec<NodeWorldError>,
}

/// Each channel's own tolerance, by (animation, channel).
type ChannelTolerances = BTreeMap<(usize, usize), f64>;

/// The channels played by a method's curve rather than by their source's, and the method.
type ByMethod<'s, 'm> = (&'s HashSet<(usize, usize)>, Option<(&'m dyn Method, Ends)>);

/// How one side of a comparison plays a channel.
enum Played<'m> {
    /// By the source's own interpolation of its keys.
    Source,
    /// By `method`'s curve through them.
    Method(&'m dyn Method, Ends),
}

/// Whether channels of `path` move their node (weights deform a mesh, pointers set other
/// properties).
fn moves_a_node(path: TargetPath) -> bool {
    matches!(
        path,
        TargetPath::Translation | TargetPath::Rotation | TargetPath::Scale
    )
}

/// The shell distance for `asset`: `shell`, or [`SHELL_SHARE`] of its skeleton's extent.
pub(crate) fn shell_for(asset: &Asset, shell: Option<f64>) -> f64 {
    shell.unwrap_or_else(|| SHELL_SHARE * Hierarchy::of(asset).extent())
}

/// The world error of `b` against `a`: for each channel of `a` (moving a node), its match
/// in `b` by `matching` (None: B leaves that property at rest), A played as `reference`
/// says for the channels in `by_method` (by the source's interpolation for the others), B by
/// its source's. `node_in_b` maps A's nodes to B's.
fn world_report(
    a: &Asset,
    b: &Asset,
    by_method: ByMethod<'_, '_>,
    matching: &dyn Fn(&Location) -> Option<Location>,
    node_in_b: &[Option<usize>],
    shell: f64,
) -> Result<WorldReport> {
    let (ha, hb) = (Hierarchy::of(a), Hierarchy::of(b));
    let mut per_node: Vec<Vec<(ErrorStats, f64)>> = vec![Vec::new(); ha.len()];
    for animation in 0..a.root.animations.len() {
        let locations: Vec<Location> = track::channels(a)
            .filter(|l| l.animation == animation && moves_a_node(l.path))
            .collect();
        if locations.is_empty() {
            continue;
        }
        // A's tracks as each is played (fitted where the method needs it), and B's.
        let mut tracks_a: Vec<(Track, Played<'_>)> = Vec::new();
        let mut tracks_b: Vec<Track> = Vec::new();
        for l in &locations {
            let resampled = by_method.0.contains(&(l.animation, l.channel));
            let t = match track::read(a, l.clone()) {
                Ok(t) => t,
                // A bake's channel carried over because its data is invalid
                // (`--skip-invalid`): neither side can play it.
                Err(_) if by_method.1.is_some() && !resampled => continue,
                Err(e) => return Err(e.in_file(&a.path)),
            };
            let played = match by_method.1 {
                Some((method, ends)) if resampled => (
                    fitted_track(method, &t).into_owned(),
                    Played::Method(method, ends),
                ),
                _ => (t, Played::Source),
            };
            tracks_a.push(played);
            if let Some(lb) = matching(l) {
                tracks_b.push(track::read(b, lb).map_err(|e| e.in_file(&b.path))?);
            }
        }
        let inputs_a: Vec<Input<'_>> = tracks_a
            .iter()
            .map(|(t, p)| match p {
                Played::Method(m, ends) if m.uses_ends() => Input::from_track(t, *ends),
                _ => Input::from_track(t, Ends::Paper),
            })
            .collect();
        let curves_a: Vec<Curve<'_>> = inputs_a
            .iter()
            .zip(&tracks_a)
            .map(|(i, (t, p))| match p {
                Played::Method(m, _) => m.fit(i).map_err(|e| e.at(&t.location)),
                Played::Source => SourceInterpolation.fit(i),
            })
            .collect::<Result<_>>()?;
        let inputs_b: Vec<Input<'_>> = tracks_b
            .iter()
            .map(|t| Input::from_track(t, Ends::Paper))
            .collect();
        let curves_b: Vec<Curve<'_>> = inputs_b
            .iter()
            .map(|i| SourceInterpolation.fit(i))
            .collect::<Result<_>>()?;
        let reference: Vec<Animated<'_>> = tracks_a
            .iter()
            .zip(&curves_a)
            .map(|((t, _), c)| Animated {
                node: t.location.node,
                path: t.location.path,
                curve: c,
            })
            .collect();
        let played: Vec<Animated<'_>> = tracks_b
            .iter()
            .zip(&curves_b)
            .map(|(t, c)| Animated {
                node: t.location.node,
                path: t.location.path,
                curve: c,
            })
            .collect();
        let times = clip_times(curves_a.iter().chain(&curves_b), PER_GAP);
        let duration = times.last().zip(times.first()).map_or(0.0, |(e, s)| e - s);
        let errors = world_errors(&ha, &reference, &hb, &played, node_in_b, &times, shell);
        // The nodes this clip moves: the animated ones and everything below them.
        let animated: HashSet<usize> = locations.iter().map(|l| l.node).collect();
        for (n, e) in errors.into_iter().enumerate() {
            let mut up = Some(n);
            while let Some(k) = up {
                if animated.contains(&k) {
                    per_node[n].push((e, duration));
                    break;
                }
                up = ha.parent(k);
            }
        }
    }
    let nodes: Vec<NodeWorldError> = per_node
        .iter()
        .enumerate()
        .filter(|(_, parts)| !parts.is_empty())
        .map(|(n, parts)| NodeWorldError {
            node: n,
            node_name: a.names.node(n).map(|n| n.to_string()),
            error: combine(parts.iter().copied()),
        })
        .collect();
    let error = combine(per_node.iter().flatten().copied());
    Ok(WorldReport {
        tolerance: None,
        shell,
        error,
        nodes,
    })
}

/// `diff --shell`: B's world error against A, both played as the glTF specification plays
/// them; channels matched by `matching`, nodes by `node_in_b`.
pub(crate) fn diff_world(
    a: &Asset,
    b: &Asset,
    matching: &dyn Fn(&Location) -> Option<Location>,
    node_in_b: &[Option<usize>],
    shell: Option<f64>,
) -> Result<WorldReport> {
    let shell = shell_for(a, shell);
    world_report(a, b, (&HashSet::new(), None), matching, node_in_b, shell)
}

/// The world error of `output` (a bake of `asset` by `options`) against the method's curves
/// of the channels it resampled, `resampled`.
fn bake_world_error(
    asset: &Asset,
    output: &Asset,
    options: &Options,
    resampled: &HashSet<(usize, usize)>,
    shell: f64,
) -> Result<WorldReport> {
    let identity: Vec<Option<usize>> = (0..asset.root.nodes.len()).map(Some).collect();
    // The bake keeps every channel where it was.
    let channels: std::collections::HashMap<(usize, usize), Location> = track::channels(output)
        .map(|o| ((o.animation, o.channel), o))
        .collect();
    let same = |l: &Location| channels.get(&(l.animation, l.channel)).cloned();
    let method = (options.method, options.ends);
    world_report(
        asset,
        output,
        (resampled, Some(method)),
        &same,
        &identity,
        shell,
    )
}

/// Per-channel tolerances for `--tolerance world=D`: the budgets of the module's doc, scaled
/// by the largest of the factors tried whose bake keeps every node within `distance`; and
/// the world error measured under them. The bakes are done in memory, as a `.glb`; the
/// caller bakes again, with the tolerances returned, to write its output.
pub(crate) fn world_tolerances(
    asset: &Asset,
    options: &Options,
    distance: f64,
    shell: Option<f64>,
) -> Result<(ChannelTolerances, WorldReport)> {
    let shell = shell_for(asset, shell);
    let seed = budgets(asset, options, distance, shell);
    let probe = Path::new("world.glb");
    let measured = |factor: f64| -> Result<(ChannelTolerances, WorldReport)> {
        let tolerances: BTreeMap<(usize, usize), f64> =
            seed.iter().map(|(k, v)| (*k, v * factor)).collect();
        let mut opts = options.clone();
        opts.channel_tolerances = tolerances.clone();
        // The per-channel errors are not needed to try a factor: the world error is.
        opts.measure = false;
        let (report, files) = resample_asset(asset, probe, &opts)?;
        let baked = Asset::from_bytes(probe, &files[0].bytes)?;
        let resampled: HashSet<(usize, usize)> = report
            .channels
            .iter()
            .map(|c| (c.id.animation, c.id.channel))
            .collect();
        Ok((
            tolerances,
            bake_world_error(asset, &baked, &opts, &resampled, shell)?,
        ))
    };
    // The error grows about in proportion to the budgets: each try aims at 0.97 D from
    // the last; the largest factor that met D is kept.
    let mut factor = 1.0;
    let mut best: Option<(f64, ChannelTolerances, WorldReport)> = None;
    let mut last = None;
    for _ in 0..TRIES {
        let (tolerances, world) = measured(factor)?;
        let worst = world.error.max;
        let meets = worst <= distance;
        if meets && best.as_ref().is_none_or(|b| factor > b.0) {
            best = Some((factor, tolerances.clone(), world.clone()));
        }
        let next = if worst > 0.0 {
            factor * 0.97 * distance / worst
        } else {
            factor * 4.0
        };
        last = Some((tolerances, world));
        if meets && (next / factor - 1.0).abs() < 0.02 {
            break;
        }
        factor = next.min(factor * 4.0);
    }
    let (tolerances, mut world) = match (best, last) {
        (Some((_, t, w)), _) => (t, w),
        (None, Some(last)) => last,
        (None, None) => unreachable!("TRIES is above 0"),
    };
    world.tolerance = Some(distance);
    Ok((tolerances, world))
}

/// The starting budget of each node channel to resample (the module's doc), by
/// (animation, channel); in each path's report units (degrees for rotations).
fn budgets(
    asset: &Asset,
    options: &Options,
    distance: f64,
    shell: f64,
) -> BTreeMap<(usize, usize), f64> {
    let h = Hierarchy::of(asset);
    let rest = h.rest_world();
    let n = h.len();
    let locations: Vec<Location> = track::channels(asset)
        .filter(|l| options.paths.contains(&l.path) && moves_a_node(l.path))
        .collect();
    let mut animated_paths = vec![0usize; n];
    for l in &locations {
        animated_paths[l.node] += 1;
    }
    let animated = |k: usize| animated_paths[k] > 0;
    // Animated nodes on the chain from the root to each node, itself included.
    let chain = |mut k: usize| {
        let mut count = 0;
        loop {
            count += usize::from(animated(k));
            match h.parent(k) {
                Some(p) => k = p,
                None => return count,
            }
        }
    };
    // Each node's lever arm and the longest chain below it.
    let (mut arm, mut deepest) = (vec![shell; n], vec![0usize; n]);
    for d in 0..n {
        let below = chain(d);
        let origin = rest[d].w_axis.truncate();
        let mut up = Some(d);
        while let Some(k) = up {
            let reach = (origin - rest[k].w_axis.truncate()).length() + shell;
            arm[k] = arm[k].max(reach);
            deepest[k] = deepest[k].max(below);
            up = h.parent(k);
        }
    }
    locations
        .iter()
        .map(|l| {
            let share = distance / (deepest[l.node].max(1) * animated_paths[l.node].max(1)) as f64;
            let budget = match l.path {
                TargetPath::Translation => share,
                TargetPath::Rotation => (share / arm[l.node]).to_degrees(),
                TargetPath::Scale | TargetPath::Weights | TargetPath::Pointer => {
                    share / arm[l.node]
                }
            };
            ((l.animation, l.channel), budget)
        })
        .collect()
}
