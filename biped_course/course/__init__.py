"""The course layer: what the notebooks show and check.

Holds the figures and animations of thesis 3.5 (:mod:`.plots`), the dashboard that
stands in for the thesis's GUI and the chapters' slider panels (:mod:`.widgets`), and
the ``check_...()`` functions of the exercises (:mod:`.exercises`, one module a
chapter), the labelled diagrams of the robot's coordinates (:mod:`.diagrams`, thesis
figs 2.3/2.4) and the block diagrams of the hybrid system and the closed loop
(:mod:`.blocks`, figs 2.2, 2.8, 3.1).

May import every layer below: :mod:`biped_course.errors`, :mod:`~biped_course.model`,
:mod:`~biped_course.control`, :mod:`~biped_course.sim` and :mod:`~biped_course.gait`.
"""
