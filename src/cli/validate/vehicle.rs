//! Vehicle–track interaction (`docs/models/vehicle.md`): a slow wheel's static load and Hertz
//! deflection, small roughness against the linear receptance theory, a dipped joint against
//! Jenkins' P2, and the convergence of a wheel flat's peak force.

use super::{Context, Failure, Section};
use trackdyn::validation::vehicle;

pub fn section(context: &Context) -> Result<Section, Failure> {
    Ok(Section {
        intro: "Vehicle checks: a wheel at 1 m/s on a smooth rail against its static load and \
                the Hertz deflection, 5 µm roughness with a linear contact against the linear \
                receptance theory with the Floquet rail receptance, a cosine dipped joint \
                against Jenkins' P2 formula, and the peak force of a 50 mm wheel flat under a \
                halved time step and a refined mesh; on the reference track of `docs/models/vehicle.md` \
                (`scenarios/dipped_joint_100kmh.toml`, `scenarios/wheel_flat_50mm.toml`); \
                tolerances and their reasons in `src/validation/vehicle.rs` (`Tolerances`)."
            .into(),
        rows: vehicle::vehicle_checks(context.quick)?,
        ..Default::default()
    })
}
