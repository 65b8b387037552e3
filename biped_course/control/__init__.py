"""The control layer: outputs, input-output linearization and LQR (thesis 2.6-2.8).

Holds the Lie-derivative engine and the linear replacement (:mod:`.lie`), the output
families behind one interface (:mod:`.outputs`: the thesis's constant references and
Bezier virtual constraints), the LQR (:mod:`.lqr`), the IO-linearizing controller
with saturation (:mod:`.controller`, fig. 3.1) and the one-call design (:mod:`.design`).

May import: :mod:`biped_course.errors` and :mod:`biped_course.model`.
"""
