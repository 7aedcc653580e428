"""The geometrically exact rod of the blade reference.

A shear-rigid rod with a torsion angle, in the blade frame turning at a held rotor speed:
the section description (:mod:`.sections`), the strains and element kernels
(:mod:`.kernels`), the assembled rod, its steady state and linear modes (:mod:`.model`),
its time integration (:mod:`.integrate`) and its release and timing (:mod:`.release`).
"""
