# 3D dam break: a 0.4 x 0.4 x 0.8 m column in a 1.6 x 0.4 x 1.0 m open tank.
scenario "dam-break-3d"
dimension 3
spacing 0.04 m                 # coarse, so it runs in about a minute; try 0.02 m
duration 0.6 s

domain (0, 0, 0) (1.6, 0.4, 1.0) walls left right front back bottom

material water { newtonian density 1000 kg/m3 viscosity 1.0e-3 Pa.s }
region water box (0, 0, 0) (0.4, 0.4, 0.8)

gauge surface at (1.0 m, 0.2 m)        # (x, y): the surface height above this point
gauge pressure at (1.59, 0.2, 0.1)     # on the far wall
output vtk every 0.02 s
