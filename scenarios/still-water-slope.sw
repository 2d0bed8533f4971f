# Still water over a sloping bed: nothing should move. A check of the bathymetry walls and
# the hydrostatic start (the largest speed must stay below 1% of sqrt(g depth)).
scenario "still-water-slope"
dimension 2
spacing 0.02 m
duration 3 s

let depth = 0.5 m
let slope = 20 deg

# A beach rising from x = 1 m at the angle `slope`; the bed polyline is solid below.
domain (0, 0) (2.5 m, 1.0 m) walls left right     # the bed closes the bottom
bathymetry polyline (0, 0) (1.0, 0) (2.5, 1.5 * tan(slope))
water level depth

gauge surface at x = 0.5 m
gauge pressure at (0.5 m, 0.1 m)
output vtk every 0.1 s
