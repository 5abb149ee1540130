#!/usr/bin/env bash
# The `vtla` verbs end to end: each prints what it should, and on bad input exits non-zero with
# exactly one line "vtla: error: ...".
set -uo pipefail
vtla=$1 src=$2 fixtures=$3
cd "$src"
fails=0 passes=0
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

ok() { passes=$((passes + 1)); }
bad() { echo "FAIL: $*"; fails=$((fails + 1)); }

# expect_ok NAME PATTERN -- CMD...: CMD exits 0 and its stdout matches the grep -E PATTERN.
expect_ok() {
  local name=$1 pattern=$2; shift 3
  local out rc=0
  out=$("$@" 2>"$tmp/err") || rc=$?
  if [ "$rc" != 0 ]; then bad "$name: exit $rc ($(head -c 300 "$tmp/err"))"; return; fi
  if grep -Eq -- "$pattern" <<<"$out"; then ok; else bad "$name: output lacks /$pattern/:"$'\n'"$out"; fi
}

# expect_error NAME PATTERN -- CMD...: CMD exits non-zero, stderr is one line "vtla: error: ..." matching PATTERN.
expect_error() {
  local name=$1 pattern=$2; shift 3
  if "$@" >"$tmp/out" 2>"$tmp/err"; then bad "$name: exited 0"; return; fi
  local lines
  lines=$(wc -l <"$tmp/err")
  if [ "$lines" != 1 ]; then bad "$name: $lines stderr lines:"$'\n'"$(cat "$tmp/err")"; return; fi
  if grep -Eq -- "^vtla: error: .*$pattern" "$tmp/err"; then ok; else bad "$name: stderr lacks /$pattern/: $(cat "$tmp/err")"; fi
}

# plugins
expect_ok plugins "end_effector +end_effector.parallel_gripper +[0-9.]+ +/.*/libvtla_parallel_gripper.so" -- "$vtla" plugins
expect_ok plugins.hand "end_effector.dexterous_hand" -- "$vtla" plugins
expect_ok plugins.verbose "    urdf \(path\)" -- "$vtla" plugins -v

# config resolve
expect_ok config.resolve "^  end_effector:" -- "$vtla" config resolve configs/variants/omnivtla.yaml
expect_ok config.resolve.base "^scale: tiny" -- "$vtla" config resolve configs/variants/omnivtla.yaml
expect_ok config.resolve.set "threads: 3$" -- "$vtla" config resolve configs/variants/omnivtla.yaml --set runtime.threads=3
expect_error config.missing "no/such.yaml" -- "$vtla" config resolve no/such.yaml
printf 'a: [1, 2\nb: 3\n' >"$tmp/broken.yaml"
expect_error config.malformed "broken.yaml:[0-9]+" -- "$vtla" config resolve "$tmp/broken.yaml"
expect_error config.badset "runtime" -- "$vtla" config resolve configs/variants/omnivtla.yaml --set runtime

# inspect
expect_ok inspect "policy.encoders.2 +encoder.dual" -- "$vtla" inspect configs/variants/omnivtla.yaml
expect_ok inspect.ee "policy.end_effector +end_effector.parallel_gripper" -- "$vtla" inspect configs/variants/omnivtla.yaml
expect_ok inspect.total "^total parameters: [1-9][0-9]* " -- "$vtla" inspect configs/variants/omnivtla.yaml
expect_ok inspect.json '"total_params": [1-9]' -- "$vtla" inspect configs/variants/omnivtla.yaml --json
expect_ok inspect.json.modules '"type": "end_effector.parallel_gripper"' -- "$vtla" inspect configs/variants/omnivtla.yaml --json
expect_ok inspect.paper "^total parameters: [0-9]+ \(3\.[0-9]+B\)" -- "$vtla" inspect configs/variants/vla_pi0.yaml --scale paper
expect_error inspect.scale "scale 'huge' not found.*paper" -- "$vtla" inspect configs/variants/omnivtla.yaml --scale huge
expect_error inspect.preset "unknown preset 'camras'.*cameras" -- "$vtla" inspect configs/variants/omnivtla.yaml --set policy.encoders.0.preset=camras
expect_error inspect.unknown.type "unknown end_effector type 'end_effector.claw'.*known end_effector types: end_effector.dexterous_hand \(from .*\)" -- \
  "$vtla" inspect configs/variants/omnivtla.yaml --set policy.end_effector.type=end_effector.claw
expect_error inspect.unknown.key "frobnicate" -- "$vtla" inspect configs/variants/omnivtla.yaml --set policy.end_effector.frobnicate=1
expect_error inspect.bad.choice "state" -- "$vtla" inspect configs/variants/omnivtla.yaml --set policy.end_effector.state=quaternion
expect_error inspect.top.key "polcy" -- "$vtla" inspect configs/variants/omnivtla.yaml --set polcy.x=1

# act / encode
expect_ok act.example "images/base +uint8 \[64, 64, 3\]" -- "$vtla" act configs/variants/omnivtla.yaml --random-init --example-obs "$tmp/obs.safetensors"
expect_ok act "actions \[1, 10, 10\]" -- "$vtla" act configs/variants/omnivtla.yaml --random-init --obs "$tmp/obs.safetensors" \
  --prompt "pick up the can" --out "$tmp/chunk1.safetensors" --seed 3
"$vtla" act configs/variants/omnivtla.yaml --random-init --obs "$tmp/obs.safetensors" --prompt "pick up the can" \
  --out "$tmp/chunk2.safetensors" --seed 3 >/dev/null 2>&1
if cmp -s "$tmp/chunk1.safetensors" "$tmp/chunk2.safetensors"; then ok; else bad "act: the same seed gave a different chunk"; fi
expect_ok act.out "commands/tool_pose +F64 +\[1, 10, 4, 4\]" -- "$vtla" weights inspect "$tmp/chunk1.safetensors"
expect_ok act.out.ik "commands/ik_converged +BOOL +\[1, 10\]" -- "$vtla" weights inspect "$tmp/chunk1.safetensors"
expect_error act.noinit "needs .*siglip_vision.safetensors.*vtla pretrain.*--random-init" -- env VTLA_WEIGHTS_DIR="$tmp/none" VTLA_WEIGHTS_FALLBACK=0 \
  "$vtla" act configs/variants/omnivtla.yaml --obs "$tmp/obs.safetensors" --out "$tmp/x.safetensors"
# Without --random-init every variant starts from its paper initialisation: on a fresh clone the
# weights search ends at the committed tiny encoders (models/encoders/).
for v in omnivtla vtla_pre_pre vtla_pre_tac vtla_sa vtla_pre; do
  expect_ok "act.init.$v" "actions \[1, 10, 10\]" -- env VTLA_WEIGHTS_DIR="$tmp/none" \
    "$vtla" act "configs/variants/$v.yaml" --obs "$tmp/obs.safetensors" --out "$tmp/init_$v.safetensors"
done
"$vtla" act configs/variants/vla_pi0.yaml --random-init --example-obs "$tmp/obs_notac.safetensors" >/dev/null 2>&1
expect_error act.missing "missing observation 'tactile/gripper' \[108, 3\]" -- "$vtla" act configs/variants/omnivtla.yaml --random-init \
  --obs "$tmp/obs_notac.safetensors" --out "$tmp/x.safetensors"
if [ ! -e "$tmp/x.safetensors" ]; then ok; else bad "act: a failed run left its output"; fi
printf 'type: encoder.vit\nflavour: clip\ninputs: [tactile/gripper]\nimage_size: 32\npatch_size: 8\nwidth: 32\ndepth: 1\nheads: 2\n' >"$tmp/enc.yaml"
if /usr/bin/python3 -c "import torch" 2>/dev/null; then
  /usr/bin/python3 -c "import sys; sys.path.insert(0, 'tests/parity/twins'); import st_io, torch; \
st_io.save({'input': torch.rand(2, 3, 32, 32) * 2 - 1}, '$tmp/in.safetensors'); st_io.save({'input': torch.rand(2, 3, 16, 16)}, '$tmp/small.safetensors')"
  expect_ok encode "output \[2, 17, 32\]" -- "$vtla" encode "$tmp/enc.yaml" --random-init --input "$tmp/in.safetensors" --out "$tmp/tok.safetensors"
  expect_error encode.size "tactile/gripper.*16, 16" -- "$vtla" encode "$tmp/enc.yaml" --random-init --input "$tmp/small.safetensors" --out "$tmp/tok.safetensors"
fi
expect_error encode.noweights "--weights FILE or --random-init" -- "$vtla" encode "$tmp/enc.yaml" --input "$tmp/in.safetensors" --out "$tmp/tok.safetensors"
# encoder.torchscript: a traced torchvision resnet18 (--random-init keeps the module file's weights) vs PyTorch.
if /usr/bin/python3 -c "import torch, torchvision" 2>/dev/null; then
  ts=$tmp/ts st="import sys; sys.path.insert(0, 'tests/parity/twins'); import st_io"
  /usr/bin/python3 tests/fixtures/torchscript/make_torchscript_encoder.py "$ts" >/dev/null
  printf 'type: encoder.torchscript\nmodule: resnet18.pt\ninput_keys: [images/base]\noutput_width: 512\n' >"$ts/enc.yaml"
  /usr/bin/python3 -c "$st; st_io.save({'input': st_io.load('$ts/reference.safetensors')['resnet.base_u8']}, '$ts/in.safetensors')"
  expect_ok encode.torchscript "output \[2, 1, 512\]" -- "$vtla" encode "$ts/enc.yaml" --random-init --input "$ts/in.safetensors" --out "$ts/tok.safetensors"
  if /usr/bin/python3 -c "$st; r = st_io.load('$ts/reference.safetensors'); t = st_io.load('$ts/tok.safetensors'); \
sys.exit(0 if (t['output'][:, 0] - r['resnet.base_out']).abs().max().item() <= 1e-5 else 1)"; then ok; else bad "encode.torchscript: tokens differ from PyTorch"; fi
  expect_error encode.torchscript.width "resnet18.pt: input 'images/base'.*got \[2, 512\]" -- "$vtla" encode "$ts/enc.yaml" --random-init \
    --set output_width=256 --input "$ts/in.safetensors" --out "$ts/tok.safetensors"
  printf 'base: [%s/configs/scales/tiny.yaml, %s/configs/variants/families/dp_gripper.yaml]\npolicy:\n  encoders:\n%s\n%s\n%s\n' "$src" "$src" \
    '    - {type: encoder.torchscript, module: resnet18.pt, input_keys: [images/base, images/wrist], output_width: 512}' \
    '    - {preset: dp_state}' \
    '  fusion: {preset: dp_fusion, widths: [512, 10]}' >"$ts/dp_ts.yaml"
  printf '  action_head: {preset: dp_head, global_cond_dim: 2068}\n' >>"$ts/dp_ts.yaml"
  expect_ok inspect.torchscript "policy.encoders.0 +encoder.torchscript +11176512 " -- "$vtla" inspect "$ts/dp_ts.yaml"
fi

# weights inspect
expect_ok weights "^[a-z_]+ +F32 +\[" -- "$vtla" weights inspect "$fixtures/safetensors/numpy_written.safetensors"
expect_ok weights.meta "^metadata:" -- "$vtla" weights inspect "$fixtures/safetensors/numpy_written.safetensors"
head -c 20 "$fixtures/safetensors/numpy_written.safetensors" >"$tmp/truncated.safetensors"
expect_error weights.truncated "truncated.safetensors" -- "$vtla" weights inspect "$tmp/truncated.safetensors"

# robot info / fk / ik
urdf=configs/robots/ur5_gripper.urdf
expect_ok robot.info "shoulder_pan_joint +revolute" -- "$vtla" robot info configs/robots/ur5.urdf
expect_ok robot.info.chain "base_link -> tool0 +\(6 DoF\)" -- "$vtla" robot info configs/robots/ur5.urdf
# UR5 at zero: tool0 at x = a2 + a3 = -0.81725, y = -(d4 + d6) = -0.19145, z = d1 - d5 = -0.005491
expect_ok robot.fk "^ +-?[0-9.]+ +-?[0-9.]+ +-?[0-9.]+ +-0\.817250$" -- "$vtla" robot fk configs/robots/ur5.urdf --tip tool0 --q 0,0,0,0,0,0
expect_ok robot.fk.y "^ +-?[0-9.]+ +-?[0-9.]+ +-?[0-9.]+ +-0\.191450$" -- "$vtla" robot fk configs/robots/ur5.urdf --tip tool0 --q 0,0,0,0,0,0
expect_error robot.fk.count "has 3 values" -- "$vtla" robot fk "$urdf" --tip tcp --q 0,0,0
expect_error robot.fk.nan "not a finite number" -- "$vtla" robot fk "$urdf" --tip tcp --q 0,0,nan,0,0,0
expect_error robot.fk.tip "no_such_link" -- "$vtla" robot fk "$urdf" --tip no_such_link --q 0,0,0,0,0,0
expect_ok robot.ik "^-?[0-9.]+(,-?[0-9.]+){5}$" -- "$vtla" robot ik configs/robots/ur5.urdf --tip tool0 --pose 0.4,0.2,0.3,0,1,0,0
expect_error robot.ik.unreachable "no solution" -- "$vtla" robot ik configs/robots/ur5.urdf --tip tool0 --pose 3,0,0,1,0,0,0
expect_error robot.ik.pose "needs 7 values" -- "$vtla" robot ik configs/robots/ur5.urdf --tip tool0 --pose 1,2,3
expect_error robot.missing "nope.urdf" -- "$vtla" robot info nope.urdf

# tactile layout / render
expect_ok tactile.layout "^pad left_pad taxels 54 grid 9x6$" -- "$vtla" tactile layout configs/sensors/paxini_gripper.yaml
expect_ok tactile.layout.order "^pad palm_lower_pad taxels 168 grid 7x24$" -- "$vtla" tactile layout configs/sensors/paxini_hand.yaml
out=$("$vtla" tactile layout configs/sensors/paxini_hand.yaml 2>&1)
if [ "$(wc -l <<<"$out")" = 11 ] && [ "$(head -1 <<<"$out")" = "pad index_tip_pad taxels 35 grid 7x5" ]; then ok; else bad "tactile.layout.hand: $out"; fi
expect_ok tactile.render "tactile image 64x64" -- "$vtla" tactile render --forces "$fixtures/tactile/gripper_press.csv" \
  --layout configs/sensors/paxini_gripper.yaml --size 64 --out "$tmp/grip.png" --raw "$tmp/grip.safetensors"
if [ -s "$tmp/grip.png" ] && [ "$(head -c 8 "$tmp/grip.png" | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ]; then ok; else bad "tactile.render: no PNG"; fi
expect_ok tactile.raw "^image +U8 +\[64, 64, 3\]" -- "$vtla" weights inspect "$tmp/grip.safetensors"
expect_ok tactile.raw.meta "mode: fixed" -- "$vtla" weights inspect "$tmp/grip.safetensors"
expect_ok tactile.render.hand "tactile image 224x224 \(11 pads, 824 taxels, canvas 37x24, per_frame, linear\)" -- \
  "$vtla" tactile render --forces "$fixtures/tactile/hand_grasp.csv" --layout configs/sensors/paxini_hand.yaml \
  --out "$tmp/hand.png" --mode per_frame --interp linear --view rgb --raw "$tmp/hand.safetensors"
expect_ok tactile.raw.hand "^image +U8 +\[224, 224, 3\]" -- "$vtla" weights inspect "$tmp/hand.safetensors"
grep -v '^right_pad' "$fixtures/tactile/gripper_press.csv" >"$tmp/nopad.csv"
expect_error tactile.missing.pad "nopad.csv: pad 'right_pad' is missing" -- "$vtla" tactile render --forces "$tmp/nopad.csv" \
  --layout configs/sensors/paxini_gripper.yaml --size 32 --out "$tmp/x.png"
grep -v '^left_pad,17,' "$fixtures/tactile/gripper_press.csv" >"$tmp/notaxel.csv"
expect_error tactile.missing.taxel "notaxel.csv: pad 'left_pad' taxel 17 is missing" -- "$vtla" tactile render --forces "$tmp/notaxel.csv" \
  --layout configs/sensors/paxini_gripper.yaml --size 32 --out "$tmp/x.png"
sed 's/^left_pad,3,.*/left_pad,3,0,nan,1/' "$fixtures/tactile/gripper_press.csv" >"$tmp/nan.csv"
expect_error tactile.nan "nan.csv:5: pad 'left_pad' taxel 3: fy is not finite" -- "$vtla" tactile render --forces "$tmp/nan.csv" \
  --layout configs/sensors/paxini_gripper.yaml --size 32 --out "$tmp/x.png"
expect_error tactile.mode "unknown mode 'auto'" -- "$vtla" tactile render --forces "$fixtures/tactile/gripper_press.csv" \
  --layout configs/sensors/paxini_gripper.yaml --size 32 --out "$tmp/x.png" --mode auto
if [ ! -e "$tmp/x.png" ]; then ok; else bad "tactile: a failed render left $tmp/x.png"; fi
printf 'name: x\npads:\n  - {name: a, grid: [2, 2], pitch_mm: 3, at: [0, 0], colour: red}\n' >"$tmp/badlayout.yaml"
expect_error tactile.layout.bad "badlayout.yaml:3:.*unknown key 'colour'" -- "$vtla" tactile layout "$tmp/badlayout.yaml"

# objtac probe and datagen: bad input is one clear line (the datagen run itself is test_synth).
expect_error objtac.probe.missing "$tmp/nowhere: not a folder" -- "$vtla" objtac probe "$tmp/nowhere"
mkdir -p "$tmp/probe_empty"
expect_error objtac.probe.empty "no touches found" -- "$vtla" objtac probe "$tmp/probe_empty"
expect_error objtac.probe.by "'frame' is not one of object, trial" -- "$vtla" objtac probe "$tmp/probe_empty" --by frame
if "$vtla" --help 2>/dev/null | grep -q "datagen"; then
  printf 'objects:\n  - {name: A, material: stone, roughness: rough, hardness: rigid, shape: box, size_mm: [1, 2, 3]}\n' >"$tmp/table.yaml"
  expect_error datagen.table "table.yaml:2:.*material 'stone'" -- "$vtla" datagen objtac --out "$tmp/dg" --objects "$tmp/table.yaml" --quiet
  mkdir -p "$tmp/dg_full" && touch "$tmp/dg_full/x"
  expect_error datagen.nonempty "dg_full: already exists and is not an empty folder" -- "$vtla" datagen objtac --out "$tmp/dg_full" --quiet
  # task files: list, and show's errors and pictures (skipped where there is no EGL)
  expect_ok task.list "^pick_place_gripper  kind pick_place  objects can,coffee_bottle" -- "$vtla" task list
  expect_ok task.kinds "^kind pick_place_soft: " -- "$vtla" task list
  expect_error task.show.object "no object 'teapot' \\(objects: can, coffee_bottle" -- "$vtla" task show --object teapot --out "$tmp/show"
  expect_error task.show.task "task 'nowhere'" -- "$vtla" task show --task nowhere --out "$tmp/show"
  if "$vtla" task show --size 32 --steps 5 --out "$tmp/show" >"$tmp/out" 2>"$tmp/err"; then
    for f in base wrist tactile; do
      if [ -s "$tmp/show/pick_place_gripper_can_$f.png" ]; then ok; else bad "task show: no $f picture"; fi
    done
  elif ! grep -q "EGL" "$tmp/err"; then
    bad "task show: $(cat "$tmp/err")"
  fi
fi

# IK round trip: FK of the IK solution reproduces the target translation.
q=$("$vtla" robot ik configs/robots/ur5.urdf --tip tool0 --pose 0.4,0.2,0.3,0,1,0,0 2>/dev/null)
fk=$("$vtla" robot fk configs/robots/ur5.urdf --tip tool0 --q "$q" 2>/dev/null | awk 'NR<=3 {printf "%s ", $4}')
if awk -v v="$fk" 'BEGIN { split(v, a, " "); exit !((a[1]-0.4)^2 + (a[2]-0.2)^2 + (a[3]-0.3)^2 < 1e-8) }'; then ok; else bad "ik/fk round trip: $fk"; fi

echo "$passes passed, $fails failed"
[ "$fails" = 0 ]
