# VLA (pi0) on the four-finger hand (paper table "dexterous hand").
base: [../scales/tiny.yaml, families/pi0_hand.yaml]
name: vla_pi0_hand
description: pi0 baseline, no touch; UR5 with the 16-joint four-finger hand
