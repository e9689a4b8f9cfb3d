//! The desktop build of the lab.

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
        Box::new(|cc| Ok(Box::new(app::LabApp::new(cc, None)))),
    )
}
