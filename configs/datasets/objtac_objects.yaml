# The ObjTac object list (OmniVTLA paper, appendix table "List of items in our dataset ObjTac"):
# 56 objects in 10 material categories. The paper gives names and categories only; roughness and
# hardness are this project's labels for the synthetic set (what the object feels like to a
# fingertip pressing on its top). `vtla datagen objtac` builds each object from its row:
#   shape   box | cylinder (upright) | hcylinder (lying along x) | sphere | ellipsoid
#   size_mm full extents along x, y, z (cylinders: [diameter, diameter, height]; hcylinder:
#           [length, diameter, diameter]); the fingertip touches the top
# Physics follow the labels (docs/data.md, "Synthetic ObjTac"): friction from the material,
# contact stiffness from the hardness, surface bumps from the roughness.
name: objtac_objects
objects:
  # plastic (7)
  - {name: Plastic bulb,         material: plastic, roughness: smooth, hardness: rigid, shape: sphere,    size_mm: [60, 60, 60]}
  - {name: Beverage bottle 1,    material: plastic, roughness: smooth, hardness: rigid, shape: hcylinder, size_mm: [200, 65, 65]}
  - {name: Beverage bottle 2,    material: plastic, roughness: smooth, hardness: soft,  shape: hcylinder, size_mm: [220, 70, 70]}
  - {name: Remote control,       material: plastic, roughness: rough,  hardness: rigid, shape: box,       size_mm: [180, 50, 20]}
  - {name: Phone case,           material: plastic, roughness: smooth, hardness: soft,  shape: box,       size_mm: [150, 75, 10]}
  - {name: Plastic cup lid,      material: plastic, roughness: rough,  hardness: rigid, shape: cylinder,  size_mm: [90, 90, 10]}
  - {name: Plastic goblet,       material: plastic, roughness: smooth, hardness: rigid, shape: cylinder,  size_mm: [70, 70, 150]}
  # glass (3)
  - {name: Glass bottle,         material: glass,   roughness: smooth, hardness: rigid, shape: hcylinder, size_mm: [250, 70, 70]}
  - {name: Glass 1,              material: glass,   roughness: smooth, hardness: rigid, shape: cylinder,  size_mm: [75, 75, 100]}
  - {name: Glass 2,              material: glass,   roughness: smooth, hardness: rigid, shape: cylinder,  size_mm: [65, 65, 120]}
  # wood (1)
  - {name: Wooden board,         material: wood,    roughness: rough,  hardness: rigid, shape: box,       size_mm: [200, 150, 15]}
  # brick (6)
  - {name: Stone 1,              material: brick,   roughness: rough,  hardness: rigid, shape: box,       size_mm: [120, 90, 50]}
  - {name: Stone 2,              material: brick,   roughness: rough,  hardness: rigid, shape: ellipsoid, size_mm: [110, 80, 50]}
  - {name: Stone 3,              material: brick,   roughness: rough,  hardness: rigid, shape: box,       size_mm: [90, 90, 40]}
  - {name: Pebble 1,             material: brick,   roughness: smooth, hardness: rigid, shape: ellipsoid, size_mm: [70, 50, 30]}
  - {name: Pebble 2,             material: brick,   roughness: smooth, hardness: rigid, shape: ellipsoid, size_mm: [60, 45, 25]}
  - {name: Pebble 3,             material: brick,   roughness: smooth, hardness: rigid, shape: sphere,    size_mm: [50, 50, 50]}
  # metal (6)
  - {name: Vice,                 material: metal,   roughness: rough,  hardness: rigid, shape: box,       size_mm: [150, 80, 90]}
  - {name: Metal box,            material: metal,   roughness: smooth, hardness: rigid, shape: box,       size_mm: [120, 80, 40]}
  - {name: Thermos cup,          material: metal,   roughness: smooth, hardness: rigid, shape: hcylinder, size_mm: [220, 70, 70]}
  - {name: Laptop,               material: metal,   roughness: smooth, hardness: rigid, shape: box,       size_mm: [300, 210, 18]}
  - {name: Fountain pen,         material: metal,   roughness: smooth, hardness: rigid, shape: hcylinder, size_mm: [140, 14, 14]}
  - {name: Adapter,              material: metal,   roughness: rough,  hardness: rigid, shape: box,       size_mm: [60, 45, 30]}
  # fabric (15)
  - {name: Pure cotton fabric 1, material: fabric,  roughness: rough,  hardness: soft,  shape: box,       size_mm: [200, 200, 4]}
  - {name: Pure cotton fabric 2, material: fabric,  roughness: rough,  hardness: soft,  shape: box,       size_mm: [200, 200, 6]}
  - {name: Pure cotton fabric 3, material: fabric,  roughness: smooth, hardness: soft,  shape: box,       size_mm: [200, 200, 3]}
  - {name: Jeans,                material: fabric,  roughness: rough,  hardness: soft,  shape: box,       size_mm: [250, 200, 8]}
  - {name: Pillowcase,           material: fabric,  roughness: smooth, hardness: soft,  shape: box,       size_mm: [300, 200, 10]}
  - {name: Linen pants,          material: fabric,  roughness: rough,  hardness: soft,  shape: box,       size_mm: [250, 200, 8]}
  - {name: Nylon shirt,          material: fabric,  roughness: smooth, hardness: soft,  shape: box,       size_mm: [250, 200, 6]}
  - {name: Sweater,              material: fabric,  roughness: rough,  hardness: soft,  shape: box,       size_mm: [250, 200, 15]}
  - {name: Sponge 1,             material: fabric,  roughness: rough,  hardness: soft,  shape: box,       size_mm: [100, 70, 30]}
  - {name: Sponge 2,             material: fabric,  roughness: rough,  hardness: soft,  shape: box,       size_mm: [90, 60, 40]}
  - {name: Canvas peaked cap,    material: fabric,  roughness: rough,  hardness: soft,  shape: ellipsoid, size_mm: [200, 180, 90]}
  - {name: Plush toy 1,          material: fabric,  roughness: smooth, hardness: soft,  shape: ellipsoid, size_mm: [150, 120, 100]}
  - {name: Plush toy 2,          material: fabric,  roughness: smooth, hardness: soft,  shape: sphere,    size_mm: [120, 120, 120]}
  - {name: Plush toy 3,          material: fabric,  roughness: rough,  hardness: soft,  shape: ellipsoid, size_mm: [180, 130, 110]}
  - {name: Plush toy 4,          material: fabric,  roughness: rough,  hardness: soft,  shape: box,       size_mm: [140, 100, 80]}
  # leather (3)
  - {name: Leather bag 1,        material: leather, roughness: smooth, hardness: soft,  shape: box,       size_mm: [300, 120, 220]}
  - {name: Leather bag 2,        material: leather, roughness: rough,  hardness: soft,  shape: box,       size_mm: [280, 110, 200]}
  - {name: Leather bag 3,        material: leather, roughness: smooth, hardness: rigid, shape: box,       size_mm: [250, 100, 180]}
  # ceramic (5)
  - {name: Ceramic bowl,         material: ceramic, roughness: smooth, hardness: rigid, shape: ellipsoid, size_mm: [150, 150, 70]}
  - {name: Ceramic tile 1,       material: ceramic, roughness: smooth, hardness: rigid, shape: box,       size_mm: [150, 150, 8]}
  - {name: Ceramic tile 2,       material: ceramic, roughness: smooth, hardness: rigid, shape: box,       size_mm: [100, 100, 8]}
  - {name: Ceramic tile 3,       material: ceramic, roughness: rough,  hardness: rigid, shape: box,       size_mm: [150, 150, 10]}
  - {name: Ceramic tile 4,       material: ceramic, roughness: rough,  hardness: rigid, shape: box,       size_mm: [100, 100, 10]}
  # paper (6)
  - {name: Toilet paper,         material: paper,   roughness: rough,  hardness: soft,  shape: cylinder,  size_mm: [110, 110, 100]}
  - {name: Newspaper,            material: paper,   roughness: smooth, hardness: soft,  shape: box,       size_mm: [300, 200, 6]}
  - {name: Writing paper,        material: paper,   roughness: smooth, hardness: rigid, shape: box,       size_mm: [210, 297, 2]}
  - {name: Business card,        material: paper,   roughness: smooth, hardness: rigid, shape: box,       size_mm: [90, 54, 1]}
  - {name: Corrugated paper,     material: paper,   roughness: rough,  hardness: soft,  shape: box,       size_mm: [250, 200, 5]}
  - {name: Paper shopping bag,   material: paper,   roughness: rough,  hardness: soft,  shape: box,       size_mm: [260, 120, 300]}
  # others (4)
  - {name: Apple,                material: others,  roughness: smooth, hardness: rigid, shape: sphere,    size_mm: [80, 80, 80]}
  - {name: Frosted glass,        material: others,  roughness: rough,  hardness: rigid, shape: box,       size_mm: [150, 100, 6]}
  - {name: Mouse pad,            material: others,  roughness: rough,  hardness: soft,  shape: box,       size_mm: [250, 210, 4]}
  - {name: Notebook cover,       material: others,  roughness: smooth, hardness: soft,  shape: box,       size_mm: [210, 150, 5]}
