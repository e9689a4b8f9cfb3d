//! Colours for egui from the palettes `sim::io::palette` shares with the CLI.

/// An egui colour from RGB bytes.
pub const fn rgb([r, g, b]: [u8; 3]) -> egui::Color32 {
    egui::Color32::from_rgb(r, g, b)
}
