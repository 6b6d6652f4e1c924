//! The README's printed examples, run: every `$ stablegrasp ...` line of a `text` block is
//! executed (in order, in one scratch folder holding a copy of `examples/`), and the lines shown
//! under it must be what the program prints (standard output, then standard error). A line
//! `...` stands for any number of lines; a block without one must match line for line. `$ head
//! -N FILE` shows the start of a file an example wrote. So the README cannot drift.

use std::path::{Path, PathBuf};
use std::process::Command;

/// One example: the command line and the lines the README shows for it.
struct Example {
    line: usize,
    command: String,
    expected: Vec<String>,
}

fn examples(readme: &str) -> Vec<Example> {
    let mut out: Vec<Example> = Vec::new();
    let mut in_text = false;
    for (i, line) in readme.lines().enumerate() {
        if line.starts_with("```") {
            in_text = line == "```text" && !in_text;
            continue;
        }
        if !in_text {
            continue;
        }
        if let Some(cmd) = line.strip_prefix("$ ") {
            // A trailing `# ...` is a comment for the reader.
            let cmd = cmd.split(" #").next().unwrap_or(cmd).trim().to_string();
            out.push(Example {
                line: i + 1,
                command: cmd,
                expected: Vec::new(),
            });
        } else if let Some(e) = out.last_mut() {
            e.expected.push(line.trim_end().to_string());
        }
    }
    out
}

/// Split a command line into words, with single or double quotes.
fn words(cmd: &str) -> Vec<String> {
    let (mut out, mut cur, mut quote, mut any) = (Vec::new(), String::new(), None, false);
    for c in cmd.chars() {
        match (quote, c) {
            (None, '\'' | '"') => {
                quote = Some(c);
                any = true;
            }
            (Some(q), c) if c == q => quote = None,
            (None, ' ') => {
                if any {
                    out.push(std::mem::take(&mut cur));
                    any = false;
                }
            }
            _ => {
                cur.push(c);
                any = true;
            }
        }
    }
    if any {
        out.push(cur);
    }
    out
}

/// Whether `actual` shows `expected`: segments between `...` lines appear in order, each as
/// consecutive lines; without `...` the whole output.
fn shows(expected: &[String], actual: &[String]) -> Result<(), String> {
    if !expected.iter().any(|l| l.trim() == "...") {
        return if expected == actual {
            Ok(())
        } else {
            Err(format!("expected exactly\n{}\n", expected.join("\n")))
        };
    }
    let mut at = 0;
    let segments: Vec<&[String]> = expected.split(|l| l.trim() == "...").collect();
    for (k, seg) in segments.iter().enumerate() {
        if seg.is_empty() {
            continue;
        }
        let found = if k == 0 {
            actual.len() >= seg.len() && actual[..seg.len()] == **seg
        } else {
            false
        };
        if found {
            at = seg.len();
            continue;
        }
        if k == 0 {
            return Err(format!("output does not start with\n{}", seg.join("\n")));
        }
        match (at..=actual.len().saturating_sub(seg.len()))
            .find(|&i| actual[i..i + seg.len()] == **seg)
        {
            Some(i) => at = i + seg.len(),
            None => return Err(format!("missing, in order:\n{}", seg.join("\n"))),
        }
    }
    Ok(())
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        let target = to.join(entry.file_name());
        if entry.file_type().unwrap().is_dir() {
            copy_dir(&entry.path(), &target);
        } else {
            std::fs::copy(entry.path(), target).unwrap();
        }
    }
}

#[test]
fn every_printed_example_is_what_the_program_prints() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let readme = std::fs::read_to_string(root.join("README.md")).unwrap();
    let dir = std::env::temp_dir().join(format!("stablegrasp-readme-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    copy_dir(&root.join("examples"), &dir.join("examples"));
    let bin = env!("CARGO_BIN_EXE_stablegrasp");
    let mut failures = Vec::new();
    let all = examples(&readme);
    assert!(all.len() >= 20, "only {} examples found", all.len());
    for ex in &all {
        let w = words(&ex.command);
        let text = match w.first().map(String::as_str) {
            Some("stablegrasp") => {
                let out = Command::new(bin)
                    .args(&w[1..])
                    .current_dir(&dir)
                    .output()
                    .unwrap();
                let mut text = String::from_utf8_lossy(&out.stdout).into_owned();
                text.push_str(&String::from_utf8_lossy(&out.stderr));
                text
            }
            Some("head") => {
                let n: usize = w[1].trim_start_matches('-').parse().unwrap();
                let file = std::fs::read_to_string(dir.join(&w[2]))
                    .unwrap_or_else(|e| format!("cannot read {}: {e}", w[2]));
                file.lines().take(n).map(|l| format!("{l}\n")).collect()
            }
            other => panic!("README.md:{}: cannot run {other:?}", ex.line),
        };
        let actual: Vec<String> = text.lines().map(|l| l.trim_end().to_string()).collect();
        if let Err(why) = shows(&ex.expected, &actual) {
            failures.push(format!(
                "README.md:{}: $ {}\n{why}\n--- the program printed:\n{}\n",
                ex.line,
                ex.command,
                actual.join("\n")
            ));
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
