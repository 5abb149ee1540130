# OmniVTLA (paper: "OmniVTLA"): pi0-style VLA whose tactile path is a dual encoder,
# [SigLIP pretrained ViT, semantically aligned tactile ViT (SA-ViT)], driving a parallel gripper
# with 10-D actions (3 relative position + 6D relative rotation + gripper width).
# The encoder, fusion and action-head blocks join this file with the neural plugins; today it
# composes the end-effector, which `vtla inspect` shows.
base: ../scales/tiny.yaml
name: omnivtla
description: dual tactile encoder (SigLIP + SA-ViT) VTLA on a UR5 with a two-finger tactile gripper
policy:
  end_effector:
    type: end_effector.parallel_gripper
    urdf: ../robots/ur5_gripper.urdf
    state: eef
