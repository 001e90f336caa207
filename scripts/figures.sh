#!/usr/bin/env bash
# Regenerates the renderer's figures in docs/figures/ from the scenes that make them (run after
# scripts/build.sh; CPU backend unless HVCAST_BACKEND says otherwise):
#   fig3-emission-absorption.png, fig3-single-scattering.png   the paper's figure 3 pair: the
#       built-in scene at the transition state without and with single scattering
#   highlight-banded.png, highlight-printed.png   the isosurface highlight, both formulas
#       (data/scenes/figures/highlight-*.json)
#   jitter-off.png, jitter-on.png   a coarse step's rings, and the jitter that breaks them up
#   default-look.png, esp-surface.png   the built-in scene's own look beside an opaque ESP-mapped
#       isosurface as VMD or ChimeraX draw one (data/scenes/figures/esp-surface.json)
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
$render --quality draft --jitter off --out "$out/jitter-off.png"
$render --quality draft --jitter on --out "$out/jitter-on.png"
$render --quality final --out "$out/default-look.png"
$render --quality final --scene data/scenes/figures/esp-surface.json --out "$out/esp-surface.png"
echo "figures in $out/"
