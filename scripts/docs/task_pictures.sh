#!/usr/bin/env bash
# Regenerates docs/images/tasks/: each benchmark task's base and wrist cameras and its tactile
# image, at the start of a seeded episode and mid-task (N scripted-expert steps), via `vtla task show`.
# Usage: scripts/docs/task_pictures.sh [path/to/vtla]   (default: build/bin/vtla)
set -euo pipefail
cd "$(dirname "$0")/../.."
vtla=${1:-build/bin/vtla}
out=docs/images/tasks
mkdir -p "$out"
export EGL_PLATFORM=${EGL_PLATFORM:-surfaceless}
# task object mid-task-steps
while read -r task object steps; do
  "$vtla" task show --task "$task" --object "$object" --seed 0 --cell 4 --size 192 --out "$out/start" >/dev/null
  "$vtla" task show --task "$task" --object "$object" --seed 0 --cell 4 --size 192 --steps "$steps" --out "$out/mid" >/dev/null
  echo "$task: $object, start and after $steps steps"
done <<'LIST'
pick_place_gripper can 120
pick_place_soft sponge 140
pick_place_hand coffee_bottle 190
peg_insertion square_peg 200
LIST
