//! `delkit generate`: writes the EPDDL domain and problem of a benchmark family, so that any
//! EPDDL planner can be run on the same tasks as delkit. The planner library knows nothing of
//! these families; only this command does.

pub mod pass_through;

use crate::exit::Failure;
use crate::output::outln;
use std::path::Path;
use std::process::ExitCode;

/// `delkit generate pass-through`: writes the family's domain and the problem of `family`
/// into `dir` (each file written beside its target and renamed, so it appears whole or not
/// at all) and prints their paths, domain first.
pub fn pass_through(family: &pass_through::Family, dir: &Path) -> Result<ExitCode, Failure> {
    crate::output::require_directory(dir)?;
    let domain = dir.join(family.domain_file());
    let problem = dir.join(format!("{}.epddl", family.problem_name()));
    write_atomically(&domain, family.domain())?;
    write_atomically(&problem, &family.problem())?;
    outln!("{}", domain.display())?;
    outln!("{}", problem.display())?;
    Ok(ExitCode::SUCCESS)
}

fn write_atomically(target: &Path, text: &str) -> Result<(), Failure> {
    let name = target
        .file_name()
        .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
    let temporary = target.with_file_name(format!(".{name}.{}.tmp", std::process::id()));
    let written =
        std::fs::write(&temporary, text).and_then(|()| std::fs::rename(&temporary, target));
    if let Err(e) = written {
        let _ = std::fs::remove_file(&temporary);
        return Err(Failure::write(&target.display().to_string(), &e));
    }
    Ok(())
}
