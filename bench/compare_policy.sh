#!/usr/bin/env bash
# C++ Policy::act against its PyTorch twin (bench/reference/policy_torch.py) on the same weights,
# input and noise, at the same thread count; encoder throughput against SGEMM in the same run.
#   THREADS=1 REPS=5 bench/compare_policy.sh [build-dir]      (docs/results/performance.md)
# Ends with one line: act_ratio=<C++/Python> kv_speedup=<no-cache/cache> encoder_sgemm=<fraction>.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build-bench}
threads=${THREADS:-1}
reps=${REPS:-5}
export CCACHE_BASEDIR=$root
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DVTLA_BUILD_BENCH=ON -DVTLA_BUILD_TESTS=OFF >/dev/null
# Plugins are loaded at run time, so they are targets of their own: the ones omnivtla composes.
plugins="vtla_plugin_vit vtla_plugin_dual vtla_plugin_text vtla_plugin_prefix_transformer vtla_plugin_flow_matching
  vtla_plugin_parallel_gripper"
cmake --build "$build" -j2 --target bench_policy $plugins >/dev/null

ckpt=${VTLA_BENCH_CKPT:-$(mktemp -d)/ckpt}
cpp=$(VTLA_BENCH_THREADS=$threads VTLA_BENCH_CKPT=$ckpt "$build/bin/bench_policy" --benchmark_format=json \
  --benchmark_repetitions="$reps" --benchmark_report_aggregates_only=true)
py=$(/usr/bin/python3 "$root/bench/reference/policy_torch.py" "$ckpt" --threads "$threads")
echo "$py" | head -1
/usr/bin/python3 - "$cpp" "$py" <<'PY'
import json, sys
cpp = json.loads(sys.argv[1])
py = dict(kv.split("=") for line in sys.argv[2].splitlines() for kv in line.split() if "=" in kv)
med = {b["run_name"].split("/")[0]: b for b in cpp["benchmarks"] if b.get("aggregate_name") == "median"}
ctx = cpp["context"]
print(f"machine: {ctx.get('num_cpus')} CPUs @ {ctx.get('mhz_per_cpu')} MHz, torch threads "
      f"{ctx.get('torch_intra_op_threads')}, BLAS {ctx.get('blas')}, python threads {py['py_threads']}")
act, nc = med["BM_Act"]["real_time"], med["BM_ActNoCache"]["real_time"]
act_c, nc_c = med["BM_Act"]["cpu_time"], med["BM_ActNoCache"]["cpu_time"]
pa, pnc = float(py["py_act_ms"]), float(py["py_act_nocache_ms"])
pa_c, pnc_c = float(py["py_act_cpu_ms"]), float(py["py_act_nocache_cpu_ms"])
enc, sgemm = med["BM_Encoder"]["GFLOPS"], med["BM_Sgemm"]["GFLOPS"]  # GFLOP per CPU second already
print()
print("| measure | C++ wall | Python wall | C++ CPU | Python CPU | C++ / Python (CPU) |")
print("|---|---|---|---|---|---|")
print(f"| act(), KV cache, 10 steps | {act:.2f} ms | {pa:.2f} ms | {act_c:.2f} ms | {pa_c:.2f} ms | {act_c / pa_c:.2f} |")
print(f"| act(), no cache, 10 steps | {nc:.2f} ms | {pnc:.2f} ms | {nc_c:.2f} ms | {pnc_c:.2f} ms | {nc_c / pnc_c:.2f} |")
print(f"| no-cache / cache | {nc / act:.2f}x | {pnc / pa:.2f}x | {nc_c / act_c:.2f}x | {pnc_c / pa_c:.2f}x | |")
print(f"| ViT-B/16 224px encoder (C++) | {med['BM_Encoder']['real_time']:.1f} ms | | {enc:.1f} GFLOPS | | |")
print(f"| SGEMM 197x768x3072 (C++) | {med['BM_Sgemm']['real_time']:.2f} ms | | {sgemm:.1f} GFLOPS | | |")
print()
# Medians of process CPU time (the machine is shared: wall time includes waiting for the cores).
print(f"act_ratio={act_c / pa_c:.3f} kv_speedup={nc_c / act_c:.3f} encoder_sgemm={enc / sgemm:.3f}")
PY
