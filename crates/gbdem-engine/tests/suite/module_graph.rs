//! No import loops between the modules of the engine, or of any other crate of the workspace.
//!
//! Every file of `src/` is a module (`src/a/b.rs` and `src/a/b/mod.rs` are `a::b`). Every path
//! in the code that starts with `crate::`, `super::` or `self::` (in `use` lines, with `{}`
//! groups expanded, and inline; comments left out) is resolved to the deepest module it names.
//! When module S names module T, their closest common ancestor P gets an edge from the child of
//! P that holds S to the child of P that holds T; a module naming its own ancestor or descendant
//! adds nothing. So at the top level a folder module (all its files) is one node, and inside
//! each folder its files and subfolders are the nodes. No level may have a cycle: no module A
//! imports from B while B imports from A, directly or through others.
//!
//! (`super::` inside an inline module such as `mod tests` is read as the file's parent, which
//! can only make the check stricter.)

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

type ModPath = Vec<String>;

/// The modules of the crate source folder `src`, each with its text (comments removed).
fn module_files(src: &Path) -> BTreeMap<ModPath, String> {
    fn walk(dir: &Path, rel: &mut Vec<String>, out: &mut BTreeMap<ModPath, String>) {
        let mut entries: Vec<_> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .collect();
        entries.sort();
        for p in entries {
            let name = p.file_name().unwrap().to_string_lossy().to_string();
            if p.is_dir() {
                rel.push(name);
                walk(&p, rel, out);
                rel.pop();
            } else if let Some(stem) = name.strip_suffix(".rs") {
                let mut m = rel.clone();
                if stem != "mod" && !(rel.is_empty() && (stem == "lib" || stem == "main")) {
                    m.push(stem.to_string());
                }
                let text = std::fs::read_to_string(&p).unwrap();
                let code: Vec<&str> = text
                    .lines()
                    .map(|l| l.split("//").next().unwrap_or(""))
                    .collect();
                out.insert(m, code.join("\n"));
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(src, &mut Vec::new(), &mut out);
    out
}

/// Reads the path segments after a `crate::`/`super::`/`self::` prefix, expanding groups.
struct PathReader<'a> {
    s: &'a [u8],
    i: usize,
}

impl PathReader<'_> {
    fn skip_ws(&mut self) {
        while self.i < self.s.len() && self.s[self.i].is_ascii_whitespace() {
            self.i += 1;
        }
    }

    fn ident(&mut self) -> Option<String> {
        let start = self.i;
        while self.i < self.s.len()
            && (self.s[self.i].is_ascii_alphanumeric() || self.s[self.i] == b'_')
        {
            self.i += 1;
        }
        (self.i > start).then(|| String::from_utf8_lossy(&self.s[start..self.i]).into_owned())
    }

    fn read(&mut self, prefix: Vec<String>, out: &mut Vec<Vec<String>>) {
        let mut segs = prefix;
        loop {
            self.skip_ws();
            if let Some(id) = self.ident() {
                segs.push(id);
                self.skip_ws();
                if self.s[self.i..].starts_with(b"::") {
                    self.i += 2;
                    continue;
                }
                out.push(segs);
                return;
            }
            if self.s.get(self.i) == Some(&b'{') {
                self.i += 1;
                loop {
                    let at = self.i;
                    self.read(segs.clone(), out);
                    self.skip_ws();
                    match self.s.get(self.i) {
                        Some(b',') => self.i += 1,
                        Some(b'}') => {
                            self.i += 1;
                            return;
                        }
                        None => return,
                        Some(_) if self.i == at => self.i += 1,
                        Some(_) => {}
                    }
                }
            }
            out.push(segs);
            return;
        }
    }
}

/// Edges (level, from child, to child) of the import graph of `mods` (see the module doc).
fn import_edges(mods: &BTreeMap<ModPath, String>) -> BTreeSet<(ModPath, String, String)> {
    let mut edges = BTreeSet::new();
    for (m, text) in mods {
        for kind in ["crate::", "super::", "self::"] {
            for (at, _) in text.match_indices(kind) {
                let before = text[..at].chars().next_back();
                if before.is_some_and(|c| c.is_alphanumeric() || c == '_' || c == ':') {
                    continue; // part of a longer path or name (`super::super::`, `$crate::`)
                }
                let mut reader = PathReader {
                    s: text.as_bytes(),
                    i: at + kind.len(),
                };
                let mut paths = Vec::new();
                reader.read(Vec::new(), &mut paths);
                for mut segs in paths {
                    let mut full: ModPath = match kind {
                        "crate::" => Vec::new(),
                        "self::" => m.clone(),
                        _ => {
                            let mut base = m[..m.len().saturating_sub(1)].to_vec();
                            while segs.first().is_some_and(|s| s == "super") {
                                base.pop();
                                segs.remove(0);
                            }
                            base
                        }
                    };
                    full.extend(segs.into_iter().filter(|s| s != "self"));
                    let target = (0..=full.len())
                        .rev()
                        .map(|k| full[..k].to_vec())
                        .find(|p| mods.contains_key(p))
                        .unwrap_or_default();
                    let common = m.iter().zip(&target).take_while(|(a, b)| a == b).count();
                    if common < m.len() && common < target.len() {
                        edges.insert((
                            m[..common].to_vec(),
                            m[common].clone(),
                            target[common].clone(),
                        ));
                    }
                }
            }
        }
    }
    edges
}

/// The loops of the import graph: for every level with a cycle, its name and the nodes on
/// cycles (each node that can reach itself).
fn loops(mods: &BTreeMap<ModPath, String>) -> Vec<String> {
    let mut levels: BTreeMap<ModPath, BTreeMap<String, BTreeSet<String>>> = BTreeMap::new();
    for (level, a, b) in import_edges(mods) {
        levels
            .entry(level)
            .or_default()
            .entry(a)
            .or_default()
            .insert(b);
    }
    let mut out = Vec::new();
    for (level, adj) in &levels {
        let reaches_itself = |start: &String| {
            let mut seen = BTreeSet::new();
            let mut stack: Vec<&String> = adj.get(start).into_iter().flatten().collect();
            while let Some(n) = stack.pop() {
                if n == start {
                    return true;
                }
                if seen.insert(n) {
                    stack.extend(adj.get(n).into_iter().flatten());
                }
            }
            false
        };
        let on_cycle: Vec<&String> = adj.keys().filter(|n| reaches_itself(n)).collect();
        if !on_cycle.is_empty() {
            let name = std::iter::once("crate")
                .chain(level.iter().map(String::as_str))
                .collect::<Vec<_>>()
                .join("::");
            out.push(format!("{name}: modules on an import loop: {on_cycle:?}"));
        }
    }
    out
}

#[test]
fn engine_modules_have_no_import_loops() {
    let mods = module_files(&Path::new(env!("CARGO_MANIFEST_DIR")).join("src"));
    assert!(mods.len() > 30, "found only {} modules", mods.len());
    let edges = import_edges(&mods);
    let top = |a: &str, b: &str| edges.contains(&(Vec::new(), a.to_string(), b.to_string()));
    // the reader sees the imports it should (so an empty graph cannot pass)
    assert!(top("step", "world") && top("world", "interactions") && top("interactions", "models"));
    let found = loops(&mods);
    assert!(found.is_empty(), "import loops:\n{}", found.join("\n"));
}

/// Every crate of the workspace (`crates/*/src`) passes the same check.
#[test]
fn no_crate_of_the_workspace_has_import_loops() {
    let crates = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut names: Vec<_> = std::fs::read_dir(&crates)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.join("src").is_dir())
        .collect();
    names.sort();
    assert!(names.len() >= 9, "found only {} crates", names.len());
    let mut found = Vec::new();
    for c in &names {
        let mods = module_files(&c.join("src"));
        let name = c.file_name().unwrap().to_string_lossy().to_string();
        found.extend(loops(&mods).into_iter().map(|l| format!("{name}: {l}")));
    }
    assert!(found.is_empty(), "import loops:\n{}", found.join("\n"));
}

#[test]
fn the_loop_check_finds_direct_indirect_and_folder_loops() {
    let mods = |files: &[(&str, &str)]| -> BTreeMap<ModPath, String> {
        files
            .iter()
            .map(|(p, t)| {
                let path = p.split("::").filter(|s| !s.is_empty()).map(String::from);
                (path.collect(), t.to_string())
            })
            .collect()
    };
    // a <-> b
    let direct = mods(&[
        ("", ""),
        ("a", "use crate::b::X;"),
        ("b", "use crate::{a::Y, c};"),
    ]);
    assert_eq!(loops(&direct).len(), 1);
    // a -> b -> c -> a, inline path
    let indirect = mods(&[
        ("", ""),
        ("a", "use crate::b::X;"),
        ("b", "fn f() { crate::c::g() }"),
        ("c", "use crate::a;"),
    ]);
    assert_eq!(loops(&indirect).len(), 1);
    // a file of folder s imports w, and w imports another file of s: a loop s <-> w
    let folder = mods(&[
        ("", ""),
        ("s", "mod x; mod y;"),
        ("s::x", "use crate::w::W;"),
        ("s::y", ""),
        ("w", "use crate::s::y::Z;"),
    ]);
    assert_eq!(loops(&folder).len(), 1);
    // inside a folder: s::x <-> s::y through super::
    let inner = mods(&[
        ("", ""),
        ("s", ""),
        ("s::x", "use super::y::A;"),
        ("s::y", "use super::x::B;"),
    ]);
    assert_eq!(loops(&inner).len(), 1);
    // no loop: a -> b, s::x -> s::y, a file naming its own folder
    let none = mods(&[
        ("", ""),
        ("a", "use crate::b::X;"),
        ("b", ""),
        ("s", ""),
        ("s::x", "use super::y::A; use crate::s::Q;"),
        ("s::y", "use super::P;"),
    ]);
    assert!(loops(&none).is_empty(), "{:?}", loops(&none));
}
