//! The driveline drawn from its network, one panel per gear position: rotors as boxes, gears as
//! circles sized by their teeth over a support hatch, couplings as lines, meshes as double lines,
//! the position's engaged couplings and loaded mesh in colour, what it leaves disengaged dashed,
//! its idle gears marked with their drag. A reviewer sees at a glance what was modelled.

use crate::figures::Figure;
use crate::report::escape;
use ptolife_stages::dynamics::network::{DrivelineNetwork, Element};
use std::fmt::Write as _;

/// Grid cell \[px\].
/// A white outline under a label, so that it reads over lines and boxes.
const HALO: &str = "stroke=\"white\" stroke-width=\"3\" paint-order=\"stroke\"";
const CELL_W: f64 = 104.0;
const CELL_H: f64 = 92.0;
const MARGIN: f64 = 34.0;
const ENGAGED: &str = "#0072b2";
const LOADED: &str = "#d55e00";
const IDLE: &str = "#777777";

/// The cell of every body: the engine first, then each body as the elements reach it, a shaft's
/// couplings before its meshes; a coupling's far body to the right (else below), a mesh's mate
/// below (else further right), never in a cell already taken.
fn layout(network: &DrivelineNetwork) -> Vec<(usize, usize)> {
    let n = network.bodies.len();
    let mut cell: Vec<Option<(usize, usize)>> = vec![None; n];
    let taken = |cell: &[Option<(usize, usize)>], at: (usize, usize)| cell.contains(&Some(at));
    let free_from = |cell: &[Option<(usize, usize)>], (c, r): (usize, usize)| {
        (c..)
            .map(|c| (c, r))
            .find(|&at| !taken(cell, at))
            .expect("a free cell")
    };
    let mut queue = std::collections::VecDeque::from([network.engine]);
    cell[network.engine] = Some((0, 0));
    let edges: Vec<(usize, usize, bool)> = network
        .couplings
        .iter()
        .map(|c| (c.bodies.0, c.bodies.1, false))
        .chain(network.meshes.iter().map(|m| (m.pinion, m.wheel, true)))
        .collect();
    while let Some(at) = queue.pop_front() {
        let (c, r) = cell[at].expect("placed before queued");
        for &(a, b, mesh) in &edges {
            let next = if a == at {
                b
            } else if b == at {
                a
            } else {
                continue;
            };
            if cell[next].is_some() {
                continue;
            }
            let place = if !mesh && !taken(&cell, (c + 1, r)) {
                (c + 1, r)
            } else if !taken(&cell, (c, r + 1)) {
                (c, r + 1)
            } else {
                free_from(&cell, (c, r + 1))
            };
            cell[next] = Some(place);
            // A shaft is laid out before what meshes with it: its couplings first.
            if mesh {
                queue.push_back(next);
            } else {
                queue.push_front(next);
            }
        }
    }
    // A body nothing reaches (the checks refuse one) goes on a row of its own.
    let rows = cell
        .iter()
        .flatten()
        .map(|&(_, r)| r + 1)
        .max()
        .unwrap_or(1);
    cell.iter()
        .enumerate()
        .map(|(i, c)| c.unwrap_or((i, rows)))
        .collect()
}

fn centre((c, r): (usize, usize), top: f64) -> (f64, f64) {
    (
        MARGIN + CELL_W * (c as f64 + 0.5),
        top + CELL_H * (r as f64 + 0.5),
    )
}

/// The schematic of `network`, a panel per gear position.
pub fn schematic(network: &DrivelineNetwork) -> Figure {
    let cells = layout(network);
    let columns = cells.iter().map(|&(c, _)| c + 1).max().unwrap_or(1) as f64;
    let rows = cells.iter().map(|&(_, r)| r + 1).max().unwrap_or(1) as f64;
    let panel_h = CELL_H * rows + 2.0 * MARGIN;
    let width = (CELL_W * columns + 2.0 * MARGIN).max(420.0);
    let height = panel_h * network.positions.len() as f64 + 28.0;
    let mut svg = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{width:.0}\" height=\"{height:.0}\" \
         viewBox=\"0 0 {width:.0} {height:.0}\" font-family=\"sans-serif\" font-size=\"11\">\n\
         <rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n\
         <text x=\"{MARGIN}\" y=\"18\" font-size=\"12\">engaged coupling <tspan fill=\"{ENGAGED}\">━</tspan>, \
         loaded mesh <tspan fill=\"{LOADED}\">═</tspan>, idle <tspan fill=\"{IDLE}\">━</tspan>, \
         disengaged <tspan fill=\"{IDLE}\">╌</tspan></text>\n"
    );
    let radius = |teeth: u32| 9.0 + 21.0 * (f64::from(teeth) / 70.0).min(1.0);
    for (p, position) in network.positions.iter().enumerate() {
        let top = 28.0 + panel_h * p as f64;
        let driveline = network.driveline(p).ok();
        let loaded: Vec<String> = driveline.as_ref().map_or_else(Vec::new, |d| {
            d.loaded_meshes
                .iter()
                .map(|&m| d.meshes[m].name.clone())
                .collect()
        });
        let _ = writeln!(
            svg,
            "<text x=\"{MARGIN}\" y=\"{:.0}\" font-size=\"13\" font-weight=\"bold\">position {}</text>",
            top + 18.0,
            escape(&position.id)
        );
        // Drawn last, over the bodies, with a white halo: a short coupling's label would
        // otherwise run under the box at its end, a gear's name under a mesh's lines.
        let mut labels = Vec::new();
        let shiftable = |e: Element| network.positions.iter().any(|p| p.engaged.contains(&e));
        let engaged = |e: Element| !shiftable(e) || position.engaged.contains(&e);
        for (i, c) in network.couplings.iter().enumerate() {
            let (a, b) = (
                centre(cells[c.bodies.0], top),
                centre(cells[c.bodies.1], top),
            );
            let on = engaged(Element::Coupling(i));
            let style = if on {
                format!("stroke=\"{ENGAGED}\" stroke-width=\"3\"")
            } else {
                format!("stroke=\"{IDLE}\" stroke-width=\"1.5\" stroke-dasharray=\"5 4\"")
            };
            let _ = writeln!(
                svg,
                "<line x1=\"{:.1}\" y1=\"{:.1}\" x2=\"{:.1}\" y2=\"{:.1}\" {style}/>",
                a.0, a.1, b.0, b.1,
            );
            labels.push(format!(
                "<text x=\"{:.1}\" y=\"{:.1}\" fill=\"{}\" font-size=\"10\" {HALO}>{}</text>",
                // A third of the way from the first body, so that two couplings into one body
                // keep their labels apart.
                a.0 + 0.35 * (b.0 - a.0) + 5.0,
                a.1 + 0.35 * (b.1 - a.1) - 5.0,
                if on { ENGAGED } else { IDLE },
                escape(&c.name)
            ));
        }
        for (i, m) in network.meshes.iter().enumerate() {
            let (a, b) = (centre(cells[m.pinion], top), centre(cells[m.wheel], top));
            let on = engaged(Element::Mesh(i));
            let colour = if loaded.contains(&m.name) {
                LOADED
            } else {
                IDLE
            };
            let dash = if on { "" } else { " stroke-dasharray=\"5 4\"" };
            for offset in [-3.0, 3.0] {
                let _ = writeln!(
                    svg,
                    "<line x1=\"{:.1}\" y1=\"{:.1}\" x2=\"{:.1}\" y2=\"{:.1}\" stroke=\"{colour}\" stroke-width=\"2\"{dash}/>",
                    a.0 + offset,
                    a.1,
                    b.0 + offset,
                    b.1
                );
            }
            labels.push(format!(
                "<text x=\"{:.1}\" y=\"{:.1}\" fill=\"{colour}\" font-size=\"10\" {HALO}>{}</text>",
                0.5 * (a.0 + b.0) + 7.0,
                0.5 * (a.1 + b.1) + 4.0,
                escape(&m.name)
            ));
        }
        for (id, body) in network.bodies.iter().enumerate() {
            let (x, y) = centre(cells[id], top);
            let name = escape(&body.name);
            match &body.gear {
                Some(g) => {
                    let r = radius(g.geometry.teeth);
                    // The support to ground: a hatch under the gear.
                    let ground = y + r + 6.0;
                    let _ = writeln!(
                        svg,
                        "<line x1=\"{x:.1}\" y1=\"{:.1}\" x2=\"{x:.1}\" y2=\"{ground:.1}\" stroke=\"#444\"/>\
                         <line x1=\"{:.1}\" y1=\"{ground:.1}\" x2=\"{:.1}\" y2=\"{ground:.1}\" stroke=\"#444\"/>\
                         <circle cx=\"{x:.1}\" cy=\"{y:.1}\" r=\"{r:.1}\" fill=\"#f4f4f4\" stroke=\"#222\" stroke-width=\"1.5\"/>\
                         <text x=\"{x:.1}\" y=\"{:.1}\" text-anchor=\"middle\" {HALO}>{name}</text>\
                         <text x=\"{:.1}\" y=\"{:.1}\" font-size=\"9\" fill=\"#555\">z {}</text>",
                        y + r,
                        x - 8.0,
                        x + 8.0,
                        y - r - 4.0,
                        x + r + 3.0,
                        y + r,
                        g.geometry.teeth
                    );
                }
                None => {
                    let _ = writeln!(
                        svg,
                        "<rect x=\"{:.1}\" y=\"{:.1}\" width=\"64\" height=\"26\" fill=\"#f4f4f4\" stroke=\"#222\" stroke-width=\"1.5\"/>\
                         <text x=\"{x:.1}\" y=\"{:.1}\" text-anchor=\"middle\">{name}</text>",
                        x - 32.0,
                        y - 13.0,
                        y + 4.0
                    );
                }
            }
        }
        for label in labels {
            let _ = writeln!(svg, "{label}");
        }
        for (k, drag) in position.drags.iter().enumerate() {
            let (x, y) = centre(cells[drag.body], top);
            // Several drags on one body stack, a line each.
            let above = position.drags[..k]
                .iter()
                .filter(|d| d.body == drag.body)
                .count() as f64;
            let _ = writeln!(
                svg,
                "<text x=\"{:.1}\" y=\"{:.1}\" font-size=\"9\" fill=\"{IDLE}\">drag {} N·m</text>",
                x + 14.0,
                y - 22.0 + 10.0 * above,
                drag.torque_nm
            );
        }
    }
    svg.push_str("</svg>\n");
    Figure {
        id: "schematic",
        caption: "The driveline as modelled, a panel per gear position: engaged couplings and the \
                  loaded mesh in colour, what the position leaves disengaged dashed, supports \
                  hatched under each gear"
            .into(),
        svg,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ptolife_stages::dynamics::shao2022::Shao2022Parameters;

    #[test]
    fn the_papers_gearbox_is_laid_out_in_two_shafts_and_each_panel_colours_its_path() {
        let network = Shao2022Parameters::default().network();
        let cells = layout(&network);
        // engine —clutch— gear1 —shaft— gear2 on the top row; gears 3 and 4 under their mates;
        // gear 5 and the load below gear 3.
        assert_eq!(
            cells,
            [(0, 0), (1, 0), (2, 0), (1, 1), (2, 1), (1, 2), (2, 2)]
        );
        let f = schematic(&network);
        assert_eq!(f.svg.matches("position pto").count(), 2);
        // One loaded mesh per panel, drawn as two lines; the sleeve not engaged dashed.
        assert_eq!(
            f.svg.matches(&format!("stroke=\"{LOADED}\"")).count(),
            2 * 2
        );
        assert_eq!(f.svg.matches("stroke-dasharray").count(), 2);
        assert!(f.svg.contains(">sleeve-540<") && f.svg.contains("drag 2 N·m"));
    }
}
