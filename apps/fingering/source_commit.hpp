#pragma once
// The git commit this executable was built from ("<sha>", "<sha>-dirty" with uncommitted
// changes to tracked files, "unknown" outside a git checkout). Generated at build time by
// cmake/source_commit.cmake, so only this one file recompiles when the commit changes; recorded
// in results.h5 and summary.json (results::Provenance::source_commit).
namespace fingering::app {
const char* source_commit();
}  // namespace fingering::app
