name: ceramic mug
material: ceramic
roughness: smooth
hardness: rigid
description: a white ceramic mug with a handle
