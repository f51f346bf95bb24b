#!/usr/bin/env bash
# cmake --install into a temporary prefix, then the installed rall from another folder: it
# reports its commit, evaluates a trajectory, and runs the demo at its shortest with the model
# installed under PREFIX/share/rall (not the source tree's).
set -euo pipefail
build="$1"; work="$2"
rm -rf "$work"; mkdir -p "$work/elsewhere"
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
rall="$work/prefix/bin/rall"
test -x "$rall"
test -s "$work/prefix/share/rall/results/models/quick-l12-l3/model.safetensors"
ls "$work/prefix"/lib/rall/python/rall_metrics*.so > /dev/null
cd "$work/elsewhere"
"$rall" --version | grep -q '^rall '
printf '0 0 0\n1 0 0\n2 0.1 0\n' > gt.txt
printf '0 0 0\n1.1 0 0\n2 0 0\n' > est.txt
"$rall" evaluate --format rall --gt gt.txt --est est.txt --out report.json > /dev/null
grep -q '"trans_rmse_m"' report.json
"$rall" demo --frames 300 --out demo --quiet > demo.log
grep -q "localizing along the loop with $work/prefix/share/rall/results/models/" demo.log ||
  { echo "the installed demo did not use the installed model:"; cat demo.log; exit 1; }
test -s demo/report.json
echo "install: $(du -sh "$work/prefix" | cut -f1) installed; evaluate and demo ran from $work/elsewhere"
