//! Located errors: every problem with a scenario names the byte span, line and column, with a
//! hint, and renders as a miette report with the file as a named source.

use miette::{GraphicalReportHandler, GraphicalTheme, LabeledSpan, MietteDiagnostic, NamedSource};
use std::ops::Range;

/// Longest source line shown whole in a report (characters, counted as bytes).
const MAX_SHOWN_LINE: usize = 1000;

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
        // The renderer cannot show a column past 65,535 (and a line that long says nothing
        // on a terminal): a long line is shown as a window around the error instead.
        let line_start = src[..self.span.start.min(src.len())]
            .rfind('\n')
            .map_or(0, |i| i + 1);
        let line_end = src[line_start..]
            .find('\n')
            .map_or(src.len(), |i| line_start + i);
        if line_end - line_start > MAX_SHOWN_LINE {
            return self.render_window(file_name, src, line_start..line_end, color);
        }
        self.render_in(file_name, file_name, src, self.span.clone(), color)
    }

    /// The report over a window of the long line `line` (about 80 characters either side of
    /// the error), with the real line and column in the message.
    fn render_window(&self, file_name: &str, src: &str, line: Range<usize>, color: bool) -> String {
        let floor = |mut i: usize| {
            while !src.is_char_boundary(i) {
                i -= 1;
            }
            i
        };
        let from = floor(self.span.start.saturating_sub(80).max(line.start));
        let to = floor((self.span.start + 80).min(line.end));
        let window = format!("…{}…", &src[from..to]);
        let start = self.span.start - from + '…'.len_utf8();
        let end = (self.span.end.min(to) - from + '…'.len_utf8()).max(start);
        let excerpt = format!("{file_name}, excerpt of line {}", self.line);
        self.render_in(file_name, &excerpt, &window, start..end, color)
    }

    /// The report of this error over `src` (shown as `source_name`), with its label at
    /// `span` of `src`.
    fn render_in(
        &self,
        file_name: &str,
        source_name: &str,
        src: &str,
        span: Range<usize>,
        color: bool,
    ) -> String {
        let mut diag = MietteDiagnostic::new(format!(
            "{} ({}:{}:{})",
            self.message, file_name, self.line, self.column
        ));
        let len = (span.end - span.start)
            .max(1)
            .min(src.len().saturating_sub(span.start).max(1));
        diag = diag.with_label(LabeledSpan::at(span.start..span.start + len, "here"));
        if let Some(h) = &self.help {
            diag = diag.with_help(h.clone());
        }
        let report = miette::Report::new(diag)
            .with_source_code(NamedSource::new(source_name, src.to_string()));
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
