//! A simulation to step and read from Python, for experiments of one's own.

use crate::arrays::f64_bytes;
use crate::config::{parse, sim_error, value_error};
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict, PyList};
use sim::glam::DVec2;
use sim::{StartPose, experiment::free_run::calibrate_heading};
use std::sync::{Mutex, MutexGuard};

/// Steps taken with the interpreter's lock released between two looks for Ctrl-C.
const STEPS_PER_LOOK: u64 = 2000;

/// The robot and posts of a configuration, stepped on request: the engine the configuration
/// names, at its time step.
///
/// `Simulation(config, head=(0.0, 0.0), heading=None)`: `config` is JSON text; the head point
/// (the nose disc's centre) starts at `head`, `(x, z)` in m; `heading` is the head segment's
/// axis in rad from +z toward +x, or None for the heading a free run calibrates to travel
/// along +z on average (as every trial starts). Positions are m, velocities m/s, forces N,
/// torques N m, angles rad, times s. Raises ValueError for a bad configuration or start.
#[pyclass(module = "snake_scatter._native")]
pub struct Simulation {
    inner: Mutex<sim::Simulation>,
}

/// Why a stretch of steps failed, found without the interpreter's lock.
enum Failed {
    /// A thread panicked while it held the simulation.
    Poisoned,
    /// The physics failed.
    Sim(sim::SimError),
}

impl Failed {
    fn into_py(self) -> PyErr {
        match self {
            Self::Poisoned => PyRuntimeError::new_err("the simulation failed in another thread"),
            Self::Sim(e) => sim_error(e),
        }
    }
}

impl Simulation {
    fn lock_unattached(&self) -> Result<MutexGuard<'_, sim::Simulation>, Failed> {
        self.inner.lock().map_err(|_| Failed::Poisoned)
    }

    fn lock(&self) -> PyResult<MutexGuard<'_, sim::Simulation>> {
        self.lock_unattached().map_err(Failed::into_py)
    }
}

#[pymethods]
impl Simulation {
    #[new]
    #[pyo3(signature = (config, head=(0.0, 0.0), heading=None))]
    fn new(py: Python<'_>, config: &str, head: (f64, f64), heading: Option<f64>) -> PyResult<Self> {
        let physics = parse(config)?.physics;
        let heading = match heading {
            Some(h) => h,
            None => py
                .detach(|| calibrate_heading(&physics))
                .map_err(sim_error)?,
        };
        let start = StartPose {
            head: DVec2::new(head.0, head.1),
            heading,
        };
        let inner = sim::Simulation::new(physics, start).map_err(sim_error)?;
        Ok(Self {
            inner: Mutex::new(inner),
        })
    }

    /// step(steps=1): advances `steps` steps of the configuration's time step, with the
    /// interpreter's lock released. Raises RuntimeError if the physics blows up, and
    /// KeyboardInterrupt at Ctrl-C (within 2000 steps).
    #[pyo3(signature = (steps=1))]
    fn step(&self, py: Python<'_>, steps: u64) -> PyResult<()> {
        let mut left = steps;
        while left > 0 {
            let now = left.min(STEPS_PER_LOOK);
            // The simulation's lock is taken and given back with the interpreter's released,
            // so that a thread reading the simulation meanwhile (which holds the
            // interpreter's) never waits on a thread that waits for it.
            py.detach(|| {
                let mut sim = self.lock_unattached()?;
                (0..now).try_for_each(|_| sim.step()).map_err(Failed::Sim)
            })
            .map_err(Failed::into_py)?;
            left -= now;
            py.check_signals()?;
        }
        Ok(())
    }

    /// Simulated time, s.
    #[getter]
    fn time(&self) -> PyResult<f64> {
        Ok(self.lock()?.time())
    }

    /// Steps taken.
    #[getter]
    fn steps(&self) -> PyResult<u64> {
        Ok(self.lock()?.steps())
    }

    /// The time step, s.
    #[getter]
    fn dt(&self) -> PyResult<f64> {
        Ok(self.lock()?.config().integrator.dt)
    }

    /// Number of segments, head first.
    #[getter]
    fn segments(&self) -> PyResult<usize> {
        Ok(self.lock()?.shapes().len())
    }

    /// The physics it runs, as configuration JSON (the `physics` object).
    #[getter]
    fn physics(&self) -> PyResult<String> {
        serde_json::to_string(self.lock()?.config()).map_err(value_error)
    }

    /// Each segment's pose now: float64 bytes of `(x, z, axis_x, axis_z)` per segment, head
    /// first: its centre in m and its axis's unit vector toward the head.
    fn poses<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyBytes>> {
        let sim = self.lock()?;
        let values = (0..sim.shapes().len()).flat_map(|k| {
            let (c, a) = sim.segment_pose(k);
            [c.x, c.y, a.x, a.y]
        });
        Ok(f64_bytes(py, values.collect::<Vec<f64>>()))
    }

    /// Each segment centre's velocity now: float64 bytes of `(vx, vz)` per segment, m/s.
    fn velocities<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyBytes>> {
        let sim = self.lock()?;
        let values = (0..sim.shapes().len()).flat_map(|k| sim.segment_velocity(k).to_array());
        Ok(f64_bytes(py, values.collect::<Vec<f64>>()))
    }

    /// The ground's force on each segment at its current velocity: float64 bytes of
    /// `(fx, fz)` per segment, N.
    fn ground_forces<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyBytes>> {
        let sim = self.lock()?;
        let values = (0..sim.shapes().len()).flat_map(|k| sim.ground_force(k).to_array());
        Ok(f64_bytes(py, values.collect::<Vec<f64>>()))
    }

    /// Each joint's measured angle, joint 1 (behind the head) first, rad: float64 bytes.
    fn joint_angles<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyBytes>> {
        let sim = self.lock()?;
        let joints = sim.shapes().len().saturating_sub(1);
        Ok(f64_bytes(
            py,
            (1..=joints)
                .map(|k| sim.joint_angle(k))
                .collect::<Vec<f64>>(),
        ))
    }

    /// Each servo's torque over the last step, joint 1 first, N m (empty for engines whose
    /// joints follow the gait exactly): float64 bytes.
    fn servo_torques<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyBytes>> {
        Ok(f64_bytes(py, self.lock()?.servo_torques().to_vec()))
    }

    /// The head point (nose disc's centre), the nose tip and the tail tip, `(x, z)` in m.
    fn ends(&self) -> PyResult<[(f64, f64); 3]> {
        let sim = self.lock()?;
        let pair = |p: DVec2| (p.x, p.y);
        Ok([sim.head(), sim.nose_tip(), sim.tail_tip()].map(pair))
    }

    /// The posts' contacts over the last step: a list of dicts with `segment` (0 at the head),
    /// `post` (its index), `force` (on the segment, `(fx, fz)` in N) and `point` (the mean
    /// contact point, `(x, z)` in m).
    fn contacts<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let sim = self.lock()?;
        let list = PyList::empty(py);
        for c in sim.contacts() {
            let d = PyDict::new(py);
            d.set_item("segment", c.segment)?;
            d.set_item("post", c.post)?;
            d.set_item("force", (c.force.x, c.force.y))?;
            d.set_item("point", (c.point.x, c.point.y))?;
            list.append(d)?;
        }
        Ok(list)
    }

    /// The posts, `(x, z, r)` in m, in the layout's order.
    fn posts(&self) -> PyResult<Vec<(f64, f64, f64)>> {
        let sim = self.lock()?;
        Ok(sim
            .posts()
            .iter()
            .map(|p| (p.centre.x, p.centre.y, p.radius))
            .collect())
    }
}
