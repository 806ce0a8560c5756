//! What a release adds to an FMU beyond its interface: its version, copyright and licence
//! (the `version`, `copyright` and `license` attributes), the licence texts and the icons.
//!
//! Each FMU's version comes from `CHANGELOG.md`: the newest `### <Id> <version>` entry,
//! which also records the GUID and FMI 3.0 instantiationToken of that version. The GUID is a
//! fingerprint of the interface only (the release attributes are left out of it), so a
//! changed interface shows as a GUID the changelog does not know, and [`check_changelog`]
//! fails until an entry with a new version is added (CHANGELOG.md says how).

use std::collections::BTreeMap;
use std::fs;
use std::path::Path;

/// The `copyright` attribute of every FMU.
pub const COPYRIGHT: &str = "Copyright (c) the quadtool-fmu developers";

/// The `license` attribute: the workspace's SPDX expression, and where the texts are.
pub const LICENSE: &str = concat!(
    env!("CARGO_PKG_LICENSE"),
    "; texts in documentation/licenses/"
);

/// The project's own licence texts, as at the repository root.
pub const LICENSE_MIT: &str = include_str!("../../../LICENSE-MIT");
pub const LICENSE_APACHE: &str = include_str!("../../../LICENSE-APACHE");

/// The release of the whole project (the bundle `quadtool-fmu-<version>.zip`).
pub const PROJECT_VERSION: &str = env!("CARGO_PKG_VERSION");

/// One `### <Id> <version>` entry of CHANGELOG.md.
#[derive(Clone, Debug, PartialEq)]
pub struct FmuVersion {
    /// The project release (`## quadtool-fmu <release>`) the entry is listed under.
    pub release: String,
    pub version: String,
    pub guid: String,
    pub token: String,
}

/// `major.minor.patch`, the only version form the changelog uses.
pub fn parse_semver(text: &str) -> Option<(u64, u64, u64)> {
    let mut parts = text.split('.').map(|p| p.parse::<u64>().ok());
    match (parts.next(), parts.next(), parts.next(), parts.next()) {
        (Some(Some(a)), Some(Some(b)), Some(Some(c)), None) => Some((a, b, c)),
        _ => None,
    }
}

/// The first `` `{…}` `` on `line`.
fn first_code_guid(line: &str) -> Option<String> {
    let start = line.find("`{")? + 1;
    let end = start + line[start..].find("}`")? + 1;
    Some(line[start..end].to_owned())
}

/// Every FMU's entries in `changelog` (the text of CHANGELOG.md), newest first (in file order).
pub fn parse_changelog(changelog: &str) -> Result<BTreeMap<String, Vec<FmuVersion>>, String> {
    let mut fmus: BTreeMap<String, Vec<FmuVersion>> = BTreeMap::new();
    let mut release: Option<String> = None;
    let mut current: Option<(String, FmuVersion)> = None;
    let finish = |current: &mut Option<(String, FmuVersion)>,
                  fmus: &mut BTreeMap<String, Vec<FmuVersion>>|
     -> Result<(), String> {
        if let Some((id, entry)) = current.take() {
            if entry.guid.is_empty() || entry.token.is_empty() {
                return Err(format!(
                    "CHANGELOG.md: the entry `### {id} {}` needs a `- GUID `{{…}}`` line and a \
                     `- FMI 3.0 instantiationToken `{{…}}`` line",
                    entry.version
                ));
            }
            fmus.entry(id).or_default().push(entry);
        }
        Ok(())
    };
    for (number, line) in changelog.lines().enumerate() {
        let at = || format!("CHANGELOG.md line {}", number + 1);
        if let Some(rest) = line.strip_prefix("## quadtool-fmu ") {
            finish(&mut current, &mut fmus)?;
            let version = rest.split_whitespace().next().unwrap_or("");
            if parse_semver(version).is_none() {
                return Err(format!(
                    "{}: `{line}` needs a version major.minor.patch",
                    at()
                ));
            }
            release = Some(version.to_owned());
        } else if let Some(rest) = line.strip_prefix("### ") {
            finish(&mut current, &mut fmus)?;
            let words: Vec<&str> = rest.split_whitespace().collect();
            let [id, version] = words.as_slice() else {
                return Err(format!("{}: `{line}` should be `### <Id> <version>`", at()));
            };
            if parse_semver(version).is_none() {
                return Err(format!(
                    "{}: `{line}`: the version must be major.minor.patch",
                    at()
                ));
            }
            let Some(release) = release.clone() else {
                return Err(format!(
                    "{}: `{line}` comes before any `## quadtool-fmu <version>`",
                    at()
                ));
            };
            current = Some((
                (*id).to_owned(),
                FmuVersion {
                    release,
                    version: (*version).to_owned(),
                    guid: String::new(),
                    token: String::new(),
                },
            ));
        } else if let Some((_, entry)) = current.as_mut() {
            if line.starts_with("- GUID ") {
                entry.guid =
                    first_code_guid(line).ok_or_else(|| format!("{}: no `{{GUID}}`", at()))?;
            } else if line.starts_with("- FMI 3.0 instantiationToken ") {
                entry.token =
                    first_code_guid(line).ok_or_else(|| format!("{}: no `{{token}}`", at()))?;
            }
        } else if line.starts_with("## ") {
            finish(&mut current, &mut fmus)?;
        }
    }
    finish(&mut current, &mut fmus)?;
    Ok(fmus)
}

/// The newest release named in the changelog (its first `## quadtool-fmu` heading).
pub fn newest_release(changelog: &str) -> Option<&str> {
    changelog
        .lines()
        .find_map(|line| line.strip_prefix("## quadtool-fmu "))
        .and_then(|rest| rest.split_whitespace().next())
}

/// What is wrong between the FMUs `(id, GUID, FMI 3.0 token)` and the changelog; empty when
/// every FMU's newest entry has its current GUID and token and the versions only go up.
pub fn check_changelog(fmus: &[(&str, &str, &str)], changelog: &str) -> Vec<String> {
    let entries = match parse_changelog(changelog) {
        Ok(entries) => entries,
        Err(message) => return vec![message],
    };
    let mut problems = Vec::new();
    if newest_release(changelog) != Some(PROJECT_VERSION) {
        problems.push(format!(
            "CHANGELOG.md: the newest `## quadtool-fmu <version>` is {:?}, the workspace version \
             (Cargo.toml) is {PROJECT_VERSION}: they must agree",
            newest_release(changelog)
        ));
    }
    let how = "add an entry with a new version to CHANGELOG.md \
               (`.venv/bin/python build-scripts/changelog_draft.py` drafts it; CHANGELOG.md says how)";
    for &(id, guid, token) in fmus {
        let Some(versions) = entries.get(id) else {
            problems.push(format!("CHANGELOG.md has no entry for {id}: {how}"));
            continue;
        };
        let newest = &versions[0];
        if newest.guid != guid || newest.token != token {
            problems.push(format!(
                "{id}'s interface changed: its GUID is {guid} and FMI 3.0 instantiationToken {token}, \
                 CHANGELOG.md's newest entry ({id} {}) has {} and {}: {how}",
                newest.version, newest.guid, newest.token
            ));
        }
        for pair in versions.windows(2) {
            if parse_semver(&pair[0].version) <= parse_semver(&pair[1].version) {
                problems.push(format!(
                    "CHANGELOG.md: {id} {} is listed above {id} {}: versions must go up, newest first",
                    pair[0].version, pair[1].version
                ));
            }
        }
    }
    problems
}

/// The version of FMU `id` in the changelog's newest entry.
pub fn version_of(id: &str, changelog: &str) -> Result<String, String> {
    parse_changelog(changelog)?
        .get(id)
        .map(|versions| versions[0].version.clone())
        .ok_or_else(|| format!("CHANGELOG.md has no entry for {id}: add one (see its top)"))
}

/// The members every FMU carries beyond its model description, binary and page:
/// `documentation/licenses/` (the project's licence and the third-party licences of the
/// crates compiled into the binary), and the icon as `model.png` (FMI 2.0) or
/// `terminalsAndIcons/icon.png` with `terminalsAndIcons.xml` (FMI 3.0). `assets` is what
/// build-scripts/build-fmus.sh prepared: `<assets>/third-party-licenses/<Id>.html`
/// (build-scripts/third_party_licenses.py)
/// and `<assets>/icons/<Id>/` (build-scripts/fmu_icons.py).
pub fn extra_members(
    assets: &Path,
    id: &str,
    fmi_version: u8,
) -> Result<Vec<(String, Vec<u8>)>, String> {
    let read = |path: &Path, made_by: &str| {
        fs::read(path).map_err(|e| {
            format!(
                "cannot read {} ({e}): {made_by} makes it (build-scripts/build-fmus.sh runs it)",
                path.display()
            )
        })
    };
    let third_party = read(
        &assets.join(format!("third-party-licenses/{id}.html")),
        "build-scripts/third_party_licenses.py",
    )?;
    let icons = assets.join(format!("icons/{id}"));
    let icon = read(&icons.join("icon.png"), "build-scripts/fmu_icons.py")?;
    let summary = format!(
        "{id}, an FMU of quadtool-fmu.\n{COPYRIGHT}.\n\n\
         Licensed under either of the Apache License, Version 2.0 (LICENSE-APACHE) or the MIT\n\
         license (LICENSE-MIT), at your option (SPDX: {}).\n\n\
         The binary includes Rust crates by others; their licences are in\n\
         third-party-licenses.html: the crates linked into it, their licences as cargo-deny\n\
         lists them and the licence files they ship.\n",
        env!("CARGO_PKG_LICENSE")
    );
    let mut members = vec![
        (
            "documentation/licenses/license.txt".to_owned(),
            summary.into_bytes(),
        ),
        (
            "documentation/licenses/LICENSE-MIT".to_owned(),
            LICENSE_MIT.as_bytes().to_vec(),
        ),
        (
            "documentation/licenses/LICENSE-APACHE".to_owned(),
            LICENSE_APACHE.as_bytes().to_vec(),
        ),
        (
            "documentation/licenses/third-party-licenses.html".to_owned(),
            third_party,
        ),
    ];
    if fmi_version == 2 {
        members.push(("model.png".to_owned(), icon));
    } else {
        let terminals = read(
            &icons.join("terminalsAndIcons.xml"),
            "build-scripts/fmu_icons.py",
        )?;
        members.push(("terminalsAndIcons/icon.png".to_owned(), icon));
        members.push((
            "terminalsAndIcons/terminalsAndIcons.xml".to_owned(),
            terminals,
        ));
    }
    Ok(members)
}

#[cfg(test)]
mod tests {
    use super::*;

    const CHANGELOG: &str = "# Changelog\n\n## quadtool-fmu 0.1.0 (2026-12-21)\n\n\
        ### A 2.0.0\n- GUID `{new}` (was `{old}`)\n- FMI 3.0 instantiationToken `{t2}` (was `{t1}`)\n\
        - removed `x`\n\n## quadtool-fmu 0.0.1\n\n### A 1.0.0\n- GUID `{old}`\n\
        - FMI 3.0 instantiationToken `{t1}`\n";

    #[test]
    fn the_newest_entry_gives_the_version() {
        let entries = parse_changelog(CHANGELOG).expect("parses");
        assert_eq!(entries["A"].len(), 2);
        assert_eq!(entries["A"][0].version, "2.0.0");
        assert_eq!(entries["A"][0].guid, "{new}");
        assert_eq!(entries["A"][0].token, "{t2}");
        assert_eq!(entries["A"][1].release, "0.0.1");
        assert_eq!(version_of("A", CHANGELOG).as_deref(), Ok("2.0.0"));
    }

    #[test]
    fn a_changed_fingerprint_without_an_entry_is_reported() {
        assert!(check_changelog(&[("A", "{new}", "{t2}")], CHANGELOG).is_empty());
        let problems = check_changelog(&[("A", "{newer}", "{t2}")], CHANGELOG);
        assert_eq!(problems.len(), 1, "{problems:?}");
        assert!(
            problems[0].contains("A's interface changed"),
            "{problems:?}"
        );
        let problems = check_changelog(&[("B", "{b}", "{b}")], CHANGELOG);
        assert!(problems[0].contains("no entry for B"), "{problems:?}");
    }

    #[test]
    fn versions_must_go_up_and_entries_need_both_fingerprints() {
        let swapped = CHANGELOG.replace("### A 1.0.0", "### A 3.0.0");
        let problems = check_changelog(&[("A", "{new}", "{t2}")], &swapped);
        assert!(problems[0].contains("versions must go up"), "{problems:?}");
        let no_token = CHANGELOG.replace("- FMI 3.0 instantiationToken `{t1}`\n", "");
        assert!(parse_changelog(&no_token).is_err());
        assert!(parse_changelog("## quadtool-fmu 1.0\n").is_err());
    }
}
