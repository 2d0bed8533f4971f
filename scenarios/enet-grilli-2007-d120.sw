# Enet & Grilli (2007), NTHMP landslide benchmark BM2: a rigid slide of length b = 0.395 m,
# width w = 0.680 m and thickness T = 0.082 m on a 15 degree slope, initial submergence
# d = 120 mm. Record: enet_grilli_2007_d120mm__nhwave.dat, read from the data folder
# (SLIDEWAVE_DATA; tests/data/SOURCES.md says where it is published).
#
# The slide's shape is the benchmark's quasi-Gaussian mound (the "semi-elliptical" slide of
# the papers): thickness T / (1 - eps) [sech(k_b x) sech(k_w y) - eps] normal to the bed,
# eps = 0.717, k_b = 2 acosh(1 / eps) / b, k_w = 2 acosh(1 / eps) / w; its volume is 7.73 l,
# two thirds of a half ellipsoid with the same b, w and T.
#
# Half of the tank: y >= 0, the slide's centre plane y = 0 is a wall (symmetry). The bed is
# NHWAVE's plane slope (shoreline at x = 0.1 m, water level z = 0). The tank is cut at
# x = 3.3 m (0.86 m deep; the slide's front reaches about 3.0 m at 2 s in the d189 case) and
# y = 1.0 m to keep the run affordable: waves reflected at y = 1 m reach the off-centre gauges
# about 0.25 s after the first wave, so the end of their 2 s records is not the open tank's.
# The slide's top (the middle of its upper surface) lies d below the water at
# x0 = 0.1 + (d + T / cos 15) / tan 15 m, the benchmark's convention; the middle of its base
# is T sin 15 upslope of that, on the bed.
#
# Gauges: the lab's, in the benchmark's polar coordinates from the shoreline (r, phi) =
# (1.510 m, 13.4 deg), (1.929 m, 0), (1.992 m, 14.5 deg) plus gauge 1 above the slide's middle,
# shifted by the shoreline's x = 0.1 m (record columns 3, 4, 5 and 2; NHWAVE's stat.txt
# lists the second one at x = 1.929 m without the shift). The two on the centre line sit
# 0.045 m (1.5 spacings) off the symmetry wall: the surface right at a wall sinks by a few
# millimetres in still water (measured when the case was set up), while across a symmetry plane the
# elevation is flat to second order, so 0.045 m off it reads the centre line's wave.
#
# The slide moves by the measured law s(t) = s0 ln cosh(t / t0), u_t = 1.70 m/s,
# a0 = 1.12 m/s2 (Watts 1998; Grilli & Watts 2005). For the free run replace the motion line with
#   slides along bathymetry
# (tests/tests/suite/enet_grilli.rs runs both). The laboratory's slide ran on low-friction
# wheels, 4 mm above the slope; the free run models neither the gap nor the wheels' friction.
# `slides along bathymetry friction MU` adds a Coulomb friction on the slide's weight less
# its buoyancy; no coefficient for the wheels comes with the benchmark, and 0.042 is only
# what would bring the ideal flow's start (1.33 m/s2 at d = 120 mm) to the law's a0.
scenario "enet-grilli-2007-d120"
dimension 3
spacing 0.03 m           # coarse: the slide is 2.7 spacings thick (2 at 0.04 m, which runs too)
duration 2.0 s

let theta = 15 deg
let d     = 0.120 m
let T     = 0.082 m
let x0    = 0.1 m + (d + T / cos(theta)) / tan(theta)
let xb    = x0 - T * sin(theta)

domain (0, 0, -0.9) (3.3 m, 1.0 m, 0.1 m) walls front back right
bathymetry from "enet-grilli-2007-bed.xyz"
water level 0 m

material water { newtonian density 1000 kg/m3 viscosity 1.0e-3 Pa.s }
# Specific density 2.4 is the value quoted for the BM2 slide; it is not in the laboratory
# records and only matters for the free run.
material slide { rigid density 2400 kg/m3 }

slide slide sech_mound (xb, 0, -(xb - 0.1 m) * tan(theta)) size (0.395 m, 0.680 m, T) cutoff 0.717 pitch theta {
    moves along (cos(theta), 0, -sin(theta)) by law a0 1.12 m/s2 terminal 1.70 m/s
}

track slide
gauge surface at (x0, 0.045 m)            # gauge 1, over the slide (column 2)
gauge surface at (1.569 m, 0.350 m)       # gauge 2 (column 3)
gauge surface at (2.029 m, 0.045 m)       # gauge 3, centre line (column 4)
gauge surface at (2.029 m, 0.499 m)       # gauge 4 (column 5)

# The laboratory record (published with NHWAVE's benchmark examples): time in column 1, the
# gauges in millimetres in columns 2 to 5; valid to 2 s (later the columns change meaning).
reference gauges from "enet_grilli_2007_d120mm__nhwave.dat" time column 1 until 2.0 s
    columns 2, 3, 4, 5 scaled by 1 mm
output gauges every 0.01 s
output vtk every 0.1 s
