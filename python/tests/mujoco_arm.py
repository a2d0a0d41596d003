"""MuJoCo models of symdyn's robots, and a delayed-torque plant harness around them.

MuJoCo is an independent rigid-body library: these models give a second dynamics check of the
generated code (``test_mujoco.py``) and a plant that nobody here wrote for the delay controller
(``python/examples/mujoco_delay.py``).

``load_arm(name)`` reads the robot file ``generated/robots/NAME.toml`` and builds an
``mujoco.MjModel`` of the same chain through MuJoCo's URDF importer:

* a robot file with a ``urdf`` key: that URDF, pruned to what symdyn's reduction keeps (the
  chain ``base_link`` → ``tip_link``; the links hanging off the chain's moving bodies, joints off
  the chain fixed at 0 or at the file's ``locked`` position; subtrees off the base, such as
  Baxter's head, and everything above the base left out);
* a DH robot file (the Panda, the UR5: the repository has no URDF of them): a URDF written here
  from the DH table (``dh_urdf``), one URDF link per DH link with its inertial figures moved
  from DH frame i into the link's joint frame, so that MuJoCo reads the same figures.

In both, visual and collision elements are removed, ``<dynamics>`` (damping, friction) and
``<limit>`` are dropped unless asked for, and a ``<mujoco>`` extension element sets the
compiler so that the inertial figures are taken as written (no inertias from geometry, no
balancing, no mass or inertia bounds) and the options: the robot file's gravity (in the base
frame, which is MuJoCo's world frame here), the time step and the integrator. MuJoCo's URDF
importer adds no armature; the robot file's armature (a ``drives`` table or DH ``armature``
keys) is set on MuJoCo's joints, so M is the same matrix, and ``load_arm`` checks that damping
and friction loss are 0 unless ``damping=True`` (then the URDF's, overridden by the file's
``viscous`` and ``coulomb``). Every body has ``gravcomp = 1`` compiled in (``qfrc_gravcomp`` is the
model's G(q)), switched on or off per run by :func:`run_delayed`.
"""

import math
import tomllib
import xml.etree.ElementTree as ET
from collections import deque
from pathlib import Path

import mujoco
import numpy as np

ROOT = Path(__file__).resolve().parents[2]
ROBOTS = ROOT / "generated" / "robots"


# --- small rigid-transform helpers (4 x 4 homogeneous matrices) --------------------------------

def _rx(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1.0]])


def _rz(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])


def _tr(x, y, z):
    t = np.eye(4)
    t[:3, 3] = (x, y, z)
    return t


def _rot_axis(axis, angle):
    """Rotation by ``angle`` about the unit vector ``axis`` (Rodrigues), 4 x 4."""
    k = np.asarray(axis, dtype=float)
    k = k / np.linalg.norm(k)
    kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    t = np.eye(4)
    t[:3, :3] = np.eye(3) + math.sin(angle) * kx + (1 - math.cos(angle)) * kx @ kx
    return t


def _rpy(r):
    """URDF roll-pitch-yaw of a rotation matrix: R = Rz(yaw) Ry(pitch) Rx(roll)."""
    roll = math.atan2(r[2, 1], r[2, 2])
    pitch = math.atan2(-r[2, 0], math.hypot(r[2, 1], r[2, 2]))
    yaw = math.atan2(r[1, 0], r[0, 0])
    return roll, pitch, yaw


def _from_origin(xyz, rpy):
    """The 4 x 4 transform of a URDF ``<origin xyz rpy>``."""
    r, p, y = rpy
    t = _rz(y) @ _ry(p) @ _rx(r)
    t[:3, 3] = xyz
    return t


def _ry(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, s, 0], [0, 1, 0, 0], [-s, 0, c, 0], [0, 0, 0, 1.0]])


def _fmt(v):
    return " ".join(repr(float(x)) for x in v)


def _origin(parent, t):
    """Appends ``<origin>`` of transform ``t`` to ``parent``."""
    ET.SubElement(parent, "origin", xyz=_fmt(t[:3, 3]), rpy=_fmt(_rpy(t[:3, :3])))


# --- robot files ---------------------------------------------------------------------------------

def robot_file(name):
    """The robot file ``generated/robots/NAME.toml`` as a dict (with its path under ``path``)."""
    path = ROBOTS / f"{name}.toml"
    with open(path, "rb") as f:
        robot = tomllib.load(f)
    robot["path"] = path
    return robot


def dh_urdf(robot):
    """A URDF of a DH robot file's chain: link ``link0`` (the base, DH frame 0, massless) and one
    link per DH row whose frame is its joint frame (joint i moves about its z axis), with the
    row's mass, centre of mass and inertia (given in DH frame i) moved into that frame.

    Standard DH, ``T = Rz(θ) Tz(d) Tx(a) Rx(α)``: link i's frame is DH frame i−1 followed by
    the joint variable's motion (``Rz(q)``, or ``Tz(q)`` for a prismatic joint), so joint i's
    origin is the previous row's part after its variable (revolute: ``Tz(d) Tx(a) Rx(α)``;
    prismatic: ``Tx(a) Rx(α)``) times this row's offset (``Rz(θ)``; prismatic: ``Rz(θ) Tz(d)``),
    and DH frame i is the rest of the row from link i's frame. Modified DH,
    ``T = Rx(α) Tx(a) Rz(θ) Tz(d)``: link i's frame is DH frame i itself, joint i's origin
    the whole row at q = 0.
    """
    convention = robot.get("convention", "standard")
    if convention not in ("standard", "modified"):
        raise ValueError(f"{robot['name']}: unknown DH convention {convention!r}")
    urdf = ET.Element("robot", name=robot["name"])
    ET.SubElement(urdf, "link", name="link0")
    fixed_prev = np.eye(4)  # standard DH: the previous row's part after its joint variable
    for i, row in enumerate(robot["link"], start=1):
        kind = row.get("type", "revolute")
        if kind not in ("revolute", "prismatic"):
            raise ValueError(f"{robot['name']}: link {i} has joint type {kind!r}")
        a, d, alpha = row["a"], row["d"], row["alpha"]
        theta = row.get("theta_offset", 0.0)
        if convention == "standard":
            if kind == "revolute":  # Rz(q + θ) then Tz(d) Tx(a) Rx(α)
                origin = fixed_prev @ _rz(theta)
                to_dh = _tr(0, 0, d) @ _tr(a, 0, 0) @ _rx(alpha)
            else:  # Rz(θ) Tz(q + d) Tx(a) Rx(α)
                origin = fixed_prev @ _rz(theta) @ _tr(0, 0, d)
                to_dh = _tr(a, 0, 0) @ _rx(alpha)
            fixed_prev = to_dh
        else:  # Rx(α) Tx(a) Rz(q + θ) Tz(d), or Rx(α) Tx(a) Rz(θ) Tz(q + d)
            origin = _rx(alpha) @ _tr(a, 0, 0) @ _rz(theta) @ _tr(0, 0, d)
            to_dh = np.eye(4)
        link = ET.SubElement(urdf, "link", name=f"link{i}")
        inertial = ET.SubElement(link, "inertial")
        com = to_dh @ np.append(np.asarray(row["com"], dtype=float), 1.0)
        # The inertial frame: at the centre of mass, with DH frame i's axes, so the inertia
        # entries are the robot file's.
        t = to_dh.copy()
        t[:3, 3] = com[:3]
        _origin(inertial, t)
        ET.SubElement(inertial, "mass", value=repr(float(row["mass"])))
        inertia = np.asarray(row["inertia"], dtype=float)
        ET.SubElement(inertial, "inertia", **{
            k: repr(float(inertia[r, c]))
            for k, (r, c) in {"ixx": (0, 0), "ixy": (0, 1), "ixz": (0, 2), "iyy": (1, 1),
                              "iyz": (1, 2), "izz": (2, 2)}.items()
        })
        joint = ET.SubElement(urdf, "joint", name=row["joint"], type=kind)
        _origin(joint, origin)
        ET.SubElement(joint, "parent", link=f"link{i - 1}")
        ET.SubElement(joint, "child", link=f"link{i}")
        ET.SubElement(joint, "axis", xyz="0 0 1")
        lim = row.get("limits", {})
        if "position" in lim:
            lo, hi = lim["position"]
            ET.SubElement(joint, "limit", lower=repr(float(lo)), upper=repr(float(hi)),
                          effort=repr(float(lim.get("effort", 0.0))),
                          velocity=repr(float(lim.get("velocity", 0.0))))
    return urdf


def _joint_transform(joint, value):
    """The transform of a moving URDF joint at position ``value`` after its origin."""
    axis = joint.find("axis")
    k = [float(x) for x in axis.get("xyz").split()] if axis is not None else [1.0, 0.0, 0.0]
    if joint.get("type") in ("revolute", "continuous"):
        return _rot_axis(k, value)
    if joint.get("type") == "prismatic":
        k = np.asarray(k) / np.linalg.norm(k)
        return _tr(*(value * k))
    raise ValueError(f"joint {joint.get('name')!r}: cannot lock a {joint.get('type')} joint")


def _fix(joint, value):
    """Turns a moving URDF joint into a fixed one at position ``value``."""
    o = joint.find("origin")
    xyz = [float(x) for x in o.get("xyz", "0 0 0").split()] if o is not None else [0, 0, 0]
    rpy = [float(x) for x in o.get("rpy", "0 0 0").split()] if o is not None else [0, 0, 0]
    t = _from_origin(xyz, rpy) @ _joint_transform(joint, value)
    for child in list(joint):
        if child.tag not in ("parent", "child"):
            joint.remove(child)
    _origin(joint, t)
    joint.set("type", "fixed")


def prune_urdf(urdf, base, tip, locked=None):
    """The URDF tree (an ``ET.Element``) pruned to symdyn's reduction of the chain base → tip;
    returns the chain's moving joint names, base to tip. Joints off the chain are fixed at 0
    or at ``locked[name]``."""
    locked = dict(locked or {})
    joints = {j.get("name"): j for j in urdf.findall("joint")}
    parent_joint = {j.find("child").get("link"): j for j in joints.values()}
    children = {}
    for j in joints.values():
        children.setdefault(j.find("parent").get("link"), []).append(j)
    chain, link = [], tip
    while link != base:
        if link not in parent_joint:
            raise ValueError(f"link {tip!r} does not descend from {base!r}")
        j = parent_joint[link]
        chain.append(j)
        link = j.find("parent").get("link")
    chain.reverse()
    chain_names = {j.get("name") for j in chain}
    keep_links, keep_joints = {base}, set()
    stack = [j.find("child").get("link") for j in chain]
    keep_joints |= chain_names
    while stack:  # every link hanging off a moving chain body
        link = stack.pop()
        if link in keep_links:
            continue
        keep_links.add(link)
        for j in children.get(link, []):
            keep_joints.add(j.get("name"))
            stack.append(j.find("child").get("link"))
    for element in list(urdf):
        if element.tag == "link" and element.get("name") in keep_links:
            continue
        if element.tag == "joint" and element.get("name") in keep_joints:
            name = element.get("name")
            if name not in chain_names and element.get("type") != "fixed":
                _fix(element, locked.pop(name, 0.0))
            continue
        urdf.remove(element)
    if locked:
        raise ValueError(f"`locked` names joints that are not off the chain: {sorted(locked)}")
    moving = [j.get("name") for j in chain if j.get("type") != "fixed"]
    return moving


def arm_urdf(name, *, damping=False, limits=False):
    """The URDF (an ``ET.Element``) of robot ``name`` as :func:`load_arm` builds it, with its
    chain's joint names, the robot file's gravity and its drive terms (``{joint: {"armature":
    …, "viscous": …, "coulomb": …}}``, the keys the file gives)."""
    robot = robot_file(name)
    gravity = robot.get("gravity", [0.0, 0.0, -9.81])
    if "urdf" in robot:
        urdf = ET.parse(robot["path"].parent / robot["urdf"]).getroot()
        names = prune_urdf(urdf, robot["base_link"], robot["tip_link"], robot.get("locked"))
        drives = dict(robot.get("drives", {}))
    else:
        urdf = dh_urdf(robot)
        names = [row["joint"] for row in robot["link"]]
        drives = {row["joint"]: {k: row[k] for k in ("armature", "viscous", "coulomb") if k in row}
                  for row in robot["link"]}
    for element in list(urdf):
        if element.tag not in ("link", "joint"):
            urdf.remove(element)  # materials, transmissions, gazebo tags, an old <mujoco>
    for link in urdf.findall("link"):
        for tag in ("visual", "collision"):
            for e in link.findall(tag):
                link.remove(e)
    for joint in urdf.findall("joint"):
        for tag, keep in (("dynamics", damping), ("limit", limits), ("safety_controller", False),
                          ("calibration", False)):
            for e in joint.findall(tag):
                if not keep:
                    joint.remove(e)
    return urdf, names, gravity, drives


def load_arm(name, *, timestep=0.001, integrator="RK4", damping=False, limits=False,
             fusestatic=True):
    """An ``mujoco.MjModel`` of robot ``name`` (a robot file of ``generated/robots/``): see the
    module. ``damping``: keep the URDF's ``<dynamics damping friction>`` (MuJoCo's damping and
    frictionloss); ``limits``: keep its joint limits (MuJoCo's joint ranges)."""
    urdf, names, gravity, drives = arm_urdf(name, damping=damping, limits=limits)
    ext = ET.Element("mujoco")
    urdf.insert(0, ext)
    ET.SubElement(ext, "compiler", angle="radian", balanceinertia="false", discardvisual="true",
                  inertiafromgeom="false", boundmass="0", boundinertia="0",
                  fusestatic=str(fusestatic).lower(), autolimits="true")
    ET.SubElement(ext, "option", gravity=_fmt(gravity), timestep=repr(float(timestep)),
                  integrator=integrator)
    spec = mujoco.MjSpec.from_string(ET.tostring(urdf, encoding="unicode"))
    for body in spec.bodies:
        body.gravcomp = 1.0
    # The robot file's drive terms: armature (added to M's diagonal by MuJoCo as by symdyn);
    # with `damping`, viscous and Coulomb friction over the URDF's (damping, frictionloss).
    armature = np.zeros(len(names))
    for joint in spec.joints:
        drive = drives.get(joint.name, {})
        joint.armature = armature[names.index(joint.name)] = drive.get("armature", 0.0)
        if damping and "viscous" in drive:
            joint.damping = drive["viscous"]
        if damping and "coulomb" in drive:
            joint.frictionloss = drive["coulomb"]
    model = spec.compile()
    got = [model.joint(i).name for i in range(model.njnt)]
    if got != names:
        raise ValueError(f"{name}: MuJoCo's joints {got} are not the chain's {names}")
    if model.nv != len(names) or model.nq != len(names):
        raise ValueError(f"{name}: MuJoCo has nq = {model.nq}, nv = {model.nv}, the chain "
                         f"{len(names)} joints")
    if not np.array_equal(model.dof_armature, armature):
        raise ValueError(f"{name}: MuJoCo's armature {model.dof_armature} is not the robot "
                         f"file's {armature}")
    if not damping and (np.any(model.dof_damping != 0) or np.any(model.dof_frictionloss != 0)):
        raise ValueError(f"{name}: joint damping or friction loss left in the model")
    # Gravity compensation is off until a run asks for it (see run_delayed).
    model.body_gravcomp[:] = 0.0
    return model


def joint_names(model):
    return [model.joint(i).name for i in range(model.njnt)]


def dynamics(model, data, q, qd):
    """MuJoCo's mass matrix (``mj_fullM``), bias ``qfrc_bias`` = C(q, q̇) q̇ + G(q) and gravity
    torque (``qfrc_bias`` at q̇ = 0) at one state."""
    data.qpos[:] = q
    data.qvel[:] = 0.0
    mujoco.mj_forward(model, data)
    g = data.qfrc_bias.copy()
    data.qvel[:] = qd
    mujoco.mj_forward(model, data)
    m = np.zeros((model.nv, model.nv))
    try:
        mujoco.mj_fullM(model, data, m)  # MuJoCo >= 3.4: (m, d, dst)
    except TypeError:
        mujoco.mj_fullM(model, m, data.qM)  # earlier: (m, dst, qM)
    return m, data.qfrc_bias.copy(), g


# --- the delayed plant ----------------------------------------------------------------------------

def run_delayed(model, controller_step, delay, ts, duration, q0, qd0=None, *,
                gravity_compensation=True, initial_torque=None):
    """Runs ``controller_step`` against MuJoCo through an input delay; returns arrays.

    MuJoCo steps at ``model.opt.timestep`` (1 kHz from :func:`load_arm`). Every ``ts`` seconds,
    at t_k = k·ts, the controller is called with the measured state: ``tau =
    controller_step(t_k, q, qd)`` (a length-n array). The command goes into a delay line and acts
    over [t_k + D, t_k + D + ts) (zero-order hold, ``qfrc_applied``); over [0, D) the line holds
    ``initial_torque`` (the commands of [−D, 0); zero by default). ``delay`` and ``duration``
    must be whole numbers of samples, ``ts`` a whole number of plant steps.

    ``gravity_compensation``: the robot adds G(q) itself, as Baxter's firmware does in torque
    mode: MuJoCo's ``qfrc_gravcomp`` (every body's ``gravcomp = 1``), a passive force evaluated
    in every stage of every plant step at the current q, so the compensation is continuous and
    exact for the plant, and the command is the torque beyond it. Without it the command is the
    whole joint torque.

    Returns ``t`` (s,), ``q``, ``qd`` (s, n) measured at the samples, ``tau_cmd`` (s, n) the
    command computed at t_k, ``tau`` (s, n) the command acting over [t_k, t_k + ts), and
    ``gravcomp`` (s, n) the robot's compensation at t_k (zeros without it), s = duration/ts + 1.
    A run that MuJoCo finds unstable (and resets) raises ``RuntimeError``.
    """
    h = model.opt.timestep
    sub = round(ts / h)
    d = round(delay / ts)
    samples = round(duration / ts)
    if sub < 1 or abs(sub * h - ts) > 1e-9 * ts:
        raise ValueError(f"ts = {ts} s is not a whole number of plant steps of {h} s")
    if d < 0 or abs(d * ts - delay) > 1e-9 * max(ts, delay):
        raise ValueError(f"delay = {delay} s is not a whole number of samples of {ts} s")
    if samples < 0 or abs(samples * ts - duration) > 1e-9 * max(ts, duration):
        raise ValueError(f"duration = {duration} s is not a whole number of samples of {ts} s")
    n = model.nv
    data = mujoco.MjData(model)
    model.body_gravcomp[:] = 1.0 if gravity_compensation else 0.0
    data.qpos[:] = q0
    data.qvel[:] = 0.0 if qd0 is None else qd0
    initial = np.zeros(n) if initial_torque is None else np.asarray(initial_torque, float)
    if initial.shape != (n,):
        raise ValueError(f"initial_torque has shape {initial.shape}, the model needs ({n},)")
    line = deque(initial.copy() for _ in range(d))
    out = {k: np.zeros((samples + 1, n)) for k in ("q", "qd", "tau_cmd", "tau", "gravcomp")}
    out["t"] = ts * np.arange(samples + 1)
    for k in range(samples + 1):
        t = out["t"][k]
        # The derived quantities at the sample's state (after an RK4 step MuJoCo's are those of
        # its last stage): the gravity compensation recorded here.
        mujoco.mj_forward(model, data)
        q, qd = data.qpos.copy(), data.qvel.copy()
        tau = np.asarray(controller_step(t, q, qd), dtype=float)
        if tau.shape != (n,) or not np.isfinite(tau).all():
            raise ValueError(f"the controller returned {tau!r} at t = {t}: needs {n} finite values")
        line.append(tau.copy())
        acting = line.popleft()
        out["q"][k], out["qd"][k], out["tau_cmd"][k], out["tau"][k] = q, qd, tau, acting
        out["gravcomp"][k] = data.qfrc_gravcomp
        if k == samples:
            break
        data.qfrc_applied[:] = acting
        for _ in range(sub):
            mujoco.mj_step(model, data)
        bad = [w for w in (mujoco.mjtWarning.mjWARN_BADQPOS, mujoco.mjtWarning.mjWARN_BADQVEL,
                           mujoco.mjtWarning.mjWARN_BADQACC) if data.warning[w].number]
        if bad:  # MuJoCo has reset the state: never go on with it
            model.body_gravcomp[:] = 0.0
            raise RuntimeError(f"the MuJoCo simulation became unstable before t = "
                               f"{t + ts:g} s ({', '.join(w.name for w in bad)}) and was reset")
    model.body_gravcomp[:] = 0.0
    return out
