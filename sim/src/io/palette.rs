//! The colour ramp that the CLI's PNG maps and the app's heat map share, so they read alike.

/// A perceptual dark-to-bright colour ramp (black, purple, orange, pale yellow).
pub fn ramp(v: f64) -> [u8; 3] {
    const STOPS: [[f64; 3]; 5] = [
        [0.0, 0.0, 0.02],
        [0.34, 0.06, 0.43],
        [0.73, 0.21, 0.33],
        [0.98, 0.55, 0.04],
        [0.99, 1.0, 0.64],
    ];
    let x = v.clamp(0.0, 1.0) * (STOPS.len() - 1) as f64;
    let i = (x.floor() as usize).min(STOPS.len() - 2);
    let w = x - i as f64;
    let c = |k: usize| ((STOPS[i][k] * (1.0 - w) + STOPS[i + 1][k] * w) * 255.0).round() as u8;
    [c(0), c(1), c(2)]
}
