//! The lines `trackdyn run` prints after its summary line in a run with vehicles: each
//! wheel's contact force extremes, its static load and how long it lost contact, and what the
//! vehicle tables' `static_load` and `unsprung_mass` are per.

use trackdyn::timedomain::{RunSummary, WheelSummary};

/// One line per wheel of `summary` (each starting with a newline), after a line saying what
/// `static_load` and `unsprung_mass` are per; empty without vehicles.
pub fn wheel_lines(summary: &RunSummary) -> String {
    let Some(first) = summary.wheels.first() else {
        return String::new();
    };
    let mut text = String::from(match first.rail {
        None => {
            "\nwheels (static_load and unsprung_mass are per wheel: the wheel on this one rail \
             is half a wheelset):"
        }
        Some(_) => {
            "\nwheels (static_load and unsprung_mass are per wheel: each wheelset has a wheel on \
             each rail and carries twice them):"
        }
    });
    for wheel in &summary.wheels {
        text.push_str("\n  ");
        text.push_str(&wheel_line(wheel));
    }
    text
}

/// `LABEL: contact force MIN to MAX kN (static S kN), contact kept | lost N steps (T ms)`.
fn wheel_line(w: &WheelSummary) -> String {
    let contact = if w.contact_lost_steps == 0 {
        "contact kept".to_string()
    } else {
        format!(
            "contact lost at {} step(s), {:.3} ms",
            w.contact_lost_steps,
            w.contact_lost_time * 1e3
        )
    };
    format!(
        "{}: contact force {:.1} to {:.1} kN (static {:.1} kN), {contact}",
        w.label,
        w.min_contact_force * 1e-3,
        w.max_contact_force * 1e-3,
        w.static_load * 1e-3
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn wheel(label: &str, rail: Option<usize>, lost: usize) -> WheelSummary {
        WheelSummary {
            label: label.into(),
            rail,
            static_load: 98.1e3,
            max_contact_force: 245.94e3,
            min_contact_force: if lost > 0 { 0.0 } else { 63.2e3 },
            contact_lost_steps: lost,
            contact_lost_time: lost as f64 * 2e-5,
        }
    }

    #[test]
    fn each_wheel_gets_a_line_in_kn_with_its_loss_of_contact() {
        let mut summary = RunSummary::default();
        assert_eq!(wheel_lines(&summary), "");
        summary.wheels = vec![wheel("vehicle[0] wheel 1", None, 630)];
        let text = wheel_lines(&summary);
        assert!(text.starts_with('\n'), "{text}");
        assert!(
            text.contains("per wheel") && text.contains("half a wheelset"),
            "{text}"
        );
        assert!(
            text.contains(
                "vehicle[0] wheel 1: contact force 0.0 to 245.9 kN (static 98.1 kN), contact \
                 lost at 630 step(s), 12.600 ms"
            ),
            "{text}"
        );
        summary.wheels = vec![
            wheel("vehicle[0] wheel 1 left", Some(0), 0),
            wheel("vehicle[0] wheel 1 right", Some(1), 0),
        ];
        let text = wheel_lines(&summary);
        assert_eq!(text.lines().count(), 4, "{text}");
        assert!(text.contains("carries twice them"), "{text}");
        assert!(
            text.contains(
                "wheel 1 right: contact force 63.2 to 245.9 kN (static 98.1 kN), contact kept"
            ),
            "{text}"
        );
    }
}
