//! Everything a run is not asked to change comes out equal by content, whatever its index
//! becomes: per asset and per output container.

mod common;

use common::*;
use gltf_resample::internals::Asset;
use gltf_resample::Json;
use serde_json::json;

/// The bytes an accessor reads: its buffer view from the accessor's offset on, and its sparse
/// index and value bytes. Equal bytes mean equal content, whatever the indices.
fn accessor_bytes(asset: &Asset, index: usize) -> Vec<u8> {
    let a = &asset.json["accessors"][index];
    let view_bytes = |view: &Json, offset: u64| -> Vec<u8> {
        let v = &asset.json["bufferViews"][view.as_u64().unwrap() as usize];
        // A compressed view: its stream as stored, what it says of itself, and where in the
        // decoded view the accessor starts.
        if let Some(ext) = v["extensions"].get("EXT_meshopt_compression") {
            let at = ext["byteOffset"].as_u64().unwrap_or(0) as usize;
            let end = at + ext["byteLength"].as_u64().unwrap() as usize;
            let buffer = ext["buffer"].as_u64().unwrap() as usize;
            let mut bytes = asset.buffers[buffer][at..end].to_vec();
            for key in ["byteStride", "count", "mode", "filter"] {
                bytes.extend(ext[key].to_string().bytes());
            }
            bytes.extend(offset.to_le_bytes());
            return bytes;
        }
        let start = v["byteOffset"].as_u64().unwrap_or(0) + offset;
        let end = v["byteOffset"].as_u64().unwrap_or(0) + v["byteLength"].as_u64().unwrap();
        asset.buffers[v["buffer"].as_u64().unwrap() as usize][start as usize..end as usize].to_vec()
    };
    let mut bytes = Vec::new();
    if !a["bufferView"].is_null() {
        bytes.extend(view_bytes(
            &a["bufferView"],
            a["byteOffset"].as_u64().unwrap_or(0),
        ));
    }
    if let Some(sparse) = a.get("sparse") {
        for part in ["indices", "values"] {
            bytes.extend(view_bytes(
                &sparse[part]["bufferView"],
                sparse[part]["byteOffset"].as_u64().unwrap_or(0),
            ));
        }
    }
    bytes
}

/// An accessor's description without its (renumberable) buffer view.
fn accessor_meta(asset: &Asset, index: usize) -> Json {
    let mut a = asset.json["accessors"][index].clone();
    let o = a.as_object_mut().unwrap();
    o.remove("bufferView");
    o.remove("byteOffset");
    if let Some(s) = o.get_mut("sparse") {
        for part in ["indices", "values"] {
            s[part].as_object_mut().unwrap().remove("bufferView");
            s[part].as_object_mut().unwrap().remove("byteOffset");
        }
    }
    a
}

/// An image's bytes, from a data URI or a buffer view.
fn image_bytes(asset: &Asset, index: usize) -> Vec<u8> {
    let image = &asset.json["images"][index];
    match image.get("uri").and_then(Json::as_str) {
        Some(uri) => asset.read_uri(uri).unwrap().0,
        None => {
            let v = &asset.json["bufferViews"][image["bufferView"].as_u64().unwrap() as usize];
            let start = v["byteOffset"].as_u64().unwrap_or(0) as usize;
            asset.buffers[v["buffer"].as_u64().unwrap() as usize]
                [start..start + v["byteLength"].as_u64().unwrap() as usize]
                .to_vec()
        }
    }
}

fn without(mut v: Json, keys: &[&str]) -> Json {
    for k in keys {
        v.as_object_mut().unwrap().remove(k);
    }
    v
}

fn assert_lossless(input: &std::path::Path, output: &std::path::Path) {
    let (a, b) = (Asset::open(input).unwrap(), Asset::open(output).unwrap());
    let name = input.display();
    // Every top-level member that does not hold binary layout is equal as JSON.
    for (key, value) in a.json.as_object().unwrap() {
        if [
            "accessors",
            "bufferViews",
            "buffers",
            "animations",
            "meshes",
            "skins",
            "images",
        ]
        .contains(&key)
        {
            continue;
        }
        // The one extension the run may retire: meshopt, once no view is compressed.
        let compressed = |doc: &Json| {
            doc["bufferViews"].as_array().is_some_and(|v| {
                v.iter()
                    .any(|v| v["extensions"].get("EXT_meshopt_compression").is_some())
            })
        };
        if key.starts_with("extensions") && key != "extensions" && !compressed(&b.json) {
            let mut names = value.as_array().unwrap().clone();
            names.retain(|n| n != "EXT_meshopt_compression");
            let expected = (!names.is_empty()).then_some(Json::Array(names));
            assert_eq!(expected.as_ref(), b.json.get(key), "{name}: {key}");
            continue;
        }
        assert_eq!(Some(value), b.json.get(key), "{name}: {key}");
    }
    // Meshes: the same JSON but for accessor indices, and the same accessor contents.
    let meshes = a.json["meshes"].as_array().cloned().unwrap_or_default();
    for (m, mesh) in meshes.iter().enumerate() {
        let out_mesh = &b.json["meshes"][m];
        assert_eq!(
            without(mesh.clone(), &["primitives"]),
            without(out_mesh.clone(), &["primitives"]),
            "{name}: mesh {m}"
        );
        for (p, prim) in mesh["primitives"].as_array().unwrap().iter().enumerate() {
            let out_prim = &out_mesh["primitives"][p];
            // A Draco primitive: the same compressed bytes, wherever their view went.
            let draco = |asset: &Asset, prim: &Json| {
                let view =
                    prim["extensions"]["KHR_draco_mesh_compression"]["bufferView"].as_u64()?;
                let v = &asset.json["bufferViews"][view as usize];
                let start = v["byteOffset"].as_u64().unwrap_or(0) as usize;
                let end = start + v["byteLength"].as_u64().unwrap() as usize;
                Some(asset.buffers[v["buffer"].as_u64().unwrap() as usize][start..end].to_vec())
            };
            assert_eq!(
                draco(&a, prim),
                draco(&b, out_prim),
                "{name}: mesh {m} Draco bytes"
            );
            let layout = |prim: &Json| {
                let mut prim = without(prim.clone(), &["attributes", "indices", "targets"]);
                if let Some(d) = prim
                    .get_mut("extensions")
                    .and_then(|e| e.get_mut("KHR_draco_mesh_compression"))
                {
                    d.as_object_mut().unwrap().remove("bufferView");
                }
                prim
            };
            assert_eq!(
                layout(prim),
                layout(out_prim),
                "{name}: mesh {m} primitive {p}"
            );
            let mut pairs = Vec::new();
            for (sem, i) in prim["attributes"].as_object().unwrap() {
                pairs.push((format!("attribute {sem}"), i, &out_prim["attributes"][sem]));
            }
            if !prim["indices"].is_null() {
                pairs.push(("indices".into(), &prim["indices"], &out_prim["indices"]));
            }
            for (t, target) in prim["targets"].as_array().into_iter().flatten().enumerate() {
                for (sem, i) in target.as_object().unwrap() {
                    pairs.push((format!("target {t} {sem}"), i, &out_prim["targets"][t][sem]));
                }
            }
            for (what, i, j) in pairs {
                let (i, j) = (i.as_u64().unwrap() as usize, j.as_u64().unwrap() as usize);
                assert_eq!(
                    accessor_meta(&a, i),
                    accessor_meta(&b, j),
                    "{name}: mesh {m} {what}"
                );
                assert_eq!(
                    accessor_bytes(&a, i),
                    accessor_bytes(&b, j),
                    "{name}: mesh {m} {what} bytes"
                );
            }
        }
    }
    for (s, skin) in a.json["skins"]
        .as_array()
        .cloned()
        .unwrap_or_default()
        .iter()
        .enumerate()
    {
        let out = &b.json["skins"][s];
        assert_eq!(
            without(skin.clone(), &["inverseBindMatrices"]),
            without(out.clone(), &["inverseBindMatrices"])
        );
        if let (Some(i), Some(j)) = (
            skin["inverseBindMatrices"].as_u64(),
            out["inverseBindMatrices"].as_u64(),
        ) {
            assert_eq!(
                accessor_bytes(&a, i as usize),
                accessor_bytes(&b, j as usize),
                "{name}: skin {s} matrices"
            );
        }
    }
    for (i, image) in a.json["images"]
        .as_array()
        .cloned()
        .unwrap_or_default()
        .iter()
        .enumerate()
    {
        let out = &b.json["images"][i];
        assert_eq!(
            image_bytes(&a, i),
            image_bytes(&b, i),
            "{name}: image {i} bytes"
        );
        assert_eq!(image.get("name"), out.get("name"));
        assert_eq!(image.get("extras"), out.get("extras"));
        assert_eq!(image.get("extensions"), out.get("extensions"));
    }
    // Animations: names, extras, channel targets.
    for (k, anim) in a.json["animations"]
        .as_array()
        .cloned()
        .unwrap_or_default()
        .iter()
        .enumerate()
    {
        let out = &b.json["animations"][k];
        assert_eq!(
            without(anim.clone(), &["samplers", "channels"]),
            without(out.clone(), &["samplers", "channels"])
        );
        for (c, ch) in anim["channels"].as_array().unwrap().iter().enumerate() {
            assert_eq!(
                ch["target"], out["channels"][c]["target"],
                "{name}: animation {k} channel {c}"
            );
        }
    }
}

#[test]
fn every_bundled_asset_keeps_what_was_not_resampled_in_both_containers() {
    let dir = out_dir("lossless");
    for entry in std::fs::read_dir(testdata("")).unwrap() {
        let input = entry.unwrap().path();
        if !matches!(
            input.extension().and_then(|e| e.to_str()),
            Some("glb" | "gltf")
        ) {
            continue;
        }
        let stem = input.file_stem().unwrap().to_str().unwrap().to_string();
        for ext in ["glb", "gltf"] {
            let output = dir.join(format!("{stem}.{ext}"));
            resample_reported(&input, &output, &["--paths", "all", "--method", "cm", "-q"]);
            assert_lossless(&input, &output);
        }
    }
}

#[test]
fn extensions_known_and_unknown_and_extras_survive() {
    let dir = out_dir("lossless_extensions");
    let input = dir.join("ext.gltf");
    one_channel_gltf(&input);
    let mut doc: serde_json::Value =
        serde_json::from_slice(&std::fs::read(&input).unwrap()).unwrap();
    doc["extensionsUsed"] = json!([
        "KHR_lights_punctual",
        "KHR_materials_emissive_strength",
        "VENDOR_custom_thing"
    ]);
    doc["extensions"] = json!({
        "KHR_lights_punctual": {"lights": [{"type": "point", "color": [1, 0.5, 0.25], "intensity": 3}]},
        "VENDOR_custom_thing": {"anything": [1, {"nested": true}], "accessor": 1}
    });
    doc["nodes"][0]["extensions"] = json!({"KHR_lights_punctual": {"light": 0}});
    doc["nodes"][0]["extras"] = json!({"rig": "hips", "weights": [0.1, 0.2]});
    doc["materials"] = json!([{"name": "glow", "emissiveFactor": [1, 1, 1],
        "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": 5}}}]);
    doc["asset"]["copyright"] = json!("© 2026 somebody");
    doc["asset"]["extras"] = json!({"pipeline": "test"});
    doc["animations"][0]["extras"] = json!({"clip": "walk"});
    doc["cameras"] = json!([{"type": "perspective", "perspective": {"yfov": 0.8, "znear": 0.1}}]);
    std::fs::write(&input, serde_json::to_vec_pretty(&doc).unwrap()).unwrap();
    validate(&[&input]);
    for ext in ["glb", "gltf"] {
        let output = dir.join(format!("out.{ext}"));
        resample_reported(&input, &output, &["--method", "bp", "-q"]);
        validate(&[&output]);
        assert_lossless(&input, &output);
        let out = Asset::open(&output).unwrap();
        assert_eq!(out.json["extensionsUsed"], doc["extensionsUsed"]);
        assert_eq!(out.json["extensions"], doc["extensions"]);
        assert_eq!(out.json["asset"], doc["asset"]);
        // An unknown extension may hold indices nobody can renumber: nothing old was
        // dropped, so accessor 1, which the vendor extension names, is still accessor 1.
        assert_eq!(
            accessor_bytes(&Asset::open(&input).unwrap(), 1),
            accessor_bytes(&out, 1)
        );
    }
}
