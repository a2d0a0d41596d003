#!/usr/bin/env python3
"""Figures of an independent library for symdyn's mimic-joint tests (issue #21, item 4).

Writes, under tests/support/fixtures/:

* pr2_finger.urdf, romeo_left_hand.urdf, romeo_right_hand.urdf: the chain (links on the path
  with their <inertial>, the joints between them with origin, parent, child, axis, limit,
  dynamics and mimic) from `base_link` to `tip_link` of example-robot-data's pr2.urdf and
  romeo.urdf, whose last joints mimic an earlier joint of the same chain (a finger tip that
  follows its finger, two phalanges that follow the hand joint); pr2_finger_scaled.urdf is
  pr2_finger.urdf with the tip's mimic given multiplier -0.7 and offset 0.2;
* mimic_pinocchio.json: for each chain and a few seeded states of its independent joints,
  M, the generalized gravity G, the inverse dynamics rnea(q, v, a), and the tip_link
  placement and frame Jacobian (LOCAL_WORLD_ALIGNED; the base_link is the URDF root, so these
  are base axes), computed by Pinocchio with buildModelFromUrdf(..., mimic=True), all in the
  independent coordinates.

No Coriolis matrix: pin 4.1.0's computeCoriolisMatrix on the PR2 chains (a mimic joint last)
misses rnea's bias, C(q, v) v = rnea(q, v, 0) - G, by about 5e-4 (while rnea agrees with the
Lagrangian of crba's M, dM/dt v - 1/2 d(v'Mv)/dq, to 1e-10). symdyn's C is held to rnea's
bias through tau, and to the Christoffel identities in its own tests.

Usage (the figures in the repository were made with pin 4.1.0 and example-robot-data 6.0.0):

    python3 -m venv /tmp/venv-pin && /tmp/venv-pin/bin/pip install pin example-robot-data
    /tmp/venv-pin/bin/python scripts/pinocchio_mimic.py
"""

import json
import os
import random
import sysconfig
import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FIXTURES = os.path.join(ROOT, "tests", "support", "fixtures")

# name, file under example-robot-data's robots/, base_link, tip_link
CHAINS = [
    ("pr2_finger", "pr2_description/urdf/pr2.urdf", "torso_lift_link",
     "r_gripper_l_finger_tip_link"),
    ("romeo_left_hand", "romeo_description/urdf/romeo.urdf", "body", "LFinger13Link"),
    ("romeo_right_hand", "romeo_description/urdf/romeo.urdf", "body", "RFinger13Link"),
]
JOINT_CHILDREN = ("origin", "parent", "child", "axis", "limit", "dynamics", "mimic")
STATES = 6


def robots_dir():
    """Where example-robot-data installs its robots (its cmeel prefix)."""
    return os.path.join(sysconfig.get_paths()["purelib"], "cmeel.prefix", "share",
                        "example-robot-data", "robots")


def cut(src, base, tip):
    """The links and joints of `src` on the path base -> tip, as an element tree."""
    root = ET.parse(src).getroot()
    by_child = {j.find("child").get("link"): j for j in root.findall("joint")}
    links = {l.get("name"): l for l in root.findall("link")}
    path, link = [], tip
    while link != base:
        j = by_child[link]
        path.append(j)
        link = j.find("parent").get("link")
    path.reverse()
    out = ET.Element("robot", {"name": root.get("name")})
    for name in [base] + [j.find("child").get("link") for j in path]:
        link = ET.SubElement(out, "link", {"name": name})
        inertial = links[name].find("inertial")
        if inertial is not None:
            link.append(inertial)
    for e in path:
        joint = ET.SubElement(out, "joint", {"name": e.get("name"), "type": e.get("type")})
        for c in e:
            if c.tag in JOINT_CHILDREN:
                joint.append(c)
    return out


def write(out, dst, name, src):
    ET.indent(out)
    header = (
        f"<!-- {name}: the chain links (with <inertial>) and joints of example-robot-data "
        f"6.0.0's\n     {os.path.basename(src)}, written by scripts/pinocchio_mimic.py. "
        "Figures only. -->\n"
    )
    with open(dst, "w") as f:
        f.write('<?xml version="1.0"?>\n' + header + ET.tostring(out, encoding="unicode") + "\n")


def pin_q(model, angles):
    """Pinocchio's configuration of the independent joint positions `angles` (a continuous
    joint is (cos, sin))."""
    q = pin.neutral(model)
    k = 0
    for j in range(1, model.njoints):
        jm = model.joints[j]
        if jm.nv == 0:
            continue  # a mimic joint has no coordinate of its own
        if jm.nq == 2:
            q[jm.idx_q], q[jm.idx_q + 1] = np.cos(angles[k]), np.sin(angles[k])
        else:
            q[jm.idx_q] = angles[k]
        k += 1
    return q


def figures(urdf, tip, rng):
    model = pin.buildModelFromUrdf(urdf, mimic=True)
    data = model.createData()
    tip_id = model.getFrameId(tip)
    names = [model.names[j] for j in range(1, model.njoints) if model.joints[j].nv > 0]
    lower = np.maximum(model.lowerPositionLimit, -3.0)
    upper = np.minimum(model.upperPositionLimit, 3.0)
    states = []
    for _ in range(STATES):
        angles, k = [], 0
        for j in range(1, model.njoints):
            jm = model.joints[j]
            if jm.nv == 0:
                continue
            lo, hi = (-3.0, 3.0) if jm.nq == 2 else (lower[jm.idx_q], upper[jm.idx_q])
            angles.append(rng.uniform(lo, hi))
        q = pin_q(model, angles)
        v = np.array([rng.uniform(-2.0, 2.0) for _ in range(model.nv)])
        a = np.array([rng.uniform(-2.0, 2.0) for _ in range(model.nv)])
        mass = pin.crba(model, data, q)
        mass = np.triu(mass) + np.triu(mass, 1).T
        gravity = pin.computeGeneralizedGravity(model, data, q).copy()
        tau = pin.rnea(model, data, q, v, a).copy()
        pin.forwardKinematics(model, data, q)
        pin.updateFramePlacements(model, data)
        placement = data.oMf[tip_id]
        jac = pin.computeFrameJacobian(model, data, q, tip_id, pin.LOCAL_WORLD_ALIGNED)
        states.append({
            "q": angles, "qd": v.tolist(), "qdd": a.tolist(),
            "M": mass.tolist(), "G": gravity.tolist(),
            "tau": tau.tolist(),
            "rotation": placement.rotation.tolist(),
            "translation": placement.translation.tolist(),
            "jacobian": jac.tolist(),
        })
    return names, states


def main():
    rng = random.Random(4)
    doc = {
        "header": {
            "source": "pinocchio %s (buildModelFromUrdf mimic=True, crba, "
                      "computeGeneralizedGravity, rnea, "
                      "updateFramePlacements, computeFrameJacobian LOCAL_WORLD_ALIGNED) on the "
                      "URDFs beside this file, cut from example-robot-data 6.0.0"
                      % pin.__version__,
            "frames": "coordinates of the independent joints; placement of tip_link in "
                      "base_link (the URDF root); jacobian 6 x n, rows vx vy vz wx wy wz",
            "units": "m, rad, kg, s",
        },
        "chains": [],
    }
    chains = [(n, os.path.join(robots_dir(), p), b, t, None) for n, p, b, t in CHAINS]
    chains.insert(1, ("pr2_finger_scaled", chains[0][1], chains[0][2], chains[0][3],
                      ("-0.7", "0.2")))
    for name, src, base, tip, scaled in chains:
        out = cut(src, base, tip)
        if scaled:
            for m in out.iter("mimic"):
                m.set("multiplier", scaled[0])
                m.set("offset", scaled[1])
        dst = os.path.join(FIXTURES, name + ".urdf")
        write(out, dst, name, src)
        names, states = figures(dst, tip, rng)
        doc["chains"].append({"name": name, "urdf": name + ".urdf", "base_link": base,
                              "tip_link": tip, "joint_names": names, "states": states})
    with open(os.path.join(FIXTURES, "mimic_pinocchio.json"), "w") as f:
        json.dump(doc, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
