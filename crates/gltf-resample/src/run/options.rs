//! What a run is asked to do: [`Options`], as the command line's flags set them.

use crate::asset::track::TargetPath;
use crate::bake::Rule;
use crate::curve::methods::{by_name, Ends, Method};
use crate::run::files::Durability;
use crate::run::tolerance::Tolerance;

/// What to do with STEP channels.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Steps {
    /// Carry them over unchanged (re-interpolating an intended jump destroys it).
    Keep,
    /// Bake them to LINEAR with their jumps kept (`bake_step`).
    Bake,
}

/// What to do.
#[derive(Clone)]
pub struct Options {
    /// The interpolation method ([`crate::methods::by_name`]).
    pub method: &'static dyn Method,
    /// Where to sample: `--du` or `--fps`.
    pub rule: Rule,
    /// The animated properties to resample; other channels are carried over unchanged.
    pub paths: Vec<TargetPath>,
    /// End condition of the tangent-deriving methods (`auto` decides per channel).
    pub ends: Ends,
    /// What to do with STEP channels.
    pub steps: Steps,
    /// Carry channels with invalid animation data over unchanged (listed under `skipped`,
    /// with the reason) instead of failing.
    pub skip_invalid: bool,
    /// Measure both errors of every channel, which the report holds. Off, they are left
    /// at zero: for runs whose report nobody sees (`--quiet` with no `--report`; batch
    /// mode with no `--report`), where measuring would be most of the work. The output
    /// file is the same either way.
    pub measure: bool,
    /// Whether the outputs are on the disk before the run returns (`--no-sync`: left to
    /// the operating system).
    pub durability: Durability,
    /// `--tolerance`: of the samples `rule` takes, only the fewest LINEAR keys whose
    /// playback stays within these errors of the method's curve are written.
    pub tolerance: Option<Tolerance>,
    /// With a tolerance, keep every original key among those written (`--keep-keys`).
    pub keep_keys: bool,
    /// Rotations written as normalized 16-bit integers (`--quantize`), their rounding
    /// measured in the baking error and, with a tolerance, counted against it.
    pub quantize: bool,
    /// With a tolerance and no grid asked for: the keys may fall anywhere, so the rule's
    /// candidates are halved wherever two neighbours are too far apart for the tolerance.
    pub keys_anywhere: bool,
    /// With a tolerance: the tolerance of single channels, by (animation, channel), in
    /// their paths' units, where it is not the path's (`--tolerance world=D` sets them).
    pub channel_tolerances: std::collections::BTreeMap<(usize, usize), f64>,
}

impl Options {
    /// The tolerance of the channel at `location`: its own where
    /// [`Options::channel_tolerances`] has one, else its path's; `None` without a tolerance.
    pub(crate) fn tolerance_of(&self, location: &crate::asset::track::Location) -> Option<f64> {
        let own = self
            .channel_tolerances
            .get(&(location.animation, location.channel));
        self.tolerance
            .map(|t| own.copied().unwrap_or_else(|| t.of(location.path)))
    }

    /// Whether every original key is among the keys written: always where the rule takes
    /// every key and no tolerance chooses among them, else where `--keep-keys` asks.
    pub fn keeps_every_key(&self) -> bool {
        match self.tolerance {
            None => self.rule.keeps_keys(),
            Some(_) => self.keep_keys || matches!(self.rule, Rule::FpsAndKeys(_)),
        }
    }
}

impl Default for Options {
    /// The command line's defaults: `cm` at ΔU 0.1 on translation channels, `--ends auto`,
    /// STEP channels kept, both errors measured, the outputs synced.
    fn default() -> Self {
        Options {
            method: by_name("cm").expect("cm is registered"),
            rule: Rule::Du(0.1),
            paths: vec![TargetPath::Translation],
            ends: Ends::Auto,
            steps: Steps::Keep,
            skip_invalid: false,
            measure: true,
            durability: Durability::Synced,
            tolerance: None,
            keep_keys: false,
            keys_anywhere: false,
            quantize: false,
            channel_tolerances: std::collections::BTreeMap::new(),
        }
    }
}
