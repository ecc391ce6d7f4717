//! `make demo`: the best end-to-end run that exists so far, the report's Tables 2 and 3
//! recomputed by product update, printed and written under the output directory.

use pass_through::tables::{table_2, table_3};
use std::path::PathBuf;
use std::process::ExitCode;

fn main() -> ExitCode {
    let mut args = std::env::args().skip(1);
    let mut out = PathBuf::from("out");
    while let Some(arg) = args.next() {
        match (arg.as_str(), args.next()) {
            ("--out", Some(dir)) => out = PathBuf::from(dir),
            _ => {
                eprintln!("usage: pass-through-demo [--out DIR]");
                return ExitCode::from(2);
            }
        }
    }
    match run(&out) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("pass-through-demo: {message}");
            ExitCode::FAILURE
        }
    }
}

fn run(out: &std::path::Path) -> Result<(), String> {
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let sections = [
        ("table2.txt", "Table 2: the model after each action of the third leaf (semi-private exchanges)", table_2()),
        ("table3.txt", "Table 3: the private variant along its second leaf (the carrier's relation becomes empty)", table_3()),
    ];
    for (file, title, table) in sections {
        let table = table.map_err(|e| e.to_string())?;
        let text = format!("{title}\n\n{table}");
        println!("{text}");
        let path = out.join(file);
        std::fs::write(&path, &text).map_err(|e| format!("{}: {e}", path.display()))?;
    }
    println!("written under {}", out.display());
    Ok(())
}
