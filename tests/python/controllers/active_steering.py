"""Active wheelset steering as a pythonfmu Co-Simulation FMU (examples/cosim/rail_active_steering.py).

Build: pythonfmu build -f active_steering.py -d OUTDIR   (gives OUTDIR/ActiveSteering.fmu)

For each wheelset i (1, 2 in the front bogie, 3, 4 in the rear; leading first) the yaw torque
against its bogie is

    T_i = k_psi * kappa_i * a_i + k_fb * (kappa_i * a_i - e_i),   kappa_i = a_lat_i / speed**2

with e_i the wheelset's yaw against its bogie (the primary yaw spring's deflection), a_i = +a, -a
the wheelset's offset from the bogie centre, and kappa_i the track curvature under it, measured
from the uncompensated lateral acceleration (track without cant, constant speed). The first
term cancels the primary yaw springs' resistance to the radial position e_i = kappa_i a_i; the
second is a stiffness about that position. A static law: outputs are computed when read (direct
feedthrough), like skyhook.py.
"""

from pythonfmu import Fmi2Causality, Fmi2Initial, Fmi2Slave, Fmi2Variability, Real


class ActiveSteering(Fmi2Slave):
    author = "guideway"
    description = "Active wheelset steering: yaw torque to the radial position from the measured curvature"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.k_psi = 6.28e7   # N m/rad: the coach's primary yaw stiffness per wheelset
        self.k_fb = 2.0e7     # N m/rad
        self.speed = 30.0     # m/s
        self.a = 1.28         # m
        for name, desc in (("k_psi", "primary yaw stiffness compensated (N m/rad)"),
                           ("k_fb", "feedback stiffness about the radial position (N m/rad)"),
                           ("speed", "forward speed (m/s)"),
                           ("a", "wheelset semi-spacing in the bogie (m)")):
            self.register_variable(Real(name, causality=Fmi2Causality.parameter,
                                        variability=Fmi2Variability.tunable, description=desc))
        for i in range(1, 5):
            setattr(self, f"a_lat{i}", 0.0)
            setattr(self, f"e{i}", 0.0)
            self.register_variable(Real(f"a_lat{i}", causality=Fmi2Causality.input, start=0.0,
                                        description=f"uncompensated lateral acceleration at wheelset {i} (m/s2)"))
            self.register_variable(Real(f"e{i}", causality=Fmi2Causality.input, start=0.0,
                                        description=f"yaw of wheelset {i} against its bogie (rad)"))
            self.register_variable(Real(f"t_steer{i}", causality=Fmi2Causality.output,
                                        initial=Fmi2Initial.exact, start=0.0,
                                        getter=(lambda i=i: self.torque(i)),
                                        description=f"steering torque on wheelset {i} (N m)"))

    def torque(self, i):
        offset = self.a if i in (1, 3) else -self.a
        radial = getattr(self, f"a_lat{i}") / self.speed ** 2 * offset
        return self.k_psi * radial + self.k_fb * (radial - getattr(self, f"e{i}"))

    def do_step(self, current_time, step_size):
        return True
