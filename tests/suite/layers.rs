//! The modules of src/ in layers: no module uses one of a higher layer, and
//! no two modules use each other, directly or around a cycle. A module is a
//! top-level file or folder of src/; it uses another when its code names
//! `crate::X` (also in `use crate::{a, b}`).

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Each module's layer, lowest first; a module may use its own layer and
/// those below.
const LAYERS: [(&str, &[&str]); 4] = [
    (
        "core",
        &[
            "space",
            "geometry",
            "kernel",
            "domain",
            "materials",
            "density",
            "particles",
            "ranks",
            "neighbors",
            "neighbor_list",
            "effects",
            "solver",
            "snapshot",
            "table",
        ],
    ),
    ("input", &["scene", "init"]),
    ("analysis", &["exact", "gauges", "metrics"]),
    (
        "harness",
        &[
            "io",
            "memory",
            "simulation",
            "bench",
            "jobs",
            "refined",
            "case_store",
            "study",
            "report",
            "output",
            "vtk",
            "pictures",
        ],
    ),
];

#[test]
fn modules_form_layers_without_cycles() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let edges = module_edges(&src);
    let problems = check(&edges);
    assert!(
        problems.is_empty(),
        "the modules of src/ break their layers:\n  {}",
        problems.join("\n  ")
    );
}

#[test]
fn an_upward_reference_fails() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut edges = module_edges(&src);
    edges
        .entry("kernel".into())
        .or_default()
        .insert("study".into());
    let problems = check(&edges);
    assert!(
        problems
            .iter()
            .any(|p| p.contains("kernel -> study") && p.contains("core")),
        "{problems:?}"
    );
}

#[test]
fn a_cycle_fails() {
    let edges: BTreeMap<String, BTreeSet<String>> = [
        ("study", &["report"][..]),
        ("report", &["study"]),
        ("space", &[]),
    ]
    .into_iter()
    .map(|(from, to)| (from.into(), to.iter().map(|t| t.to_string()).collect()))
    .collect();
    let problems = check(&edges);
    assert!(
        problems.iter().any(|p| p.contains("cycle")
            && p.contains("report -> study")
            && p.contains("study -> report")),
        "{problems:?}"
    );
}

#[test]
fn a_module_without_a_layer_fails() {
    let edges: BTreeMap<String, BTreeSet<String>> =
        [("gizmo".to_string(), BTreeSet::from(["space".to_string()]))].into();
    let problems = check(&edges);
    assert!(
        problems
            .iter()
            .any(|p| p == "assign module gizmo to a layer"),
        "{problems:?}"
    );
}

#[test]
fn references_are_read_from_code_only() {
    let text = r#"
        use crate::space::Vector;
        use crate::{domain::Domain, kernel::{self, Kernel}};
        // use crate::study;
        /* crate::report */
        let s = "crate::output";
        let c = '"'; let l: &'static str = "";
        fn f() { crate::metrics::l1_errors(); }
        use crate :: { eos , io::WriteError };
    "#;
    let found: BTreeSet<String> = references(text).into_iter().collect();
    let expected: BTreeSet<String> = ["space", "domain", "kernel", "metrics", "eos", "io"]
        .map(String::from)
        .into();
    assert_eq!(found, expected);
}

/// The effects a scene can switch on, by their registry names and their
/// files' names under src/effects/.
fn effect_names(src: &Path) -> BTreeSet<String> {
    let registry = std::fs::read_to_string(src.join("effects/mod.rs")).expect("effects/mod.rs");
    let code = strip(&registry);
    let start = code.find("registry!").expect("the registry line");
    let body = &code[start..code[start..].find('}').expect("its end") + start];
    let mut names: BTreeSet<String> = tokens(body)
        .windows(2)
        .filter(|pair| pair[1] == ":" && is_identifier(pair[0]))
        .map(|pair| pair[0].to_string())
        .collect();
    for entry in std::fs::read_dir(src.join("effects")).expect("src/effects lists") {
        let path = entry.expect("an entry").path();
        let stem = path
            .file_stem()
            .expect("a name")
            .to_string_lossy()
            .to_string();
        if !["mod", "registry", "evaluation"].contains(&stem.as_str()) {
            names.insert(stem);
        }
    }
    names
}

#[test]
fn the_solver_names_no_effect() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let effects = effect_names(&src);
    assert!(
        effects.contains("viscosity") && effects.contains("adaptive_h"),
        "{effects:?}"
    );
    let mut named = Vec::new();
    for file in rust_files(&src.join("solver")) {
        let code = strip(&std::fs::read_to_string(&file).expect("readable source"));
        for token in tokens(&code) {
            if effects.contains(token) {
                named.push(format!("{}: {token}", file.display()));
            }
        }
    }
    assert!(
        named.is_empty(),
        "the solver names effects:\n  {}",
        named.join("\n  ")
    );
}

#[test]
fn anyhow_is_used_in_the_driver_only() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let users: Vec<String> = rust_files(&src)
        .into_iter()
        .filter(|file| !file.starts_with(src.join("bin")))
        .filter(|file| {
            let code = strip(&std::fs::read_to_string(file).expect("readable source"));
            tokens(&code).contains(&"anyhow")
        })
        .map(|file| file.display().to_string())
        .collect();
    assert!(users.is_empty(), "the library uses anyhow: {users:?}");
}

#[test]
fn files_inside_a_module_use_each_other_without_cycles() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut problems = Vec::new();
    for folder in folders(&src) {
        let edges = sibling_edges(&folder);
        let graph: BTreeMap<&str, Vec<&str>> = edges
            .iter()
            .map(|(from, to)| (from.as_str(), to.iter().map(String::as_str).collect()))
            .collect();
        for cycle in cycles(&graph) {
            problems.push(format!("{}: {}", folder.display(), cycle.join(" -> ")));
        }
    }
    assert!(
        problems.is_empty(),
        "files use each other around a cycle:\n  {}",
        problems.join("\n  ")
    );
}

#[test]
fn a_cycle_of_sibling_files_is_found() {
    let folder = tempfile::tempdir().unwrap();
    std::fs::write(folder.path().join("mod.rs"), "mod a; mod b;").unwrap();
    std::fs::write(folder.path().join("a.rs"), "use super::b::thing;").unwrap();
    std::fs::write(folder.path().join("b.rs"), "fn f() { super::a::other(); }").unwrap();
    let edges = sibling_edges(folder.path());
    assert_eq!(edges["a"], BTreeSet::from(["b".to_string()]));
    assert_eq!(edges["b"], BTreeSet::from(["a".to_string()]));
}

/// The longest function and file the code may hold, in lines.
const MAX_FUNCTION_LINES: usize = 120;
const MAX_FILE_LINES: usize = 900;

#[test]
fn no_function_is_long_and_no_file_is_large() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut problems = Vec::new();
    for file in rust_files(&src) {
        let text = std::fs::read_to_string(&file).expect("readable source");
        let lines = text.lines().count();
        if lines > MAX_FILE_LINES {
            problems.push(format!("{}: {lines} lines", file.display()));
        }
        for (name, length) in function_lengths(&strip(&text)) {
            if length > MAX_FUNCTION_LINES {
                problems.push(format!("{}: fn {name} is {length} lines", file.display()));
            }
        }
    }
    assert!(
        problems.is_empty(),
        "too long:\n  {}",
        problems.join("\n  ")
    );
}

#[test]
fn function_lengths_count_from_the_signature_to_the_closing_brace() {
    let code = "fn a() {\n    let x = { 1 };\n}\n\nfn b(x: u8) -> u8\nwhere\n{\n    x\n}\ntrait T { fn c(&self); }\n";
    assert_eq!(
        function_lengths(code),
        vec![("a".to_string(), 3), ("b".to_string(), 5)]
    );
}

/// Each function of (stripped) `code` that has a body, with its length in
/// lines from `fn` to its closing brace.
fn function_lengths(code: &str) -> Vec<(String, usize)> {
    let lines: Vec<&str> = code.lines().collect();
    let mut found = Vec::new();
    let mut i = 0;
    while i < lines.len() {
        let words = tokens(lines[i]);
        let Some(at) = words.iter().position(|&w| w == "fn") else {
            i += 1;
            continue;
        };
        let Some(&name) = words.get(at + 1).filter(|w| is_identifier(w)) else {
            i += 1;
            continue;
        };
        // the body opens at the first `{` after the signature, unless a `;` ends it first
        let (mut depth, mut opened, mut end) = (0i64, false, None);
        let column = lines[i].find("fn").expect("found above");
        'scan: for (j, line) in lines.iter().enumerate().skip(i) {
            let text = if j == i { &line[column..] } else { line };
            for c in text.chars() {
                match c {
                    ';' if !opened => break 'scan,
                    '{' => {
                        depth += 1;
                        opened = true;
                    }
                    '}' if opened => {
                        depth -= 1;
                        if depth == 0 {
                            end = Some(j);
                            break 'scan;
                        }
                    }
                    _ => {}
                }
            }
        }
        match end {
            Some(j) => {
                found.push((name.to_string(), j - i + 1));
                i += 1;
            }
            None => i += 1,
        }
    }
    found
}

/// Every folder of `dir` (a module's files), `dir` among them.
fn folders(dir: &Path) -> Vec<PathBuf> {
    let mut found = vec![dir.to_path_buf()];
    for entry in std::fs::read_dir(dir).expect("a folder lists") {
        let path = entry.expect("an entry").path();
        if path.is_dir() {
            found.extend(folders(&path));
        }
    }
    found
}

/// For each file of `folder` but mod.rs (and each subfolder), the sibling
/// files it names as `super::X` (also in `use super::{a, b}`).
fn sibling_edges(folder: &Path) -> BTreeMap<String, BTreeSet<String>> {
    let mut siblings = BTreeMap::new();
    for entry in std::fs::read_dir(folder).expect("a folder lists") {
        let path = entry.expect("an entry").path();
        let stem = path
            .file_stem()
            .expect("a name")
            .to_string_lossy()
            .to_string();
        let files = if path.is_dir() {
            rust_files(&path)
        } else if path.extension().is_some_and(|e| e == "rs") && stem != "mod" {
            vec![path]
        } else {
            continue;
        };
        siblings.insert(stem, files);
    }
    let names: BTreeSet<String> = siblings.keys().cloned().collect();
    siblings
        .iter()
        .map(|(name, files)| {
            let named: BTreeSet<String> = files
                .iter()
                .flat_map(|file| {
                    let text = std::fs::read_to_string(file).expect("readable source");
                    named_after(&text, "super")
                })
                .filter(|other| other != name && names.contains(other))
                .collect();
            (name.clone(), named)
        })
        .collect()
}

/// Every problem with `edges`: modules without a layer, edges that run up
/// a layer, and cycles.
fn check(edges: &BTreeMap<String, BTreeSet<String>>) -> Vec<String> {
    let layer_of = |module: &str| {
        LAYERS
            .iter()
            .position(|(_, modules)| modules.contains(&module))
    };
    let mut problems = Vec::new();
    let modules: BTreeSet<&String> = edges.keys().chain(edges.values().flatten()).collect();
    for module in &modules {
        if layer_of(module).is_none() {
            problems.push(format!("assign module {module} to a layer"));
        }
    }
    let kept: BTreeMap<&str, Vec<&str>> = edges
        .iter()
        .map(|(from, to)| {
            let to = to
                .iter()
                .filter(|to| *to != from)
                .map(String::as_str)
                .collect();
            (from.as_str(), to)
        })
        .collect();
    for (from, targets) in &kept {
        for to in targets {
            if let (Some(a), Some(b)) = (layer_of(from), layer_of(to)) {
                if b > a {
                    problems.push(format!(
                        "{from} -> {to}: {from} is {}, {to} is {} (a higher layer)",
                        LAYERS[a].0, LAYERS[b].0
                    ));
                }
            }
        }
    }
    for cycle in cycles(&kept) {
        let path: Vec<String> = cycle
            .iter()
            .zip(cycle.iter().cycle().skip(1))
            .map(|(a, b)| format!("{a} -> {b}"))
            .collect();
        problems.push(format!("cycle: {}", path.join(", ")));
    }
    problems
}

/// The modules on each cycle of the graph, one cycle per strongly connected
/// component with more than one module (found by depth-first search).
fn cycles<'a>(graph: &BTreeMap<&'a str, Vec<&'a str>>) -> Vec<Vec<&'a str>> {
    let reaches = |from: &'a str| -> BTreeSet<&'a str> {
        let mut seen = BTreeSet::new();
        let mut stack = vec![from];
        while let Some(node) = stack.pop() {
            for &next in graph.get(node).into_iter().flatten() {
                if seen.insert(next) {
                    stack.push(next);
                }
            }
        }
        seen
    };
    let mut found = Vec::new();
    let mut placed = BTreeSet::new();
    for &start in graph.keys() {
        if placed.contains(start) || !reaches(start).contains(start) {
            continue;
        }
        // one concrete cycle through `start`: a shortest path back to it
        let mut previous: BTreeMap<&str, &str> = BTreeMap::new();
        let mut queue = std::collections::VecDeque::from([start]);
        'search: while let Some(node) = queue.pop_front() {
            for &next in graph.get(node).into_iter().flatten() {
                if next == start {
                    previous.insert(start, node);
                    break 'search;
                }
                if !previous.contains_key(next) {
                    previous.insert(next, node);
                    queue.push_back(next);
                }
            }
        }
        let mut cycle = vec![start];
        let mut node = previous[start];
        while node != start {
            cycle.push(node);
            node = previous[node];
        }
        cycle.reverse();
        cycle.rotate_right(1);
        placed.extend(cycle.iter().copied());
        found.push(cycle);
    }
    found
}

/// For every module of `src` (a top-level file or folder, without bin/,
/// build.rs and lib.rs), the modules it names as `crate::X`.
fn module_edges(src: &Path) -> BTreeMap<String, BTreeSet<String>> {
    let mut edges: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for file in rust_files(src) {
        let relative = file.strip_prefix(src).expect("under src");
        let first = relative
            .components()
            .next()
            .expect("a file")
            .as_os_str()
            .to_string_lossy()
            .to_string();
        if first == "bin" || first == "build.rs" || first == "lib.rs" {
            continue;
        }
        let module = first.trim_end_matches(".rs").to_string();
        let text = std::fs::read_to_string(&file).expect("readable source");
        let targets = edges.entry(module.clone()).or_default();
        targets.extend(references(&text).into_iter().filter(|t| *t != module));
    }
    edges
}

fn rust_files(dir: &Path) -> Vec<PathBuf> {
    let mut files = Vec::new();
    for entry in std::fs::read_dir(dir).expect("src/ lists") {
        let path = entry.expect("an entry").path();
        if path.is_dir() {
            files.extend(rust_files(&path));
        } else if path.extension().is_some_and(|e| e == "rs") {
            files.push(path);
        }
    }
    files.sort();
    files
}

/// The top-level modules `text` names after `crate::`, in code (comments,
/// strings and character literals are skipped).
fn references(text: &str) -> Vec<String> {
    named_after(text, "crate")
}

/// The names `text` gives right after `root::` (`crate` or `super`), in
/// code, with each top-level item of `use root::{a, b::c}`.
fn named_after(text: &str, root: &str) -> Vec<String> {
    let code = strip(text);
    let tokens = tokens(&code);
    let mut found = Vec::new();
    let mut i = 0;
    while i < tokens.len() {
        let after_dollar = i > 0 && tokens[i - 1] == "$";
        if tokens[i] == root && !after_dollar && tokens.get(i + 1) == Some(&"::") {
            match tokens.get(i + 2) {
                Some(&"{") => {
                    // use crate::{a, b::c, d::{e, f}}: the first name of each top-level item
                    let mut depth = 0;
                    let mut expect_name = true;
                    for &token in &tokens[i + 2..] {
                        match token {
                            "{" => {
                                depth += 1;
                                if depth > 1 {
                                    expect_name = false;
                                }
                            }
                            "}" => {
                                depth -= 1;
                                if depth == 0 {
                                    break;
                                }
                            }
                            "," if depth == 1 => expect_name = true,
                            name if depth == 1 && expect_name && is_identifier(name) => {
                                if name != "self" {
                                    found.push(name.to_string());
                                }
                                expect_name = false;
                            }
                            _ => {}
                        }
                    }
                }
                Some(name) if is_identifier(name) => found.push(name.to_string()),
                _ => {}
            }
        }
        i += 1;
    }
    found
}

fn is_identifier(token: &str) -> bool {
    token
        .chars()
        .next()
        .is_some_and(|c| c.is_alphabetic() || c == '_')
}

/// Identifiers, `::` and single punctuation characters.
fn tokens(code: &str) -> Vec<&str> {
    let mut tokens = Vec::new();
    let bytes = code.as_bytes();
    let mut i = 0;
    while i < bytes.len() {
        let c = bytes[i];
        if c.is_ascii_whitespace() {
            i += 1;
        } else if c.is_ascii_alphanumeric() || c == b'_' || c >= 0x80 {
            let start = i;
            while i < bytes.len()
                && (bytes[i].is_ascii_alphanumeric() || bytes[i] == b'_' || bytes[i] >= 0x80)
            {
                i += 1;
            }
            tokens.push(&code[start..i]);
        } else if c == b':' && bytes.get(i + 1) == Some(&b':') {
            tokens.push("::");
            i += 2;
        } else {
            tokens.push(&code[i..i + 1]);
            i += 1;
        }
    }
    tokens
}

/// `text` with comments, string literals and character literals blanked.
fn strip(text: &str) -> String {
    let chars: Vec<char> = text.chars().collect();
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    let at = |i: usize| chars.get(i).copied();
    while i < chars.len() {
        let c = chars[i];
        if c == '/' && at(i + 1) == Some('/') {
            while i < chars.len() && chars[i] != '\n' {
                i += 1;
            }
        } else if c == '/' && at(i + 1) == Some('*') {
            let mut depth = 0;
            while i < chars.len() {
                if chars[i] == '/' && at(i + 1) == Some('*') {
                    depth += 1;
                    i += 2;
                } else if chars[i] == '*' && at(i + 1) == Some('/') {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    i += 1;
                }
            }
            out.push(' ');
        } else if c == 'r'
            && (at(i + 1) == Some('"') || at(i + 1) == Some('#'))
            && !at(i.wrapping_sub(1)).is_some_and(|p| p.is_alphanumeric() || p == '_')
        {
            // raw string r#"..."#
            let mut j = i + 1;
            let mut hashes = 0;
            while at(j) == Some('#') {
                hashes += 1;
                j += 1;
            }
            if at(j) != Some('"') {
                out.push(c);
                i += 1;
                continue;
            }
            j += 1;
            loop {
                match at(j) {
                    None => break,
                    Some('"') if (1..=hashes).all(|k| at(j + k) == Some('#')) => {
                        j += 1 + hashes;
                        break;
                    }
                    _ => j += 1,
                }
            }
            i = j;
            out.push_str("\"\"");
        } else if c == '"' {
            i += 1;
            while i < chars.len() && chars[i] != '"' {
                if chars[i] == '\\' {
                    i += 1;
                }
                i += 1;
            }
            i += 1;
            out.push_str("\"\"");
        } else if c == '\'' {
            // a character literal ('x', '\n', '\u{..}') or a lifetime ('a)
            if at(i + 1) == Some('\\') {
                let mut j = i + 2;
                while j < chars.len() && chars[j] != '\'' {
                    j += 1;
                }
                i = j + 1;
                out.push_str("' '");
            } else if at(i + 2) == Some('\'') {
                i += 3;
                out.push_str("' '");
            } else {
                out.push(c);
                i += 1;
            }
        } else {
            out.push(c);
            i += 1;
        }
    }
    out
}
