//! Batch mode on a folder of the test assets, good files and bad ones mixed.

mod common;

use common::*;

#[test]
fn a_folder_is_resampled_in_parallel_and_bad_files_are_reported_at_the_end() {
    let dir = out_dir("batch");
    let input = dir.join("library");
    std::fs::create_dir_all(input.join("characters")).unwrap();
    for name in ["Fox.glb", "BoxAnimated.gltf", "MorphStressTest.gltf"] {
        std::fs::copy(testdata(name), input.join(name)).unwrap();
    }
    for name in [
        "animations_external.gltf",
        "animations_external.bin",
        "cubic_jitter.glb",
    ] {
        std::fs::copy(testdata(name), input.join("characters").join(name)).unwrap();
    }
    std::fs::write(
        input.join("truncated.glb"),
        &std::fs::read(testdata("Fox.glb")).unwrap()[..3000],
    )
    .unwrap();
    std::fs::write(input.join("characters/not-json.gltf"), b"<html>").unwrap();
    std::fs::create_dir_all(input.join("broken")).unwrap();
    std::fs::write(input.join("broken/empty.glb"), b"").unwrap();
    std::fs::write(input.join("readme.txt"), b"not an asset").unwrap();

    let out = dir.join("baked");
    let reports = dir.join("reports");
    let o = run(&[
        "resample",
        input.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--paths",
        "all",
        "--method",
        "source",
        "--fps",
        "30",
        "--report",
        reports.to_str().unwrap(),
    ]);
    assert_eq!(
        o.status.code(),
        Some(1),
        "a failed file makes the batch fail"
    );
    let err = stderr(&o);
    // On a pipe: no progress bar, just the summary and one line per failure.
    assert!(err.contains("8 files: 5 resampled"), "{err}");
    assert!(err.contains("3 failed"));
    let errors: Vec<&str> = err.lines().filter(|l| l.starts_with("error: ")).collect();
    assert_eq!(errors.len(), 3, "{err}");
    // In the inputs' order (the folder's, sorted), whichever finished first.
    assert!(errors[0].contains("broken/empty.glb: "), "{err}");
    assert!(errors[1].contains("not-json.gltf: not glTF JSON"), "{err}");
    assert!(errors[2].contains("truncated.glb: GLB header"), "{err}");
    // A folder of bad files only leaves no folder behind, of outputs or of reports.
    assert!(!out.join("broken").exists() && !reports.join("broken").exists());
    assert!(!err.contains('\r'), "no progress bar on a pipe");

    let written = [
        "Fox.glb",
        "BoxAnimated.gltf",
        "MorphStressTest.gltf",
        "characters/animations_external.gltf",
        "characters/cubic_jitter.glb",
    ];
    for name in written {
        let output = out.join(name);
        assert!(output.exists(), "{name}");
        let report = report(&reports.join(format!("{name}.report.json")));
        assert_eq!(report["output"]["path"], output.to_str().unwrap());
        assert_eq!(
            tracks(&testdata(name.rsplit('/').next().unwrap())).len(),
            tracks(&output).len()
        );
    }
    assert!(out.join("characters/animations_external.bin").exists());
    assert!(!out.join("truncated.glb").exists() && !out.join("readme.txt").exists());
    validate(
        &written
            .iter()
            .map(|n| out.join(n))
            .collect::<Vec<_>>()
            .iter()
            .map(|p| p.as_path())
            .collect::<Vec<_>>(),
    );

    // --quiet: only the failures.
    let o = run(&[
        "resample",
        input.to_str().unwrap(),
        "-o",
        dir.join("q").to_str().unwrap(),
        "-q",
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).lines().all(|l| l.starts_with("error: ")),
        "{}",
        stderr(&o)
    );

    // Several files named on the command line, all good: exit 0; and with --no-sync, the
    // same files (only not waiting for the disk), and nothing else.
    let good = [testdata("Fox.glb"), testdata("BoxAnimated.gltf")];
    let two = |folder: &str, extra: &[&str]| {
        let out = dir.join(folder);
        let mut args: Vec<&str> = vec!["resample"];
        args.extend(good.iter().map(|p| p.to_str().unwrap()));
        args.extend(["-o", out.to_str().unwrap(), "-q"]);
        args.extend(extra);
        let o = run(&args);
        assert!(o.status.success(), "{}", stderr(&o));
    };
    two("two", &[]);
    assert!(dir.join("two/Fox.glb").exists() && dir.join("two/BoxAnimated.gltf").exists());
    two("two-unsynced", &["--no-sync"]);
    let listing = |d: &str| {
        let mut names: Vec<_> = std::fs::read_dir(dir.join(d))
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        names.sort();
        names
    };
    assert_eq!(listing("two-unsynced"), listing("two"));
    for name in listing("two") {
        assert!(
            std::fs::read(dir.join("two").join(&name)).unwrap()
                == std::fs::read(dir.join("two-unsynced").join(&name)).unwrap(),
            "{name:?}"
        );
    }
}
