"""The model layer: from link parameters to compiled equations of motion.

Holds the kinematics (DH relative and shape coordinates, 2.3), the Lagrange
derivation of the swing phase (2.2, 2.4), the impact model (2.5), the code generation
and its disk cache (3.2), the numeric models, the parameter presets, and an
independent ``sympy.physics.mechanics`` derivation to check against.

May import: :mod:`biped_course.errors` only.  Nothing here knows about controllers,
simulators or walkers.
"""
