// runner/process.h — starting helper programs (the plot script) without a shell: the arguments go
// to the program as they are, so a path with quotes, spaces, `$( )` or `;` is only ever a path.
#pragma once

#include <string>
#include <vector>

namespace infobot::runner {

// Runs argv[0] (an absolute path; no PATH search, no shell) with argv and waits for it. With
// `quiet`, its stdout and stderr go to /dev/null. Returns its exit status, 128 + the signal's
// number when a signal ended it, or -1 when it could not be started.
int RunProgram(const std::vector<std::string>& argv, bool quiet);

}  // namespace infobot::runner
