//! The XML tree of a Mitsuba scene: roxmltree's parse turned into owned elements that carry the
//! file and line they came from, with `<include>` expanded and `$name` parameters substituted.

use super::defaults::Parameters;
use crate::error::SceneError;
use crate::load::files::FileSource;
use std::path::{Path, PathBuf};
use std::rc::Rc;

/// How deeply `<include>` may nest before the loader assumes a cycle.
pub const MAX_INCLUDE_DEPTH: usize = 16;

/// Most `<include>`s one load follows (a file that includes itself twice per level would
/// otherwise be read 2¹⁶ times before the depth guard stops it).
pub const MAX_INCLUDES: usize = 1024;

/// Most XML nodes one file may hold (a guard against pathological input).
const NODES_LIMIT: u32 = 10_000_000;

/// Deepest element nesting accepted (a scene needs a handful; the guard keeps the recursive
/// conversion's stack bounded).
pub const MAX_NESTING: usize = 64;

/// One XML element, after substitution.
///
/// Invariants: `line` is the 1-based line of the element's start tag in `file`; `uid` is unique
/// among all elements of one load (it keys per-object caches such as filed materials).
#[derive(Clone, Debug)]
pub struct Element {
    /// Tag name (`shape`, `float`, ...).
    pub tag: String,
    /// Attributes in document order, values with `$name` replaced.
    pub attrs: Vec<(String, String)>,
    /// Child elements in document order (text and comments are dropped).
    pub children: Vec<Element>,
    /// The file the element is in.
    pub file: Rc<PathBuf>,
    /// Its line in that file.
    pub line: usize,
    /// A number unique to this element within the load.
    pub uid: usize,
}

impl Element {
    /// The value of attribute `name`.
    pub fn attr(&self, name: &str) -> Option<&str> {
        self.attrs
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_str())
    }

    /// An error at this element's line.
    pub fn error(&self, message: impl Into<String>) -> SceneError {
        SceneError::line(self.file.as_path(), self.line, message)
    }

    /// The value of attribute `name`, or an error saying that `what` needs it.
    pub fn required(&self, name: &str, what: &str) -> Result<&str, SceneError> {
        self.attr(name).ok_or_else(|| {
            self.error(format!(
                "<{}> ({what}) needs a `{name}` attribute",
                self.tag
            ))
        })
    }
}

/// A parse error at its line, said plainly for the common cases.
fn xml_error(path: &Path, text: &str, e: &roxmltree::Error) -> SceneError {
    use roxmltree::Error as E;
    match e {
        E::UnexpectedCloseTag(expected, actual, pos) => SceneError::line(
            path,
            pos.row as usize,
            format!(
                "malformed XML: </{actual}> closes <{expected}>, which is still open \
                 (is a tag left unclosed?)"
            ),
        ),
        // roxmltree places these at 1:1; the problem is at the end of the file.
        E::UnclosedRootNode | E::UnexpectedEndOfStream => SceneError::line(
            path,
            text.lines().count().max(1),
            "malformed XML: the file ends before every tag is closed",
        ),
        _ => SceneError::line(path, e.pos().row as usize, format!("malformed XML: {e}")),
    }
}

/// Reads scene files and numbers their elements.
pub struct Reader<'a> {
    files: &'a dyn FileSource,
    next_uid: usize,
    includes: usize,
}

impl<'a> Reader<'a> {
    /// A reader over `files`.
    pub fn new(files: &'a dyn FileSource) -> Self {
        Self {
            files,
            next_uid: 0,
            includes: 0,
        }
    }

    /// Parse the scene file at `path` into its `<scene>` element, expanding includes and
    /// substituting `params` (to which the file's own `<default>`s are added).
    pub fn read_scene(
        &mut self,
        path: &Path,
        params: &mut Parameters,
        depth: usize,
    ) -> Result<Element, SceneError> {
        let bytes = self
            .files
            .read(path)
            .map_err(|e| SceneError::file(path, format!("cannot read scene file: {e}")))?;
        let text = std::str::from_utf8(&bytes)
            .map_err(|e| SceneError::file(path, format!("is not UTF-8 text: {e}")))?;
        let options = roxmltree::ParsingOptions {
            allow_dtd: false,
            nodes_limit: NODES_LIMIT,
            ..Default::default()
        };
        let doc = roxmltree::Document::parse_with_options(text, options)
            .map_err(|e| xml_error(path, text, &e))?;
        let root = doc.root_element();
        let file = Rc::new(path.to_path_buf());
        let line = |node: roxmltree::Node| doc.text_pos_at(node.range().start).row as usize;
        if root.tag_name().name() != "scene" {
            return Err(SceneError::line(
                path,
                line(root),
                format!(
                    "the root element is <{}>; a Mitsuba scene starts with <scene version=\"3.0.0\">",
                    root.tag_name().name()
                ),
            ));
        }
        params.add_defaults(&file, root, &doc)?;
        self.convert(root, &doc, &file, params, depth)
    }

    fn convert(
        &mut self,
        node: roxmltree::Node,
        doc: &roxmltree::Document,
        file: &Rc<PathBuf>,
        params: &mut Parameters,
        depth: usize,
    ) -> Result<Element, SceneError> {
        let line = doc.text_pos_at(node.range().start).row as usize;
        if node.ancestors().count() > MAX_NESTING {
            return Err(SceneError::line(
                file.as_path(),
                line,
                format!("elements nest more than {MAX_NESTING} deep"),
            ));
        }
        let attrs = node
            .attributes()
            .map(|a| {
                params
                    .substitute(a.value())
                    .map(|v| (a.name().to_owned(), v))
                    .map_err(|m| SceneError::line(file.as_path(), line, m))
            })
            .collect::<Result<Vec<_>, _>>()?;
        let mut element = Element {
            tag: node.tag_name().name().to_owned(),
            attrs,
            children: Vec::new(),
            file: Rc::clone(file),
            line,
            uid: self.next_uid,
        };
        self.next_uid += 1;
        for child in node.children().filter(|c| c.is_element()) {
            if child.tag_name().name() == "include" {
                let included = self.include(child, doc, file, params, depth)?;
                element.children.extend(included.children);
            } else if child.tag_name().name() != "default" {
                let converted = self.convert(child, doc, file, params, depth)?;
                element.children.push(converted);
            }
        }
        Ok(element)
    }

    /// `<include filename="..."/>`: the children of the named file's `<scene>`, resolved
    /// relative to the including file.
    fn include(
        &mut self,
        node: roxmltree::Node,
        doc: &roxmltree::Document,
        file: &Rc<PathBuf>,
        params: &mut Parameters,
        depth: usize,
    ) -> Result<Element, SceneError> {
        let line = doc.text_pos_at(node.range().start).row as usize;
        let at = |m: String| SceneError::line(file.as_path(), line, m);
        let name = node
            .attribute("filename")
            .ok_or_else(|| at("<include> needs a `filename` attribute".into()))?;
        let name = params.substitute(name).map_err(at)?;
        self.includes += 1;
        if self.includes > MAX_INCLUDES {
            return Err(at(format!(
                "<include filename=\"{name}\">: more than {MAX_INCLUDES} includes in one scene"
            )));
        }
        if depth + 1 > MAX_INCLUDE_DEPTH {
            return Err(at(format!(
                "<include filename=\"{name}\"> nests more than {MAX_INCLUDE_DEPTH} deep \
                 (does a file include itself?)"
            )));
        }
        let dir = file.parent().unwrap_or(Path::new(""));
        let path = dir.join(&name);
        self.read_scene(&path, params, depth + 1)
            .map_err(|e| match e.location {
                crate::error::Location::File if e.file == path => {
                    at(format!("<include filename=\"{name}\">: {}", e.message))
                }
                _ => e,
            })
    }
}
