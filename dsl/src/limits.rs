//! Limits checked on the raw text before parsing, so that no input can overflow the stack of
//! the recursive-descent parser or of the expression evaluator: parentheses nested at most
//! [`MAX_NESTING`] deep, at most [`MAX_SIGNS`] signs in a row, at most [`MAX_POWERS`] `^` in
//! one statement line (`^` is right-associative, so a chain recurses once per `^`), and a
//! source of at most [`MAX_SOURCE_BYTES`]. Comments and strings are skipped. The limits are
//! far above what a scenario writes and far below what overflows an 8 MiB main stack
//! (15,000 signs or 20,000 powers did).

use crate::error::{Result, ScenarioError};

/// Deepest nesting of parentheses (calls and grouping).
pub const MAX_NESTING: usize = 64;
/// Most signs (`-`, `+`) in a row.
pub const MAX_SIGNS: usize = 16;
/// Most `^` on one line.
pub const MAX_POWERS: usize = 64;
/// Largest scenario text (bytes).
pub const MAX_SOURCE_BYTES: usize = 16 << 20;

/// Refuses a text past any limit, located at the character that passes it.
pub fn check(src: &str) -> Result<()> {
    if src.len() > MAX_SOURCE_BYTES {
        return Err(ScenarioError::at(
            src,
            MAX_SOURCE_BYTES..MAX_SOURCE_BYTES,
            format!("the scenario is longer than {} MiB", MAX_SOURCE_BYTES >> 20),
            Some("read large data (bathymetry, motion tables) from files".into()),
        ));
    }
    let deep = |i: usize, what: String| {
        Err(ScenarioError::at(
            src,
            i..i + 1,
            format!("nested too deeply: {what}"),
            Some("write the expression in steps with `let`".into()),
        ))
    };
    let (mut depth, mut signs, mut powers) = (0usize, 0usize, 0usize);
    let (mut in_comment, mut in_string) = (false, false);
    let bytes = src.as_bytes();
    for (i, c) in src.char_indices() {
        if in_comment {
            if c == '\n' {
                in_comment = false;
                powers = 0;
            }
            continue;
        }
        if in_string {
            in_string = c != '"' && c != '\n';
            continue;
        }
        match c {
            '#' => in_comment = true,
            '/' if bytes.get(i + 1) == Some(&b'/') => in_comment = true,
            '"' => in_string = true,
            '\n' => powers = 0,
            '(' => {
                depth += 1;
                if depth > MAX_NESTING {
                    return deep(
                        i,
                        format!("more than {MAX_NESTING} parentheses inside each other"),
                    );
                }
            }
            ')' => depth = depth.saturating_sub(1),
            '^' => {
                powers += 1;
                if powers > MAX_POWERS {
                    return deep(i, format!("more than {MAX_POWERS} powers `^` on one line"));
                }
            }
            _ => {}
        }
        match c {
            '-' | '+' => {
                signs += 1;
                if signs > MAX_SIGNS {
                    return deep(i, format!("more than {MAX_SIGNS} signs in a row"));
                }
            }
            c if c.is_whitespace() => {}
            _ => signs = 0,
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn deep_text_is_refused_where_it_gets_too_deep() {
        let e = check(&format!("duration {}1 s", "-".repeat(15_000))).expect_err("signs");
        assert_eq!(e.column, 9 + MAX_SIGNS + 1, "{e}");
        let nested = format!("let a = {}1{}", "abs(".repeat(5_000), ")".repeat(5_000));
        let e = check(&nested).expect_err("parentheses");
        assert!(e.message.contains("parentheses"), "{e}");
        let e = check(&format!("let a = {}", vec!["2"; 20_000].join("^"))).expect_err("powers");
        assert!(e.message.contains("powers"), "{e}");
        // What scenarios write passes, comments and strings are not counted.
        check("let a = -(-(2 ^ 3) - +1) # ((((((((( ---------------------\n").expect("plain");
        check("let a = 1 // ((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((\n")
            .expect("comment");
        check(&format!("bathymetry from \"{}\"\n", "(".repeat(100))).expect("string");
    }
}
