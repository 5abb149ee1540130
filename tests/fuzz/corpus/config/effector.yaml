base: base.yaml
end_effector:
  type: end_effector.parallel_gripper
  ik_restarts: 3

--8<--
end_effector: {urdf: robots/x.urdf, state: joint, workspace_min: [0, 0, 0], workspace_max: [1, 1, 1]}
