//! The page's text: the template, its script, three.js as `data:` modules, and the files
//! in base64.

use std::collections::BTreeMap;

use base64::engine::general_purpose::STANDARD;
use base64::Engine as _;
use serde::Serialize;

use crate::asset::load::{Asset, FileBytes};
use crate::error::{Error, Result};

use super::ViewData;

const TEMPLATE: &str = include_str!("page.html");
const SCRIPT: &str = include_str!("page.js");

/// One of three.js's modules: the name the import map gives it, its source, and the
/// relative imports in it renamed to names of the map.
struct Module {
    name: &'static str,
    source: &'static str,
    renames: &'static [(&'static str, &'static str)],
}

const MODULES: [Module; 7] = [
    Module {
        name: "three/core",
        source: include_str!("three/three.core.js"),
        renames: &[],
    },
    Module {
        name: "three",
        source: include_str!("three/three.module.js"),
        renames: &[("'./three.core.js'", "'three/core'")],
    },
    Module {
        name: "three/addons/utils/BufferGeometryUtils.js",
        source: include_str!("three/BufferGeometryUtils.js"),
        renames: &[],
    },
    Module {
        name: "three/addons/utils/SkeletonUtils.js",
        source: include_str!("three/SkeletonUtils.js"),
        renames: &[],
    },
    Module {
        name: "three/addons/loaders/GLTFLoader.js",
        source: include_str!("three/GLTFLoader.js"),
        renames: &[
            (
                "'../utils/BufferGeometryUtils.js'",
                "'three/addons/utils/BufferGeometryUtils.js'",
            ),
            (
                "'../utils/SkeletonUtils.js'",
                "'three/addons/utils/SkeletonUtils.js'",
            ),
        ],
    },
    Module {
        name: "three/addons/libs/meshopt_decoder.module.js",
        source: include_str!("three/meshopt_decoder.module.js"),
        renames: &[],
    },
    Module {
        name: "three/addons/controls/OrbitControls.js",
        source: include_str!("three/OrbitControls.js"),
        renames: &[],
    },
];

impl Module {
    /// The source with its relative imports renamed.
    fn renamed(&self) -> String {
        let mut source = self.source.to_string();
        for (from, to) in self.renames {
            source = source.replace(from, to);
        }
        source
    }
}

/// The bytes of three.js the page carries, before base64.
pub(super) const THREE_BYTES: usize = {
    let mut total = 0;
    let mut i = 0;
    while i < MODULES.len() {
        total += MODULES[i].source.len();
        i += 1;
    }
    total
};

/// One file of the page and the resources it reads, in base64.
#[derive(Serialize)]
pub(super) struct EmbeddedFile {
    /// The file itself: a GLB, or a `.gltf`'s JSON text.
    main: String,
    /// Each external buffer and image, by the URI the file names it by.
    resources: BTreeMap<String, String>,
}

/// `asset`'s file and every external resource it reads (inside its folder, as the loader
/// reads them), in base64.
pub(super) fn files_of(asset: &Asset) -> Result<EmbeddedFile> {
    let bytes = FileBytes::of(&asset.path).map_err(|e| Error::io(&asset.path, e))?;
    let uris = asset
        .root
        .buffers
        .iter()
        .filter_map(|b| b.uri.as_deref())
        .chain(asset.root.images.iter().filter_map(|i| i.uri.as_deref()))
        .filter(|uri| !uri.starts_with("data:"));
    let mut resources = BTreeMap::new();
    for uri in uris {
        if !resources.contains_key(uri) {
            let (data, _) = asset.read_uri(uri).map_err(|e| e.in_file(&asset.path))?;
            resources.insert(uri.to_string(), STANDARD.encode(data));
        }
    }
    Ok(EmbeddedFile {
        main: STANDARD.encode(&bytes[..]),
        resources,
    })
}

/// The import map that names three.js's modules as `data:` URLs.
fn import_map() -> String {
    let imports: BTreeMap<&str, String> = MODULES
        .iter()
        .map(|m| {
            let url = format!(
                "data:text/javascript;base64,{}",
                STANDARD.encode(m.renamed())
            );
            (m.name, url)
        })
        .collect();
    serde_json::json!({ "imports": imports }).to_string()
}

/// JSON that may stand inside a `<script>` element: no `<` anywhere (only strings can hold
/// one, where `\u003c` reads the same).
fn script_json(value: &impl Serialize) -> String {
    let text = serde_json::to_string(value).unwrap_or_else(|_| "null".to_string());
    text.replace('<', "\\u003c")
}

/// The whole page.
pub(super) fn html(data: &ViewData, files: &[EmbeddedFile]) -> String {
    let title = data
        .files
        .iter()
        .map(|f| f.name.as_str())
        .collect::<Vec<_>>()
        .join(" vs ");
    fill(
        TEMPLATE,
        &[
            ("{{TITLE}}", &escape_html(&title)),
            ("{{IMPORT_MAP}}", &import_map()),
            ("{{SCRIPT}}", SCRIPT),
            ("{{VIEW_DATA}}", &script_json(data)),
            ("{{VIEW_FILES}}", &script_json(&files)),
        ],
    )
}

/// `template` with each placeholder replaced by its text; only the template's own text is
/// searched, never what was put in.
fn fill(template: &str, parts: &[(&str, &str)]) -> String {
    let mut out =
        String::with_capacity(template.len() + parts.iter().map(|p| p.1.len()).sum::<usize>());
    let mut rest = template;
    while let Some((at, (key, text))) = parts
        .iter()
        .filter_map(|p| rest.find(p.0).map(|i| (i, p)))
        .min_by_key(|(i, _)| *i)
    {
        out.push_str(&rest[..at]);
        out.push_str(text);
        rest = &rest[at + key.len()..];
    }
    out.push_str(rest);
    out
}

/// Text as HTML shows it.
fn escape_html(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn modules_import_only_names_of_the_map() {
        let names: Vec<&str> = MODULES.iter().map(|m| m.name).collect();
        let mut checked = 0;
        for m in &MODULES {
            for (from, _) in m.renames {
                assert!(m.source.contains(from), "{} imports {from}", m.name);
            }
            let source = m.renamed();
            // Every `import ... from '...'` and `export ... from '...'` statement.
            let statements = source.lines().filter(|l| {
                let starts = ["import ", "export ", "} from "]
                    .iter()
                    .any(|p| l.starts_with(p));
                starts && l.contains(" from '")
            });
            for line in statements {
                let after = line.rsplit(" from '").next().unwrap_or("");
                let specifier = after.split('\'').next().unwrap_or("");
                assert!(names.contains(&specifier), "{} imports {specifier}", m.name);
                checked += 1;
            }
            assert!(
                !source.contains("</script"),
                "{} would end its script",
                m.name
            );
        }
        // three.module.js 2, GLTFLoader 3, each of the other addons 1.
        assert_eq!(checked, 8);
        assert!(!SCRIPT.contains("</script"));
    }

    #[test]
    fn placeholders_are_filled_from_the_template_only() {
        let page = fill("<{{A}}|{{B}}>", &[("{{A}}", "{{B}}"), ("{{B}}", "b")]);
        assert_eq!(page, "<{{B}}|b>");
    }

    #[test]
    fn json_in_a_script_holds_no_angle_bracket() {
        let text = script_json(&serde_json::json!({ "name": "</script><b>" }));
        assert!(!text.contains('<'));
        let back: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(back["name"], "</script><b>");
    }
}
