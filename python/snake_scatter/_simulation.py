"""A simulation to step and read, for experiments of one's own."""

from . import _native
from ._config import config_text, whole
from ._results import array


class Simulation:
    """The robot and posts of a configuration, stepped on request.

    ``Simulation(config=None, head=(0, 0), heading=None)``: the head point (the nose disc's
    centre) starts at ``head``, ``(x, z)`` in m, with the head segment's axis at ``heading``
    rad from +z toward +x, or, if None, at the heading that a free run calibrates to travel
    along +z on average (as every trial starts). Positions are m, velocities m/s, forces N,
    torques N m, angles rad, times s.

        >>> s = Simulation({"physics": {"posts": {"kind": "none"}}})
        >>> s.step(1200)                  # 10 s at the default 1/120 s step
        >>> s.poses()[:, :2]              # segment centres, m
    """

    def __init__(self, config=None, head=(0.0, 0.0), heading=None):
        head = (float(head[0]), float(head[1]))
        heading = None if heading is None else float(heading)
        self._sim = _native.Simulation(config_text(config), head, heading)

    def step(self, steps=1):
        """Advances ``steps`` time steps (the interpreter's lock released). Raises
        RuntimeError if the physics blows up and KeyboardInterrupt at Ctrl-C."""
        self._sim.step(whole("steps", steps))

    @property
    def time(self):
        """Simulated time, s."""
        return self._sim.time

    @property
    def steps(self):
        """Steps taken."""
        return self._sim.steps

    @property
    def dt(self):
        """The time step, s."""
        return self._sim.dt

    @property
    def segments(self):
        """Number of segments."""
        return self._sim.segments

    def poses(self):
        """Each segment's centre and axis, head first: an ``(n, 4)`` array of ``(x, z, ax,
        az)``, the centre in m and the axis's unit vector toward the head."""
        return array(self._sim.poses(), shape=(-1, 4))

    def velocities(self):
        """Each segment centre's velocity, an ``(n, 2)`` array in m/s."""
        return array(self._sim.velocities(), shape=(-1, 2))

    def ground_forces(self):
        """The ground's force on each segment at its velocity, an ``(n, 2)`` array in N."""
        return array(self._sim.ground_forces(), shape=(-1, 2))

    def joint_angles(self):
        """Each joint's measured angle, joint 1 (behind the head) first, rad."""
        return array(self._sim.joint_angles())

    def servo_torques(self):
        """Each servo's torque over the last step, N m (empty on the ideal servos)."""
        return array(self._sim.servo_torques())

    def head(self):
        """The head point (the nose disc's centre), ``(x, z)`` in m."""
        return self._sim.ends()[0]

    def nose_tip(self):
        """The nose tip, ``(x, z)`` in m."""
        return self._sim.ends()[1]

    def tail_tip(self):
        """The tail tip, ``(x, z)`` in m."""
        return self._sim.ends()[2]

    def contacts(self):
        """The posts' contacts over the last step: dicts of ``segment`` (0 at the head),
        ``post``, ``force`` (on the segment, ``(fx, fz)`` N) and ``point`` (``(x, z)`` m)."""
        return self._sim.contacts()

    def posts(self):
        """The posts, ``(x, z, r)`` in m."""
        return self._sim.posts()

    def __repr__(self):
        return f"Simulation(t={self.time:.3f} s, steps={self.steps}, segments={self.segments})"
