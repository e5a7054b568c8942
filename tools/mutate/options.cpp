#include "tools/mutate/options.h"

#include <iostream>
#include <map>

#include <CLI/CLI.hpp>

#include "runner/exit_codes.h"

namespace ser::mutation {

namespace {

struct TierPreset {
  const char* filter;
  const char* modules;
};
const std::map<std::string, TierPreset> kTiers = {
    // CI on lavapipe: the capture pipeline's built-ins against the scenes that tell them apart.
    {"smoke",
     {"scene.multi_instance:scene.aabb_spheres:scene.mixed_triangles_aabbs:scene.extreme_t_range",
      "capture*:intersection_sphere.rint"}},
    // Every scene and every hit-object case (the latter NotSupported, hence left out, without SER).
    {"default", {"scene.*:ser.*", "*"}},
    {"full", {"*", "*"}},
};

}  // namespace

std::vector<std::string> Options::operatorPatterns() const {
  std::vector<std::string> patterns;
  for (size_t b = 0, e; b <= operators.size(); b = e + 1) {
    e = std::min(operators.find(',', b), operators.size());
    patterns.push_back(operators.substr(b, e - b));
  }
  return patterns;
}

std::optional<int> parseOptions(int argc, char** argv, Options& o) {
  CLI::App app{"Mutation score of the SER conformance suite: one SPIR-V fault at a time", "ser-mutate"};
  app.add_option("--tier", o.tier, "smoke (CI: capture modules x 4 scenes), default (scene.* and ser.*), full (*)")
      ->check(CLI::IsMember({"smoke", "default", "full"}));
  app.add_option("--filter", o.filter, "the cases to run against each mutant (GoogleTest-style; default: the tier's)");
  app.add_option("--caselist", o.caselists, "only the cases named in FILE, one per line (repeatable; as ser-suite's)")
      ->type_name("FILE");
  app.add_option("--modules", o.modules, "the modules to mutate, by compileGlsl name (wildcards; default: the tier's)");
  app.add_option("--operators", o.operators,
                 "operators, as FAMILY:NAME patterns, comma-separated, e.g. 'builtin.*', 'execute.*', 'float.ulp:4ulp' "
                 "(default *; mutator.h lists them)");
  app.add_option("--device", o.device, "physical device: index, UUID, PCI address or substring of its name (default: the first)");
  app.add_option("--ser-emulation", o.serEmulation,
                 "VK_LAYER_SER_emulation: off (default: SER cases run only where the driver has SER), auto (on lavapipe, "
                 "as ser-suite's default), on (native SER hidden)")
      ->check(CLI::IsMember({"off", "auto", "on"}));
  app.add_option("--validation", o.validation, "Khronos validation layer: on, off (default), auto")
      ->check(CLI::IsMember({"on", "off", "auto"}));
  app.add_option("--json", o.json, "write every mutant and the scores to FILE")->type_name("FILE");
  app.add_option("--equivalent", o.equivalentFile,
                 "known survivors: 'ID  # why' per line, or rules 'PATTERN  # why' (score.h: Equivalents)")
      ->type_name("FILE");
  app.add_flag("--expect-all-killed", o.expectKilled,
               "exit 1 unless every mutant ran and is killed or listed in --equivalent (and every listed one survives)");
  app.add_flag("--keep-going", o.keepGoing,
               "run every case of the module against every mutant (default: stop at the first kill)");
  app.add_option("--timeout", o.timeout, "seconds a mutant may run before it counts as killed (Timeout; default 60)")
      ->check(CLI::Range(1u, 86400u));
  app.add_option("--jobs", o.jobs, "worker processes running mutants at once (default 1)")->check(CLI::Range(1u, 64u));
  app.add_option("--seed", o.seed, "the seed of the mutants' random order (default 1)");
  app.add_option("--max-mutants", o.maxMutants, "score a random sample of N mutants (default: all)");
  app.add_option("--seconds", o.seconds, "start no mutant after S seconds: a random sample of what fits (default: no limit)");
  app.add_flag("--list", o.list, "list the valid mutants and exit");
  app.add_option("--rescore", o.rescoreFiles,
                 "score the mutants of earlier --json FILEs (one run, or its parts made with --from) again with the "
                 "current --equivalent rules (no device)")
      ->type_name("FILE...");
  app.add_option("--from", o.from,
                 "start at candidate N of the seeded order: continues a run that examined N (its --json 'examined')");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "ser-mutate: " << e.what() << "\n" << app.help();
    return kExitUsage;
  }
  o.tierGiven = app.count("--tier") > 0;
  if (o.filter.empty()) o.filter = o.caselists.empty() ? kTiers.at(o.tier).filter : "*";
  if (o.modules.empty()) o.modules = kTiers.at(o.tier).modules;
  return std::nullopt;
}

}  // namespace ser::mutation
