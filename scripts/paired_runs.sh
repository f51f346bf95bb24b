# Sourced by the paired accuracy checks (run_bf16_accuracy.sh, run_conv_kernel_accuracy.sh): the
# same runs under two values of one inference option, resumable (runs whose report exists are
# kept). Needs $rall.
#
# paired_tracks SEQ_ROOT RUNS OPTION VALUE...: rall track, KF on the quick l12 and l12-l3 models,
# first 1000 frames of oxford-sim-02 and dcc-sim-02 (the two sequences in parallel, one thread
# each), into RUNS/track/<sequence>-<model>-kf-<value>.
paired_tracks() {
  local seqs="$1" runs="$2" option="$3"; shift 3
  mkdir -p "$runs/track"
  local sequence
  for sequence in oxford-sim-02 dcc-sim-02; do
    (
      for value in "$@"; do
        for model in l12 l12-l3; do
          out="$runs/track/$sequence-$model-kf-$value"
          [ -f "$out/report.json" ] && continue
          "$rall" track --sequence "$seqs/$sequence" --frames 0:1000 --filter kf \
            --weights "results/models/quick-$model/model.safetensors" --threads 1 \
            "$option" "$value" --quiet --out "$out"
        done
      done
    ) &
  done
  wait
}

# paired_real DATA OUT OPTION...: rall table real on both quick models into OUT/real_radar.json.
paired_real() {
  local data="$1" out="$2"; shift 2
  [ -f "$out/real_radar.json" ] && return 0
  "$rall" table real --data "$data" --weights results/models/quick-l12-l3/model.safetensors \
    results/models/quick-l12/model.safetensors "$@" --quiet --out "$out"
}
