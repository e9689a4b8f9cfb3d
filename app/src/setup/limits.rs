//! What the lab can run without freezing: a set-up's calibrating free run runs on the UI
//! thread, so the lab refuses set-ups that would take too many steps (links, imports and the
//! remembered set-up alike).

/// The most physics steps a set-up's calibrating free run may take here: more would freeze
/// the page (the calibration runs seven undulation periods on the UI thread).
const MAX_SETUP_STEPS: f64 = 2.0e5;

/// Whether `config` can run in the lab without freezing it, or why not.
pub fn affordable(config: &sim::Config) -> Result<(), String> {
    let physics = &config.physics;
    let steps = 7.0 * physics.gait.period() / physics.integrator.dt;
    if steps > MAX_SETUP_STEPS {
        return Err(format!(
            "f = {} Hz with dt = {} s needs {steps:.0} steps to calibrate; the lab allows {MAX_SETUP_STEPS:.0} (use the scatter CLI for such runs)",
            physics.gait.frequency, physics.integrator.dt
        ));
    }
    Ok(())
}
