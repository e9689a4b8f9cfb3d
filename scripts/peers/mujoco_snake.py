"""The project's robot, gait and wheel law in MuJoCo, for the peer benchmark (`scripts/bench peers`).

The paper's simulation body: 13 boxes (head 6.0 cm, eleven of 5.1 cm, tail 7.5 cm; 3.2 cm wide,
3.5 cm high, 1200 kg/m^3), joined by twelve hinges about the vertical, the head free in the
plane. The joints follow the serpenoid wave `zeta_k = A sin(2 pi k / 12 - omega t)` (A = 0.605
rad, 0.15 Hz) through stiff position servos. Each segment meets the wheel law the project
uses (`sim/src/world/ground.rs`): `F_par(psi)` and `1.2 F_perp(psi)` against the two components
of its centre's velocity in its own frame, explicit, made smooth below 0.1 mm/s. No gravity,
no floor contact: the law is the floor.

It runs 40 s free runs at several steps, measures the advance per cycle from the head's path,
and times the runs: the engine alone (`mj_step`) and with the law's forces computed in Python
each step. Prints one JSON line per step size.

    python3 mujoco_snake.py [STEPS_PER_SECOND ...]   (default: 250 500 1000 2000 4000)
"""

import json
import math
import sys
import time

import mujoco
import numpy as np

JOINTS = 12
HEAD, SEGMENT, TAIL = 0.060, 0.051, 0.075
WIDTH, HEIGHT, DENSITY = 0.032, 0.035, 1200.0
AMPLITUDE, FREQUENCY = 0.605, 0.15
PERP_SCALE, REGULARISATION = 1.2, 1e-4
KP, KV = 20.0, 0.5
DURATION = 40.0

PAR = [-7.8e-9, 1.2e-6, -8.7e-5, 0.0030, 0.097]
A, B, C, E = 0.0011, 0.47, 1.1, -0.19


def f_par(psi):
    acc = 0.0
    for p in PAR:
        acc = acc * psi + p
    return acc


def f_perp(psi):
    return A * psi + B / (1.0 + np.exp(-psi / C)) + E


def spans():
    return [HEAD] + [SEGMENT] * (JOINTS - 1) + [TAIL]


def model_xml(dt):
    s = spans()
    box = lambda span: (
        f'<geom type="box" size="{span / 2} {WIDTH / 2} {HEIGHT / 2}" density="{DENSITY}" '
        'contype="0" conaffinity="0"/>'
    )
    # The head's centre at the origin, its axis along +x; each child hangs behind its parent.
    body = f'<body name="s0" pos="0 0 0">' \
           '<joint name="x" type="slide" axis="1 0 0"/><joint name="y" type="slide" axis="0 1 0"/>' \
           '<joint name="yaw" type="hinge" axis="0 0 1"/>' + box(s[0])
    for k in range(1, JOINTS + 1):
        offset = -(s[k - 1] / 2 + s[k] / 2)
        body += (f'<body name="s{k}" pos="{offset} 0 0">'
                 f'<joint name="j{k}" type="hinge" axis="0 0 1" pos="{s[k] / 2} 0 0"/>' + box(s[k]))
    body += "</body>" * (JOINTS + 1)
    actuators = "".join(
        f'<position joint="j{k}" kp="{KP}" kv="{KV}" ctrllimited="false"/>' for k in range(1, JOINTS + 1)
    )
    return (f'<mujoco><option timestep="{dt}" gravity="0 0 0" integrator="implicitfast"/>'
            f'<worldbody>{body}</worldbody><actuator>{actuators}</actuator></mujoco>')


def gait(t):
    omega = 2 * math.pi * FREQUENCY
    k = np.arange(1, JOINTS + 1)
    return AMPLITUDE * np.sin(2 * math.pi * k / JOINTS - omega * t)


def run(hz):
    dt = 1.0 / hz
    model = mujoco.MjModel.from_xml_string(model_xml(dt))
    data = mujoco.MjData(model)
    bodies = [model.body(f"s{k}").id for k in range(JOINTS + 1)]
    joint_q = [model.joint(f"j{k}").qposadr[0] for k in range(1, JOINTS + 1)]
    # Start in the gait's shape, at rest.
    data.qpos[joint_q] = gait(0.0)
    mujoco.mj_forward(model, data)
    steps = int(round(DURATION / dt))
    head = np.empty((steps + 1, 2))
    head[0] = data.xpos[bodies[0]][:2]
    engine = 0.0
    began = time.perf_counter()
    vel = np.zeros(6)
    for i in range(steps):
        t = data.time
        data.ctrl[:] = gait(t + dt)
        data.xfrc_applied[:] = 0.0
        for b in bodies:
            mujoco.mj_objectVelocity(model, data, mujoco.mjtObj.mjOBJ_BODY, b, vel, 1)
            vx, vy = vel[3], vel[4]
            speed = math.hypot(vx, vy)
            if speed == 0.0:
                continue
            psi = math.degrees(math.atan2(abs(vy), abs(vx)))
            fx = -f_par(psi) * vx / max(abs(vx), REGULARISATION)
            fy = -PERP_SCALE * f_perp(psi) * vy / max(abs(vy), REGULARISATION)
            rot = data.xmat[b].reshape(3, 3)
            data.xfrc_applied[b, :3] = rot @ np.array([fx, fy, 0.0])
        tick = time.perf_counter()
        mujoco.mj_step(model, data)
        engine += time.perf_counter() - tick
        head[i + 1] = data.xpos[bodies[0]][:2]
    total = time.perf_counter() - began
    # Advance per cycle: the head's displacement over whole periods after the first.
    per = int(round(1.0 / FREQUENCY / dt))
    cycles = (steps - per) // per
    moved = head[per + cycles * per] - head[per]
    return {
        "steps_per_second": hz,
        "advance_per_cycle_cm": float(np.hypot(*moved) / cycles * 100),
        "engine_s_per_40s": engine,
        "engine_us_per_step": engine / steps * 1e6,
        "with_law_s_per_40s": total,
    }


if __name__ == "__main__":
    rates = [float(a) for a in sys.argv[1:]] or [250, 500, 1000, 2000, 4000]
    for hz in rates:
        print(json.dumps(run(hz)), flush=True)
