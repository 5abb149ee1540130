# VA (DP): Diffusion Policy from vision and proprioception only.
base: [../scales/tiny.yaml, families/dp_gripper.yaml]
name: dp
description: Diffusion Policy baseline (vision + state), UR5 with a two-finger gripper
