#!/usr/bin/env bash
# vtla serve under load, driven by an openpi-style Python client (tests/integration/
# serve_openpi_client.py): a tiny random-init OmniVTLA on loopback, CLIENTS concurrent clients x
# REQUESTS requests (parity with `vtla act` checked first), then BAD malformed clients mixed with as
# many good ones; then bench_serve's overhead ratio (the same observation through infer and as a
# loopback request). Needs python3-websockets, python3-msgpack.
#   CLIENTS=64 REQUESTS=100 BAD=8 bench/serve_load.sh [build-dir]     (docs/results/serving.md)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
clients=${CLIENTS:-64}
requests=${REQUESTS:-100}
bad=${BAD:-8}
export VTLA_PLUGIN_PATH= OMP_WAIT_POLICY=PASSIVE
echo "load: $(uptime | sed 's/.*load average/load average/')"
/usr/bin/python3 "$root/tests/integration/serve_openpi_client.py" "$build/bin/vtla" "$root/configs/variants/omnivtla.yaml" \
  "$(mktemp -d)" --clients "$clients" --requests "$requests" --bad "$bad" --bad-requests 20
"$build/bin/bench_serve" --benchmark_repetitions=3 --benchmark_report_aggregates_only=true 2>&1 | grep -E "BM_|threads"
