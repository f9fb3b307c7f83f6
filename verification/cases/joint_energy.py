"""A single cohesive joint driven apart (mode I) or sheared (mode II): the energy dissipated by softening
against GI L and GII L (Munjiza / Evans-Marathe curve with the residual opening and slip of docs/physics.md)."""
import time

import numpy as np

NAME = "joint_energy"
TITLE = "Single joint: fracture energy GI L and GII L"
ABOUT = ("One 4-node joint of length L = 0.1 m (ft = 1 MPa, c = 2 MPa, pf = 10 GPa, GI = 10 J/m^2, GII = 40 J/m^2) is "
         "driven by prescribed displacement increments of its B face: normal opening to 1e-4 m (mode I) or slip to "
         "2e-4 m (mode II), through the same `joint_forces` kernel the solver steps. The error is the softening work "
         "over GI L (resp. GII L) minus one; the resolution is the size of the displacement increment.")
TOLERANCE = {"GI_L": 0.02, "GII_L": 0.02}
REASON = {"GI_L": "the issue's 2%; what remains is the rectangle rule over the increments (first order)",
          "GII_L": "the issue's 2%, as for mode I"}
L_JOINT = 0.1


def tasks(quick):
    out = []
    for mode, total in (("I", 1e-4), ("II", 2e-4)):
        for n in ((250, 1000, 4000) if quick else (250, 1000, 4000, 16000)):
            out.append({"method": f"fdem mode {mode}", "resolution": f"{n} increments", "h": total / n, "mode": mode,
                        "increments": n, "total": total, "target": n == 4000})
    return out


class OneJoint:
    """The arrays of `joints.joint_forces` for one joint of length L whose four nodes are apart: A's n0, n1 are
    nodes 0, 1 and B's m0, m1 nodes 2, 3 (B's nodes start at A's positions, t = +x, n = -y)."""

    def __init__(self, L=L_JOINT, ft=1e6, c=2e6, pf=1e10, GI=10.0, GII=40.0, tanphi=0.0, offset=None):
        from fdem.kernels import joints
        self.kernel = joints.joint_forces
        self.x = np.array([[0.0, 0.0], [L, 0.0], [0.0, 0.0], [L, 0.0]])
        self.nodes = np.array([[0, 1, 2, 3]], dtype=np.int32)
        self.h = np.array([L])
        self.law = joints.material_law(pf, ft, c, tanphi, GI, GII)
        self.offset = np.zeros((0, 2)) if offset is None else np.asarray(offset, float).reshape(1, 2)
        start = np.zeros((1, 2)) if offset is None else self.offset
        self.state = np.repeat(start[:, None, :], 2, axis=1)       # (1, 2, 2): opening and slip of each end
        self.damage = np.zeros((1, 2))
        self.work, self.soft = np.zeros(1), np.zeros(1)
        self.broken, self.newly = np.zeros(1, dtype=np.bool_), np.zeros(1, dtype=np.bool_)
        self.node_force = np.zeros((4, 2, 2))

    def step(self):
        """One call of the kernel at the current positions self.x; returns the forces on the nodes (4, 2) N/m."""
        self.kernel(self.x, self.nodes, self.h, np.zeros(1, dtype=np.int32), self.law, self.offset,
                    np.array([True]), self.broken, self.damage, self.state, self.work, self.soft, self.newly,
                    self.node_force)
        return self.node_force.sum(axis=1)

    def tractions(self):
        """(sigma, tau) Pa at each end, (2, 2), from the forces on B's nodes (m0 is node 2, m1 node 3)."""
        f = self.node_force.sum(axis=1)[2:] / (-0.5 * self.h[0])     # sig n + tau t, with n = -y, t = +x
        return np.column_stack([-f[:, 1], f[:, 0]])


def drive_joint(direction, total, steps, ft=1e6, c=2e6, pf=1e10, GI=10.0, GII=40.0, L=L_JOINT):
    """Move B's nodes along `direction` (opening along n = -y, slip along t = +x) in `steps` equal increments;
    returns (driver work J/m, softening work J/m, broken, joint state)."""
    joint = OneJoint(L, ft, c, pf, GI, GII)
    force = np.zeros((4, 2))
    W = 0.0
    d = np.asarray(direction, float)
    for _ in range(steps):
        x_old = joint.x.copy()
        joint.x[2:] += d * total / steps
        f_prev = force
        force = joint.step()
        # work done by the driver against the joint force on B (trapezoid in the force)
        W -= 0.5 * ((force[2:] + f_prev[2:]) * (joint.x[2:] - x_old[2:])).sum()
        if joint.broken[0]:
            break
    return W, joint.soft[0], bool(joint.broken[0]), joint.state


def run(task):
    mode = task["mode"]
    drive_joint([0.0, -1.0], 1e-5, 10)          # JIT outside the timing
    t0 = time.perf_counter()
    direction = [0.0, -1.0] if mode == "I" else [1.0, 0.0]
    W, soft, broken, _ = drive_joint(direction, task["total"], task["increments"])
    wall = time.perf_counter() - t0
    if not broken:
        raise RuntimeError(f"mode {mode}: the joint did not break within {task['total']} m")
    G = 10.0 if mode == "I" else 40.0
    return {"error": {f"G{mode}_L": soft / (G * L_JOINT) - 1.0}, "wall_s": wall, "steps": task["increments"], "elements": 1,
            "driver_work": W}
