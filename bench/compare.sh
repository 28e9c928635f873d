#!/usr/bin/env bash
# End to end against gltfpack: builds the big assets with tools/make_big_anim.py, runs
# `gltf-resample resample IN -o OUT --paths all --method source --fps 120` (which measures
# both errors of every channel for the summary it prints), the same with `-q` (nothing
# printed, so nothing measured) and `gltfpack -i IN -o OUT -af 120 -noq` alternately, and
# prints the median wall time and peak memory of each and their ratios to gltfpack's.
# Beside them, `floor`: writing the bytes of our output alone, with the same writer
# (examples/write_floor.rs: a temporary file synced in the background as it grows, fsync,
# renamed over the previous output), the least a run that leaves them durably on disk pays
# on this machine's disk.
# gltfpack does less than it is asked here: it clamps -af to 100 Hz and writes rotations as
# 16-bit integers even with -noq; the ratios compare the commands as written, and
# `ours-100` runs ours at 100 fps, the rate gltfpack really writes. `ours-nosync` runs it with `--no-sync`: leaving the
# output to the operating system to write back, as gltfpack leaves its own.
# Needs gltfpack (Debian: apt-get install gltfpack).
#
#   bash bench/compare.sh            # 3000 and 30000 keys a channel, 5 runs each
#   bash bench/compare.sh --quick    # 300 keys, 2 runs (CI smoke run)
#   RUNS=3 SIZES=3000 bash bench/compare.sh
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${RUNS:-5}
sizes=${SIZES:-"3000 30000"}
if [ "${1:-}" = "--quick" ]; then runs=2; sizes="300"; fi
command -v gltfpack >/dev/null || { echo "gltfpack not found: apt-get install gltfpack" >&2; exit 2; }
[ -x /usr/bin/time ] || { echo "GNU time not found at /usr/bin/time: apt-get install time" >&2; exit 2; }
# One build for both: an example may use dev-dependencies, whose features differ, so
# building the binary and the example apart would compile the library twice.
cargo build --release --quiet -p gltf-resample-cli -p gltf-resample --bin gltf-resample --example write_floor
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

median() { sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }

# Runs a command, appending "wall-seconds peak-KiB" to file $1. GNU time's own %e counts
# hundredths of a second, too coarse for a 0.07 s run, so the wall time is read from the
# clock in nanoseconds around it (GNU time's fork and exec, about a millisecond, counted
# for every tool alike); GNU time gives the peak memory.
timed() {
  local out=$1; shift
  local start end
  # Untimed, every file written before (the last tool's output among them) first reaches
  # the disk: a run that syncs its own output (ours, the floor) would otherwise also wait
  # for the data another tool left in the page cache (gltfpack does not sync), and its time
  # would depend on which tool ran before it.
  sync
  start=$(date +%s%N)
  /usr/bin/time -f "%M" -o "$tmp/t" "$@"
  end=$(date +%s%N)
  echo "$(awk -v ns=$((end - start)) 'BEGIN {printf "%.4f", ns / 1e9}') $(cat "$tmp/t")" >> "$out"
}

printf '%-8s %-21s %12s %12s\n' keys tool "wall (s)" "peak (MiB)"
for keys in $sizes; do
  in="$tmp/big$keys.glb"
  python3 tools/make_big_anim.py "$in" --nodes 100 --keys "$keys" --jitter 0.3
  for tool in ours ours-q ours-100 ours-nosync gltfpack floor; do : > "$tmp/$tool"; done
  for _ in $(seq "$runs"); do
    timed "$tmp/ours" target/release/gltf-resample resample "$in" -o "$tmp/ours.glb" \
      --paths all --method source --fps 120 >/dev/null 2>&1
    timed "$tmp/ours-q" target/release/gltf-resample resample "$in" -o "$tmp/ours.glb" \
      --paths all --method source --fps 120 -q
    timed "$tmp/ours-100" target/release/gltf-resample resample "$in" -o "$tmp/ours-100.glb" \
      --paths all --method source --fps 100 >/dev/null 2>&1
    timed "$tmp/ours-nosync" target/release/gltf-resample resample "$in" -o "$tmp/ours-nosync.glb" \
      --paths all --method source --fps 120 --no-sync >/dev/null 2>&1
    timed "$tmp/gltfpack" gltfpack -i "$in" -o "$tmp/gltfpack.glb" -af 120 -noq >/dev/null
    timed "$tmp/floor" target/release/examples/write_floor "$tmp/ours.glb" "$tmp/floor.glb"
  done
  for tool in ours ours-q ours-100 ours-nosync gltfpack floor; do
    wall=$(cut -d' ' -f1 "$tmp/$tool" | median)
    mem=$(cut -d' ' -f2 "$tmp/$tool" | median)
    printf '%-8s %-21s %12.3f %12.1f\n' "$keys" "$tool" "$wall" "$(awk -v m="$mem" 'BEGIN {print m / 1024}')"
    eval "${tool//-/_}_wall=$wall ${tool//-/_}_mem=$mem"
  done
  for tool in ours ours_q ours_100 ours_nosync; do
    wall_var="${tool}_wall" mem_var="${tool}_mem"
    printf '%-8s %-21s %12.2fx %11.2fx   (input %s MB)\n' "$keys" "${tool//_/-}/gltfpack" \
      "$(awk -v a="${!wall_var}" -v b="$gltfpack_wall" 'BEGIN {print a / b}')" \
      "$(awk -v a="${!mem_var}" -v b="$gltfpack_mem" 'BEGIN {print a / b}')" \
      "$(($(stat -c %s "$in") / 1000000))"
  done
  # The floor's memory is mostly the mapping of its source: only its time compares.
  printf '%-8s %-21s %12.2fx %12s   (output %s MB)\n' "$keys" "floor/gltfpack" \
    "$(awk -v a="$floor_wall" -v b="$gltfpack_wall" 'BEGIN {print a / b}')" "" \
    "$(($(stat -c %s "$tmp/ours.glb") / 1000000))"
done
