//! Name rules of ROS 2 interfaces (rosidl): packages, types, fields, constants.

/// `lower_snake`: starts with a lowercase letter, then lowercase letters, digits and single
/// underscores, not ending in an underscore.
pub fn is_lower_snake(name: &str) -> bool {
    snake_like(name, |c| c.is_ascii_lowercase())
}

/// `UPPER_SNAKE`, the rule for constants.
pub fn is_upper_snake(name: &str) -> bool {
    snake_like(name, |c| c.is_ascii_uppercase())
}

fn snake_like(name: &str, letter: impl Fn(char) -> bool) -> bool {
    let mut chars = name.chars();
    let Some(first) = chars.next() else {
        return false;
    };
    letter(first)
        && name
            .chars()
            .all(|c| letter(c) || c.is_ascii_digit() || c == '_')
        && !name.contains("__")
        && !name.ends_with('_')
}

/// `UpperCamel`, the rule for message type names.
pub fn is_type_name(name: &str) -> bool {
    let mut chars = name.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_uppercase())
        && chars.all(|c| c.is_ascii_alphanumeric())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn snake_names() {
        assert!(is_lower_snake("gap_m"));
        assert!(is_lower_snake("x2"));
        assert!(!is_lower_snake("Gap"));
        assert!(!is_lower_snake("gap__m"));
        assert!(!is_lower_snake("gap_"));
        assert!(!is_lower_snake("_gap"));
        assert!(!is_lower_snake(""));
        assert!(is_upper_snake("STAGE_IDLE"));
        assert!(!is_upper_snake("Stage"));
    }

    #[test]
    fn type_names() {
        assert!(is_type_name("MergeRisk"));
        assert!(is_type_name("UUID"));
        assert!(!is_type_name("mergeRisk"));
        assert!(!is_type_name("Merge_Risk"));
    }
}
