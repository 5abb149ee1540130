#!/usr/bin/env bash
# Paper-scale act() on this CPU against its FLOP limit: composes vla_pi0 and omnivtla at
# `--scale paper` with random init (3.2B / 5.9B parameters, fp32), times act() alone (median of
# REPEAT after a warm-up, per stage), counts the analytic FLOPs of each composed model
# (`vtla inspect --json`) and measures 2048^3 SGEMM GFLOPS in the same run:
#   flop_limit_s = analytic FLOPs / SGEMM GFLOPS,   ratio = act / flop_limit.
#   THREADS=2 REPEAT=3 bench/paper_scale.sh [build-dir]      (docs/results/performance.md)
# Peak memory ~13 GB (vla_pi0), ~16 GB (omnivtla); PAPER_MODELS picks the models. The PaliGemma SentencePiece model cannot
# be shipped, so the prompt uses the tiny tokenizer (48 tokens either way; its cost is an embedding
# lookup). Ends with one line:
#   paper_act_s=<vla_pi0> flop_limit_s=<...> ratio=<...> omnivtla_ratio=<...> rss_gb=<peak, vla_pi0>
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build-bench}
threads=${THREADS:-2}
repeat=${REPEAT:-3}
models=${PAPER_MODELS:-"vla_pi0 omnivtla"}
export CCACHE_BASEDIR=$root
# A build directory that exists is used as it is (it must have VTLA_BUILD_BENCH=ON); a new one is Release.
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DVTLA_BUILD_BENCH=ON -DVTLA_BUILD_TESTS=OFF >/dev/null
fi
cmake --build "$build" -j2 --target vtla_cli bench_policy vtla_plugin_vit vtla_plugin_dual vtla_plugin_text \
  vtla_plugin_prefix_transformer vtla_plugin_flow_matching vtla_plugin_parallel_gripper >/dev/null
out=$(mktemp -d)
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
VTLA_BENCH_THREADS=$threads "$build/bin/bench_policy" --benchmark_filter='BM_Sgemm2048' --benchmark_format=json \
  --benchmark_repetitions=5 --benchmark_report_aggregates_only=true >"$out/sgemm.json"
tokenizer=presets.prompt.tokenizer=$root/configs/tokenizers/tiny.model
for m in $models; do
  cfg=$root/configs/variants/$m.yaml
  "$build/bin/vtla" inspect "$cfg" --scale paper --set "$tokenizer" --json >"$out/$m.inspect.json"
  echo "$m: composing (random init) and timing act(), $repeat runs after a warm-up ..." >&2
  "$build/bin/vtla" act "$cfg" --scale paper --random-init --set "$tokenizer" --threads "$threads" \
    --profile --repeat "$repeat" >"$out/$m.profile.txt"
  cat "$out/$m.profile.txt"
done
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
/usr/bin/python3 - "$out" "$models" <<'PY'
import json, os, sys
out, models = sys.argv[1], sys.argv[2].split()
sgemm = [b for b in json.load(open(os.path.join(out, "sgemm.json")))["benchmarks"] if b.get("aggregate_name") == "median"][0]
gflops = sgemm["GFLOP"] / (sgemm["real_time"] * 1e-3)
print(f"SGEMM 2048^3: {gflops:.1f} GFLOPS at {int(sgemm['threads'])} threads (median of 5)")
rows = {}
for m in models:
    flops = json.load(open(os.path.join(out, f"{m}.inspect.json")))["flops"]
    line = open(os.path.join(out, f"{m}.profile.txt")).read().split("\n")
    kv = dict(x.split("=") for l in line if l.startswith("act_ms=") for x in l.split())
    act_s = float(kv["act_ms"]) / 1e3
    limit = flops["total"] / (gflops * 1e9)
    rows[m] = (act_s, limit, act_s / limit, float(kv["rss_gb"]), float(kv["compose_s"]))
    print(f"| {m} | {flops['total'] / 1e12:.3f} TFLOP | act {act_s:.2f} s | limit {limit:.2f} s | ratio {act_s / limit:.3f} | "
          f"{flops['total'] / act_s / 1e9:.1f} GFLOPS | compose {kv['compose_s']} s | peak RSS {kv['rss_gb']} GB |")
first = rows[models[0]]
omni = f"{rows['omnivtla'][2]:.3f}" if "omnivtla" in rows else "n/a"
print(f"paper_act_s={first[0]:.2f} flop_limit_s={first[1]:.2f} ratio={first[2]:.3f} omnivtla_ratio={omni} rss_gb={first[3]:.2f}")
PY
