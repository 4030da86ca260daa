#!/usr/bin/env bash
# Synthesizes each RTL block (rtl/) with Yosys for the 7-series fabric (synth_xilinx -family xc7,
# without I/O buffers: a block inside the PL, not a chip's top) at a configuration's design point
# and writes OUT/<block>.json: LUT as logic, LUT as memory, FF, RAMB36 equivalents (a RAMB18
# counts 0.5), DSP48E1, from Yosys's `stat`, with the Yosys version, the parameters and the
# command (docs/rtl.md).
#   bash scripts/synth.sh [CONFIG] [OUT]     (default configs/paper.cfg, synth/)
# The sizes come from CONFIG as binofeat-sim reads them: match_executor.cores (or me.cores),
# algo.max_records, match_executor.core_latency, match_executor.clear_cycles; the ratio test's and
# the left-right check's hardware is synthesized when algo.ratio_percent > 0 / algo.left_right is
# on, as the resource model books it. Keys the file does not set take the model's defaults. A
# soc.coordinate_bits other than 10 is refused (exit 2): the RTL has no such parameter.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
config="${1:-$root/configs/paper.cfg}"
out="${2:-$root/synth}"
command -v yosys >/dev/null || { echo "synth.sh: yosys not found (bash scripts/setup.sh installs it)" >&2; exit 2; }
[ -f "$config" ] || { echo "synth.sh: no configuration file '$config'" >&2; exit 2; }
mkdir -p "$out"

# The last value of the first key present (`key = value`, # comments).
value() {
  local v=""
  for key in "$@"; do
    v=$(sed -n "s/^[[:space:]]*${key//./\\.}[[:space:]]*=[[:space:]]*\([^#[:space:]]*\).*/\1/p" "$config" | tail -n 1)
    [ -n "$v" ] && break
  done
  echo "$v"
}
cores=$(value match_executor.cores me.cores); cores=${cores:-8}
records=$(value algo.max_records); records=${records:-1024}
latency=$(value match_executor.core_latency me.core_latency); latency=${latency:-2}
clear=$(value match_executor.clear_cycles me.clear_cycles); clear=${clear:-1}
ratio=$(value algo.ratio_percent); ratio=${ratio:-0}
left_right=$(value algo.left_right); left_right=${left_right:-false}
width=$(value soc.width); width=${width:-640}
height=$(value soc.height); height=${height:-480}
integral=$(value algo.integral_bits); integral=${integral:-28}
# The RTL's records and result words have the paper's 10-bit coordinates (no parameter of rtl/).
coordinates=$(value soc.coordinate_bits); coordinates=${coordinates:-10}
if [ "$coordinates" != 10 ]; then
  echo "synth.sh: soc.coordinate_bits=$coordinates: the RTL (rtl/) has 10-bit coordinates only" >&2
  exit 2
fi
ratio_test=0; [ "$ratio" -gt 0 ] && ratio_test=1
left_right_check=0; case "$left_right" in true|1|on|yes) left_right_check=1 ;; esac

version=$(yosys -V | head -n 1)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# synth BLOCK "PARAMETERS" FILES... (each block's files from its folder rtl/BLOCK/, which is also
# where its `include files are found)
synth() {
  local block=$1 params=$2; shift 2
  case " ${BINOFEAT_SYNTH_BLOCKS:-multi_buffer match_executor feature_extractor} " in
    *" $block "*) ;;
    *) return 0 ;;
  esac
  local files=() chparam=""
  for f in "$@"; do files+=("rtl/$f"); done
  for p in $params; do chparam+=" -set ${p%%=*} ${p#*=}"; done
  local script="read_verilog -sv -I rtl/$block ${files[*]}; chparam$chparam $block; synth_xilinx -family xc7 -noiopad -top $block; flatten; tee -q -o $work/$block.stat.json stat -json"
  echo "synth.sh: $block ($params)" >&2
  (cd "$root" && yosys -q -l "$work/$block.log" -p "$script" >/dev/null)
  /usr/bin/python3 - "$work/$block.stat.json" "$out/$block.json" "$block" "$version" "$script" "$params" "$config" <<'EOF'
import json, os, sys
stat_file, out_file, block, version, script, params, config = sys.argv[1:]
text = open(stat_file).read()
stat = json.loads(text[text.index("{"):])
design = stat.get("design", stat)
cells = design.get("num_cells_by_type", {})
# LUTs a distributed-RAM or shift-register primitive occupies (UG474).
memory_luts = {"RAM32X1S": 1, "RAM32X1D": 2, "RAM32M": 4, "RAM64X1S": 1, "RAM64X1D": 2,
               "RAM64M": 4, "RAM128X1S": 2, "RAM128X1D": 4, "RAM256X1S": 4, "SRL16E": 1,
               "SRLC32E": 1, "SRLC16E": 1}
lut_logic = sum(n for c, n in cells.items() if c in ("LUT1", "LUT2", "LUT3", "LUT4", "LUT5", "LUT6"))
lut_memory = sum(memory_luts[c] * n for c, n in cells.items() if c in memory_luts)
ff = sum(n for c, n in cells.items() if c in ("FDRE", "FDSE", "FDCE", "FDPE", "LDCE", "LDPE"))
bram = cells.get("RAMB36E1", 0) + 0.5 * cells.get("RAMB18E1", 0)
result = {
    "block": block,
    "lut_logic": lut_logic,
    "lut_memory": lut_memory,
    "ff": ff,
    "bram36": bram,
    "dsp48e1": cells.get("DSP48E1", 0),
    "cells": dict(sorted(cells.items())),
    "parameters": dict(p.split("=", 1) for p in params.split()),
    "config": os.path.relpath(config, os.getcwd()) if config.startswith(os.getcwd()) else config,
    "yosys_version": version,
    "yosys_command": "yosys -p '" + script.replace(os.path.dirname(stat_file) + "/", "") + "'",
}
with open(out_file, "w") as f:
    json.dump(result, f, indent=2)
    f.write("\n")
print(f"{block}: {lut_logic} LUT, {lut_memory} LUTRAM, {ff} FF, {bram:g} BRAM36, {result['dsp48e1']} DSP")
EOF
}

cd "$root"
synth multi_buffer "SECTION_RECORDS=$records" \
  multi_buffer/multi_buffer_section.sv multi_buffer/multi_buffer.sv
synth match_executor "CORES=$cores SECTION_RECORDS=$records CORE_LATENCY=$latency CLEAR_CYCLES=$clear RATIO_TEST=$ratio_test LEFT_RIGHT_CHECK=$left_right_check" \
  match_executor/match_core.sv match_executor/match_result_check.sv match_executor/match_executor.sv
# One lane, at the configuration's image size and integral word (the fixed-point format is the
# defaults'; the co-simulation's observation port is off, OBSERVE=0).
synth feature_extractor "WIDTH=$width HEIGHT=$height INTEGRAL_BITS=$integral" \
  feature_extractor/feature_extractor_line_buffer.sv feature_extractor/feature_extractor_integrator.sv \
  feature_extractor/feature_extractor_hessian_core.sv feature_extractor/feature_extractor_nms.sv \
  feature_extractor/feature_extractor_averaging_filter.sv feature_extractor/feature_extractor_brief.sv \
  feature_extractor/feature_extractor.sv
