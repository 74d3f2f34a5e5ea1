//! How the `oberon` binary's built-in processes start: the standard flags
//! (hub, token, name, mission, clock), the whole mission checked as the launcher
//! checks it, then the process's App on the framework with its section.

use oberon_app::args::StandardArgs;
use oberon_app::{App, Setup};

use super::mission::{self, Mission};

/// The flags every built-in process takes.
pub type VehicleArgs = StandardArgs;

/// Runs app `A` as `default_name` (or `--name`), its settings taken from
/// the checked mission (and the process's own flags) by `settings`: their
/// error ends the process before it joins the hub.
pub fn run_builtin<A: App>(
    args: &VehicleArgs,
    default_name: &str,
    settings: impl FnOnce(&Mission) -> anyhow::Result<A::Settings>,
) -> anyhow::Result<()> {
    let name = args.name_or(default_name);
    let _log = crate::logging::init(&name);
    let mission = mission::load(args.mission.as_deref())?;
    let settings = settings(&mission).map_err(|e| anyhow::anyhow!("{name}: {e:#}"))?;
    let setup = Setup::with_clock(
        args.client.options(&name)?,
        mission.info.time_scale,
        args.clock,
    );
    crate::runtime::block_on(oberon_app::run::<A>(
        setup,
        settings,
        crate::runtime::shutdown_signal(),
    ))??;
    Ok(())
}
