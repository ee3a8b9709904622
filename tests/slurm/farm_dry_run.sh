#!/usr/bin/env bash
# farm_dry_run.sh — tools/farm without Slurm (CTest: Farm.DryRunScriptsRenderThePieces):
# --dry-run prints the job scripts and sbatch lines with the array, throttle, partition,
# account and afterok dependency; the printed piece script, run by hand once per array index,
# and the merge script make the unsplit render's image bit for bit (for sample ranges, and
# for row regions with the adaptive sampler); bad requests are refused in one line.
#
#   tests/slurm/farm_dry_run.sh BUILD/drt SOURCE_DIR
set -euo pipefail
DRT=$1
SRC=$2
T=$(mktemp -d /tmp/drt-farm-dry.XXXXXX)
trap 'rm -rf "$T"' EXIT
fail() {
  echo "farm_dry_run: $*" >&2
  exit 1
}
scene="$SRC/scenes/default.gltf"
opts=(--width 30 --height 20 --max-bounces 2)

# The section of a dry run after "# ---- NAME" up to the next "# ---- ".
section() { awk -v n="$2" 'index($0, "# ---- ") == 1 { on = index($0, n) > 0; next } on' "$1"; }

check() { # sampler, spp, pieces, then what the piece table must say
  local sampler=$1 spp=$2 pieces=$3 want=$4
  local out="$T/$sampler.exr"
  "$SRC/tools/farm" "$scene" --spp "$spp" --pieces "$pieces" "${opts[@]}" --sampler "$sampler" \
    --out "$out" --throttle 2 --partition gpu --account lab --drt "$DRT" --dry-run >"$T/dry.txt"
  grep -q -- "--array 0-$((pieces - 1))%2 " "$T/dry.txt" || fail "no throttled array line"
  grep -q -- "--partition gpu --account lab" "$T/dry.txt" || fail "partition, account not passed"
  grep -q -- '--dependency "afterok:${PIECES%%;\*}" --kill-on-invalid-dep=yes' "$T/dry.txt" ||
    fail "no afterok dependency"
  grep -q -- "$want" "$T/dry.txt" || fail "the piece table lacks '$want'"
  [ ! -e "${out%.exr}.farm" ] || fail "--dry-run made ${out%.exr}.farm"
  section "$T/dry.txt" piece.sh >"$T/piece.sh"
  section "$T/dry.txt" merge.sh >"$T/merge.sh"
  mkdir -p "${out%.exr}.farm"
  for ((i = 0; i < pieces; i++)); do
    SLURM_ARRAY_TASK_ID=$i bash "$T/piece.sh" || fail "piece $i of $sampler failed"
  done
  bash "$T/merge.sh" || fail "the merge of $sampler failed"
  "$DRT" render "$scene" "${opts[@]}" --sampler "$sampler" --spp "$spp" --out "$T/ref.exr"
  cmp "$out" "$T/ref.exr" || fail "$sampler: the merged image differs from the unsplit render"
  echo "farm_dry_run: $sampler, $pieces pieces: the scripts' image equals the unsplit render"
}
check sobol 12 3 "PIECE=(--sample-range 8:12)"
check adaptive 2 3 "PIECE=(--region 0,13,30,20)"

refuse() { # what the one error line must say, then tools/farm's arguments
  local says=$1
  shift
  local err rc=0
  err=$("$SRC/tools/farm" "$@" --drt "$DRT" --dry-run 2>&1 >/dev/null) || rc=$?
  [ $rc -eq 1 ] || fail "tools/farm $* exited $rc, not 1"
  [ "$(printf '%s\n' "$err" | wc -l)" -eq 1 ] || fail "tools/farm $*: not one line: $err"
  case "$err" in "tools/farm: error: "*"$says"*) ;; *) fail "tools/farm $*: '$err'" ;; esac
}
refuse "more than the 4 samples" "$scene" --spp 4 --pieces 5 --out "$T/x.exr"
refuse "unknown option '--frobnicate'" "$scene" --spp 4 --pieces 2 --out "$T/x.exr" --frobnicate
refuse "splits by rows only" "$scene" --spp 4 --pieces 2 --out "$T/x.exr" --sampler adaptive \
  --split samples
refuse "more than the image's 20 rows" "$scene" --spp 4 --pieces 21 --out "$T/x.exr" \
  "${opts[@]}" --split rows
refuse "--out wants IMAGE.exr" "$scene" --spp 4 --pieces 2 --out "$T/x.png"
refuse "no such file" /nonexistent.gltf --spp 4 --pieces 2 --out "$T/x.exr" --split rows
