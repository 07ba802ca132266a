// What was built: version, git commit, build type, flags and compiler, recorded at build time
// (cmake/write_build_info.cmake) for the provenance of every result file.
#pragma once

namespace diskgrav::build_info {
const char* version();  // the project's version, e.g. "0.1.0"
const char* git_commit();
const char* build_type();
const char* cxx_flags();
const char* compiler();
}  // namespace diskgrav::build_info
