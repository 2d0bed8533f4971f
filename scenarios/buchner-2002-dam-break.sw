# Buchner (2002): a 2D dam break against a wall with pressure sensors, the impact case of
# Adami, Hu & Adams (2012) and of many SPH codes' validations. A water column H = 0.6 m high
# and 2H wide stands at the left wall of a tank 5.366 H long; it collapses at t = 0 and hits
# the right wall, where sensor P1 records the pressure. Records: T* = t sqrt(g/H),
# P* = p / (rho g H); at P1 the first peak is 0.69 rho g H at T* = 2.7, then a plateau of
# about 0.54 until the overturning wave falls back at T* = 5.8.
# Where P1 is: TrixiParticles places it from Buchner's drawing with its top edge 0.16 m
# above the floor; Adami et al. (2012) and PySPH at 0.2 H = 0.12 m. Both are gauged here.
scenario "buchner-2002-dam-break"
dimension 2
spacing 0.02 m                  # H / 30; the validation figures are at 0.01 m
duration 1.8 s                  # T* = 7.3

let H = 0.6 m
let tank = 5.366 * H

domain (0, 0) (tank, 2.0 m) walls left right bottom
material water { newtonian density 1000 kg/m3 viscosity 1.0e-3 Pa.s }
region water box (0, 0) (2 * H, H)

# The Riemann scheme, with the wall's Riemann problem along the wall normal, stops the surge
# at the wall without ringing: the pressure noise after impact (its standard deviation about
# the running mean) is 0.035 rho g H at 0.01 m, against 0.086 with the classic scheme.
set scheme riemann

gauge pressure at (tank, 0.16 m)      # P1 (TrixiParticles' position)
gauge pressure at (tank, 0.2 * H)     # P1 (Adami et al. 2012, PySPH)
gauge pressure at (tank, 0.584 m)     # P2
gauge surface at x = tank - 0.01 m    # run-up at the wall
output gauges every 0.5 ms
output vtk every 0.05 s
