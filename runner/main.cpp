// ser-suite: the suite's command line. Cases are GoogleTest tests (so --gtest_filter, sharding through
// GTEST_TOTAL_SHARDS/GTEST_SHARD_INDEX and --gtest_output=xml work as usual); this adds the device
// report, the suite's own statuses, --list/--filter/--device/--json and the closing summary.
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <gtest/gtest.h>

#include "framework/core/case.h"
#include "framework/core/filter.h"
#include "framework/core/session.h"
#include "framework/vk/instance.h"
#include "runner/exit_codes.h"
#include "runner/gtest_adapter.h"
#include "runner/report.h"

int main(int argc, char** argv) {
  // GoogleTest would take --help for itself: ours comes first (GoogleTest's own: --gtest_help).
  bool help = false;
  for (int i = 1; i < argc; ++i) help = help || std::string(argv[i]) == "--help" || std::string(argv[i]) == "-h";
  // GoogleTest takes its own --gtest_* flags out of argv.
  if (!help) testing::InitGoogleTest(&argc, argv);

  CLI::App app{"Vulkan Shader Execution Reordering conformance suite", "ser-suite"};
  app.usage("usage: ser-suite [OPTIONS] [--gtest_* flags]");
  app.footer("GoogleTest's flags (--gtest_filter, --gtest_output=xml:FILE, sharding through GTEST_TOTAL_SHARDS and "
             "GTEST_SHARD_INDEX) apply too: --gtest_help lists them. Exit status: 0 nothing failed, 1 a case "
             "failed, 2 bad usage, 3 no Vulkan device, 4 no case selected, 5 bad input or output file.");
  bool list = false, measure = false;
  std::string filter = "*", device, json, validation = "auto";
  app.add_flag("--list", list, "print the names of the selected cases, one per line, and exit");
  app.add_option("--filter", filter, "GoogleTest-style filter: POS1:POS2-NEG1:NEG2 ('*', '?' wildcards)");
  app.add_option("--device", device, "physical device: index, or a substring of its name (default: the first)");
  app.add_option("--json", json, "write the results (device report, cases, summary) to this file");
  app.add_flag("--measure", measure, "print the largest error observed per float field, next to its tolerance");
  app.add_option("--validation", validation, "Khronos validation layer: on (required), off, auto (if present)")
      ->check(CLI::IsMember({"on", "off", "auto"}));
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "ser-suite: " << e.what() << "\n" << app.help();
    return ser::kExitUsage;
  }

  std::vector<const ser::Case*> selected;
  try {
    const ser::CaseFilter caseFilter(filter);
    for (const ser::Case& c : ser::allCases())
      if (caseFilter.matches(c.name)) selected.push_back(&c);
  } catch (const std::exception& e) {
    std::cerr << "ser-suite: error: the cases could not be generated: " << e.what() << "\n";
    return ser::kExitBadInput;
  }
  if (selected.empty()) {
    std::cerr << "ser-suite: no case matches --filter '" << filter << "' (" << ser::allCases().size()
              << " cases exist; try --list)\n";
    return ser::kExitNoMatch;
  }
  if (list) {
    for (const ser::Case* c : selected) std::cout << c->name << "\n";
    return ser::kExitOk;
  }

  const auto mode = validation == "on"    ? ser::ValidationMode::Required
                    : validation == "off" ? ser::ValidationMode::Off
                                          : ser::ValidationMode::Auto;
  try {
    ser::Instance instance(mode);
    const ser::DeviceInfo& info = instance.select(device);
    std::cout << ser::formatDeviceReport(info);
    std::cout << "  validation layer:     " << (instance.validationEnabled() ? "on" : "off") << "\n\n";
    std::cout.flush();
    ser::Report report(info, instance.validationEnabled());
    {
      ser::Session session(info);  // its devices go before the instance does
      ser::runWithGoogleTest(session, selected, report);
    }
    if (measure) report.printErrors(std::cout);
    report.printSummary(std::cout);
    if (!json.empty() && !report.writeJson(json)) {
      std::cerr << "ser-suite: error: cannot write " << json << "\n";
      return ser::kExitBadInput;
    }
    return report.anyFailure() ? ser::kExitFailures : ser::kExitOk;
  } catch (const ser::NoDeviceError& e) {
    std::cerr << "ser-suite: no Vulkan device: " << e.what() << "\n";
    return ser::kExitNoDevice;
  }
}
