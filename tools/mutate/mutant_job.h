// One mutant as a job of ser-mutate's workers (workers.h). The job is the line
//   INDEX \t OPERATOR \t SITE \t MODULE \t CASE CASE ...
// (INDEX: the mutant's place in the run, OPERATOR an index into allOperators(), CASE indices into the
// discovery's passing cases, in the order to run them). The worker compiles MODULE mutated (through the
// SPIR-V hook) in a new Session, so that shared pipelines are rebuilt with it, and answers "case I" before
// each case, "killed I\tSTATUS: MESSAGE" for a case that fails, and "applied N" (how often the mutated
// module was handed out) at the end.
#pragma once

#include <string>
#include <vector>

#include "tools/mutate/discovery.h"
#include "tools/mutate/score.h"
#include "tools/mutate/workers.h"

namespace ser::mutation {

// `m` is mutant number `index`; `order` lists every case of the discovery, in the order to try them: the
// job takes those that use m's module.
std::string mutantJob(size_t index, const Mutant& m, const Discovery& d, const std::vector<size_t>& order);
size_t mutantIndex(const JobEnd& end);

// The worker's side (makes its Vulkan instance): runs the job's cases until one kills the mutant, or all
// of them with `keepGoing`.
JobRunner mutantRunner(const Discovery& d, const WorkerDevice& device, bool keepGoing);

// The parent's side: m's outcome from the job's end. Killed: the first case that failed, or the case
// running when the worker died (Crash) or was killed for the time (Timeout); survived: the mutated module
// was compiled and nothing failed; not_exercised: no case compiled it.
void readOutcome(const JobEnd& end, const Discovery& d, Mutant& m);

}  // namespace ser::mutation
