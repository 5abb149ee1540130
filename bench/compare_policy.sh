#!/usr/bin/env bash
# C++ Policy::act against its PyTorch twin (bench/reference/policy_torch.py) on the same weights,
# input and noise, at 1 and at 2 threads in one invocation; encoder throughput against SGEMM in the
# same run. Every figure is a wall-clock median (what a user feels on a quiet machine); the machine
# load before and after is printed so a noisy run can be told apart.
#   REPS=5 bench/compare_policy.sh [build-dir]          (docs/results/performance.md)
# Ends with one line:
#   act_ratio_1t=<C++/Python wall> act_ratio_2t=<...> thread_speedup=<act 1t / act 2t>
#   kv_speedup=<no-cache / cache, 2 threads> encoder_sgemm_2t=<encoder GFLOPS / SGEMM GFLOPS, 2 threads>
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build-bench}
reps=${REPS:-5}
export CCACHE_BASEDIR=$root
# A build directory that exists is used as it is (it must have VTLA_BUILD_BENCH=ON); a new one is Release.
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DVTLA_BUILD_BENCH=ON -DVTLA_BUILD_TESTS=OFF >/dev/null
fi
# Plugins are loaded at run time, so they are targets of their own: the ones omnivtla composes.
plugins="vtla_plugin_vit vtla_plugin_dual vtla_plugin_text vtla_plugin_prefix_transformer vtla_plugin_flow_matching
  vtla_plugin_parallel_gripper"
cmake --build "$build" -j2 --target bench_policy $plugins >/dev/null

load_before=$(cut -d' ' -f1-3 /proc/loadavg)
ckpt=${VTLA_BENCH_CKPT:-$(mktemp -d)/ckpt}
results=$(mktemp -d)
for t in 1 2; do
  echo "threads $t: C++ ..." >&2
  VTLA_BENCH_THREADS=$t VTLA_BENCH_CKPT=$ckpt "$build/bin/bench_policy" --benchmark_format=json \
    --benchmark_repetitions="$reps" --benchmark_report_aggregates_only=true >"$results/cpp_$t.json"
  echo "threads $t: PyTorch twin ..." >&2
  /usr/bin/python3 "$root/bench/reference/policy_torch.py" "$ckpt" --threads "$t" >"$results/py_$t.txt"
done
load_after=$(cut -d' ' -f1-3 /proc/loadavg)
head -1 "$results/py_1.txt"
/usr/bin/python3 - "$results" "$load_before" "$load_after" <<'PY'
import json, os, sys
results, load_before, load_after = sys.argv[1:4]
cpp, py, elementwise = {}, {}, {}
names = ["LayerNorm [512,1152]", "RMSNorm [560,2048]", "softmax [8,560,560]", "GELU-tanh [560,16384]", "RoPE [1,8,560,256]"]
for t in (1, 2):
    with open(os.path.join(results, f"cpp_{t}.json")) as f:
        j = json.load(f)
    medians = [b for b in j["benchmarks"] if b.get("aggregate_name") == "median"]
    cpp[t] = {b["run_name"].split("/")[0]: b for b in medians}
    elementwise[t] = {int(b["run_name"].split("/")[1]): b["real_time"] for b in medians
                      if b["run_name"].startswith("BM_Elementwise/")}
    ctx = j["context"]
    with open(os.path.join(results, f"py_{t}.txt")) as f:
        py[t] = dict(kv.split("=") for line in f for kv in line.split() if "=" in kv)
print(f"machine: {ctx.get('num_cpus')} CPUs @ {ctx.get('mhz_per_cpu')} MHz, BLAS {ctx.get('blas')}")
print(f"load average (1/5/15 min): before {load_before}, after {load_after}")
print()
print("| measure | threads | C++ wall | PyTorch wall | C++ / PyTorch |")
print("|---|---|---|---|---|")
act, gflops = {}, {}
for t in (1, 2):
    m, p = cpp[t], py[t]
    assert int(m["BM_Act"]["threads"]) == t and int(m["BM_Act"]["blas_threads"]) == t, "thread counts not as asked"
    assert int(p["py_threads"]) == t
    act[t] = m["BM_Act"]["real_time"]
    nc = m["BM_ActNoCache"]["real_time"]
    pa, pnc = float(p["py_act_ms"]), float(p["py_act_nocache_ms"])
    print(f"| act(), KV cache, 10 steps | {t} | {act[t]:.2f} ms | {pa:.2f} ms | {act[t] / pa:.2f} |")
    print(f"| act(), no cache, 10 steps | {t} | {nc:.2f} ms | {pnc:.2f} ms | {nc / pnc:.2f} |")
    stages = ", ".join(f"{k[3:]} {v:.2f}" for k, v in m["BM_Act"].items() if k.startswith("ms_"))
    print(f"| act() stages (ms): {stages} | {t} | | | |")
    # GFLOP per call over wall time (the counters hold the per-call GFLOP).
    gflops[t] = {n: m[n]["GFLOP"] / (m[n]["real_time"] * 1e-3) for n in ("BM_Encoder", "BM_Sgemm")}
    print(f"| ViT-B/16 224px encoder | {t} | {m['BM_Encoder']['real_time']:.1f} ms ({gflops[t]['BM_Encoder']:.1f} GFLOPS) | | |")
    print(f"| SGEMM 197x768x3072 | {t} | {m['BM_Sgemm']['real_time']:.2f} ms ({gflops[t]['BM_Sgemm']:.1f} GFLOPS) | | |")
print()
print("| element-wise kernel (LibTorch) | 1 thread | 2 threads | speed-up |")
print("|---|---|---|---|")
for i, name in enumerate(names):
    a, b = elementwise[1][i], elementwise[2][i]
    print(f"| {name} | {a:.0f} us | {b:.0f} us | {a / b:.2f}x |")
print()
ratio = {t: act[t] / float(py[t]["py_act_ms"]) for t in (1, 2)}
kv = cpp[2]["BM_ActNoCache"]["real_time"] / act[2]
print(f"act_ratio_1t={ratio[1]:.3f} act_ratio_2t={ratio[2]:.3f} thread_speedup={act[1] / act[2]:.3f} "
      f"kv_speedup={kv:.3f} encoder_sgemm_2t={gflops[2]['BM_Encoder'] / gflops[2]['BM_Sgemm']:.3f}")
PY
