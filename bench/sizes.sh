#!/usr/bin/env bash
# Animation bytes against the peers at each peer's own error. For each asset and peer
# command, runs the peer, measures what it did with `gltf-resample diff` (max per path
# against the source's own playback), then bakes the source with `--method source
# --tolerance` at those errors, rotations and weights in 16 bits (`--quantize`), and prints
# both animation bytes (the accessors the animations read), their ratio and the errors.
#
# Peers: gltfpack's default command (`gltfpack -i IN -o OUT`: 30 Hz, 16-bit rotations,
# constant tracks dropped; Debian: apt-get install gltfpack) and glTF-Transform's
# `resample` at its default tolerance and at 0.01 (npm `@gltf-transform/cli`, pinned by
# bench/package-lock.json, installed here on the first run). A peer that changed nothing
# of an asset's animation is listed as such.
#
#   bash bench/sizes.sh
set -euo pipefail
cd "$(dirname "$0")/.."
command -v gltfpack >/dev/null || { echo "gltfpack not found: apt-get install gltfpack" >&2; exit 2; }
[ -d bench/node_modules/@gltf-transform/cli ] || npm ci --prefix bench --no-audit --no-fund --loglevel=error
cargo build --release --quiet --bin gltf-resample
bin=target/release/gltf-resample
gltf_transform=bench/node_modules/.bin/gltf-transform
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
python3 tools/make_big_anim.py "$tmp/linear.glb" --nodes 100 --keys 3000 --jitter 0.3 >/dev/null
python3 tools/make_big_anim.py "$tmp/cubic.glb" --nodes 20 --keys 1000 --interp CUBICSPLINE >/dev/null

# A field of a JSON file: json_field FILE EXPRESSION (Python, on `d`).
json_field() {
  python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print($2)" "$1"
}
# The animation bytes of a file: what a run reports reading (the run itself is discarded).
animation_bytes() {
  "$bin" resample "$1" -o "$tmp/probe.glb" --paths all --method source --du 1 --report "$tmp/probe.json" -q --no-sync
  json_field "$tmp/probe.json" "d['totals']['animation_bytes_in']"
}
# The largest error per path of `diff A B`, as `path=max` pairs.
errors() {
  "$bin" diff "$1" "$2" --json "$tmp/diff.json" >/dev/null
  json_field "$tmp/diff.json" \
    "','.join(f\"{p}={max(v['error']['max'], 1e-9):.6g}\" for p, v in d['by_path'].items())"
}
# Runs peer $1 on $2, writing $3.
peer() {
  case "$1" in
    gltfpack) gltfpack -i "$2" -o "$3" >/dev/null 2>&1 ;;
    gltf-transform) "$gltf_transform" resample "$2" "$3" >/dev/null 2>&1 ;;
    gltf-transform-0.01) "$gltf_transform" resample "$2" "$3" --tolerance 0.01 >/dev/null 2>&1 ;;
  esac
}

printf '%-18s %-20s %10s %10s %7s   %s\n' asset peer peer ours ratio "the peer's max errors (ours within them)"
for input in testdata/Fox.glb testdata/SimpleSkin.gltf "$tmp/linear.glb" "$tmp/cubic.glb"; do
  name=$(basename "$input")
  source_bytes=$(animation_bytes "$input")
  for p in gltfpack gltf-transform gltf-transform-0.01; do
    peer "$p" "$input" "$tmp/peer.glb"
    theirs=$(animation_bytes "$tmp/peer.glb")
    if [ "$p" != gltfpack ] && [ "$theirs" = "$source_bytes" ]; then
      printf '%-18s %-20s %10s %10s %7s   %s\n' "$name" "$p" "$theirs" - - "changed nothing"
      continue
    fi
    spec=$(errors "$input" "$tmp/peer.glb")
    if [ -z "$spec" ]; then
      printf '%-18s %-20s %s\n' "$name" "$p" "diff matched no channel (the peer renumbers unnamed nodes)"
      continue
    fi
    "$bin" resample "$input" -o "$tmp/ours.glb" --paths all --method source --tolerance "$spec" --quantize \
      --report "$tmp/ours.json" -q --no-sync
    ours=$(json_field "$tmp/ours.json" "d['totals']['animation_bytes_out']")
    met=$(json_field "$tmp/ours.json" "all(c['baking_error']['max'] <= c['tolerance'] for c in d['channels'])")
    printf '%-18s %-20s %10s %10s %6.2fx   %s (%s)\n' "$name" "$p" "$theirs" "$ours" \
      "$(python3 -c "print($ours / $theirs)")" "$spec" "within: $met"
  done
done

# Each tool at its own defaults: bytes and measured max errors (ours: `--method source
# --tolerance --quantize`, the default tolerances).
echo
printf '%-18s %-16s %10s   %s\n' asset tool bytes "max error against the source's playback"
for input in testdata/Fox.glb testdata/SimpleSkin.gltf "$tmp/linear.glb" "$tmp/cubic.glb"; do
  name=$(basename "$input")
  printf '%-18s %-16s %10s\n' "$name" source "$(animation_bytes "$input")"
  for p in gltfpack gltf-transform ours; do
    if [ "$p" = ours ]; then
      "$bin" resample "$input" -o "$tmp/peer.glb" --paths all --method source --tolerance --quantize -q --no-sync
    else
      peer "$p" "$input" "$tmp/peer.glb"
    fi
    printf '%-18s %-16s %10s   %s\n' "$name" "$p" "$(animation_bytes "$tmp/peer.glb")" "$(errors "$input" "$tmp/peer.glb")"
  done
done
