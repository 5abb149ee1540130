# VLA (pi0): no tactile input — cameras and prompt only (paper row "VLA (pi0)").
base: [../scales/tiny.yaml, families/pi0_gripper.yaml]
name: vla_pi0
description: pi0 baseline, no touch; UR5 with a two-finger gripper
