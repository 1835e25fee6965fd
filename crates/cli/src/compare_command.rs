//! `radiant compare A.exr B.exr`: error metrics of A against the reference B.

use clap::Args;
use radiant_render::compare::compare_images;
use radiant_render::output::exr::read_exr;
use std::path::PathBuf;

/// Arguments of `radiant compare`.
#[derive(Args)]
pub struct CompareArgs {
    /// The image under test (EXR).
    test: PathBuf,
    /// The reference image (EXR).
    reference: PathBuf,
    /// Print one JSON object instead of text.
    #[arg(long)]
    json: bool,
}

/// Run `radiant compare`; the error is one line for stderr.
pub fn run(args: &CompareArgs) -> Result<(), String> {
    let (test, _) = read_exr(&args.test).map_err(|e| e.to_string())?;
    let (reference, _) = read_exr(&args.reference).map_err(|e| e.to_string())?;
    let c = compare_images(&test, &reference).map_err(|e| {
        format!(
            "{} against {}: {e}",
            args.test.display(),
            args.reference.display()
        )
    })?;
    let (tm, rm) = (c.test_mean, c.reference_mean);
    if args.json {
        println!(
            "{{\"rmse\": {:e}, \"rel_mse\": {:e}, \"mean_absolute_error\": {:e}, \"test_mean\": [{:e}, {:e}, {:e}], \"reference_mean\": [{:e}, {:e}, {:e}]}}",
            c.rmse, c.rel_mse, c.mean_absolute_error, tm.x, tm.y, tm.z, rm.x, rm.y, rm.z
        );
    } else {
        println!("RMSE      {:.6e}", c.rmse);
        println!("relMSE    {:.6e}", c.rel_mse);
        println!("MAE       {:.6e}", c.mean_absolute_error);
        println!("mean A    {:.6} {:.6} {:.6}", tm.x, tm.y, tm.z);
        println!("mean B    {:.6} {:.6} {:.6}", rm.x, rm.y, rm.z);
    }
    Ok(())
}
