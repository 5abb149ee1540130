base: paxini_gripper.yaml
name: derived
