//! Errors of model loading: every one names the file and the element, and says why.

use std::fmt;
use std::path::{Path, PathBuf};

/// A model file that could not be loaded.
#[derive(Debug, thiserror::Error)]
pub struct ModelError {
    /// The file (or `<string>` for text given directly).
    pub file: PathBuf,
    /// What is wrong.
    pub kind: ModelErrorKind,
}

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.file.display(), self.kind)
    }
}

impl ModelError {
    pub(crate) fn new(file: &Path, kind: ModelErrorKind) -> ModelError {
        ModelError { file: file.to_path_buf(), kind }
    }
}

/// What is wrong with a model file.
#[derive(Debug, thiserror::Error)]
pub enum ModelErrorKind {
    /// The file could not be read.
    #[error("cannot read the file: {0}")]
    Io(#[from] std::io::Error),
    /// The text is not well-formed XML.
    #[error("not valid XML: {0}")]
    Xml(String),
    /// The XML is not a URDF robot description.
    #[error("not a valid URDF: {0}")]
    Urdf(String),
    /// Two links or two joints share a name.
    #[error("duplicate {element} name '{name}'")]
    Duplicate {
        /// "link" or "joint".
        element: &'static str,
        /// The repeated name.
        name: String,
    },
    /// A joint refers to a link that does not exist.
    #[error("joint '{joint}': {role} link '{link}' does not exist")]
    MissingLink {
        /// The joint.
        joint: String,
        /// "parent" or "child".
        role: &'static str,
        /// The missing link.
        link: String,
    },
    /// The links do not form one tree.
    #[error("{0}")]
    Tree(String),
    /// A link's mass is negative or not finite.
    #[error("link '{link}': mass {mass} is negative or not finite")]
    Mass {
        /// The link.
        link: String,
        /// The rejected mass.
        mass: f64,
    },
    /// A link's inertia is not symmetric positive definite (or, for a massless link, zero).
    #[error("link '{link}': inertia is not positive definite ({reason})")]
    Inertia {
        /// The link.
        link: String,
        /// Why.
        reason: String,
    },
    /// A joint's parameters are invalid.
    #[error("joint '{joint}': {reason}")]
    Joint {
        /// The joint.
        joint: String,
        /// Why.
        reason: String,
    },
    /// A geometry element is invalid.
    #[error("link '{link}': collision {reason}")]
    Geometry {
        /// The link.
        link: String,
        /// Why.
        reason: String,
    },
    /// A collision mesh file is absent or unreadable.
    #[error("link '{link}': collision mesh '{mesh}' {reason}")]
    Mesh {
        /// The link.
        link: String,
        /// The mesh file as written in the URDF.
        mesh: String,
        /// Why it cannot be used.
        reason: String,
    },
    /// The robot is not a quadruped with three actuated joints per leg.
    #[error("not a quadruped: {0}")]
    Legs(String),
}
