"""A Simulation stepped from Python: shapes, units, and the same run as a trial's."""

import math

import numpy as np

import snake_scatter as ss


def test_free_running_shapes_and_units():
    s = ss.Simulation({"physics": {"posts": {"kind": "none"}}})
    assert s.segments == 13 and s.dt == 1 / 120
    s.step(1200)
    assert s.steps == 1200 and math.isclose(s.time, 10.0)
    poses = s.poses()
    assert poses.shape == (13, 4)
    np.testing.assert_allclose(np.hypot(poses[:, 2], poses[:, 3]), 1.0, atol=1e-12)
    # Neighbouring centres are about a segment apart (5.1 cm on the paper's body).
    gaps = np.hypot(*np.diff(poses[:, :2], axis=0).T)
    assert np.all((0.03 < gaps) & (gaps < 0.07))
    assert s.velocities().shape == (13, 2) and s.ground_forces().shape == (13, 2)
    assert s.joint_angles().shape == (12,)
    # The calibrated heading takes the robot along +z, some cm per second.
    x, z = s.head()
    assert 0.05 < z < 1.0 and abs(x) < 0.1
    assert s.contacts() == [] and s.posts() == []


def test_a_trial_s_start_steps_as_the_trial_does_and_touches_the_post():
    trial = ss.trial(index=3)
    assert trial.measures["interaction"] == "head"
    s = ss.Simulation({}, head=trial.start)
    (x, z, r), = s.posts()
    contacts, heads = [], []
    while s.time < trial.measures["tau_max"] + 20:
        s.step()
        contacts += s.contacts()
        if s.steps % 4 == 0:
            heads.append(s.head())
    # The head path a trial keeps (every 4 steps, as float32) is this run's, through the
    # collision.
    n = len(heads)
    np.testing.assert_allclose(heads, trial.path[:n], atol=1e-6)
    assert contacts, "the robot never touched the post"
    for c in contacts:
        assert c["post"] == 0 and 0 <= c["segment"] < 13
        out = np.subtract(c["point"], (x, z))
        # On the post's surface, and pushing the robot away from the post's centre.
        assert math.isclose(np.hypot(*out), r, rel_tol=0.05)
        assert np.dot(c["force"], out) > 0


def test_the_compliant_engine_reports_its_servos():
    s = ss.Simulation({"physics": {"integrator": {"engine": "compliant"}}}, head=(0.0, -0.5))
    s.step(60)
    torques = s.servo_torques()
    assert torques.shape == (12,) and np.all(np.isfinite(torques))


def test_reading_while_another_thread_steps():
    import threading

    s = ss.Simulation({"physics": {"posts": {"kind": "none"}}})
    stepper = threading.Thread(target=s.step, args=(20_000,))
    stepper.start()
    reads = 0
    while stepper.is_alive():
        assert s.poses().shape == (13, 4)
        reads += 1
    stepper.join()
    assert s.steps == 20_000 and reads > 0
