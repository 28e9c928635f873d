//! The names of an asset's animations and nodes, read once from its document and shared by
//! every location and report row that names them (a name of any length is held once more,
//! not once a channel; the typed document holds none).

use std::sync::Arc;

use crate::asset::json::Json;

/// The names of an asset's animations and nodes, by index.
#[derive(Default)]
pub(crate) struct Names {
    animations: Vec<Option<Arc<str>>>,
    nodes: Vec<Option<Arc<str>>>,
}

impl Names {
    /// The names in `json`, a glTF document (a name that is not a string is none).
    pub(crate) fn of(json: &Json) -> Names {
        let names = |key: &str| -> Vec<Option<Arc<str>>> {
            json[key]
                .as_array()
                .into_iter()
                .flatten()
                .map(|item| item["name"].as_str().map(Arc::from))
                .collect()
        };
        Names {
            animations: names("animations"),
            nodes: names("nodes"),
        }
    }

    /// Animation `a`'s name, shared.
    pub(crate) fn animation(&self, a: usize) -> Option<&Arc<str>> {
        self.animations.get(a)?.as_ref()
    }

    /// Node `n`'s name, shared.
    pub(crate) fn node(&self, n: usize) -> Option<&Arc<str>> {
        self.nodes.get(n)?.as_ref()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::asset::json::json_doc;

    #[test]
    fn names_are_read_by_index() {
        let json: Json = json_doc!({
            "animations": [{"name": "walk"}, {}],
            "nodes": [{}, {"name": "hip"}, {"name": 3}],
        });
        let names = Names::of(&json);
        assert_eq!(names.animation(0).map(|n| &**n), Some("walk"));
        assert_eq!(names.animation(1), None);
        assert_eq!(names.node(1).map(|n| &**n), Some("hip"));
        assert_eq!(
            (names.node(0), names.node(2), names.node(9)),
            (None, None, None)
        );
    }
}
