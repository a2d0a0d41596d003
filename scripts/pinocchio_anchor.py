#!/usr/bin/env python3
"""The Pinocchio anchor of issue #25's table: Pinocchio's numeric algorithms on Baxter's left arm
(`generated/robots/baxter_left.urdf` without its head: the 7 arm joints), timed from Python, to set beside `symdyn bench
baxter_left` run on the same machine just before or after.

Each figure is the best of 7 rounds of a loop over 200 seeded random states (q, v, τ within
±1.5, a within ±10), in µs per call. The Python call is included: the row `call overhead` is a
bound function that does nothing useful (`pin.SE3.Identity()`), so a C++ caller would see each
figure less about that much. Pinocchio's code-generated versions (CasADi/CppADCodeGen) are not
in the pip package and are not timed.

Usage (figures in docs/src/benchmarks/dynamics.md were made with the pip package `pin`):

    python3 -m venv /tmp/venv-pin && /tmp/venv-pin/bin/pip install pin
    /tmp/venv-pin/bin/python scripts/pinocchio_anchor.py
"""

import os
import timeit
import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
URDF = os.path.join(ROOT, "generated", "robots", "baxter_left.urdf")
STATES = 200
ROUNDS = 7


def arm_only(path):
    """The URDF without the head (a branch off the torso): the 7 arm joints, as
    baxter_left_urdf.toml cuts the chain."""
    tree = ET.parse(path)
    robot = tree.getroot()
    for joint in robot.findall("joint"):
        if joint.get("name") == "head_pan":
            child = joint.find("child").get("link")
            robot.remove(joint)
            for link in robot.findall("link"):
                if link.get("name") == child:
                    robot.remove(link)
    return ET.tostring(robot, encoding="unicode")


def main():
    model = pin.buildModelFromXML(arm_only(URDF))
    data = model.createData()
    rng = np.random.default_rng(25)
    nv = model.nv
    states = [
        (
            rng.uniform(-1.5, 1.5, nv),
            rng.uniform(-1.5, 1.5, nv),
            rng.uniform(-10.0, 10.0, nv),
            rng.uniform(-1.5, 1.5, nv),
        )
        for _ in range(STATES)
    ]
    rows = {
        "call overhead (pin.SE3.Identity)": lambda q, v, a, t: pin.SE3.Identity(),
        "crba (M)": lambda q, v, a, t: pin.crba(model, data, q),
        "computeCoriolisMatrix (C)": lambda q, v, a, t: pin.computeCoriolisMatrix(model, data, q, v),
        "computeGeneralizedGravity (G)": lambda q, v, a, t: pin.computeGeneralizedGravity(model, data, q),
        "computeMinverse (M⁻¹)": lambda q, v, a, t: pin.computeMinverse(model, data, q),
        "rnea (τ)": lambda q, v, a, t: pin.rnea(model, data, q, v, a),
        "aba (q̈)": lambda q, v, a, t: pin.aba(model, data, q, v, t),
        "computeRNEADerivatives (∂τ/∂q, ∂τ/∂q̇)": lambda q, v, a, t: pin.computeRNEADerivatives(model, data, q, v, a),
        "computeABADerivatives (∂q̈/∂q, ∂q̈/∂q̇, ∂q̈/∂τ)": lambda q, v, a, t: pin.computeABADerivatives(model, data, q, v, t),
    }
    print(f"pinocchio {pin.__version__}, {model.name}, nv = {nv}, {STATES} states, best of {ROUNDS}")
    print("| algorithm | µs per call |")
    print("|---|---|")
    for name, f in rows.items():
        loop = lambda: [f(q, v, a, t) for (q, v, t, a) in states]
        best = min(timeit.repeat(loop, number=1, repeat=ROUNDS)) / STATES
        print(f"| {name} | {best * 1e6:.2f} |")


if __name__ == "__main__":
    main()
