#!/usr/bin/env python3
"""Figures of an independent library for symdyn's tool-frame tests (issue #21, item 6).

Writes, under tests/support/fixtures/:

* ur5.urdf and panda.urdf: the links (with their <inertial>) and joints (origin, parent,
  child, axis, limit, dynamics, mimic) of example-robot-data's ur5_robot.urdf and panda.urdf,
  without visual and collision geometry, so that the repository holds the figures only;
* tool_frames_pinocchio.json: for each robot and each of a few seeded configurations, the
  placement of the `tip_link` frame in the `base_link` frame and its 6xn geometric Jacobian
  (linear rows first, base-frame axes: LOCAL_WORLD_ALIGNED seen from the base), computed by
  Pinocchio from those URDFs.

Usage (the figures in the repository were made with pin 4.1.0 and example-robot-data 6.0.0):

    python3 -m venv /tmp/venv-pin && /tmp/venv-pin/bin/pip install pin example-robot-data
    /tmp/venv-pin/bin/python scripts/pinocchio_tool_frames.py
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
ROBOTS = [
    ("ur5", "ur_description/urdf/ur5_robot.urdf", "base_link", "tool0"),
    ("panda", "panda_description/urdf/panda.urdf", "panda_link0", "panda_hand_tcp"),
]
JOINT_CHILDREN = ("origin", "parent", "child", "axis", "limit", "dynamics", "mimic")
STATES = 8


def robots_dir():
    """Where example-robot-data installs its robots (its cmeel prefix)."""
    return os.path.join(sysconfig.get_paths()["purelib"], "cmeel.prefix", "share",
                        "example-robot-data", "robots")


def extract(src, dst, name):
    """The links' inertials and the joints' kinematics of `src`, written to `dst`."""
    root = ET.parse(src).getroot()
    out = ET.Element("robot", {"name": root.get("name")})
    for e in root:
        if e.tag == "link":
            link = ET.SubElement(out, "link", {"name": e.get("name")})
            inertial = e.find("inertial")
            if inertial is not None:
                link.append(inertial)
        elif e.tag == "joint":
            joint = ET.SubElement(out, "joint", {"name": e.get("name"), "type": e.get("type")})
            for c in e:
                if c.tag in JOINT_CHILDREN:
                    joint.append(c)
    ET.indent(out)
    header = (
        f"<!-- {name}: the links (with <inertial>) and joints of example-robot-data 6.0.0's\n"
        f"     {os.path.basename(src)}, visual and collision geometry left out; written by\n"
        "     scripts/pinocchio_tool_frames.py. Figures only. -->\n"
    )
    with open(dst, "w") as f:
        f.write('<?xml version="1.0"?>\n' + header + ET.tostring(out, encoding="unicode") + "\n")


def figures(urdf, base, tip, rng):
    model = pin.buildModelFromUrdf(urdf)
    # Joints off the base -> tip chain (the Panda's fingers) are locked at 0, as symdyn does.
    tip_frame = model.getFrameId(tip)
    chain = set()
    j = model.frames[tip_frame].parentJoint
    while j != 0:
        chain.add(j)
        j = model.parents[j]
    lock = [j for j in range(1, model.njoints) if j not in chain]
    if lock:
        model = pin.buildReducedModel(model, lock, pin.neutral(model))
    data = model.createData()
    base_id, tip_id = model.getFrameId(base), model.getFrameId(tip)
    names = [model.names[j] for j in range(1, model.njoints)]
    states = []
    for _ in range(STATES):
        q = np.array([rng.uniform(lo, hi) for lo, hi in
                      zip(np.maximum(model.lowerPositionLimit, -3.0),
                          np.minimum(model.upperPositionLimit, 3.0))])
        pin.forwardKinematics(model, data, q)
        pin.updateFramePlacements(model, data)
        ob = data.oMf[base_id]
        placement = ob.inverse() * data.oMf[tip_id]
        jac = pin.computeFrameJacobian(model, data, q, tip_id, pin.LOCAL_WORLD_ALIGNED)
        r = ob.rotation.T
        jac = np.vstack([r @ jac[:3], r @ jac[3:]])
        states.append({
            "q": q.tolist(),
            "rotation": placement.rotation.tolist(),
            "translation": placement.translation.tolist(),
            "jacobian": jac.tolist(),
        })
    return names, states


def main():
    rng = random.Random(21)
    doc = {
        "header": {
            "source": "pinocchio %s (buildModelFromUrdf, updateFramePlacements, "
                      "computeFrameJacobian LOCAL_WORLD_ALIGNED) on the URDFs beside this "
                      "file, cut from example-robot-data 6.0.0" % pin.__version__,
            "frames": "placement of tip_link in base_link; jacobian 6 x n, rows vx vy vz wx wy "
                      "wz of the tip_link origin, base_link axes; joints off the chain locked at 0",
            "units": "m, rad",
        },
        "robots": [],
    }
    for name, path, base, tip in ROBOTS:
        dst = os.path.join(FIXTURES, name + ".urdf")
        extract(os.path.join(robots_dir(), path), dst, name)
        names, states = figures(dst, base, tip, rng)
        doc["robots"].append({"name": name, "urdf": name + ".urdf", "base_link": base,
                              "tip_link": tip, "joint_names": names, "states": states})
    with open(os.path.join(FIXTURES, "tool_frames_pinocchio.json"), "w") as f:
        json.dump(doc, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
