# pick_place_soft (docs/tasks.md, "pick_place_soft"): the UR5 + parallel gripper with a Paxini-style
# pad on each finger picks a soft object from a seeded grid on the table and puts it on the plate.
# Both objects are unseen (held out of demonstrations). Each is a MuJoCo 2.2 composite soft body
# (shape soft_box: <composite type="box">, a shell of particles on radial springs around a free
# centre body, with a skin): size is the full extent [m], soft.count the particles per axis (MuJoCo
# uses one spacing, so size[i] / (count[i] - 1) must agree), soft.stiffness each particle's radial
# spring [N/m]; mass [kg], friction and stiffness are drawn uniformly per episode from the ranges.
task: pick_place_soft
kind: pick_place_soft    # pick_place | pick_place_soft | pick_place_hand | peg_insertion (`vtla task list`)
tactile_group: gripper   # the episode file's tactile group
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
image: {width: 64, height: 64}
grid: {x: [0.40, 0.50], y: [-0.20, -0.08], nx: 3, ny: 3, yaw_jitter: 0.3}
plate: {xy: [0.45, 0.20], radius: 0.085}
gains: {arm_kp: 2500, wrist_kp: 600, finger_kp: 800}
objects:
  # A kitchen sponge: an 80 x 60 x 40 mm block, light and squashy (54 particles).
  - name: sponge
    label: sponge
    shape: soft_box
    size: [0.080, 0.060, 0.040]
    mass: [0.04, 0.12]
    friction: [0.5, 1.0]
    rgba: [0.95, 0.8, 0.2, 1]
    unseen: true
    soft: {count: [5, 4, 3], particle_radius: 0.007, stiffness: [40, 120], damping: 0.3}
  # A folded hand towel: a flat 100 x 60 x 20 mm pad of fabric layers, heavier and softer (48 particles).
  - name: towel
    label: towel
    shape: soft_box
    size: [0.100, 0.060, 0.020]
    mass: [0.08, 0.20]
    friction: [0.4, 0.9]
    rgba: [0.3, 0.55, 0.85, 1]
    unseen: true
    soft: {count: [6, 4, 2], particle_radius: 0.007, stiffness: [20, 60], damping: 0.3}
