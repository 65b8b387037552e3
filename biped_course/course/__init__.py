"""The course layer: what the notebooks show and check.

Holds the figures and animations of thesis 3.5 (:mod:`.plots`), the dashboard that
stands in for the thesis's GUI and the chapters' slider panels (:mod:`.widgets`), and
the ``check_...()`` functions of the exercises (:mod:`.exercises`).

May import every layer below: :mod:`biped_course.errors`, :mod:`~biped_course.model`,
:mod:`~biped_course.control`, :mod:`~biped_course.sim` and :mod:`~biped_course.gait`.
"""
