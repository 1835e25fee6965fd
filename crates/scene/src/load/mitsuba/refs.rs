//! Object ids and `<ref id="..."/>`: every object element with an `id`, found anywhere in the
//! scene, can be referred to by id in place of a nested object of the same class.

use super::props::PROPERTY_TAGS;
use super::xml::Element;
use crate::error::SceneError;
use std::collections::HashMap;

/// The scene's objects by id.
pub struct Objects<'a> {
    by_id: HashMap<&'a str, &'a Element>,
}

impl<'a> Objects<'a> {
    /// Every object with an `id` under `root`; an id used twice is an error at its second use.
    pub fn collect(root: &'a Element) -> Result<Self, SceneError> {
        let mut objects = Self {
            by_id: HashMap::new(),
        };
        objects.visit(root)?;
        Ok(objects)
    }

    fn visit(&mut self, el: &'a Element) -> Result<(), SceneError> {
        for child in &el.children {
            if PROPERTY_TAGS.contains(&child.tag.as_str()) || child.tag == "ref" {
                continue;
            }
            if let Some(id) = child.attr("id")
                && let Some(first) = self.by_id.insert(id, child)
            {
                return Err(child.error(format!(
                    "the id `{id}` is already used by the <{}> at line {}",
                    first.tag, first.line
                )));
            }
            self.visit(child)?;
        }
        Ok(())
    }

    /// `el` itself, or the object a `<ref>` names, which must be a `<class>`.
    pub fn resolve(&self, el: &'a Element, class: &str) -> Result<&'a Element, SceneError> {
        if el.tag != "ref" {
            return Ok(el);
        }
        let id = el.required("id", "a reference")?;
        let target = self
            .by_id
            .get(id)
            .ok_or_else(|| el.error(format!("<ref id=\"{id}\">: no object has the id `{id}`")))?;
        if target.tag == class {
            Ok(target)
        } else {
            Err(el.error(format!(
                "<ref id=\"{id}\"> names a <{}> (line {}), but a <{class}> belongs here",
                target.tag, target.line
            )))
        }
    }

    /// The class a `<ref>` child refers to (the tag of its target), if it resolves.
    pub fn class_of(&self, el: &'a Element) -> Option<&'a str> {
        if el.tag == "ref" {
            let id = el.attr("id")?;
            self.by_id.get(id).map(|t| t.tag.as_str())
        } else {
            Some(el.tag.as_str())
        }
    }
}
