//! The names a pipeline file gives that become file and folder names: ids (a run's name, a
//! drive mode's id), which are letters, digits, `-` and `_`, and a variant's folder, which may
//! also hold `.` but not begin with one, so that none of them leaves its folder.

/// Letters, digits, `-` and `_`, at least one: a drive mode's id, a run's name.
pub(crate) fn is_id(s: &str) -> bool {
    !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_')
}

/// A name that is one folder, on any system: letters, digits, `-`, `_` and `.`, not first.
pub(crate) fn is_folder_name(s: &str) -> bool {
    !s.is_empty()
        && !s.starts_with('.')
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.'))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ids_and_folder_names_never_leave_their_folder() {
        for id in ["pto540-g01", "paper_table5", "A1"] {
            assert!(is_id(id) && is_folder_name(id), "{id}");
        }
        for bad in ["", ".", "..", "a/b", "a b", "a\\b", "é"] {
            assert!(!is_id(bad) && !is_folder_name(bad), "{bad}");
        }
        assert!(!is_id("v1.2") && is_folder_name("v1.2"));
        assert!(!is_folder_name(".hidden"));
    }
}
