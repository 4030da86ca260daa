#!/usr/bin/env bash
# scripts/synth.sh into a temporary folder: every block's JSON is well-formed, names the Yosys
# version and command, and has non-zero logic, flip-flops and (the multi buffer) block RAM. The
# matcher's blocks only: the feature extractor's synthesis takes minutes (synth/ has its figures,
# made by scripts/synth.sh).
#   bash tests/rtl/test_synth.sh SOURCE_DIR
set -euo pipefail
src="$1"
if ! command -v yosys >/dev/null; then
  echo "SKIPPED: yosys not installed (bash scripts/setup.sh installs it)"
  exit 0
fi
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
BINOFEAT_SYNTH_BLOCKS="multi_buffer match_executor" \
  bash "$src/scripts/synth.sh" "$src/configs/paper.cfg" "$out" 2>/dev/null
/usr/bin/python3 - "$out" <<'PY'
import json, sys, os
out = sys.argv[1]
blocks = sorted(f for f in os.listdir(out) if f.endswith(".json"))
assert blocks == ["match_executor.json", "multi_buffer.json"], blocks
for name in blocks:
    j = json.load(open(os.path.join(out, name)))
    for key in ("lut_logic", "lut_memory", "ff", "bram36", "dsp48e1", "cells", "parameters",
                "yosys_version", "yosys_command"):
        assert key in j, f"{name}: no {key}"
    assert j["yosys_version"].startswith("Yosys "), j["yosys_version"]
    assert "synth_xilinx -family xc7" in j["yosys_command"], j["yosys_command"]
    assert j["lut_logic"] > 0 and j["ff"] > 0, f"{name}: {j}"
    print(f"{name}: {j['lut_logic']} LUT, {j['lut_memory']} LUTRAM, {j['ff']} FF, "
          f"{j['bram36']} BRAM36, {j['dsp48e1']} DSP48E1")
mb = json.load(open(os.path.join(out, "multi_buffer.json")))
me = json.load(open(os.path.join(out, "match_executor.json")))
assert mb["bram36"] > 0, "the multi buffer's sections are not in block RAM"
assert me["parameters"]["CORES"] == "8" and mb["parameters"]["SECTION_RECORDS"] == "1024"
PY
