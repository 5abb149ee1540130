# peg_insertion (docs/tasks.md, "peg_insertion"): the UR5 + parallel gripper with a Paxini-style pad
# on each finger picks one peg standing on the table (seeded grid cell and yaw) and inserts it
# into the fixed hole block. The hole is built for the episode's peg from wall boxes, its sides
# `clearance_mm` from the peg's sides. Sizes are full extents in metres: square [side, side,
# length], triangle (equilateral prism) [side, side, length], round [diameter, diameter, length].
# Mass [kg] and friction are drawn uniformly per episode from the ranges.
task: peg_insertion
kind: peg_insertion      # pick_place | pick_place_soft | pick_place_hand | peg_insertion (`vtla task list`)
tactile_group: gripper
robot: ../robots/ur5_gripper.urdf
tactile_layout: ../sensors/paxini_gripper.yaml
end_effector:
  type: end_effector.parallel_gripper
  urdf: ../robots/ur5_gripper.urdf
  state: eef
  relative_to: chunk_start
  workspace_min: [0.1, -0.5, 0.02]
  workspace_max: [0.8, 0.5, 0.6]
control_hz: 30
substeps: 20             # physics at 600 Hz
max_steps: 1500
demos_per_object: 54     # the paper's 54 demonstrations per peg
image: {width: 64, height: 64}
grid: {x: [0.40, 0.50], y: [-0.20, -0.08], nx: 3, ny: 3, yaw_jitter: 3.14159}
gains: {arm_kp: 2500, wrist_kp: 600, finger_kp: 2000}  # stiffer fingers: a 15 mm peg leaves little travel to squeeze
hole: {xy: [0.45, 0.15], yaw: 0.0, height: 0.04, wall: 0.012, segments: 32}
insertion: {depth: 0.02}               # success: the peg's bottom 20 mm below the hole's top
wrist_occlusion: {height: 0.10, radius: 0.08}  # the wrist image is blanked this close to the hole
peg_contact: {solref: [0.004, 1.0], solimp: [0.95, 0.99, 0.0005], margin: 0.0, torsional: 0.02}
objects:
  - {name: square_peg,   label: square peg,   shape: square,   size: [0.015, 0.015, 0.07], clearance_mm: 0.9, mass: [0.05, 0.20], friction: [0.35, 1.0], rgba: [0.85, 0.55, 0.15, 1]}
  - {name: triangle_peg, label: triangle peg, shape: triangle, size: [0.018, 0.018, 0.07], clearance_mm: 1.8, mass: [0.05, 0.20], friction: [0.35, 1.0], rgba: [0.2, 0.7, 0.35, 1]}
  - {name: round_peg,    label: round peg,    shape: round,    size: [0.015, 0.015, 0.07], clearance_mm: 1.2, mass: [0.05, 0.20], friction: [0.35, 1.0], rgba: [0.8, 0.2, 0.25, 1], unseen: true}
