"""A control loop: measured CoM state in, CoP and leg stiffness out.

Each cycle hands the stabilizer the measured CoM position and velocity and
sends its CoP [m] and stiffness lambda [s^-2] (and, with a mass, the contact
force [N]) to the robot; here the robot is the pendulum itself::

    python examples/control_loop.py
"""

import numpy as np

import vhip

g = 9.81
foot = vhip.Contact.from_rpy([0.3, -0.1, 0.0], rpy=[-0.2, -0.2, 0.5], half_sizes=(0.12, 0.06))
stabilizer = vhip.Stabilizer3D(
    foot, target_height=0.8, lambda_min=0.1 * g, lambda_max=2 * g, friction=0.7, mass=38.0
)

com, comd = np.array([0.0, 0.0, 0.8]), np.array([0.9, -0.3, 0.2])  # measured state [m], [m/s]
cycles = 0
for _ in range(100):
    try:
        controls = stabilizer.compute(com, comd)
    except vhip.NoSolutionFound as exc:  # not capturable: switch to another strategy (a step...)
        print(exc)  # which bound failed, by how much, and what would help
        break
    # send controls.cop [m], controls.lambda_i [s^-2] and controls.contact_force [N] to the robot
    com, comd = vhip.integrate(com, comd, controls.cop, controls.lambda_i, 0.03, g)
    cycles += 1
print(
    f"after {cycles} cycles: CoM {com.round(4) + 0.0}, speed {np.linalg.norm(comd):.4f} m/s"
)  # + 0.0: no -0.
print(
    f"last cycle: {controls.status}, CoP {controls.cop.round(4) + 0.0} m, "
    f"force {controls.contact_force.round(1) + 0.0} N"
)
