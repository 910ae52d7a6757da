//! The layering the design asks for, read off the sources: no import circles among the files
//! of `ipm/` and `gait/`, and `ad` (which knows no problem) imports nothing from `nlp`, `ipm`,
//! `solve` or the application modules. A module's files are in `src/` (the solvers and the
//! application) or `src/core/` (the models, the `stride-core` crate), or in both (`gait`).

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// The folders of module `dir` in the two crates, those that exist.
fn module_dirs(dir: &str) -> Vec<PathBuf> {
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR"));
    ["../src", "../src/core"]
        .iter()
        .map(|src| manifest.join(src).join(dir))
        .filter(|path| path.is_dir())
        .collect()
}

/// The sibling modules each file of module `dir` names through `super::`, by file stem.
fn sibling_imports(dir: &str) -> BTreeMap<String, BTreeSet<String>> {
    let roots = module_dirs(dir);
    let is_module = |name: &str| {
        roots
            .iter()
            .any(|root| root.join(format!("{name}.rs")).exists() || root.join(name).is_dir())
    };
    let mut graph = BTreeMap::new();
    let entries = roots
        .iter()
        .flat_map(|root| std::fs::read_dir(root).unwrap());
    for entry in entries {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "rs") {
            continue;
        }
        let stem = path.file_stem().unwrap().to_string_lossy().to_string();
        if stem == "mod" {
            continue;
        }
        let text = std::fs::read_to_string(&path).unwrap();
        let code = text.split("#[cfg(test)]").next().unwrap_or("");
        let mut names = BTreeSet::new();
        for (k, _) in code.match_indices("super::") {
            let rest = &code[k + "super::".len()..];
            let name: String = rest
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_')
                .collect();
            if is_module(&name) && name != stem {
                names.insert(name);
            }
        }
        graph.insert(stem, names);
    }
    graph
}

/// A cycle of the graph, if it has one (depth-first search).
fn find_cycle(graph: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    fn visit(
        node: &str,
        graph: &BTreeMap<String, BTreeSet<String>>,
        path: &mut Vec<String>,
        done: &mut BTreeSet<String>,
    ) -> Option<Vec<String>> {
        if let Some(start) = path.iter().position(|n| n == node) {
            let mut cycle = path[start..].to_vec();
            cycle.push(node.to_string());
            return Some(cycle);
        }
        if done.contains(node) {
            return None;
        }
        path.push(node.to_string());
        for next in graph.get(node).into_iter().flatten() {
            if let Some(cycle) = visit(next, graph, path, done) {
                return Some(cycle);
            }
        }
        path.pop();
        done.insert(node.to_string());
        None
    }
    let mut done = BTreeSet::new();
    graph
        .keys()
        .find_map(|node| visit(node, graph, &mut Vec::new(), &mut done))
}

#[test]
fn ipm_and_gait_files_import_each_other_without_circles() {
    for dir in ["ipm", "gait", "solve", "nlp", "ocp"] {
        let graph = sibling_imports(dir);
        assert!(graph.len() > 3, "{dir}: only {} files read", graph.len());
        if let Some(cycle) = find_cycle(&graph) {
            panic!("import circle in module {dir}: {}", cycle.join(" -> "));
        }
    }
}

#[test]
fn the_cycle_finder_finds_a_cycle() {
    let edge = |a: &str, b: &str| (a.to_string(), BTreeSet::from([b.to_string()]));
    let graph = BTreeMap::from([edge("a", "b"), edge("b", "c"), edge("c", "a")]);
    assert_eq!(find_cycle(&graph).unwrap(), ["a", "b", "c", "a"]);
    let graph = BTreeMap::from([edge("a", "b"), edge("b", "c")]);
    assert!(find_cycle(&graph).is_none());
}

#[test]
fn ad_imports_no_problem_solver_or_application_module() {
    let roots = module_dirs("ad");
    assert_eq!(roots.len(), 1, "ad is one folder: {roots:?}");
    for entry in std::fs::read_dir(&roots[0]).unwrap() {
        let path = entry.unwrap().path();
        let text = std::fs::read_to_string(&path).unwrap();
        for layer in [
            "nlp", "ipm", "solve", "gait", "plot", "paper", "cli", "sweep",
        ] {
            let import = format!("crate::{layer}");
            assert!(!text.contains(&import), "{} names {import}", path.display());
        }
    }
}

/// The layering of issue 47: the framework (`solve`) names no algorithm, the SQP method
/// imports nothing of the interior-point method (what they share — the filter, the
/// convergence tests, the start's push into the bounds — lives in `solve`), and only the
/// registry (`algorithms`) names both methods.
#[test]
fn the_framework_knows_no_algorithm_and_the_methods_know_each_other_not() {
    let code_of = |dir: &str| -> Vec<(PathBuf, String)> {
        module_dirs(dir)
            .iter()
            .flat_map(|root| std::fs::read_dir(root).unwrap())
            .map(|entry| entry.unwrap().path())
            .filter(|path| path.extension().is_some_and(|e| e == "rs"))
            .map(|path| {
                let text = std::fs::read_to_string(&path).unwrap();
                (path, text)
            })
            .collect()
    };
    let rules = [
        (
            "solve",
            ["crate::ipm", "crate::sqp", "crate::algorithms"].as_slice(),
        ),
        ("sqp", ["crate::ipm", "crate::algorithms"].as_slice()),
        ("ipm", ["crate::sqp", "crate::algorithms"].as_slice()),
    ];
    for (dir, forbidden) in rules {
        let files = code_of(dir);
        assert!(files.len() > 3, "{dir}: only {} files read", files.len());
        for (path, text) in files {
            for layer in forbidden {
                assert!(
                    !text.contains(&format!("{layer}::")) && !text.contains(&format!("{layer};")),
                    "{} names {layer}",
                    path.display()
                );
            }
        }
    }
}
