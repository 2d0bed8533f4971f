//! Located errors: every problem with a scenario names the byte span, line and column, with a
//! hint, and renders as a miette report with the file as a named source.

use miette::{GraphicalReportHandler, GraphicalTheme, LabeledSpan, MietteDiagnostic, NamedSource};
use std::ops::Range;

/// A problem in a scenario, located in its source.
#[derive(Clone, Debug, PartialEq)]
pub struct ScenarioError {
    /// What is wrong.
    pub message: String,
    /// How to fix it.
    pub help: Option<String>,
    /// Byte range in the source.
    pub span: Range<usize>,
    /// 1-based line of the span's start.
    pub line: usize,
    /// 1-based column (in characters) of the span's start.
    pub column: usize,
}

/// Result of the language's passes.
pub type Result<T> = std::result::Result<T, ScenarioError>;

/// 1-based (line, column) of byte offset `pos` in `src` (column counted in characters).
pub fn line_col(src: &str, pos: usize) -> (usize, usize) {
    let pos = pos.min(src.len());
    let mut line = 1;
    let mut start = 0;
    for (i, c) in src.char_indices() {
        if i >= pos {
            break;
        }
        if c == '\n' {
            line += 1;
            start = i + 1;
        }
    }
    let col = src.get(start..pos).map_or(1, |s| s.chars().count() + 1);
    (line, col)
}

impl ScenarioError {
    /// Error at `span` of `src`.
    pub fn at(
        src: &str,
        span: Range<usize>,
        message: impl Into<String>,
        help: Option<String>,
    ) -> Self {
        let start = span.start.min(src.len());
        let end = span.end.clamp(start, src.len());
        let (line, column) = line_col(src, start);
        ScenarioError {
            message: message.into(),
            help,
            span: start..end,
            line,
            column,
        }
    }

    /// Renders the error as a boxed report with file:line:column, the source lines, a caret
    /// under the span, and the hint. Colours are off unless `color`.
    pub fn render(&self, file_name: &str, src: &str, color: bool) -> String {
        let mut diag = MietteDiagnostic::new(format!(
            "{} ({}:{}:{})",
            self.message, file_name, self.line, self.column
        ));
        let len = (self.span.end - self.span.start)
            .max(1)
            .min(src.len().saturating_sub(self.span.start).max(1));
        diag = diag.with_label(LabeledSpan::at(
            self.span.start..self.span.start + len,
            "here",
        ));
        if let Some(h) = &self.help {
            diag = diag.with_help(h.clone());
        }
        let report = miette::Report::new(diag)
            .with_source_code(NamedSource::new(file_name, src.to_string()));
        let theme = if color {
            GraphicalTheme::unicode()
        } else {
            GraphicalTheme::unicode_nocolor()
        };
        let mut out = String::new();
        if GraphicalReportHandler::new_themed(theme)
            .render_report(&mut out, report.as_ref())
            .is_err()
        {
            out = format!(
                "{file_name}:{}:{}: {}",
                self.line, self.column, self.message
            );
        }
        out
    }
}

impl std::fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}:{}: {}", self.line, self.column, self.message)?;
        if let Some(h) = &self.help {
            write!(f, " (hint: {h})")?;
        }
        Ok(())
    }
}

impl std::error::Error for ScenarioError {}
