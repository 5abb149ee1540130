#!/usr/bin/env bash
# The C++ trainer (`vtla train`) against its PyTorch twin (bench/reference/train_torch.py): training
# samples/s of the same model (tiny vla_pi0, the twin loads the C++ run's checkpoint), batch and
# threads, both on in-memory data without augmentation, in one invocation. Also the C++ loader's
# share of the step time (data_wait, from metrics.csv) and both processes' peak RSS. The machine
# load before and after is printed so a noisy run can be told apart. The C++ trainer raises glibc's
# malloc thresholds (vtla/policy/allocator.hpp); the twin runs twice, with the same thresholds (set
# through glibc's environment variables: the ratio compares the code) and with glibc's defaults (what
# a plain `python3 train.py` gets).
#   STEPS=300 THREADS=1 BATCH=32 bench/compare_train.sh [build-dir]     (docs/results/performance.md)
# Ends with one line:
#   train_ratio=<C++/Python samples per s> data_wait=<fraction of the C++ step time spent waiting for the loader>
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
steps=${STEPS:-300}
threads=${THREADS:-1}
batch=${BATCH:-32}
vtla=$build/bin/vtla
[ -x "$vtla" ] || { echo "compare_train.sh: no $vtla (build the project first: scripts/test or cmake --build $build)" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

echo "demonstrations (8, pick_place_gripper) ..." >&2
"$vtla" datagen demos --task pick_place_gripper --n 8 --seed 3 --quiet --out "$work/demos.h5" >/dev/null
load_before=$(cut -d' ' -f1-3 /proc/loadavg)
echo "C++: vtla train, $steps steps, batch $batch, $threads thread(s) ..." >&2
/usr/bin/time -f "%M" -o "$work/cpp_rss" "$vtla" train "$root/configs/variants/vla_pi0.yaml" --data "$work/demos.h5" \
  --out "$work/run" --random-init --threads "$threads" --steps "$steps" --batch "$batch" --log-every 25 \
  --checkpoint-every "$steps" --set train.validation.every=0 --set train.augment.enabled=false --quiet >/dev/null
echo "PyTorch twin: the same model from the run's checkpoint, the C++ run's malloc thresholds ..." >&2
MALLOC_MMAP_THRESHOLD_=33554432 MALLOC_TRIM_THRESHOLD_=1073741824 /usr/bin/time -f "%M" -o "$work/py_rss" \
  /usr/bin/python3 "$root/bench/reference/train_torch.py" "$work/run/checkpoints/last" \
  --threads "$threads" --steps "$steps" --batch "$batch" >"$work/py.txt"
echo "PyTorch twin: glibc's default malloc thresholds ..." >&2
/usr/bin/python3 "$root/bench/reference/train_torch.py" "$work/run/checkpoints/last" \
  --threads "$threads" --steps "$steps" --batch "$batch" >"$work/py_default.txt"
load_after=$(cut -d' ' -f1-3 /proc/loadavg)
/usr/bin/python3 - "$work" "$load_before" "$load_after" "$threads" "$batch" <<'PY'
import csv, statistics, sys
work, load_before, load_after, threads, batch = sys.argv[1:6]
rows = [r for r in csv.DictReader(open(f"{work}/run/metrics.csv")) if int(r["step"]) > 50]  # after warmup
cpp = statistics.median(float(r["samples_per_s"]) for r in rows)
wait = statistics.median(float(r["data_wait_fraction"]) for r in rows)
rate = lambda f: float(open(f"{work}/{f}").read().split("py_samples_per_s=")[1].split()[0])
py, py_default = rate("py.txt"), rate("py_default.txt")
rss = lambda f: int(open(f"{work}/{f}").read().split()[-1]) / 1024
print(f"load before {load_before}, after {load_after}; threads {threads}, batch {batch}")
print("| trainer | samples/s | peak RSS [MB] |\n|---|---|---|")
print(f"| C++ vtla train | {cpp:.1f} | {rss('cpp_rss'):.0f} |")
print(f"| PyTorch twin, the same malloc thresholds | {py:.1f} | {rss('py_rss'):.0f} |")
print(f"| PyTorch twin, glibc defaults | {py_default:.1f} | |")
print(f"C++ / twin with glibc defaults: {cpp / py_default:.3f}")
print(f"train_ratio={cpp / py:.3f} data_wait={wait:.4f}")
PY
