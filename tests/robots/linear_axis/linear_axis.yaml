# The tests' third robot: one carriage on a rail, driven by one linear motor. Not a product: it
# proves that a robot is a module (its folder and one registration line per floor).
format: nacelle-robot
version: 1
robot: linear-axis

axis:
  mass:      {value: 2.0,  unit: kg,    source: assumed}   # the controller's model
  friction:  {value: 4.0,  unit: N*s/m, source: assumed}   # viscous
  stroke:    {value: [-0.2, 0.2], unit: m, source: assumed}
  max_force: {value: 60,   unit: N,     source: assumed}
  max_speed: {value: 0.5,  unit: m/s,   source: assumed}

control:
  rate:              {value: 1000, unit: Hz, source: assumed}
  natural_frequency: {value: 15,   unit: Hz, source: assumed}
  damping_ratio:     {value: 1.0,  unit: "1", source: assumed}

simulation:
  # The plant's truth, a little off the model: the error channel shows the difference.
  mass:     {value: 2.2, unit: kg,    source: assumed}
  friction: {value: 5.0, unit: N*s/m, source: assumed}
