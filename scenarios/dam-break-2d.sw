# 2D dam break: Martin & Moyce's (1952) column, twice as high as wide, released at t = 0.
# This is also the standard benchmark geometry other SPH codes report (front at about
# 1.41 m at t = 0.2 s in other SPH codes).
scenario "dam-break-2d"
dimension 2
precision f64                  # f32 runs too; `slidewave run --precision f32` overrides
spacing 0.02 m                 # particle spacing: 50 particles across the column
duration 1.0 s
gravity 9.81 m/s2              # acts along -z (the last axis)

let width  = 1.0 m             # column width a
let height = 2 * width         # column height 2a

# The tank: 4 m long, 3 m high, open at the top. Walls are solid outside the domain.
domain (0, 0) (4 m, 3 m) walls left right bottom

material water { newtonian density 1000 kg/m3 viscosity 1.0e-3 Pa.s }
region water box (0, 0) (width, height)

gauge surface at x = 0.5 m            # water level in the column
gauge surface at x = 2.0 m            # the surge passing mid-tank
gauge pressure at (3.99 m, 0.2 m)     # on the far wall, 0.2 m up
gauge front                           # the surge front: the largest x of the water

# Martin & Moyce's (1952) front, their Fig. 3 as digitised in PySPH's examples: column 3 is
# T = t sqrt(2 g / a), column 4 is Z = z / a. Compared up to T = 2.5 (the front at 3 m): later
# the far wall of this 4 m tank is near. `study convergence` and `plot` use it when the file
# is beside this one or in the folder SLIDEWAVE_DATA names; without it they say so.
reference gauges from "martin_moyce_1952_surge_front__pysph.csv"
    time column 3 scaled by sqrt(width / (2 * 9.81 m/s2)) until 2.5 * sqrt(width / (2 * 9.81 m/s2))
    columns skip, skip, skip, 4 scaled by width
profile surface from x = 0 m to 4 m points 81 at t = 0.2 s, 0.5 s, 1.0 s
output vtk every 0.02 s
output gauges every 0.005 s
