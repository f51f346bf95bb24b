#!/usr/bin/env bash
# The probes that choose the recovery margin (rall track --recovery-min-gain, issue #25), all on
# oxford-sim-01, the training drive: the large-offset search around priors far from the truth
# (a kidnapping: the search must move the filter) and near it (a recovery declared while still on
# track: it must not), on the validation frames and on the training drive's feature-poor
# stretches (the frames of the highest measurement σ in a tracking run over frames 0:7580, where
# the flat-measurement trigger would fire first). Each probe is a `rall search` report with the
# best embedding distance and that of the sub-volume centred on the prior.
#   scripts/run_recovery_margin.sh SEQ OUT [RALL]
# SEQ: oxford-sim-01 built at full length with the default route_clearance_m (built there with
# build/bin/rall if it has no sequence.json). Reports exist: kept. Then
#   python3 scripts/recovery_margin_table.py OUT --out OUT/recovery_margin
set -euo pipefail
cd "$(dirname "$0")/.."
seq="${1:?SEQ}"; out="${2:?OUT}"; rall="${3:-build/bin/rall}"
[ -f "$seq/sequence.json" ] ||
  build/bin/rall dataset build oxford-sim-01 --data ../shared/data/rall-official --out "$seq" --quiet
mkdir -p "$out"
far=(--offset-range-m 15 --offset-range-deg 25)
near=(--offset-range-m 1 --offset-range-deg 2)
probe() {  # NAME MODEL FRAMES SAMPLES SEED OFFSETS...
  local name="$1" model="$2" frames="$3" samples="$4" seed="$5"; shift 5
  local report="$out/$model-$name.json"
  [ -f "$report" ] && return 0
  "$rall" search --sequence "$seq" --weights "results/models/quick-$model/model.safetensors" \
    --frames "$frames" --samples "$samples" --seed "$seed" --range-m 18 --range-deg 30 "$@" \
    --out "$report" --quiet
}
for model in l12-l3 l12; do
  probe val-far "$model" 7580:8866 30 1 "${far[@]}"
  probe val-near "$model" 7580:8866 20 2 "${near[@]}"
  seed=10
  for span in 1785:1822 3194:3246 3998:4014 5269:5316; do
    probe "poor-${span/:/-}-near" "$model" "$span" 8 $((seed++)) "${near[@]}"
    probe "poor-${span/:/-}-far" "$model" "$span" 5 $((seed++)) "${far[@]}"
  done
done
