//! The parser of the registry table, shared by the build script (which generates the Rust
//! list from it) and the crate's tests.

/// One line of the registry.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Row {
    pub model_identifier: String,
    pub package: String,
    pub model: String,
}

fn is_identifier(text: &str) -> bool {
    let mut chars = text.chars();
    chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// The rows of `text`: `#` starts a comment, blank lines are skipped, every other line is
/// `<model identifier> <package> <model>` separated by spaces. The error names the line.
pub fn parse(text: &str) -> Result<Vec<Row>, String> {
    let mut rows: Vec<Row> = Vec::new();
    for (k, line) in text.lines().enumerate() {
        let line_no = k + 1;
        let content = line.split('#').next().unwrap_or_default();
        let columns: Vec<&str> = content.split_whitespace().collect();
        let row = match columns.as_slice() {
            [] => continue,
            [id, package, model] => Row {
                model_identifier: (*id).to_owned(),
                package: (*package).to_owned(),
                model: (*model).to_owned(),
            },
            other => {
                return Err(format!(
                    "line {line_no}: {} columns, expected 3 (model identifier, package, model): {line:?}",
                    other.len()
                ));
            }
        };
        if !is_identifier(&row.model_identifier) {
            return Err(format!(
                "line {line_no}: model identifier {:?} must be a C and Rust identifier (letters, digits, _)",
                row.model_identifier
            ));
        }
        if row.package.is_empty()
            || !row
                .package
                .chars()
                .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '-')
        {
            return Err(format!(
                "line {line_no}: package {:?} must be a cargo package name of lower-case letters, digits and -",
                row.package
            ));
        }
        if !row.model.split("::").all(is_identifier) {
            return Err(format!(
                "line {line_no}: model {:?} must be a Rust type path (a::b::Model)",
                row.model
            ));
        }
        if let Some(previous) = rows
            .iter()
            .find(|r| r.model_identifier == row.model_identifier || r.package == row.package)
        {
            return Err(format!(
                "line {line_no}: {} / {} is already registered as {} / {}",
                row.model_identifier, row.package, previous.model_identifier, previous.package
            ));
        }
        rows.push(row);
    }
    if rows.is_empty() {
        return Err("no FMU registered".to_owned());
    }
    Ok(rows)
}

/// `QuadrotorTool` -> `quadrotor_tool`: the name of an FMU's tests.
pub fn snake_case(model_identifier: &str) -> String {
    let mut out = String::new();
    let mut previous_lower = false;
    for c in model_identifier.chars() {
        if c.is_ascii_uppercase() && previous_lower {
            out.push('_');
        }
        previous_lower = c.is_ascii_lowercase() || c.is_ascii_digit();
        out.push(c.to_ascii_lowercase());
    }
    out
}
