//! Dotted field paths into a scenario's TOML value, e.g. `controller.touchdown.step` or
//! `obstacles[0].size[2]`: parsed once, then applied to the base scenario's table before the
//! scenario parser reads it, so every scenario field can be varied and a mistyped one is
//! refused by the parser's own error naming it.

use std::fmt;

/// One step of a [`FieldPath`].
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum Segment {
    /// A table key.
    Key(String),
    /// An array index (0-based).
    Index(usize),
}

/// A parsed field path: keys separated by `.`, array indices in brackets.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct FieldPath {
    text: String,
    segments: Vec<Segment>,
}

impl fmt::Display for FieldPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.text)
    }
}

/// The longest field path accepted (characters).
pub const MAX_PATH_LEN: usize = 256;

impl FieldPath {
    /// Parses `text`: `key(.key | [index])*`, keys of `A-Z a-z 0-9 _ -`.
    ///
    /// # Errors
    /// What is wrong with the path, naming it.
    pub fn parse(text: &str) -> Result<FieldPath, String> {
        let bad = |why: &str| Err(format!("field path `{text}`: {why}"));
        if text.is_empty() {
            return bad("must not be empty");
        }
        if text.len() > MAX_PATH_LEN {
            return bad("longer than 256 characters");
        }
        let mut segments = Vec::new();
        let mut rest = text;
        let mut expect_key = true;
        while !rest.is_empty() {
            if let Some(r) = rest.strip_prefix('[') {
                let Some(end) = r.find(']') else {
                    return bad("`[` without `]`");
                };
                let Ok(i) = r[..end].parse::<usize>() else {
                    return bad(&format!("`[{}]` is not an array index", &r[..end]));
                };
                if segments.is_empty() {
                    return bad("must start with a key");
                }
                segments.push(Segment::Index(i));
                rest = &r[end + 1..];
                expect_key = false;
                continue;
            }
            if !expect_key {
                match rest.strip_prefix('.') {
                    Some(r) => rest = r,
                    None => return bad("expected `.` or `[` after `]`"),
                }
            }
            let end = rest.find(['.', '[']).unwrap_or(rest.len());
            let key = &rest[..end];
            if key.is_empty()
                || !key
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-'))
            {
                return bad(&format!("`{key}` is not a key (A-Z a-z 0-9 _ -)"));
            }
            segments.push(Segment::Key(key.to_owned()));
            rest = &rest[end..];
            expect_key = false;
        }
        Ok(FieldPath {
            text: text.to_owned(),
            segments,
        })
    }

    /// The path as written.
    pub fn as_str(&self) -> &str {
        &self.text
    }

    /// The steps of the path.
    pub fn segments(&self) -> &[Segment] {
        &self.segments
    }

    /// Sets the field to `value` in `root`. Missing tables on the way are created and a
    /// missing last key is added (the scenario parser then refuses a field it does not know);
    /// an index must address an existing array element.
    ///
    /// # Errors
    /// An out-of-range index or a step into a value that is not a table or an array, naming
    /// the path and the step.
    pub fn set(&self, root: &mut toml::Table, value: toml::Value) -> Result<(), String> {
        let mut slot = RootOrValue::Root(root);
        let mut walked = String::new();
        for (k, seg) in self.segments.iter().enumerate() {
            let last = k + 1 == self.segments.len();
            let next: &mut toml::Value = match (slot, seg) {
                (RootOrValue::Root(t), Segment::Key(key))
                | (RootOrValue::Value(toml::Value::Table(t)), Segment::Key(key)) => {
                    let placeholder = if last {
                        toml::Value::Boolean(false)
                    } else {
                        toml::Value::Table(toml::Table::new())
                    };
                    t.entry(key.clone()).or_insert(placeholder)
                }
                (RootOrValue::Value(toml::Value::Array(a)), Segment::Index(i)) => {
                    let len = a.len();
                    match a.get_mut(*i) {
                        Some(v) => v,
                        None => {
                            return Err(format!(
                                "field `{self}`: index {i} out of range: `{walked}` has {len} element{}",
                                if len == 1 { "" } else { "s" }
                            ));
                        }
                    }
                }
                (RootOrValue::Value(other), seg) => {
                    let want = match seg {
                        Segment::Key(_) => "a table",
                        Segment::Index(_) => "an array",
                    };
                    return Err(format!(
                        "field `{self}`: `{walked}` is {} ({}), not {want}",
                        article(other.type_str()),
                        other
                    ));
                }
                (RootOrValue::Root(_), Segment::Index(_)) => {
                    return Err(format!("field `{self}`: must start with a key"));
                }
            };
            match seg {
                Segment::Key(key) if walked.is_empty() => walked.push_str(key),
                Segment::Key(key) => {
                    walked.push('.');
                    walked.push_str(key);
                }
                Segment::Index(i) => walked.push_str(&format!("[{i}]")),
            }
            if last {
                *next = value;
                return Ok(());
            }
            slot = RootOrValue::Value(next);
        }
        Ok(())
    }
}

fn article(type_name: &str) -> String {
    let vowel = type_name.starts_with(['a', 'e', 'i', 'o', 'u']);
    format!("{} {type_name}", if vowel { "an" } else { "a" })
}

/// Where a step of [`FieldPath::set`] stands: the root table or a value inside it.
enum RootOrValue<'a> {
    Root(&'a mut toml::Table),
    Value(&'a mut toml::Value),
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(text: &str) -> toml::Table {
        toml::from_str(text).unwrap()
    }

    #[test]
    fn parses_keys_and_indices() {
        let p = FieldPath::parse("obstacles[0].size[2]").unwrap();
        assert_eq!(
            p.segments(),
            [
                Segment::Key("obstacles".into()),
                Segment::Index(0),
                Segment::Key("size".into()),
                Segment::Index(2)
            ]
        );
        for bad in [
            "", "a..b", "[0]", "a[x]", "a[0", "a]b", ".a", "a.", "a b", "a[0]b",
        ] {
            assert!(FieldPath::parse(bad).is_err(), "{bad:?} was accepted");
        }
    }

    #[test]
    fn sets_nested_fields_and_creates_missing_tables() {
        let mut t = table("[controller]\nmode = \"stock\"\n[[obstacles]]\nsize = [0.1, 0.2, 0.03]");
        FieldPath::parse("obstacles[0].size[2]")
            .unwrap()
            .set(&mut t, toml::Value::Float(0.05))
            .unwrap();
        FieldPath::parse("controller.touchdown.step")
            .unwrap()
            .set(&mut t, toml::Value::Float(0.02))
            .unwrap();
        let want = table(
            "[controller]\nmode = \"stock\"\ntouchdown = { step = 0.02 }\n\
             [[obstacles]]\nsize = [0.1, 0.2, 0.05]",
        );
        assert_eq!(t, want);
    }

    #[test]
    fn out_of_range_index_and_wrong_container_are_errors_naming_the_path() {
        let mut t = table("[[obstacles]]\nsize = [0.1, 0.2, 0.03]\n[command]\nvx = 0.05");
        let e = FieldPath::parse("obstacles[1].size[2]")
            .unwrap()
            .set(&mut t, toml::Value::Float(0.05))
            .unwrap_err();
        assert_eq!(
            e,
            "field `obstacles[1].size[2]`: index 1 out of range: `obstacles` has 1 element"
        );
        let e = FieldPath::parse("obstacles[0].size[3]")
            .unwrap()
            .set(&mut t, toml::Value::Float(0.05))
            .unwrap_err();
        assert!(
            e.contains("index 3 out of range: `obstacles[0].size` has 3 elements"),
            "{e}"
        );
        let e = FieldPath::parse("command.vx.y")
            .unwrap()
            .set(&mut t, toml::Value::Float(0.05))
            .unwrap_err();
        assert_eq!(
            e,
            "field `command.vx.y`: `command.vx` is a float (0.05), not a table"
        );
        let e = FieldPath::parse("command[0]")
            .unwrap()
            .set(&mut t, toml::Value::Float(0.05))
            .unwrap_err();
        assert!(e.contains("`command` is a table"), "{e}");
    }
}
