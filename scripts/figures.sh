#!/usr/bin/env bash
# Regenerates the renderer's figures in docs/figures/ from the scenes that make them (run after
# scripts/build.sh; CPU backend unless HVCAST_BACKEND says otherwise):
#   fig3-emission-absorption.png, fig3-single-scattering.png   the paper's figure 3 pair: the
#       built-in scene at the transition state without and with single scattering
#   highlight-banded.png, highlight-printed.png   the isosurface highlight, both formulas
#       (data/scenes/figures/highlight-*.json)
#   rings-plain.png, rings-jittered.png, rings-preintegrated.png   the interactive preset's
#       1-voxel step: a fixed start's rings, the jitter's noise, the pre-integrated march
#   default-look.png, esp-surface.png, peer-esp-isosurface.png   the middle frame in the
#       built-in scene's own look, hvcast drawing an opaque ESP-mapped isosurface
#       (data/scenes/figures/esp-surface.json), and VTK drawing one as VMD or ChimeraX do
#       (scripts/peer-figure.py: needs python3-vtk9 and xvfb)
set -euo pipefail
cd "$(dirname "$0")/.."
render="./build/core/tools/hvcast-render --backend ${HVCAST_BACKEND:-cpu} --time 0.6 --size 480x360"
out=docs/figures
mkdir -p "$out"
$render --quality final --optical ea --highlight off --out "$out/fig3-emission-absorption.png"
$render --quality final --optical ss --highlight off --out "$out/fig3-single-scattering.png"
for f in banded printed; do
  $render --quality final --orbit 90,10 --scene "data/scenes/figures/highlight-$f.json" \
    --out "$out/highlight-$f.png"
done
$render --quality interactive --preintegrate off --jitter off --out "$out/rings-plain.png"
$render --quality interactive --preintegrate off --jitter on --out "$out/rings-jittered.png"
$render --quality interactive --out "$out/rings-preintegrated.png"
# The series' middle frame (frame05-scan080, beside the transition state), which the series
# keeps in its file's orientation, so the peer figure reads that file as it is; with the camera
# hvcast used (its world grid is the union of the aligned frames' boxes).
at="--time 0.555556"
$render $at --quality final --out "$out/default-look.png"
camera=$($render $at --quality final --scene data/scenes/figures/esp-surface.json \
  --out "$out/esp-surface.png" | sed -n 's/^  camera //p')
if ! /usr/bin/python3 -c 'import vtk' 2>/dev/null || ! command -v xvfb-run >/dev/null; then
  echo "figures.sh: the peer figure needs VTK and xvfb: apt-get install python3-vtk9 xvfb" >&2
  exit 1
fi
# shellcheck disable=SC2086  # the camera's flags, split on purpose
xvfb-run -a /usr/bin/python3 scripts/peer-figure.py --frame frame05-scan080 $camera \
  --out "$out/peer-esp-isosurface.png"
echo "figures in $out/"
