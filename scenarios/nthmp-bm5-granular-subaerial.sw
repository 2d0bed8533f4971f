# NTHMP landslide benchmark 5 (Viroulet, Sauret & Kimmoun 2014, EPL 105:34004; IRPHE): dry
# glass beads released from behind a vertical gate above the water line of a 45 degree slope
# fall into the water and raise a wave, read by four gauges. Case 1: beads of 1.5 mm, water
# depth H = 14.8 cm, the mass's front face L = 11 cm high. (Case 2, 10 mm beads: H = 15 cm,
# L = 13.5 cm, record "nthmp_bm5_case2_d10mm__reef3d.txt"; change the two lets and the
# record's name.) Here in 2D along the flume's centre line; the gate is lifted at
# t = 0, not modelled: the laboratory's gate took time to open, and REEF3D's validation of
# this benchmark reports that a release at once leads the record by 0.12-0.2 s.
#
# The record (read from the data folder, SLIDEWAVE_DATA; tests/data/SOURCES.md says where it
# is published) starts its clock at the release: no time shift.
#
# The beads start dry, in air, so the granular law has no pore water above the water level
# (p' = p there) and the hydrostatic pore water below it. Not modelled: the water that fills
# the pores of the beads entering the water (their density stays the dry 1500 kg/m3, below
# the 1900 kg/m3 of a saturated mass), and the roughness of the laboratory's slope (beads
# glued on it): the walls are no-slip, with no friction of their own.
#
# The figures below were measured with each particle's own pressure in the beads' friction.
# With the neighbours' mean pressure (now; it keeps the pressure's acoustic noise out of the
# friction), the coarse test's WG1 at 1 cm reads a crest of 2.92 cm and a trough of
# -0.04 cm (before 2.53 / -0.32; record 1.73 / -1.32), Pearson 0.875: less friction, a higher
# crest. Since the water's density diffusion takes the water's own sound speed, 2.90 /
# -0.06 cm, Pearson 0.872.
#
# Measured at 4 mm (f64, 15 minutes alone on two cores, since the water's density diffusion
# takes its own sound speed; over each gauge's first wave, from 0.3 s before the record
# first departs from still water by 5% of its range to its first up-crossing after the
# first trough, or to the run's end at 2 s for WG4; crest / trough in cm, the record's in
# brackets):
#   WG1 3.15 / -0.93 (1.73 / -1.32), Pearson 0.92;  WG2 2.66 / -1.24 (1.42 / -1.20), 0.95;
#   WG3 2.28 / -1.25 (1.23 / -1.04), 0.95;          WG4 2.07 / -0.79 (1.14 / -0.85), 0.93;
# the simulated wave leads by 0.04-0.06 s. The crests are 82-87% too high (before that
# change 70-75%: WG1 2.99 / -0.96): the benchmark's targets (crest and trough within 20%)
# are not met. The crest falls with the friction angle:
# at 1 cm, 20.9 / 24 / 30 deg give WG1 crests of 2.33 / 2.16 / 1.70 cm (the record 1.73),
# each with the trough a third to a half of the record's (at 1 cm the water fills to 0.15 m,
# and the figures are taken against that level). 30 deg is not a measured value for these
# beads; the laboratory's rough slope holds the mass back more than bead-on-bead friction
# does, and this scenario models no basal friction of its own. The beads' deposit reaches
# x = 0.659 m at 2 s at 4 mm (the slope's toe is at 0.448 m). The rate dependence of mu(I)
# adds little: with `grain_diameter 1.5 mm grain_density 2500 kg/m3` in the beads' material the
# coarse test's WG1 reads 2.77 / +0.06 cm (2.92 / -0.04 cm without).
scenario "nthmp-bm5-granular-subaerial"
dimension 2
spacing 4 mm                    # the front face 27 spacings, about 380 bead particles; 4 mm
                                # fills the water to 0.148 m exactly (the lattice)
duration 2.0 s                  # WG4's first trough comes at 1.90 s in the record (back to
                                # still water at 2.11 s); the end wall's reflection reaches
                                # WG4 after 2 s

let depth  = 0.148 m            # H
let face   = 0.11 m             # L, the gate's height above the water line
let x_gate = 0.30 m             # the gate stands where the slope meets the water line

domain (0, 0) (2.2 m, 0.6 m) walls left right bottom
# The 45 degree slope from the left wall down to its toe at x = x_gate + depth.
bathymetry polyline (-0.1 m, x_gate + depth + 0.1 m) (x_gate + depth, 0) (2.3 m, 0)
water level depth

material water { newtonian density 1000 kg/m3 viscosity 1.0e-3 Pa.s }
# Dry bulk density: glass 2500 kg/m3 at a solid fraction of 0.6. Friction: the static friction
# of glass beads in the mu(I) rheology (Jop, Forterre & Pouliquen 2006), as in benchmark 4.
material beads { granular density 1500 kg/m3 friction_angle 20.9 deg }

# The right-isosceles triangle between the slope, the gate and the top z = H + L.
slide beads triangle (x_gate - face, depth + face) (x_gate, depth + face) (x_gate, depth)

gauge surface at x = 0.75 m     # WG1, 0.45 m from the gate
gauge surface at x = 1.05 m     # WG2
gauge surface at x = 1.35 m     # WG3
gauge surface at x = 1.65 m     # WG4
profile surface of beads from x = 0.05 m to 1.0 m points 96 at t = 0.5 s, 1 s, 2 s

# The gauges read the surface height; the record is the elevation above still water.
reference gauges from "nthmp_bm5_case1_d1.5mm__reef3d.txt" time column 1
    from 0 s until 2.0 s columns 2, 3, 4, 5 scaled by 1 cm shifted by depth
output gauges every 0.01 s
output vtk every 0.05 s
