"""Figures of the course, one module per topic; every figure function is importable from here.

Plotting boilerplate lives here, not in notebook cells: :mod:`.robot` draws the robot,
:mod:`.signals` a walk over time, :mod:`.stability` the linear and return-map pictures,
:mod:`.forces` the contact forces, :mod:`.hzd` the virtual constraints and zero dynamics.
"""
from .robot import stick_figure, strobe, animate, save_walk
from .signals import walk_signals, swing_foot_height, swing_leg, torque_profiles, damping_sweep
from .stability import (
    pole_map, rk4_stability, phase_plane, phase_portrait, state_cut, poincare_map,
    cobweb, eigenvalues, basin_map, rimless_wheel)
from .forces import ground_reaction, clearance, friction_cone, feasibility_overview
from .hzd import bezier_basis, bezier, restricted_map, zero_dynamics_orbits, jacobian_spectra

__all__ = [
    "stick_figure", "strobe", "animate", "save_walk", "walk_signals",
    "swing_foot_height", "swing_leg", "torque_profiles", "damping_sweep", "pole_map",
    "rk4_stability", "phase_plane", "phase_portrait", "state_cut", "poincare_map",
    "cobweb", "eigenvalues", "basin_map", "rimless_wheel", "ground_reaction",
    "clearance", "friction_cone", "feasibility_overview", "bezier_basis", "bezier",
    "restricted_map", "zero_dynamics_orbits", "jacobian_spectra"]
