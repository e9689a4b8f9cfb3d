//! The desktop build of the lab: `cargo run -p app --release`.

#[cfg(not(target_arch = "wasm32"))]
fn main() -> eframe::Result {
    env_logger::init();
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_inner_size([1280.0, 800.0])
            .with_title("Active collisions lab"),
        ..Default::default()
    };
    eframe::run_native(
        "active-collisions-lab",
        options,
        Box::new(|cc| {
            Ok(Box::new(app::LabApp::new(
                cc,
                None,
                app::Startup::default(),
            )))
        }),
    )
}

/// In the browser the `web` crate is the entry point; this binary is desktop-only.
#[cfg(target_arch = "wasm32")]
fn main() {}
