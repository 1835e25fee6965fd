//! Scene parameters: `<default name="..." value="..."/>` and the caller's overrides (the CLI's
//! `-D name=value`), substituted for `$name` in every attribute value.

use crate::error::SceneError;
use std::collections::HashMap;
use std::path::Path;

/// The parameters of one load.
///
/// Invariant: a value the caller defined is never replaced by a file's `<default>`.
#[derive(Clone, Debug, Default)]
pub struct Parameters {
    values: HashMap<String, String>,
}

impl Parameters {
    /// Parameters holding the caller's `defines`, each of which beats the file's defaults.
    pub fn new(defines: &[(String, String)]) -> Self {
        Self {
            values: defines.iter().cloned().collect(),
        }
    }

    /// Add the `<default>` children of `root` that the caller did not define.
    pub fn add_defaults(
        &mut self,
        file: &Path,
        root: roxmltree::Node,
        doc: &roxmltree::Document,
    ) -> Result<(), SceneError> {
        for node in root
            .children()
            .filter(|c| c.is_element() && c.tag_name().name() == "default")
        {
            let line = doc.text_pos_at(node.range().start).row as usize;
            let (Some(name), Some(value)) = (node.attribute("name"), node.attribute("value"))
            else {
                return Err(SceneError::line(
                    file,
                    line,
                    "<default> needs both `name` and `value` attributes",
                ));
            };
            if !is_identifier(name) {
                return Err(SceneError::line(
                    file,
                    line,
                    format!("<default name=\"{name}\">: a name is letters, digits and `_`"),
                ));
            }
            self.values
                .entry(name.to_owned())
                .or_insert_with(|| value.to_owned());
        }
        Ok(())
    }

    /// `text` with every `$name` replaced by its value. A `$` not followed by a name is kept.
    pub fn substitute(&self, text: &str) -> Result<String, String> {
        if !text.contains('$') {
            return Ok(text.to_owned());
        }
        let mut out = String::with_capacity(text.len());
        let mut rest = text;
        while let Some(i) = rest.find('$') {
            out.push_str(&rest[..i]);
            let after = &rest[i + 1..];
            let len = after
                .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
                .unwrap_or(after.len());
            if len == 0 {
                out.push('$');
            } else {
                let name = &after[..len];
                let value = self.values.get(name).ok_or_else(|| {
                    format!(
                        "`${name}` is not defined: add <default name=\"{name}\" value=\"...\"/> \
                         or pass -D {name}=VALUE"
                    )
                })?;
                out.push_str(value);
            }
            rest = &after[len..];
        }
        out.push_str(rest);
        Ok(out)
    }
}

fn is_identifier(name: &str) -> bool {
    !name.is_empty() && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn substitutes_names_and_keeps_lone_dollars() {
        let p = Parameters::new(&[("spp".into(), "64".into()), ("res_x".into(), "8".into())]);
        assert_eq!(p.substitute("$spp").unwrap(), "64");
        assert_eq!(p.substitute("a $res_x, $spp$").unwrap(), "a 8, 64$");
        assert_eq!(p.substitute("cost $ 5").unwrap(), "cost $ 5");
        let e = p.substitute("$resy").unwrap_err();
        assert!(e.contains("$resy") && e.contains("-D resy="), "{e}");
    }

    #[test]
    fn the_callers_defines_beat_the_files_defaults() {
        let text = r#"<scene><default name="spp" value="4"/><default name="w" value="9"/></scene>"#;
        let doc = roxmltree::Document::parse(text).unwrap();
        let mut p = Parameters::new(&[("spp".into(), "64".into())]);
        p.add_defaults(Path::new("s.xml"), doc.root_element(), &doc)
            .unwrap();
        assert_eq!(p.substitute("$spp $w").unwrap(), "64 9");
    }
}
