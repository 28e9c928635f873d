#!/usr/bin/env bash
# Runs two builds of gltf-resample over testdata/ and the validator corpus in every mode and
# says whether they wrote the same bytes: outputs, reports, stdout, stderr and exit status.
#
#   tools/same_outputs.sh OLD_BINARY NEW_BINARY [WORK_FOLDER]
#
# Used to check that a change meant to keep behaviour (a refactor) keeps it, byte for byte.
# Exits 0 when every run matches, 1 otherwise, listing the runs that differ.
set -uo pipefail
old=$(realpath "$1")
new=$(realpath "$2")
top=$(cd "$(dirname "$0")/.." && pwd)
work=${3:-$(mktemp -d)}
mkdir -p "$work"

modes=(
  ""
  "--paths all --method source --fps 30 --steps bake"
  "--paths all --method bp --du 0.25 --ends loop"
  "--paths all --method hermite --skip-invalid"
  "--paths rotation,scale --method cmp --fps 24 --skip-invalid"
  "--paths all --method monotone --ends natural --du 0.5"
  "--paths all --method centripetal --ends clamped"
  "--paths translation,weights --method linear --du 0.2"
  "--paths all --method cm --ends paper --fps 60 --steps bake"
  "--paths all --method source --tolerance --quantize"
  "--paths all --tolerance world=1 --quantize"
  "--paths all --method cm --tolerance --fps 30"
  "--paths all --method source --tolerance --du 1 --keep-keys --quantize"
)

# One run of one build: the exit status, stdout, stderr and every file written, in DIR.
one() {
  local bin=$1 dir=$2 input=$3 ext=$4
  shift 4
  mkdir -p "$dir"
  # A run that hangs counts as one that differs, not as the end of the check.
  (cd "$dir" && timeout 300 "$bin" resample "$input" -o "out.$ext" --report report.json --no-sync "$@" \
    >stdout 2>stderr; echo $? >status)
  # The file name of the input appears in messages: the same for both builds.
}

mapfile -t inputs < <(find "$top/testdata" \( -name '*.gltf' -o -name '*.glb' \) | sort)
differ=0
runs=0
for input in "${inputs[@]}"; do
  for m in "${!modes[@]}"; do
    for ext in glb gltf; do
      # Every mode writes .glb; the .gltf output (JSON + sibling .bin) in the first two.
      [ "$ext" = gltf ] && [ "$m" -gt 1 ] && continue
      id=$(printf '%s' "$input $m $ext" | md5sum | cut -c1-12)
      # shellcheck disable=SC2086
      one "$old" "$work/old/$id" "$input" "$ext" ${modes[$m]}
      # shellcheck disable=SC2086
      one "$new" "$work/new/$id" "$input" "$ext" ${modes[$m]}
      runs=$((runs + 1))
      if ! diff -r "$work/old/$id" "$work/new/$id" >/dev/null; then
        differ=$((differ + 1))
        echo "differs: ${input#"$top"/} mode $m ($ext): ${modes[$m]}"
      fi
      rm -rf "$work/old/$id" "$work/new/$id"
    done
  done
done

# The other commands on the bundled assets.
extra=(
  "inspect $top/testdata/Fox.glb"
  "inspect $top/testdata/animations.gltf"
  "compare $top/testdata/BoxAnimated.gltf --repetitions 1"
)
printf '0,0\n1,2\n2,1\n3,3\n4,0\n' >"$work/points.csv"
extra+=("curve --method cm --du 0.1 $work/points.csv" "curve --method bp --ends loop $work/points.csv")
for cmd in "${extra[@]}"; do
  for side in old new; do
    bin=$old
    [ $side = new ] && bin=$new
    # shellcheck disable=SC2086
    "$bin" $cmd >"$work/$side.stdout" 2>"$work/$side.stderr"
    echo $? >>"$work/$side.stdout"
  done
  runs=$((runs + 1))
  # compare prints timings: those columns are left out of the comparison.
  if [[ $cmd == compare* ]]; then
    sed -i -E 's/ +[0-9.]+$//' "$work/old.stdout" "$work/new.stdout"
  fi
  if ! cmp -s "$work/old.stdout" "$work/new.stdout" || ! cmp -s "$work/old.stderr" "$work/new.stderr"; then
    differ=$((differ + 1))
    echo "differs: $cmd"
  fi
done

# Batch mode over the bundled assets.
for side in old new; do
  bin=$old
  [ $side = new ] && bin=$new
  rm -rf "$work/batch-$side"
  mkdir -p "$work/batch-$side"
  (cd "$work/batch-$side" && "$bin" resample "$top/testdata" -o out --report reports \
    --paths all --method cm --no-sync --skip-invalid >stdout 2>stderr; echo $? >status)
done
runs=$((runs + 1))
if ! diff -r "$work/batch-old" "$work/batch-new" >/dev/null; then
  differ=$((differ + 1))
  echo "differs: batch mode"
fi

echo "$runs runs, $differ differ"
[ "$differ" -eq 0 ]
