#!/usr/bin/env bash
# Many small animations, or one animation of many channels: whether load, plan and write grow
# linearly. Makes files of N and 10·N one-channel animations (tools/make_many_animations.py)
# and one animation of N and 10·N channels, runs
# `resample IN -o OUT --paths all --method source -q --no-sync` on each, alternating, each
# run after IDLE seconds of rest, and prints the median wall time, CPU times and peak memory
# of each size and the ratio of the large to the small (linear: about 10).
#
#   bash bench/many.sh                 # N = 100 000, 5 runs each, 15 s idle
#   N=20000 RUNS=3 IDLE=2 bash bench/many.sh
set -euo pipefail
cd "$(dirname "$0")/.."
n=${N:-100000}
runs=${RUNS:-5}
idle=${IDLE:-15}
[ -x /usr/bin/time ] || { echo "GNU time not found at /usr/bin/time: apt-get install time" >&2; exit 2; }
cargo build --release --quiet -p gltf-resample-cli --bin gltf-resample
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

median() { sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }

# One animation of `count` channels, each with its own sampler over two shared accessors.
channels_gltf() {
  python3 - "$1" "$2" <<'EOF'
import json, sys
count, out = int(sys.argv[1]), sys.argv[2]
doc = json.load(open(out))
doc["animations"] = [{
    "samplers": [{"input": 0, "output": 1} for _ in range(count)],
    "channels": [{"sampler": i, "target": {"node": 0, "path": "translation"}} for i in range(count)],
}]
json.dump(doc, open(out, "w"))
EOF
}

small=$n
large=$((10 * n))
for size in $small $large; do
  python3 tools/make_many_animations.py "$size" "$tmp/animations$size.gltf"
  python3 tools/make_many_animations.py 1 "$tmp/channels$size.gltf"
  channels_gltf "$size" "$tmp/channels$size.gltf"
done

printf '%-11s %9s %10s %10s %10s %12s\n' kind count "wall (s)" "user (s)" "sys (s)" "peak (MiB)"
for kind in animations channels; do
  for size in $small $large; do : > "$tmp/$kind$size.times"; done
  for _ in $(seq "$runs"); do
    for size in $small $large; do
      sleep "$idle"
      /usr/bin/time -f "%e %U %S %M" -a -o "$tmp/$kind$size.times" \
        target/release/gltf-resample resample "$tmp/$kind$size.gltf" -o "$tmp/out.glb" \
        --paths all --method source -q --no-sync
    done
  done
  for size in $small $large; do
    f="$tmp/$kind$size.times"
    wall=$(cut -d' ' -f1 "$f" | median)
    printf '%-11s %9s %10.2f %10.2f %10.2f %12.1f\n' "$kind" "$size" "$wall" \
      "$(cut -d' ' -f2 "$f" | median)" "$(cut -d' ' -f3 "$f" | median)" \
      "$(cut -d' ' -f4 "$f" | median | awk '{print $1 / 1024}')"
    eval "wall_$size=$wall"
  done
  small_var="wall_$small" large_var="wall_$large"
  printf '%-11s %9s %10.1fx\n' "$kind" "ratio" \
    "$(awk -v a="${!large_var}" -v b="${!small_var}" 'BEGIN {print a / b}')"
done
