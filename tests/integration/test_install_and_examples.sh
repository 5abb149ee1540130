#!/usr/bin/env bash
# Installs the SDK into a scratch prefix, builds the out-of-tree examples against it with
# find_package(Vtla) + vtla_add_plugin() (+ vtla::nn), and checks with the installed CLI that the
# SDK's plugins and the example plugin are found, that the example's variant (OmniVTLA with
# encoder.taxel_mlp reading raw forces) composes, writes an example observation, acts on it and
# drives a short pick_place_gripper rollout (skipped without EGL: the variant reads cameras), that
# the embedding app composes a variant and decodes actions, and that the control-loop example
# drives pick_place_gripper in real time for 3 s and prints its timing statistics (skipped without
# EGL).
set -euo pipefail
build=$1 src=$2 work=$3
rm -rf "$work"
mkdir -p "$work"
prefix="$work/prefix"
cmake --install "$build" --prefix "$prefix" >/dev/null
for ex in tactile_encoder_plugin embed_app control_loop; do
  cmake -S "$src/examples/$ex" -B "$work/$ex" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix" >/dev/null
  cmake --build "$work/$ex" -j 2 >/dev/null
done
fail() { echo "FAIL: $*"; exit 1; }
vtla="$prefix/bin/vtla"
export VTLA_PLUGIN_PATH="$work/tactile_encoder_plugin/lib/vtla/plugins"

out=$("$vtla" plugins)
echo "$out"
grep -q "encoder.taxel_mlp" <<<"$out" || fail "example plugin not listed"
grep -q "end_effector.parallel_gripper.*$prefix/lib/vtla/plugins" <<<"$out" || fail "installed plugins not found beside libvtla_core"

# The example's variant, written by its build with base: in the installed configs.
variant="$work/tactile_encoder_plugin/omnivtla_taxel_mlp.yaml"
out=$("$vtla" inspect "$variant")
echo "$out"
grep -q "encoder.taxel_mlp" <<<"$out" || fail "the variant does not compose encoder.taxel_mlp"

out=$("$vtla" act "$variant" --random-init --example-obs "$work/obs.safetensors")
echo "$out"
grep -q "tactile/gripper  float32 \[108, 3\].*(read as forces)" <<<"$out" || fail "tactile/gripper is not fed as raw forces [108, 3]"
"$vtla" act "$variant" --random-init --obs "$work/obs.safetensors" --out "$work/chunk.safetensors" --steps 2
out=$("$vtla" weights inspect "$work/chunk.safetensors")
echo "$out"
grep -q "actions.*\[1, 10, 10\]" <<<"$out" || fail "no [1, 10, 10] action chunk"
grep -q "commands/arm_q.*\[1, 10, 6\]" <<<"$out" || fail "the chunk has no IK joint targets"

set +e
out=$("$vtla" rollout --task pick_place_gripper --policy "$variant" --random-init --episodes 1 --max-steps 20 \
  --execute-horizon 5 --flow-steps 2 --threads 2 --quiet --out "$work/rollout" 2>&1)
rc=$?
set -e
echo "$out"
if [ $rc -ne 0 ] && grep -q "EGL" <<<"$out"; then
  echo "rollout skipped: no headless EGL on this machine (the variant reads cameras)"
else
  [ $rc -eq 0 ] || fail "rollout of the example variant"
  row=$(sed -n 2p "$work/rollout/metrics.csv")
  [[ "$row" == 0,can,* ]] || fail "metrics.csv row: $row"
  steps=$(cut -d, -f4 <<<"$row")
  { [ "$steps" -ge 1 ] && [ "$steps" -le 20 ]; } || fail "the episode ran $steps steps (1..20 expected)"
  grep -q "executing 5 of 10 actions per chunk" "$work/rollout/summary.md" || fail "summary.md title"
fi

unset VTLA_PLUGIN_PATH
out=$("$work/embed_app/embed_app" "$prefix/share/vtla/configs/variants/omnivtla.yaml")
echo "$out"
grep -q "composed omnivtla" <<<"$out" || fail "embed_app did not compose"
[ "$(grep -c 'ik ok' <<<"$out")" = 2 ] || fail "embed_app IK"

# 3 s at 30 Hz through vtla::ControlLoop with the tiny pi0 (random init), async inference.
set +e
out=$("$work/control_loop/control_loop" --policy vla_pi0 --random-init --seconds 3 --flow-steps 2 --threads 1 2>&1)
rc=$?
set -e
echo "$out"
if [ $rc -ne 0 ] && grep -q "EGL" <<<"$out"; then
  echo "control_loop skipped: no headless EGL on this machine (the variant reads cameras)"
else
  [ $rc -eq 0 ] || fail "control_loop example"
  grep -q "| ticks | 90 (3.0 s at 30 Hz) |" <<<"$out" || fail "control_loop did not run 90 ticks"
  grep -q "late chunks" <<<"$out" || fail "control_loop printed no statistics"
  grep -q "jitter p99 .* ms" <<<"$out" || fail "control_loop printed no jitter"
fi
echo "install + examples: OK"
