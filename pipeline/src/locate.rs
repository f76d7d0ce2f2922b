//! Where each field of a YAML text is: field path (`driveline.gears[2].module_mm`, as
//! serde_path_to_error writes it) to line and column, so that errors found after parsing —
//! by the plan's checks across fields — still point at the text.

use std::collections::HashMap;
use yaml_rust2::parser::{Event, MarkedEventReceiver, Parser};
use yaml_rust2::scanner::Marker;

/// A place in the text, both counted from 1.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Location {
    /// Line.
    pub line: usize,
    /// Column.
    pub column: usize,
}

/// Field paths of a YAML document and where each key (or list item) starts.
#[derive(Debug, Clone, Default)]
pub struct FieldLocations {
    places: HashMap<String, Location>,
}

impl FieldLocations {
    /// Index `text`; a text that does not parse gives an empty index (the parser proper reports
    /// the syntax error).
    pub fn of(text: &str) -> Self {
        let mut index = Indexer::default();
        if Parser::new_from_str(text).load(&mut index, false).is_err() {
            return Self::default();
        }
        Self {
            places: index.places,
        }
    }

    /// Where `path` is, or the nearest enclosing field that is in the text.
    pub fn find(&self, path: &str) -> Option<Location> {
        let mut path = path;
        loop {
            if let Some(&l) = self.places.get(path) {
                return Some(l);
            }
            path = &path[..path.rfind(['.', '['])?];
        }
    }
}

enum Container {
    /// A mapping: the path of its current key, once read.
    Mapping { path: String, key: Option<String> },
    /// A sequence: the index of the next item.
    Sequence { path: String, next: usize },
}

#[derive(Default)]
struct Indexer {
    stack: Vec<Container>,
    places: HashMap<String, Location>,
}

impl Indexer {
    /// The path of the value that starts now (a scalar, mapping or sequence), advancing the
    /// enclosing container; `None` for a mapping key.
    fn next_value(&mut self, mark: Marker, scalar: Option<&str>) -> Option<String> {
        let here = Location {
            line: mark.line(),
            column: mark.col() + 1,
        };
        match self.stack.last_mut() {
            None => Some(String::new()),
            Some(Container::Mapping { path, key }) => match key.take() {
                Some(k) => Some(k),
                None => {
                    let name = scalar.unwrap_or_default();
                    let full = if path.is_empty() {
                        name.to_string()
                    } else {
                        format!("{path}.{name}")
                    };
                    self.places.insert(full.clone(), here);
                    *key = Some(full);
                    None
                }
            },
            Some(Container::Sequence { path, next }) => {
                let full = format!("{path}[{next}]");
                *next += 1;
                self.places.insert(full.clone(), here);
                Some(full)
            }
        }
    }
}

impl MarkedEventReceiver for Indexer {
    fn on_event(&mut self, event: Event, mark: Marker) {
        match event {
            Event::Scalar(value, ..) => {
                self.next_value(mark, Some(&value));
            }
            Event::Alias(..) => {
                self.next_value(mark, None);
            }
            Event::MappingStart(..) => {
                if let Some(path) = self.next_value(mark, None) {
                    self.stack.push(Container::Mapping { path, key: None });
                }
            }
            Event::SequenceStart(..) => {
                if let Some(path) = self.next_value(mark, None) {
                    self.stack.push(Container::Sequence { path, next: 0 });
                }
            }
            Event::MappingEnd | Event::SequenceEnd => {
                self.stack.pop();
            }
            _ => {}
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = "name: x\ndriveline:\n  preset: shao2022\n  gears:\n    - {}\n    - {}\n    - module_mm: 6.5\n";

    #[test]
    fn paths_point_at_their_keys() {
        let l = FieldLocations::of(TEXT);
        assert_eq!(l.find("name"), Some(Location { line: 1, column: 1 }));
        assert_eq!(
            l.find("driveline.preset"),
            Some(Location { line: 3, column: 3 })
        );
        assert_eq!(
            l.find("driveline.gears[2].module_mm"),
            Some(Location { line: 7, column: 7 })
        );
    }

    #[test]
    fn a_path_not_in_the_text_falls_back_to_its_nearest_parent() {
        let l = FieldLocations::of(TEXT);
        assert_eq!(
            l.find("driveline.gears[1].teeth"),
            Some(Location { line: 6, column: 7 })
        );
        assert_eq!(l.find("simulation.duration_s"), None);
    }
}
