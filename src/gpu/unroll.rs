//! Unrolls the shader's loops of fixed trip count before the source reaches the driver.
//!
//! lavapipe's NIR pipeline (Mesa 22.3) unrolls no loop itself. An array indexed by a loop counter
//! then stays in memory, and since the driver cannot know that the counter is the same in all
//! of its SIMD lanes, it loads and stores each element lane by lane, behind a test of each lane's
//! mask. LLVM unrolls those loops later, but the lane-by-lane code remains: it was three fifths
//! of the shader's time (`perf` on the JIT code: scalar `mov`, `test`, `jne` and `vpinsrd`).
//! Written out with constant indices, the arrays are split into scalars and kept in registers.
//!
//! A loop is unrolled when it reads exactly `for (var X = A; X < B; X++) {`, with `A` and `B`
//! integer literals (`3u`) or `u32` constants declared in the source (`const N: u32 = 9u;`), and
//! its body neither leaves it (`break`, `continue`, `return`) nor assigns `X`. Each pass becomes
//! a block `{ let X = Ku; ... }`, so the body reads as it did. Inner loops are unrolled first.

use std::collections::HashMap;

/// The source with every loop of fixed trip count written out pass by pass.
pub fn unroll_fixed_loops(src: &str) -> String {
    let consts = u32_constants(src);
    unroll(src, &consts)
}

/// `const NAME: u32 = Vu;` declarations, by name.
fn u32_constants(src: &str) -> HashMap<String, u32> {
    src.lines()
        .filter_map(|line| {
            let rest = line.trim().strip_prefix("const ")?;
            let (name, value) = rest.split_once(": u32 = ")?;
            Some((name.to_string(), parse_literal(value.strip_suffix(';')?)?))
        })
        .collect()
}

fn parse_literal(s: &str) -> Option<u32> {
    s.trim().strip_suffix('u')?.parse().ok()
}

/// A fixed loop's header: its variable and bounds, and the length of the text up to its `{`.
struct Header {
    var: String,
    start: u32,
    end: u32,
    len: usize,
}

/// The header at the start of `s`, if it is a fixed loop's.
fn header(s: &str, consts: &HashMap<String, u32>) -> Option<Header> {
    let rest = s.strip_prefix("for (var ")?;
    let close = rest.find(") {")?;
    let inner = &rest[..close];
    let mut parts = inner.split("; ");
    let (var, start) = parts.next()?.split_once(" = ")?;
    let cond = parts.next()?;
    let step = parts.next()?;
    if parts.next().is_some() || step != format!("{var}++") {
        return None;
    }
    let end = cond.strip_prefix(var)?.strip_prefix(" < ")?;
    let value = |t: &str| parse_literal(t).or_else(|| consts.get(t).copied());
    let is_ident = !var.is_empty() && var.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
    if !is_ident {
        return None;
    }
    Some(Header { var: var.to_string(), start: value(start)?, end: value(end)?, len: "for (var ".len() + close + 3 })
}

/// The length of the block that starts just after an opening `{`, up to and without its `}`.
pub(super) fn block_len(s: &str) -> Option<usize> {
    let mut depth = 1usize;
    for (i, c) in s.char_indices() {
        match c {
            '{' => depth += 1,
            '}' => {
                depth -= 1;
                if depth == 0 {
                    return Some(i);
                }
            }
            _ => {}
        }
    }
    None
}

/// The text after each occurrence of `word` in `s` as a whole identifier.
fn after_word<'a>(s: &'a str, word: &'a str) -> impl Iterator<Item = &'a str> {
    let ident = |c: char| c.is_ascii_alphanumeric() || c == '_';
    s.match_indices(word).filter_map(move |(i, _)| {
        let before = s[..i].chars().next_back().is_none_or(|c| !ident(c));
        let after = &s[i + word.len()..];
        (before && after.chars().next().is_none_or(|c| !ident(c))).then_some(after)
    })
}

/// Whether a loop body may be written out pass by pass: it does not leave the loop, and its
/// variable is never assigned (`X = `, `X op= `, `X++`, `X--`; a comparison `X == ` is a read).
fn unrollable(body: &str, var: &str) -> bool {
    let leaves = ["break", "continue", "return"].iter().any(|w| after_word(body, w).next().is_some());
    let assigns = after_word(body, var).any(|rest| {
        let rest = rest.trim_start();
        let compound = ["+=", "-=", "*=", "/=", "%=", "&=", "|=", "^=", "<<=", ">>=", "++", "--"];
        (rest.starts_with('=') && !rest.starts_with("==")) || compound.iter().any(|op| rest.starts_with(op))
    });
    !leaves && !assigns
}

fn unroll(src: &str, consts: &HashMap<String, u32>) -> String {
    let mut out = String::with_capacity(src.len() * 2);
    let mut rest = src;
    while let Some(at) = rest.find("for (var ") {
        out.push_str(&rest[..at]);
        rest = &rest[at..];
        let found = header(rest, consts).and_then(|h| block_len(&rest[h.len..]).map(|n| (h, n)));
        let Some((h, n)) = found else {
            out.push_str("for (var ");
            rest = &rest["for (var ".len()..];
            continue;
        };
        let body = unroll(&rest[h.len..h.len + n], consts);
        if unrollable(&body, &h.var) {
            out.push_str(&format!("{{ // {} from {} to {}, unrolled", h.var, h.start, h.end));
            for k in h.start..h.end {
                out.push_str(&format!("\n{{ let {} = {k}u;{body}}}", h.var));
            }
            out.push_str("\n}");
        } else {
            out.push_str(&rest[..h.len]);
            out.push_str(&body);
            out.push('}');
        }
        rest = &rest[h.len + n + 1..];
    }
    out.push_str(rest);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fixed_loops_are_written_out_with_constant_indices() {
        let src = "const N: u32 = 2u;\nfn f() {\n    for (var i = 0u; i < N; i++) {\n        for (var j = 1u; j < 3u; j++) {\n            a[i][j] = 1.0;\n        }\n    }\n}\n";
        let out = unroll_fixed_loops(src);
        assert!(!out.contains("for (var"), "{out}");
        assert_eq!(out.matches("let i = 0u;").count(), 1, "{out}");
        assert_eq!(out.matches("let i = 1u;").count(), 1, "{out}");
        assert_eq!(out.matches("let j = 1u;").count(), 2, "{out}");
        assert_eq!(out.matches("let j = 2u;").count(), 2, "{out}");
        assert_eq!(out.matches("a[i][j] = 1.0;").count(), 4, "{out}");
    }

    #[test]
    fn loops_that_leave_or_run_to_a_runtime_bound_are_kept() {
        let src = "fn f() {\n    for (var i = 0u; i < n; i++) {\n        x += 1.0;\n    }\n    for (var i = 0u; i < 4u; i++) {\n        if x > 1.0 { break; }\n    }\n    for (var it = 0u; it < 60u && r < 0.0; it++) {\n        r = 1.0;\n    }\n}\n";
        assert_eq!(unroll_fixed_loops(src), src);
    }

    /// A body that compares the variable (the shader's `if m == j` selections) reads it; one
    /// that assigns it in any form is kept as a loop.
    #[test]
    fn a_comparison_of_the_variable_is_no_assignment() {
        let src = "fn f() {\n    for (var m = 0u; m < 2u; m++) {\n        if m == j { x = a[m]; }\n    }\n}\n";
        let out = unroll_fixed_loops(src);
        assert!(!out.contains("for (var"), "{out}");
        assert_eq!(out.matches("if m == j { x = a[m]; }").count(), 2, "{out}");
        for assign in ["m = 1u;", "m += 1u;", "m++;", "m <<= 1u;"] {
            let src = format!("fn f() {{\n    for (var m = 0u; m < 2u; m++) {{\n        {assign}\n    }}\n}}\n");
            assert_eq!(unroll_fixed_loops(&src), src, "{assign}");
        }
    }
}
