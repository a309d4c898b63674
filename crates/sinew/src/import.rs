//! `sinew import`: an OpenSim `.osim` model into a sinew model directory
//! (`<stem>.urdf`, `<stem>.yaml`, `README.md`, the `.osim` itself and the
//! overlay), checked by loading it back.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result};
use sinew_import::{Options, Overlay};

/// Options of `sinew import`.
#[derive(Debug, Clone, clap::Args)]
pub struct ImportArgs {
    /// The OpenSim model (.osim, OpenSim 4.x format).
    pub model: PathBuf,
    /// Output directory (created if missing).
    #[arg(long)]
    pub out: PathBuf,
    /// Leave out what sinew does not model (listed in README.md and the YAML's `import.left_out`) instead of refusing.
    #[arg(long)]
    pub allow_partial: bool,
    /// Overlay YAML naming the bodies that become flexible bones (default: `<out>/overlay.yaml` if it exists).
    #[arg(long)]
    pub overlay: Option<PathBuf>,
}

/// Runs `sinew import`; returns the summary to print.
pub fn import_command(args: &ImportArgs) -> Result<String> {
    let start = Instant::now();
    let stem = args.model.file_stem().map(|s| s.to_string_lossy().into_owned()).context("the model path has no file name")?;
    let source_name = args.model.file_name().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    let kept_overlay = args.out.join("overlay.yaml");
    let overlay_path = args.overlay.clone().or_else(|| kept_overlay.is_file().then(|| kept_overlay.clone()));
    let overlay = overlay_path.as_deref().map(Overlay::read).transpose()?;
    let mut options = Options::new(&stem, &source_name);
    options.allow_partial = args.allow_partial;
    options.overlay = overlay;
    let picture = format!("{stem}.png");
    options.picture = args.out.join(&picture).is_file().then_some(picture);
    let out = sinew_import::import_file(&args.model, &options)?;
    std::fs::create_dir_all(&args.out).with_context(|| format!("creating {}", args.out.display()))?;
    let yaml_path = args.out.join(format!("{stem}.yaml"));
    write(&args.out.join(format!("{stem}.urdf")), &out.urdf)?;
    write(&yaml_path, &out.yaml)?;
    write(&args.out.join("README.md"), &out.readme)?;
    copy_unless_same(&args.model, &args.out.join(&source_name))?;
    if let Some(o) = &options.overlay {
        copy_unless_same(&o.file, &kept_overlay)?;
    }
    let model = sinew_model::load(&yaml_path).with_context(|| format!("the imported model {} does not load", yaml_path.display()))?;
    let r = &out.report;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "imported {} into {}: {} bodies, {} coordinates ({} generalized), {} muscles; {} elements translated, {} approximated, {} left out",
        args.model.display(),
        yaml_path.display(),
        model.bodies.len(),
        model.coordinates.len(),
        model.n_coords,
        model.muscles.len(),
        r.translated().count(),
        r.approximated().count(),
        r.left_out().count()
    );
    for (e, why) in r.left_out() {
        let _ = writeln!(s, "  left out: {} `{}` (line {}): {why}", e.kind, e.name, e.line);
    }
    let _ = writeln!(s, "  wall time {:.3} s (read, translate, write, load back)", start.elapsed().as_secs_f64());
    Ok(s)
}

fn write(path: &Path, text: &str) -> Result<()> {
    std::fs::write(path, text).with_context(|| format!("writing {}", path.display()))
}

/// Copies `from` to `to` unless they are the same file.
fn copy_unless_same(from: &Path, to: &Path) -> Result<()> {
    let same = match (from.canonicalize(), to.canonicalize()) {
        (Ok(a), Ok(b)) => a == b,
        _ => false,
    };
    if !same {
        std::fs::copy(from, to).with_context(|| format!("copying {} to {}", from.display(), to.display()))?;
    }
    Ok(())
}
