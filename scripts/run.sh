#!/usr/bin/env bash
# Install what is missing, build, and run the main job on the built-in default input.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j2
if [ -x build/binofeat-sim ]; then
  ./build/binofeat-sim --config configs/paper.cfg --frames 10 --out out
else
  d=/usr/share/doc/opencv-doc/examples/data
  ./build/binofeat-ref --left "$d/left01.jpg" --right "$d/right01.jpg" --out out
fi
