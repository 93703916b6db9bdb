//! Case errors: one line naming the file, the line, the element and what was expected.

use std::fmt;

/// An error in a case file or in a file the case refers to.
#[derive(Clone, Debug, PartialEq)]
pub struct CaseError {
    /// The file the error is in.
    pub file: String,
    /// 1-based line, 0 when the error concerns the whole file.
    pub line: usize,
    /// Element name, empty when not applicable.
    pub element: String,
    /// What is wrong and what was expected.
    pub message: String,
}

impl CaseError {
    /// An error at a line of a file, inside `element`.
    pub fn at(file: &str, line: usize, element: &str, message: String) -> Self {
        Self {
            file: file.to_string(),
            line,
            element: element.to_string(),
            message,
        }
    }
    /// An error about a whole file (unreadable, wrong format).
    pub fn file(file: &str, message: String) -> Self {
        Self {
            file: file.to_string(),
            line: 0,
            element: String::new(),
            message,
        }
    }
}

impl fmt::Display for CaseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file)?;
        if self.line > 0 {
            write!(f, ":{}", self.line)?;
        }
        if !self.element.is_empty() {
            write!(f, ": <{}>", self.element)?;
        }
        // Keep it to one line whatever the underlying message says.
        write!(f, ": {}", self.message.replace('\n', " "))
    }
}

impl std::error::Error for CaseError {}
