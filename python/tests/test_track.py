"""The real robot's tracked peg trial from Python against `scatter track`'s."""

import json
import pathlib

import numpy as np

import snake_scatter as ss
ROBOT = pathlib.Path(__file__).resolve().parents[2] / "data" / "robot"
POST = (0.008605, 0.497101, 0.022225)


def test_the_peg_trial_is_scatter_track_s(scatter, tmp_path):
    markers = ROBOT / "peg_trial_markers.csv"
    force = ROBOT / "peg_trial_post_force.csv"
    code, stdout, stderr = scatter("track", markers, "--posts", ",".join(map(str, POST)),
                                   "--force", force, "--no-sensitivity")
    assert code == 0, stderr
    theirs = json.loads(stdout)
    theirs.pop("file")
    t = ss.track(markers, [POST], force=force, sensitivity=False)
    assert t.document == theirs
    assert t.robot_head.shape == (len(t.robot_times), 2)
    assert t.simulated_head.shape == (len(t.simulated_times), 2)
    # The same run from arrays instead of files.
    table = np.genfromtxt(markers, delimiter=",", skip_header=1)
    forces = np.genfromtxt(force, delimiter=",", skip_header=1)
    again = ss.track(table, [POST], force=forces, sensitivity=False)
    assert again.document["robot"] == t.document["robot"]
