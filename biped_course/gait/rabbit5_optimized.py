"""rabbit5_v050, rabbit5_v075, rabbit5_v100: RABBIT on optimized HZD gaits.

Each is the result of ``gait.optimize("rabbit5_hzd", speed=v)`` (SLSQP on the hybrid
zero dynamics; cost: the integral of |u|^2 dt per metre; constraints in
:data:`~biped_course.gait.optimizer.DEFAULTS`: friction coefficient 0.6, |u| <= 150 N m,
2 cm swing-foot clearance mid-step, normal force >= 0.1 m g, lift-off) at v = 0.5, 0.75
and 1.0 m/s, stored as data so that the dashboard and the command line offer them
without optimizing: the invariant Bezier constraints and the post-impact state of the
periodic orbit.  ``tests/test_hzd.py`` re-runs the optimization and checks it
reproduces them.
"""
from ..control.outputs import OutputFamily
from .registry import WalkerSpec, register

#: what the three gaits share: the outputs' form (rabbit5's Bezier constraints)
FORM = {"kind": "bezier", "H0": [[1.0, 0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0, 1.0], [0.0, 0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 0.0, 1.0]],
        "c": [0.5, 1.0, 0.0, 0.0, 1.0], "theta0": 0.0,
        "names": ["stance knee q1", "swing thigh angle q3 + q5", "swing knee q4", "torso q5"]}

#: what gait.optimize returned for each speed: the coefficients, the phase range, the
#: orbit's post-impact state, its cost [N^2 m s], peak torque [N m] and delta_zero^2
OPTIMIZED = {
    "rabbit5_v050": {
        "speed": 0.5, "cost": 154.6379156908426, "peak_torque": 21.70314318118376,
        "delta_zero_sq": 0.8413624001434385,
        "theta_start": 2.9459086981572162, "theta_end": 3.33727660902237,
        "alpha": [
            [0.0, 0.06588197565929756, 0.08770438198010058, 0.14859349064914557, -0.218504464548528, 0.0],
            [3.33727660902237, 3.2766536009929093, 3.0815860242865694, 2.8008402402714054, 2.92014454974408, 2.9459086981572162],
            [0.0, 0.2681887627566934, 0.8736814776763726, 0.7498293039114008, 0.12142396439573638, 0.0],
            [0.13569432923306948, 0.12858490974992068, 0.1213214212846731, 0.10695893867573611, 0.15782460659272843, 0.13569432923306948],
        ],
        "q0": [0.0, 2.8102143689241466, 3.2015822797893003, 0.0, 0.13569432923306948],
        "dq0": [0.7176317290011422, 0.5712344336675036, -0.5829067615115756, 2.9212962056732454, -0.07744068001649973],
    },
    "rabbit5_v075": {
        "speed": 0.75, "cost": 374.11672732042746, "peak_torque": 26.955826174208514,
        "delta_zero_sq": 0.7686714003347846,
        "theta_start": 2.8982489339546165, "theta_end": 3.3849363732249698,
        "alpha": [
            [0.0, 0.14937858655372985, 0.2308879626973026, 0.11589598425491185, -0.2741318877879263, 0.0],
            [3.3849363732249698, 3.2864169258918183, 3.1535117551768344, 2.720496789491104, 2.892998350724464, 2.8982489339546165],
            [0.0, 0.37350404301051854, 0.7781924798251784, 0.8365512724789649, 0.09895798438076119, 0.0],
            [0.28975351964046003, 0.2865376853719135, 0.24730010739293568, 0.3299552037699248, 0.32658535725174725, 0.28975351964046003],
        ],
        "q0": [0.0, 2.6084954143141563, 3.0951828535845096, 0.0, 0.28975351964046003],
        "dq0": [1.7146586860251951, 0.29688312588246274, -1.0939531007814898, 4.287307614757469, -0.03691331059286376],
    },
    "rabbit5_v100": {
        "speed": 1.0, "cost": 798.678384362581, "peak_torque": 30.81459189016201,
        "delta_zero_sq": 0.7089236871484443,
        "theta_start": 2.857740405258568, "theta_end": 3.425444901921018,
        "alpha": [
            [0.0, 0.2427173828016247, 0.5494769008430007, -0.09380795599305304, -0.2530028024630261, 0.0],
            [3.425444901921018, 3.3300029535090943, 3.227266350795488, 2.6343564831327138, 2.874884199888004, 2.857740405258568],
            [0.0, 0.38935392867425483, 0.6602915454816185, 0.9494908046737417, 0.06306695625247918, 0.0],
            [0.516858748579987, 0.5168321058010129, 0.4728298553775138, 0.6354710692880373, 0.5756008339228661, 0.516858748579987],
        ],
        "q0": [0.0, 2.3408816566785813, 2.908586153341031, 0.0, 0.516858748579987],
        "dq0": [2.938292939085073, -0.09431825063374262, -1.1550805120994565, 4.713448564018293, -0.0003225326856841512],
    },
}


def outputs_data(name):
    """The outputs of an optimized gait as gait data (:meth:`OutputFamily.load`).

    Parameters
    ----------
    name : str
        One of :data:`OPTIMIZED`.

    Returns
    -------
    dict
    """
    d = OPTIMIZED[name]
    return {**FORM, "alpha": d["alpha"], "theta_start": d["theta_start"],
            "theta_end": d["theta_end"]}


def _spec(name, d):
    return WalkerSpec(
        name=name, dof=5, convention="physical", params="rabbit",
        how=(f"gait.optimize('rabbit5_hzd', speed={d['speed']}): HZD gait at "
             f"{d['speed']} m/s, cost {d['cost']:.1f} N^2 m s, peak torque "
             f"{d['peak_torque']:.1f} N m, delta_zero^2 {d['delta_zero_sq']:.3f}"),
        outputs=lambda: OutputFamily.load(outputs_data(name), 5), q0=d["q0"], dq0=d["dq0"],
        zmax=[0.1, 1.0] * 4, vmax=[20.0] * 4, gui_coords="relative")


SPECS = [register(_spec(name, d)) for name, d in OPTIMIZED.items()]
