//! Share and export: the set-up as a link, the results as files (trials CSV, summary JSON, the
//! map as PNG, the set-up as JSON), and a set-up imported from JSON with a clear message on
//! error. The files are the ones `scatter` writes (`sim::io::export`).

use crate::host::startup::SaveFile;
use sim::experiment::ensemble::Ensemble;
use sim::experiment::trial::Setup;

/// A file asked for: its name, its contents (or why they could not be made), its MIME type.
type Export = (&'static str, Result<Vec<u8>, String>, &'static str);

/// The panel's state: the text being imported and the last outcome.
#[derive(Default)]
pub struct Share {
    import: String,
    outcome: Option<Result<String, String>>,
}

/// The map as PNG bytes.
fn map_png(setup: &Setup, ensemble: &Ensemble) -> Result<Vec<u8>, String> {
    let (w, h, rgb) = sim::io::export::map_rgb(ensemble, setup);
    png_bytes(w, h, png::ColorType::Rgb, &rgb)
}

/// An 8-bit image of `width` x `height` pixels, rows top first, as PNG bytes.
pub(crate) fn png_bytes(
    width: usize,
    height: usize,
    color: png::ColorType,
    pixels: &[u8],
) -> Result<Vec<u8>, String> {
    let mut bytes = Vec::new();
    let mut encoder = png::Encoder::new(&mut bytes, width as u32, height as u32);
    encoder.set_color(color);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder.write_header().map_err(|e| e.to_string())?;
    writer.write_image_data(pixels).map_err(|e| e.to_string())?;
    writer.finish().map_err(|e| e.to_string())?;
    Ok(bytes)
}

impl Share {
    /// Shows the panel. `page` is the lab's address without its query (for the link),
    /// `results` the ensemble so far. Returns a set-up the user imported, already validated.
    pub fn ui(
        &mut self,
        ui: &mut egui::Ui,
        config: &sim::Config,
        page: Option<&str>,
        results: Option<(&Setup, &Ensemble)>,
        save: Option<&mut SaveFile>,
    ) -> Option<sim::Config> {
        // The file asked for this frame: name, contents, MIME type.
        let set_up_file = self.link_buttons(ui, config, page);
        let results_file = results_buttons(ui, config, results);
        if let Some(file) = results_file.or(set_up_file) {
            self.save_file(file, save);
        }
        let loaded = self.import_ui(ui);
        self.outcome_label(ui);
        loaded
    }

    /// Shows *Copy link* (which copies it at once) and *Set-up JSON*; returns the set-up's
    /// file when it is asked for.
    fn link_buttons(
        &mut self,
        ui: &mut egui::Ui,
        config: &sim::Config,
        page: Option<&str>,
    ) -> Option<Export> {
        let query = crate::host::link::to_query(config, true);
        let link = format!("{}?{query}", page.unwrap_or(""));
        let mut file: Option<Export> = None;
        ui.horizontal(|ui| {
            if ui
                .button("Copy link")
                .on_hover_text(
                    "A link that opens the lab with this whole set-up and runs its ensemble: \
                     the same seed gives the same trials.",
                )
                .clicked()
            {
                ui.ctx().copy_text(link.clone());
                self.outcome = Some(Ok("The link is on the clipboard.".into()));
            }
            if ui
                .button("Set-up JSON")
                .on_hover_text("The set-up as JSON, the format `scatter --config` reads.")
                .clicked()
            {
                let json = serde_json::to_string_pretty(config).map_err(|e| e.to_string());
                file = Some((
                    "setup.json",
                    json.map(String::into_bytes),
                    "application/json",
                ));
            }
        });
        file
    }

    /// Saves `file` through the host's `save`, and keeps how it went to show.
    fn save_file(&mut self, (name, bytes, mime): Export, save: Option<&mut SaveFile>) {
        self.outcome = Some(bytes.and_then(|bytes| match save {
            Some(save) => save(name, &bytes, mime),
            None => Err("this host cannot save files".into()),
        }));
    }

    /// Shows the import's text box and *Load set-up*; returns the set-up loaded, validated.
    fn import_ui(&mut self, ui: &mut egui::Ui) -> Option<sim::Config> {
        ui.label("Import a set-up: paste its JSON (from Set-up JSON or a scatter config).");
        ui.add(
            egui::TextEdit::multiline(&mut self.import)
                .desired_rows(3)
                .hint_text("{\"trials\": 200, \"seed\": 7}"),
        );
        let mut loaded = None;
        if ui.button("Load set-up").clicked() {
            match sim::Config::from_json(&self.import)
                .map_err(|e| e.to_string())
                .and_then(|c| crate::setup::limits::affordable(&c).map(|()| c))
            {
                Ok(config) => {
                    self.outcome = Some(Ok("Set-up loaded.".into()));
                    loaded = Some(config);
                }
                Err(why) => self.outcome = Some(Err(format!("Not loaded: {why}"))),
            }
        }
        loaded
    }

    /// Shows how the last copy, save or import went.
    fn outcome_label(&self, ui: &mut egui::Ui) {
        match &self.outcome {
            Some(Ok(text)) => {
                ui.weak(text);
            }
            Some(Err(why)) => {
                ui.colored_label(ui.visuals().error_fg_color, why);
            }
            None => {}
        }
    }
}

/// Shows the results' buttons (enabled once there are results); returns the file asked for.
fn results_buttons(
    ui: &mut egui::Ui,
    config: &sim::Config,
    results: Option<(&Setup, &Ensemble)>,
) -> Option<Export> {
    let mut file: Option<Export> = None;
    ui.add_enabled_ui(results.is_some(), |ui| {
        ui.horizontal(|ui| {
            if ui
                .button("Trials CSV")
                .on_hover_text("One row per trial, as `scatter ensemble` writes.")
                .clicked()
                && let Some((_, ensemble)) = results
            {
                let csv = sim::io::export::trials_csv(ensemble);
                file = Some(("trials.csv", Ok(csv.into_bytes()), "text/csv"));
            }
            if ui
                .button("Summary JSON")
                .on_hover_text("Statistics with bootstrap intervals, as `scatter ensemble` writes.")
                .clicked()
                && let Some((setup, ensemble)) = results
            {
                let summary = sim::io::export::summary_json(setup, ensemble, config.seed, 1000);
                let json = serde_json::to_string_pretty(&summary).map_err(|e| e.to_string());
                file = Some((
                    "summary.json",
                    json.map(String::into_bytes),
                    "application/json",
                ));
            }
            if ui
                .button("Map PNG")
                .on_hover_text("The probability map with the posts, the box and a colour bar.")
                .clicked()
                && let Some((setup, ensemble)) = results
            {
                file = Some(("map.png", map_png(setup, ensemble), "image/png"));
            }
        });
    });
    file
}
