#!/usr/bin/env bash
# Animation bytes against gltfpack at gltfpack's own error: for each asset, runs gltfpack's
# default command (`gltfpack -i IN -o OUT`: 30 Hz, 16-bit rotations, constant tracks
# dropped), measures what it did with `gltf-resample diff` (max per path against the
# source's own playback), then bakes the source with `--method source --tolerance` at those
# errors, rotations in 16 bits as gltfpack writes them (`--quantize`), and prints both
# tools' animation bytes (the accessors the animations read) and errors.
# Needs gltfpack (Debian: apt-get install gltfpack).
#
#   bash bench/sizes.sh
set -euo pipefail
cd "$(dirname "$0")/.."
command -v gltfpack >/dev/null || { echo "gltfpack not found: apt-get install gltfpack" >&2; exit 2; }
cargo build --release --quiet --bin gltf-resample
bin=target/release/gltf-resample
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
python3 tools/make_big_anim.py "$tmp/linear.glb" --nodes 100 --keys 3000 --jitter 0.3 >/dev/null
python3 tools/make_big_anim.py "$tmp/cubic.glb" --nodes 20 --keys 1000 --interp CUBICSPLINE >/dev/null

# The animation bytes of a file: what a run reports reading (the run itself is discarded).
animation_bytes() {
  "$bin" resample "$1" -o "$tmp/probe.glb" --paths all --method source --du 1 --report "$tmp/probe.json" -q --no-sync
  python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['totals']['animation_bytes_in'])" "$tmp/probe.json"
}
# The largest error per path of `diff A B`, as `path=max` pairs.
errors() {
  "$bin" diff "$1" "$2" --json "$tmp/diff.json" >/dev/null
  python3 -c "
import json,sys
d=json.load(open(sys.argv[1]))['by_path']
print(','.join(f\"{p}={max(v['error']['max'], 1e-9):.6g}\" for p, v in d.items()))" "$tmp/diff.json"
}

printf '%-18s %12s %12s %8s   %s\n' asset gltfpack ours ratio "gltfpack's max errors (ours met them)"
for input in testdata/Fox.glb testdata/SimpleSkin.gltf "$tmp/linear.glb" "$tmp/cubic.glb"; do
  name=$(basename "$input")
  gltfpack -i "$input" -o "$tmp/packed.glb" >/dev/null 2>&1
  spec=$(errors "$input" "$tmp/packed.glb")
  if [ -z "$spec" ]; then
    printf '%-18s %s\n' "$name" "diff matched no channel of gltfpack's output (it renumbers unnamed nodes)"
    continue
  fi
  "$bin" resample "$input" -o "$tmp/ours.glb" --paths all --method source --tolerance "$spec" --quantize \
    --report "$tmp/ours.json" -q --no-sync
  theirs=$(animation_bytes "$tmp/packed.glb")
  ours=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['totals']['animation_bytes_out'])" "$tmp/ours.json")
  met=$(python3 -c "
import json,sys
r=json.load(open(sys.argv[1]))
print(all(c['baking_error']['max'] <= c['tolerance'] for c in r['channels']))" "$tmp/ours.json")
  printf '%-18s %12s %12s %7.2fx   %s (%s)\n' "$name" "$theirs" "$ours" \
    "$(python3 -c "print($ours / $theirs)")" "$spec" "within: $met"
done
