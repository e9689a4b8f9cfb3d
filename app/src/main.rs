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
    // Ensembles run on every core but the one drawing the UI.
    let workers = std::thread::available_parallelism().map_or(1, |n| n.get().saturating_sub(1));
    eframe::run_native(
        "active-collisions-lab",
        options,
        Box::new(|cc| {
            let save: app::SaveFile = Box::new(|name: &str, bytes: &[u8], _mime: &str| {
                std::fs::write(name, bytes)
                    .map(|()| format!("Saved {name} in the working directory."))
                    .map_err(|e| format!("{name}: {e}"))
            });
            let startup = app::Startup {
                pool: Some(Box::new(app::pool::ThreadPool::new(workers))),
                save: Some(save),
                ..Default::default()
            };
            Ok(Box::new(app::LabApp::new(cc, None, startup)))
        }),
    )
}

/// In the browser the `web` crate is the entry point; this binary is desktop-only.
#[cfg(target_arch = "wasm32")]
fn main() {}
