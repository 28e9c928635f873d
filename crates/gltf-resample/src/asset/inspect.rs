//! `gltf-resample inspect`: what a file animates.

use std::fmt::Write as _;

use crate::asset::load::Asset;
use crate::asset::track;
use crate::error::Result;

/// A listing of the animations and channels of `asset`: per channel its target, path,
/// interpolation, key count and time range.
pub fn listing(asset: &Asset) -> Result<String> {
    let mut s = String::new();
    let animations = &asset.root.animations;
    let channel_count: usize = animations.iter().map(|a| a.channels.len()).sum();
    let _ = writeln!(
        s,
        "{}: {} animations, {} channels, {} nodes",
        asset.path.display(),
        animations.len(),
        channel_count,
        asset.root.nodes.len()
    );
    // Each animation's node channels (in document order, so each a run of the list).
    let mut by_animation: Vec<Vec<track::Location>> = vec![Vec::new(); animations.len()];
    for location in track::channels(asset) {
        by_animation[location.animation].push(location);
    }
    for (a, anim) in animations.iter().enumerate() {
        let located = &by_animation[a];
        let tracks = located
            .iter()
            .map(|l| track::read(asset, l.clone()))
            .collect::<Result<Vec<_>>>()?;
        let start = tracks
            .iter()
            .map(|t| t.times[0])
            .fold(f64::INFINITY, f64::min);
        let end = tracks
            .iter()
            .map(|t| t.times[t.len() - 1])
            .fold(f64::NEG_INFINITY, f64::max);
        let name = (asset.names.animation(a))
            .map(|n| format!(" {n:?}"))
            .unwrap_or_default();
        let _ = write!(s, "animation {a}{name}: {} channels", anim.channels.len());
        if tracks.is_empty() {
            let _ = writeln!(s);
            list_other_channels(&mut s, asset, a, located);
            continue;
        }
        let _ = writeln!(s, ", {start:.3} s to {end:.3} s ({:.3} s)", end - start);
        let _ = writeln!(
            s,
            "  {:>3}  {:<24} {:<11} {:<11} {:>6} {:>9} {:>9}",
            "ch", "node", "path", "interp", "keys", "start", "end"
        );
        for t in &tracks {
            let l = &t.location;
            let pointer = l
                .pointer
                .as_deref()
                .map(|p| format!("  (KHR_animation_pointer {p})"))
                .unwrap_or_default();
            let node = match (&l.node_name, l.path) {
                (_, track::TargetPath::Pointer) => "-".to_string(),
                (Some(n), _) => format!("{} {n}", l.node),
                (None, _) => l.node.to_string(),
            };
            let _ = writeln!(
                s,
                "  {:>3}  {:<24} {:<11} {:<11} {:>6} {:>9.3} {:>9.3}{pointer}",
                l.channel,
                node,
                l.path.name(),
                t.interpolation.name(),
                t.len(),
                t.times[0],
                t.times[t.len() - 1]
            );
        }
        list_other_channels(&mut s, asset, a, located);
    }
    Ok(crate::error::printable_lines(&s))
}

/// The channels of animation `a` that are not node channels (pointers to other properties,
/// which a run carries over unchanged), one line each.
fn list_other_channels(s: &mut String, asset: &Asset, a: usize, located: &[track::Location]) {
    let count = asset.root.animations[a].channels.len();
    let mut node_channel = vec![false; count];
    for l in located {
        node_channel[l.channel] = true;
    }
    for (c, _) in node_channel.iter().enumerate().filter(|(_, &node)| !node) {
        let target = &asset.json["animations"][a]["channels"][c]["target"];
        let pointer = &target["extensions"]["KHR_animation_pointer"]["pointer"];
        let what = match pointer.as_str() {
            Some(p) => format!("KHR_animation_pointer {p}"),
            None => format!("path {}", target["path"]),
        };
        let _ = writeln!(s, "  {c:>3}  {what} (carried over unchanged)");
    }
}
