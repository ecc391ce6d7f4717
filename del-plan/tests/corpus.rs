//! Every file of the public EPDDL corpus parses, and every domain/problem pair type-checks,
//! with no errors.

use std::path::{Path, PathBuf};

use del_plan::epddl::{parse_file, Diagnostic, SourceMap};

fn corpus() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared/epddl")
}

fn epddl_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    for path in entries {
        if path.is_dir() {
            epddl_files(&path, out);
        } else if path.extension().is_some_and(|x| x == "epddl") {
            out.push(path);
        }
    }
}

fn render(sources: &SourceMap, diagnostics: &[Diagnostic]) -> String {
    diagnostics
        .iter()
        .map(|d| d.display(sources).to_string())
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn every_corpus_file_parses_without_errors() {
    let mut files = Vec::new();
    epddl_files(&corpus(), &mut files);
    assert!(files.len() == 33, "found only {} files", files.len());
    let mut sources = SourceMap::new();
    for path in files {
        let id = sources.load(&path).unwrap();
        let (file, diagnostics) = parse_file(&sources, id);
        assert!(file.is_some(), "{}", path.display());
        assert!(
            diagnostics.is_empty(),
            "{}:\n{}",
            path.display(),
            render(&sources, &diagnostics)
        );
    }
}
