// Exit statuses of ser-suite and ser-mutate (README.md lists them); 128 + N after signal N stopped a run.
#pragma once

namespace ser {

inline constexpr int kExitOk = 0;        // every selected case passed, warned or was NotSupported
inline constexpr int kExitFailures = 1;  // at least one Fail, Crash or Timeout; ser-mutate --expect-all-killed: a
                                         // survivor unexplained, a finding, or not every mutant ran
inline constexpr int kExitUsage = 2;     // unknown flag or bad flag value
inline constexpr int kExitNoDevice = 3;  // no loader, no driver, no device matching --device, no validation layer with --validation=on
inline constexpr int kExitNoMatch = 4;   // the filter selects no case (ser-mutate: or none passes unmutated); --merge: the files hold no case
inline constexpr int kExitBadInput = 5;  // a malformed input file (or a directory), an output that cannot be written, a results file in use
inline constexpr int kExitIncomplete = 6;  // --merge: a results file or shard holds fewer cases than its header promises

}  // namespace ser
