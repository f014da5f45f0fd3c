//! Takes out of a build's shader source the code that build can never run, before the source
//! reaches the driver.
//!
//! A build's parts are `const HAS_...: bool` constants (`gpu::Variant`), and the code of a part
//! a build lacks sits behind `if` conditions that read them. The driver folds those branches
//! away, but only after it has inlined every call in them: lavapipe (Mesa 22.3) spent three
//! quarters of a pipeline's four seconds on code that it then removed (docs/performance.md,
//! "The shader's start"). The compiled program is the same either way.
//!
//! The pass works on the text, as `unroll` does, and relies on the shader's layout: functions
//! start with `fn` at the start of a line, and no `if` condition spans lines. It folds
//! - conditions: `&&`, `||`, `!` and parentheses over the constants, over functions that only
//!   `return` such a condition, and over `let` bindings of one, each evaluated with the
//!   short-circuit of WGSL, and never dropping a function call that might be evaluated;
//! - `if`/`else if`/`else` chains whose conditions fold to a constant;
//! - then functions that nothing calls any more.
//!
//! Anything it cannot read (a condition of another form) it leaves as written.

use std::collections::HashMap;

/// The source with the branches its constants rule out and the functions left uncalled
/// removed; `entry_point` is kept.
pub fn prune_dead_code(src: &str, entry_point: &str) -> String {
    let mut known: HashMap<String, bool> = src
        .lines()
        .filter_map(|line| {
            let rest = line.trim().strip_prefix("const ")?;
            let (name, value) = rest.split_once(": bool = ")?;
            Some((name.to_string(), value.strip_suffix(';')?.parse().ok()?))
        })
        .collect();
    let mut s = src.to_string();
    loop {
        let learned = learn_constants(&s, &mut known);
        let folded = fold_branches(&mut s, &known);
        if !learned && !folded {
            break;
        }
    }
    drop_uncalled_functions(&mut s, entry_point);
    s
}

/// A condition's value: a constant, or what is left of it to evaluate at run time.
#[derive(Clone, Debug, PartialEq)]
enum Value {
    Known(bool),
    Open(String),
}

/// Names that fold to constants: functions whose body is `return C;` and `let NAME = C;`
/// bindings (a name used nowhere outside the function that binds it), with `C` a condition
/// that folds. Whether any was learned.
fn learn_constants(s: &str, known: &mut HashMap<String, bool>) -> bool {
    let mut learned = false;
    let functions = functions(s);
    for f in &functions {
        let text = &s[f.start..f.end];
        let call = format!("{}()", f.name);
        if !known.contains_key(&call)
            && let Some(rest) = text.split_once("-> bool {\n    return ").map(|(_, r)| r)
            && let Some(cond) = rest.strip_suffix(";\n}\n")
            && let Some(Value::Known(v)) = fold(cond, known)
        {
            known.insert(call, v);
            learned = true;
        }
        for line in text.lines() {
            let Some((name, cond)) = line.trim().strip_prefix("let ").and_then(|r| r.split_once(" = ")) else {
                continue;
            };
            let Some(cond) = cond.strip_suffix(';') else { continue };
            if known.contains_key(name) || !is_identifier(name) || !mentions_known(cond, known) {
                continue;
            }
            let bound_here_only = words(s).filter(|&(_, w)| w == name).all(|(at, _)| at >= f.start && at < f.end)
                && text.matches(&format!("let {name} ")).count() == 1;
            if bound_here_only && let Some(Value::Known(v)) = fold(cond, known) {
                known.insert(name.to_string(), v);
                learned = true;
            }
        }
    }
    learned
}

/// Replace the first `if` chain whose condition folds (or simplifies); whether one did.
/// Repeated by the caller until nothing changes.
fn fold_branches(s: &mut String, known: &HashMap<String, bool>) -> bool {
    let mut changed = false;
    let mut from = 0;
    while let Some(found) = s[from..].find("if ") {
        let at = from + found;
        from = at + 3;
        let before = s[..at].chars().next_back();
        if before.is_some_and(|c| c.is_alphanumeric() || c == '_') {
            continue;
        }
        let Some(line_end) = s[at..].find('\n').map(|i| at + i) else { break };
        let Some(open) = s[at..line_end].rfind(" {").map(|i| at + i + 1) else { continue };
        let cond = &s[at + 3..open - 1];
        if !mentions_known(cond, known) {
            continue;
        }
        let Some(value) = fold(cond, known) else { continue };
        let Some(close) = matching_brace(s, open) else { return changed };
        match value {
            Value::Open(rest) => {
                if rest != cond {
                    s.replace_range(at + 3..open - 1, &rest);
                    changed = true;
                }
            }
            Value::Known(true) => {
                // The body stays; every `else` after it goes.
                let mut end = close + 1;
                while let Some(else_open) = else_brace(s, end) {
                    let Some(else_close) = matching_brace(s, else_open) else { return changed };
                    end = else_close + 1;
                }
                let body = s[open..=close].to_string();
                s.replace_range(at..end, &body);
                changed = true;
            }
            Value::Known(false) => {
                let tail = close + 1;
                if s[tail..].starts_with(" else if ") {
                    // `if A {..} else if B {..}` with A false: `if B {..}`.
                    s.replace_range(at..tail + " else ".len(), "");
                } else if let Some(else_open) = else_brace(s, tail) {
                    let Some(else_close) = matching_brace(s, else_open) else { return changed };
                    let body = s[else_open..=else_close].to_string();
                    s.replace_range(at..=else_close, &body);
                } else {
                    s.replace_range(at..tail, "{}");
                }
                changed = true;
            }
        }
        from = at;
    }
    changed
}

/// The `{` of an `else {` (not an `else if`) right after `at`.
fn else_brace(s: &str, at: usize) -> Option<usize> {
    s[at..].starts_with(" else {").then_some(at + " else ".len())
}

/// The `}` that closes the `{` at `open`.
fn matching_brace(s: &str, open: usize) -> Option<usize> {
    super::unroll::block_len(&s[open + 1..]).map(|len| open + 1 + len)
}

/// A function's name and the span of its text, from `fn` to its closing `}`.
struct Function {
    name: String,
    start: usize,
    end: usize,
}

fn functions(s: &str) -> Vec<Function> {
    let mut out = Vec::new();
    let mut at = 0;
    while let Some(i) = s[at..].find("\nfn ") {
        let start = at + i + 1;
        let name: String = s[start + 3..].chars().take_while(|&c| c.is_alphanumeric() || c == '_').collect();
        let Some(end) = s[start..].find('{').and_then(|j| matching_brace(s, start + j)).map(|j| j + 2) else {
            break;
        };
        out.push(Function { name, start, end });
        at = end - 1;
    }
    out
}

/// Remove every function whose name is not called outside its own text, until none is left.
fn drop_uncalled_functions(s: &mut String, entry_point: &str) {
    loop {
        let functions = functions(s);
        let definitions: std::collections::HashSet<usize> = functions.iter().map(|f| f.start + 3).collect();
        let called: std::collections::HashSet<&str> = words(s)
            .filter(|&(at, w)| s[at + w.len()..].starts_with('(') && !definitions.contains(&at))
            .map(|(_, w)| w)
            .collect();
        let uncalled: Vec<(usize, usize)> = functions
            .iter()
            .filter(|f| f.name != entry_point && !called.contains(f.name.as_str()))
            .map(|f| (f.start, f.end))
            .collect();
        if uncalled.is_empty() {
            return;
        }
        for &(start, end) in uncalled.iter().rev() {
            s.replace_range(start..end, "");
        }
    }
}

/// Every identifier-like word with its position.
fn words(s: &str) -> impl Iterator<Item = (usize, &str)> {
    let bytes = s.as_bytes();
    let is_word = |b: u8| b.is_ascii_alphanumeric() || b == b'_';
    let mut i = 0;
    std::iter::from_fn(move || {
        while i < bytes.len() && !is_word(bytes[i]) {
            i += 1;
        }
        if i >= bytes.len() {
            return None;
        }
        let start = i;
        while i < bytes.len() && is_word(bytes[i]) {
            i += 1;
        }
        Some((start, &s[start..i]))
    })
}

fn is_identifier(s: &str) -> bool {
    !s.is_empty() && s.chars().all(|c| c.is_alphanumeric() || c == '_')
}

fn mentions_known(cond: &str, known: &HashMap<String, bool>) -> bool {
    words(cond).any(|(at, w)| {
        known.contains_key(w) || (cond[at + w.len()..].starts_with("()") && known.contains_key(&format!("{w}()")))
    })
}

/// `cond` folded over `known`, or `None` where it is not of the form this pass reads.
fn fold(cond: &str, known: &HashMap<String, bool>) -> Option<Value> {
    let tokens = tokenize(cond)?;
    let mut parser = Parser { tokens: &tokens, at: 0, known };
    let v = parser.or()?;
    (parser.at == tokens.len()).then_some(v)
}

#[derive(Clone, Debug, PartialEq)]
enum Token<'a> {
    And,
    Or,
    Not,
    Open,
    Close,
    Atom(&'a str),
}

/// `&&`, `||`, `!`, grouping parentheses, and atoms: whatever lies between them (a comparison,
/// a call with its arguments, a name).
fn tokenize(c: &str) -> Option<Vec<Token<'_>>> {
    let b = c.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        match b[i] {
            b' ' => i += 1,
            b'&' if b.get(i + 1) == Some(&b'&') => {
                out.push(Token::And);
                i += 2;
            }
            b'|' if b.get(i + 1) == Some(&b'|') => {
                out.push(Token::Or);
                i += 2;
            }
            b'!' if b.get(i + 1) != Some(&b'=') => {
                out.push(Token::Not);
                i += 1;
            }
            b'(' => {
                out.push(Token::Open);
                i += 1;
            }
            b')' => {
                out.push(Token::Close);
                i += 1;
            }
            _ => {
                let start = i;
                let mut depth = 0i32;
                while i < b.len() {
                    match b[i] {
                        b'(' | b'[' => depth += 1,
                        b')' | b']' if depth == 0 => break,
                        b')' | b']' => depth -= 1,
                        b'&' | b'|' if depth == 0 && b.get(i + 1) == Some(&b[i]) => break,
                        _ => {}
                    }
                    i += 1;
                }
                let atom = c[start..i].trim();
                if atom.is_empty() || depth != 0 {
                    return None;
                }
                out.push(Token::Atom(atom));
            }
        }
    }
    Some(out)
}

struct Parser<'a, 'b> {
    tokens: &'b [Token<'a>],
    at: usize,
    known: &'b HashMap<String, bool>,
}

impl<'a> Parser<'a, '_> {
    fn peek(&self) -> Option<Token<'a>> {
        self.tokens.get(self.at).cloned()
    }

    fn or(&mut self) -> Option<Value> {
        let mut v = self.and()?;
        while self.peek() == Some(Token::Or) {
            self.at += 1;
            let w = self.and()?;
            v = combine(v, w, true);
        }
        Some(v)
    }

    fn and(&mut self) -> Option<Value> {
        let mut v = self.not()?;
        while self.peek() == Some(Token::And) {
            self.at += 1;
            let w = self.not()?;
            v = combine(v, w, false);
        }
        Some(v)
    }

    fn not(&mut self) -> Option<Value> {
        match self.peek()? {
            Token::Not => {
                self.at += 1;
                Some(match self.not()? {
                    Value::Known(b) => Value::Known(!b),
                    Value::Open(e) => Value::Open(format!("!{}", group(&e))),
                })
            }
            Token::Open => {
                self.at += 1;
                let v = self.or()?;
                (self.peek() == Some(Token::Close)).then_some(())?;
                self.at += 1;
                Some(match v {
                    Value::Open(e) => Value::Open(format!("({e})")),
                    known => known,
                })
            }
            Token::Atom(a) => {
                self.at += 1;
                Some(match self.known.get(a) {
                    Some(&b) => Value::Known(b),
                    None => Value::Open(a.to_string()),
                })
            }
            _ => None,
        }
    }
}

/// `a && b` (`or` false) or `a || b` (`or` true), short-circuit: `b` is not evaluated when `a`
/// decides, and an undecided `a` that calls a function is kept even where `b` decides.
fn combine(a: Value, b: Value, or: bool) -> Value {
    let op = if or { "||" } else { "&&" };
    match (a, b) {
        (Value::Known(x), _) if x == or => Value::Known(or),
        (Value::Known(_), b) => b,
        (Value::Open(a), Value::Known(y)) if y == or && !a.contains('(') => Value::Known(or),
        (Value::Open(a), Value::Known(y)) if y == or => Value::Open(format!("{a} {op} {y}")),
        (Value::Open(a), Value::Known(_)) => Value::Open(a),
        (Value::Open(a), Value::Open(b)) => Value::Open(format!("{a} {op} {b}")),
    }
}

/// `e` as an operand of `!`: in parentheses unless it is one name, call or group.
fn group(e: &str) -> String {
    let simple = e.chars().all(|c| c.is_alphanumeric() || "_.[]".contains(c))
        || (e.starts_with('(') && e.ends_with(')') && matching_paren_is_last(e));
    if simple { e.to_string() } else { format!("({e})") }
}

fn matching_paren_is_last(e: &str) -> bool {
    let mut depth = 0i32;
    for (i, c) in e.char_indices() {
        match c {
            '(' => depth += 1,
            ')' => {
                depth -= 1;
                if depth == 0 {
                    return i == e.len() - 1;
                }
            }
            _ => {}
        }
    }
    false
}

#[cfg(test)]
mod tests {
    use super::*;

    const SRC: &str = "const HAS_A: bool = false;
const HAS_B: bool = true;

fn has_a() -> bool {
    return HAS_A && flag != 0u;
}

fn only_a() -> f32 {
    return 1.0;
}

fn only_b() -> f32 {
    return 2.0;
}

fn entry() {
    let a_on = HAS_A && method == 2u;
    if a_on {
        x = only_a();
    } else {
        x = only_b();
    }
    if has_a() {
        x = only_a();
    }
    if HAS_B && y > 0.0 {
        x = 3.0;
    }
    if !HAS_B || z() {
        x = 4.0;
    } else if w {
        x = 5.0;
    }
}
";

    #[test]
    fn folds_the_constants_and_drops_what_only_dead_branches_called() {
        let out = prune_dead_code(SRC, "entry");
        assert!(!out.contains("only_a"), "{out}");
        assert!(!out.contains("fn has_a"), "{out}");
        assert!(out.contains("x = only_b();"), "{out}");
        assert!(out.contains("if y > 0.0 {"), "{out}");
        assert!(out.contains("if z() {"), "{out}");
        assert!(out.contains("} else if w {"), "{out}");
    }

    #[test]
    fn a_call_that_might_run_is_never_folded_away() {
        let known = HashMap::from([("HAS_A".to_string(), false), ("HAS_B".to_string(), true)]);
        assert_eq!(fold("f(x) && HAS_A", &known), Some(Value::Open("f(x) && false".into())));
        assert_eq!(fold("y && HAS_A", &known), Some(Value::Known(false)));
        assert_eq!(fold("HAS_A && f(x)", &known), Some(Value::Known(false)));
        assert_eq!(fold("!(HAS_A || g) && h", &known), Some(Value::Open("!(g) && h".into())));
        assert_eq!(fold("(a + b) > c", &known), None);
    }
}
