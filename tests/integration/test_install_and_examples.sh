#!/usr/bin/env bash
# Installs the SDK into a scratch prefix, builds the out-of-tree examples against it with
# find_package(Vtla) + vtla_add_plugin(), and checks the installed CLI finds both the SDK's plugins
# and the example plugin, and that the embedding app composes a variant and decodes actions.
set -euo pipefail
build=$1 src=$2 work=$3
rm -rf "$work"
mkdir -p "$work"
prefix="$work/prefix"
cmake --install "$build" --prefix "$prefix" >/dev/null
for ex in tactile_encoder_plugin embed_app; do
  cmake -S "$src/examples/$ex" -B "$work/$ex" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix" >/dev/null
  cmake --build "$work/$ex" -j 2 >/dev/null
done

out=$(VTLA_PLUGIN_PATH="$work/tactile_encoder_plugin/lib/vtla/plugins" "$prefix/bin/vtla" plugins)
echo "$out"
grep -q "encoder.taxel_mlp" <<<"$out" || { echo "FAIL: example plugin not listed"; exit 1; }
grep -q "end_effector.parallel_gripper.*$prefix/lib/vtla/plugins" <<<"$out" || { echo "FAIL: installed plugins not found beside libvtla_core"; exit 1; }

out=$("$work/embed_app/embed_app" "$prefix/share/vtla/configs/variants/omnivtla.yaml")
echo "$out"
grep -q "composed omnivtla" <<<"$out" || { echo "FAIL: embed_app did not compose"; exit 1; }
[ "$(grep -c 'ik ok' <<<"$out")" = 2 ] || { echo "FAIL: embed_app IK"; exit 1; }
echo "install + examples: OK"
