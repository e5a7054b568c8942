// ser-suite: the suite's command line. Cases are GoogleTest tests (so --gtest_filter, and in the single-process
// mode sharding through GTEST_TOTAL_SHARDS/GTEST_SHARD_INDEX and --gtest_output=xml, work as usual, under the
// suite's checks: gtest_flags.h); this adds the device
// report, the suite's own statuses, selection, reports and the closing summary.
//
// Three modes, one binary (so that the bundle ships one program and children are the parent's own code):
//   single process (the default): every case in this process, as GoogleTest runs them;
//   isolating (--isolate, or any flag that needs it): cases in child processes, crash and hang proof,
//     with results files, resume, retries and baselines (isolated_run.h);
//   --merge FILE...: the results files of shards made into one report.
// The child mode (--child NAME...) is internal: the isolating parent starts it.
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>

#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <gtest/gtest.h>

#include "framework/compare/sources.h"
#include "framework/core/case.h"
#include "framework/core/filter.h"
#include "framework/core/input_error.h"
#include "framework/core/tier.h"
#include "framework/core/session.h"
#include "framework/fuzz/coverage.h"
#include "framework/fuzz/program_text.h"
#include "framework/fuzz/seeds.h"
#include "framework/vk/device.h"
#include "framework/vk/instance.h"
#include "framework/vk/validation.h"
#include "runner/child.h"
#include "runner/exit_codes.h"
#include "runner/gtest_adapter.h"
#include "runner/gtest_flags.h"
#include "runner/html_report.h"
#include "runner/isolated_run.h"
#include "runner/junit_report.h"
#include "runner/merge.h"
#include "runner/report.h"
#include "runner/selection.h"
#include "runner/stop_signal.h"

namespace {

struct Outputs {
  std::string json, junit, html;
};

// Writes every report, each checked after close. Returns whether all were written (else it said which not).
bool writeOutputs(const ser::Report& report, const ser::Baseline* b, const Outputs& outputs) {
  for (const auto& [path, write] :
       {std::pair<std::string, std::function<bool()>>{outputs.json, [&] { return report.writeJson(outputs.json, b); }},
        std::pair<std::string, std::function<bool()>>{outputs.junit, [&] { return ser::writeJunit(outputs.junit, report, b); }},
        std::pair<std::string, std::function<bool()>>{outputs.html, [&] { return ser::writeHtml(outputs.html, report, b); }}}) {
    if (path.empty()) continue;
    errno = 0;
    if (!write()) {
      std::cerr << "ser-suite: error: cannot write " << path << (errno ? std::string(": ") + std::strerror(errno) : "")
                << "\n";
      return false;
    }
  }
  return true;
}

// Prints the summary (and, unless the single-process mode, the verdicts against the baseline), writes
// the reports and returns the exit status: 0 exactly when the results match the baseline (no baseline:
// nothing failed, flakes aside) and are complete; `incompleteCode` when cases are missing.
int finish(ser::Report& report, const ser::Baseline& baseline, bool baselineGiven, bool verdicts,
           const Outputs& outputs, int incompleteCode) {
  report.sortByName();
  report.printSummary(std::cout);
  const bool matches = verdicts ? report.printVerdicts(std::cout, baseline) : !report.anyFailure();
  std::cout.flush();
  if (!writeOutputs(report, baselineGiven ? &baseline : nullptr, outputs)) return ser::kExitBadInput;
  if (!report.incomplete().empty()) return incompleteCode;
  return matches ? ser::kExitOk : ser::kExitFailures;
}

// The identity of a path for "is this output also an input": device and inode of an existing regular
// file, else its absolute, normalised name. Empty for what may be named twice (devices, pipes: /dev/null).
std::string pathIdentity(const std::string& path) {
  struct stat st {};
  if (stat(path.c_str(), &st) == 0) {
    if (!S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode)) return "";
    return std::to_string(st.st_dev) + ":" + std::to_string(st.st_ino);
  }
  std::error_code ec;
  const auto p = std::filesystem::weakly_canonical(std::filesystem::absolute(path, ec), ec);
  return "path:" + p.string();
}

// Warns about the lines of a baseline file that name (or, as patterns, match) no case of this suite.
void warnUnknownCases(const std::string& path, const std::vector<ser::TextLine>& lines, bool patterns, const char* why) {
  const auto& all = ser::allCases();
  std::vector<ser::TextLine> unknown;
  for (const auto& line : lines) {
    bool known = false;
    if (patterns) {
      known = std::any_of(all.begin(), all.end(), [&](const ser::Case& c) { return ser::wildcardMatch(line.text, c.name); });
    } else {
      auto it = std::lower_bound(all.begin(), all.end(), line.text,
                                 [](const ser::Case& c, const std::string& n) { return c.name < n; });
      known = it != all.end() && it->name == line.text;
    }
    if (!known) unknown.push_back(line);
  }
  if (unknown.empty()) return;
  std::cerr << "ser-suite: warning: " << path << ": " << unknown.size() << (patterns ? " pattern(s) matching" : " name(s) of")
            << " no case of this suite (renamed or removed? " << why << "):\n";
  for (const auto& line : unknown) std::cerr << "  " << path << ":" << line.number << ": " << ser::printable(line.text) << "\n";
}

class PrintingSink : public ser::CaseSink {
 public:
  explicit PrintingSink(ser::Report& report) : report_(report) {}
  void finished(const ser::CaseRecord& record) override {
    ser::printCaseLine(std::cout, record);
    report_.add(record);
  }

 private:
  ser::Report& report_;
};

}  // namespace

int main(int argc, char** argv) {
  // GoogleTest would take --help for itself: ours comes first (GoogleTest's own: --gtest_help).
  bool help = false;
  for (int i = 1; i < argc; ++i) help = help || std::string(argv[i]) == "--help" || std::string(argv[i]) == "-h";
  // GoogleTest takes its own --gtest_* flags out of argv (and aborts on an --gtest_output naming no file).
  if (!help) {
    try {
      ser::checkGtestOutputSyntax(argc, argv);
    } catch (const std::invalid_argument& e) {
      std::cerr << "ser-suite: " << e.what() << "\n";
      return ser::kExitUsage;
    }
    testing::InitGoogleTest(&argc, argv);
  }

  CLI::App app{"Vulkan Shader Execution Reordering conformance suite", "ser-suite"};
  app.usage("usage: ser-suite [OPTIONS] [--gtest_* flags]");
  app.footer("GoogleTest's flags (--gtest_filter, --gtest_output=xml:FILE, sharding through GTEST_TOTAL_SHARDS and "
             "GTEST_SHARD_INDEX) apply too: --gtest_help lists them. Exit status: 0 nothing failed (isolating mode: "
             "the results match the baseline), 1 a case failed, 2 bad usage, 3 no Vulkan device, 4 no case "
             "selected, 5 bad input or output file.");
  bool list = false, measure = false, sources = false, sourcesTable = false, isolate = false, child = false;
  std::string filter = "*", tier = "default", device, validation = "auto", serEmulation = "auto", shard, fails, flakes, skips, results, resume;
  Outputs outputs;
  std::vector<std::string> caselists, merge, childCases;
  unsigned jobs = 1;
  size_t batchSize = 500;
  double timeout = 60;
  int retries = 1, attempt = 0;
  app.add_flag("--list", list, "print the names of the selected cases, one per line, and exit");
  app.add_option("--filter", filter, "GoogleTest-style filter: POS1:POS2-NEG1:NEG2 ('*', '?' wildcards)");
  std::string fuzzSeeds;
  app.add_option("--fuzz", fuzzSeeds,
                 "generated programs ser.<d>.fuzz.seed_<n> for the seeds FIRST..FIRST+COUNT-1 in place of the CI range "
                 "(SER_FUZZ_SEEDS); alone, selects them (tier full, filter 'ser.*.fuzz.*')")
      ->type_name("FIRST[:COUNT]")
      ->check(CLI::Validator(
          [](std::string& text) -> std::string {
            const size_t colon = text.find(':');
            const auto number = [](const std::string& t, uint64_t most) {
              if (t.empty() || t.size() > 19 || t.find_first_not_of("0123456789") != std::string::npos) return false;
              const uint64_t v = std::stoull(t);
              return v <= most && (most == UINT64_MAX / 2 || v > 0);
            };
            if (!number(text.substr(0, colon), UINT64_MAX / 2) ||
                (colon != std::string::npos && !number(text.substr(colon + 1), 1000000)))
              return "Value " + text + " is not FIRST[:COUNT] (whole numbers, COUNT 1 to 1000000)";
            return "";
          },
          "FIRST[:COUNT]"));
  std::string fuzzMinimise, fuzzReplay;
  bool fuzzCoverage = false;
  app.add_flag("--fuzz-coverage", fuzzCoverage,
               "print what the generated programs of the --fuzz range (default 1..2000) exercise: statements, getters, "
               "flags, hint bits, and each dialect's SER instructions with their counts; no device");
  app.add_option("--fuzz-minimise", fuzzMinimise,
                 "minimise each failing interpreted program (ser.<d>.fuzz_vm.*, up to 3 a batch) and write its reproduction "
                 "(standalone GLSL, program, expected output, replay command) into DIR (SER_FUZZ_MINIMISE)")
      ->type_name("DIR");
  app.add_option("--fuzz-replay", fuzzReplay,
                 "the program of FILE (a reproduction's .program) as ser.<d>.fuzz_replay.{compiled,interpreted} "
                 "(SER_FUZZ_REPLAY); alone, selects them")
      ->type_name("FILE");
  app.add_option("--tier", tier, "smoke, default or full: how much of the case space runs (README, \"Tiers\")")
      ->check(CLI::IsMember({"smoke", "default", "full"}))
      ->default_str("default");
  app.add_option("--caselist", caselists, "run only the cases named in FILE, one per line (repeatable)")
      ->type_name("FILE");
  app.add_option("--shard", shard, "run shard I of N (1 <= I <= N): a stable split by case name")->type_name("I/N");
  app.add_option("--device", device, "physical device: index, UUID, PCI address (domain:bus:device.function) or a substring of its name (default: the first)");
  app.add_option("--json", outputs.json, "write the results (device report, cases, summary) to this file");
  app.add_option("--junit", outputs.junit, "write JUnit XML results to this file");
  app.add_option("--html", outputs.html, "write an HTML report, DIR/index.html")->type_name("DIR");
  unsigned gpuTimeoutSeconds = 0;
  app.add_option("--gpu-timeout", gpuTimeoutSeconds, "seconds a GPU submission may take before its case is a Timeout (default 60)")
      ->check(CLI::Range(1u, 3600u));
  app.add_flag("--measure", measure, "print the largest error observed per float field, next to its tolerance");
  app.add_flag("--sources", sources, "print, per declared source of the verdicts, the cases and checks it judged");
  app.add_flag("--sources-table", sourcesTable, "print the table of sources of the verdicts (README) and exit");
  app.add_option("--validation", validation, "Khronos validation layer: on (required), off, auto (if present)")
      ->check(CLI::IsMember({"on", "off", "auto"}));
  app.add_option("--ser-emulation", serEmulation,
                 "SER through VK_LAYER_SER_emulation: auto (on lavapipe without SER only), on (every device, native "
                 "SER hidden), off")
      ->check(CLI::IsMember({"on", "off", "auto"}))
      ->default_str("auto");
  auto* isolation = app.add_option_group("isolation", "run cases in child processes (each of these implies --isolate)");
  isolation->add_flag("--isolate", isolate, "run cases in child processes: crashes and hangs become Crash and Timeout");
  isolation->add_option("--results", results, "append each result to FILE (JSON lines) as it ends")->type_name("FILE");
  isolation->add_option("--resume", resume, "continue the run whose results FILE holds, appending to it")
      ->type_name("FILE");
  isolation->add_option("--jobs", jobs, "child processes at once (default 1)")->check(CLI::Range(1u, 256u));
  isolation->add_option("--timeout", timeout, "seconds without progress before a case is a Timeout (default 60, at most 86400)")
      ->check(CLI::PositiveNumber)
      ->check(CLI::Validator(
          [](std::string& text) -> std::string {
            // CLI11's checks let NaN through (every comparison with it is false), and a day is plenty.
            char* end = nullptr;
            const double v = std::strtod(text.c_str(), &end);
            if (end == text.c_str() || *end || !std::isfinite(v) || v <= 0 || v > 86400)
              return "Value " + text + " is not a number of seconds in (0, 86400]";
            return "";
          },
          "SECONDS"));
  isolation->add_option("--batch-size", batchSize, "cases per child process (default 500)")->check(CLI::Range(1, 100000));
  isolation->add_option("--retries", retries, "times a new failure is run again to tell a flake (default 1)")
      ->check(CLI::Range(0, 10));
  isolation->add_option("--fails", fails, "baseline: expected failures, 'case.name,Status' per line")->type_name("FILE");
  isolation->add_option("--flakes", flakes, "baseline: case name patterns whose result may change")->type_name("FILE");
  app.add_option("--skips", skips, "baseline: case name patterns not to run")->type_name("FILE");
  app.add_option("--merge", merge, "merge these results files (of shards) into one report and verdict")
      ->type_name("FILE...");
  // Internal: the isolating parent starts children with these.
  app.add_flag("--child", child)->group("");
  app.add_option("--attempt", attempt)->group("");
  app.add_option("cases", childCases)->group("");
  std::optional<ser::GtestOutput> gtestOutput;
  try {
    app.parse(argc, argv);
    if (!childCases.empty() && !child) throw CLI::ExtrasError({childCases.front()});
    if (measure && (isolate || isolation->count_all() > 0))
      throw CLI::ValidationError("--measure", "works only in the single-process mode (no isolation flags)");
    if (sources && (isolate || isolation->count_all() > 0))
      throw CLI::ValidationError("--sources", "works only in the single-process mode (no isolation flags)");
    if (!shard.empty()) (void)ser::parseShard(shard);
    if (gpuTimeoutSeconds == 0)
      if (auto error = ser::gpuTimeoutSettingError()) throw std::invalid_argument(*error);
    if (!child) gtestOutput = ser::checkGtestFlags(!isolate && isolation->count_all() == 0 && merge.empty());
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "ser-suite: " << e.what() << "\n" << app.help();
    return ser::kExitUsage;
  } catch (const std::invalid_argument& e) {
    std::cerr << "ser-suite: " << e.what() << "\n" << app.help();
    return ser::kExitUsage;
  }
  isolate = isolate || isolation->count_all() > 0;
  // Through the environment, so that children, whose case list must be the parent's, take it too (cases/ser_fuzz.cpp).
  if (!fuzzSeeds.empty()) {
    setenv("SER_FUZZ_SEEDS", fuzzSeeds.c_str(), 1);
    if (!app.count("--filter")) filter = "ser.*.fuzz.*";
    if (!app.count("--tier")) tier = "full";
  }
  if (fuzzCoverage) {
    const auto range = ser::fuzz::seedRange(ser::fuzz::kCiInterpretedSeeds);  // --fuzz set SER_FUZZ_SEEDS above
    std::cout << ser::fuzz::coverageReport(range.first, range.count);
    return ser::kExitOk;
  }
  if (!fuzzMinimise.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(fuzzMinimise, ec);
    if (ec || !std::filesystem::is_directory(fuzzMinimise)) {
      std::cerr << "ser-suite: --fuzz-minimise " << fuzzMinimise << ": not a directory that can be made"
                << (ec ? " (" + ec.message() + ")" : std::string()) << "\n";
      return ser::kExitBadInput;
    }
    setenv("SER_FUZZ_MINIMISE", fuzzMinimise.c_str(), 1);
  }
  if (!fuzzReplay.empty()) {
    if (auto error = ser::fuzz::programFileError(fuzzReplay)) {
      std::cerr << "ser-suite: --fuzz-replay: " << *error << "\n";
      return ser::kExitBadInput;
    }
    setenv("SER_FUZZ_REPLAY", fuzzReplay.c_str(), 1);
    if (!app.count("--filter") && fuzzSeeds.empty()) filter = "ser.*.fuzz_replay.*";
  }
  if (sourcesTable) {
    std::cout << ser::sourcesTable();
    return ser::kExitOk;
  }
  if (!child) {
    // An output never replaces an input or another output (--results X --json X, --caselist F --json F).
    struct Use {
      std::string flag, path;
      bool output;
    };
    std::vector<Use> uses;
    for (const auto& c : caselists) uses.push_back({"--caselist", c, false});
    for (const auto& m : merge) uses.push_back({"--merge", m, false});
    for (const auto& [flag, path] : {std::pair{"--fails", fails}, std::pair{"--flakes", flakes}, std::pair{"--skips", skips}})
      if (!path.empty()) uses.push_back({flag, path, false});
    for (const auto& [flag, path] : {std::pair{"--results", results}, std::pair{"--resume", resume},
                                     std::pair{"--json", outputs.json}, std::pair{"--junit", outputs.junit}})
      if (!path.empty()) uses.push_back({flag, path, true});
    if (!outputs.html.empty()) uses.push_back({"--html", outputs.html + "/index.html", true});
    if (gtestOutput) uses.push_back({"--gtest_output", gtestOutput->path, true});
    for (size_t i = 0; i < uses.size(); ++i)
      for (size_t j = 0; j < i; ++j) {
        if (!uses[i].output && !uses[j].output) continue;
        const std::string a = pathIdentity(uses[i].path), b = pathIdentity(uses[j].path);
        if (a.empty() || a != b) continue;
        std::cerr << "ser-suite: " << uses[i].flag << " " << uses[i].path << " is the file of " << uses[j].flag << " "
                  << uses[j].path << ": an output must not overwrite an input or another output\n";
        return ser::kExitUsage;
      }
  }
  // Through the environment, so that the isolating mode's children take it too (framework/vk/device.h).
  if (gpuTimeoutSeconds) setenv("SER_GPU_TIMEOUT_MS", std::to_string(gpuTimeoutSeconds * 1000).c_str(), 1);
  const auto mode = validation == "on"    ? ser::ValidationMode::Required
                    : validation == "off" ? ser::ValidationMode::Off
                                          : ser::ValidationMode::Auto;
  const ser::SerEmulation emulation = *ser::parseSerEmulation(serEmulation);
  std::vector<ser::FaultRule> faults;
  try {
    faults = ser::faultsFromEnvironment();
  } catch (const std::invalid_argument& e) {
    std::cerr << "ser-suite: " << e.what() << "\n";
    return ser::kExitUsage;
  }

  try {
    if (child) {
      std::vector<const ser::Case*> cases;
      for (const std::string& name : childCases) {
        const auto& all = ser::allCases();
        auto it = std::lower_bound(all.begin(), all.end(), name,
                                   [](const ser::Case& c, const std::string& n) { return c.name < n; });
        if (it == all.end() || it->name != name) {
          std::cerr << "ser-suite: --child: no case is named '" << name << "'\n";
          return ser::kExitBadInput;
        }
        cases.push_back(&*it);
      }
      return ser::runChild({device, mode, emulation, attempt, faults}, cases);
    }

    const ser::Baseline baseline = ser::Baseline::load(fails, flakes, skips);
    const bool baselineGiven = !fails.empty() || !flakes.empty() || !skips.empty();
    // A baseline line naming no case of this suite (a renamed or removed case, a typo) can never apply.
    warnUnknownCases(fails, baseline.failLines(), false, "they can never fail");
    warnUnknownCases(flakes, baseline.flakeLines(), true, "they can never excuse a flake");
    warnUnknownCases(skips, baseline.skipLines(), true, "they skip nothing");
    // Every report is written once before anything runs: an unwritable path fails now, not after the
    // run, and a run killed later leaves reports that say they are incomplete.
    const auto openOutputs = [&] {
      ser::Report placeholder(nlohmann::json::object(), false);
      placeholder.addIncomplete("the run has not ended: it is running, or it was killed");
      if (gtestOutput && !ser::writeGtestPlaceholder(*gtestOutput)) {
        std::cerr << "ser-suite: error: cannot write " << gtestOutput->path << " (--gtest_output)\n";
        return false;
      }
      return writeOutputs(placeholder, baselineGiven ? &baseline : nullptr, outputs);
    };
    if (!merge.empty()) {
      if (!openOutputs()) return ser::kExitBadInput;
      auto report = ser::mergeResults(merge);
      if (report->records().empty()) {
        report->printSummary(std::cout);
        std::cout.flush();
        (void)writeOutputs(*report, baselineGiven ? &baseline : nullptr, outputs);
        std::cerr << "ser-suite: the merge holds no case: the results files hold no case record\n";
        return ser::kExitNoMatch;
      }
      return finish(*report, baseline, baselineGiven, true, outputs, ser::kExitIncomplete);
    }

    // Selection: --tier and --filter (--gtest_filter selects too, in every mode: GoogleTest's own run applies
    // it again, to the same effect), then the caselists (their union), the skips, the shard.
    const ser::SelectionFlags selectionFlags{filter, testing::GTEST_FLAG(filter), caselists, tier,
                                             app.count("--tier") > 0 || !fuzzSeeds.empty(), shard, skips};
    const ser::Selection selection = ser::selectCases(selectionFlags, baseline, ser::allCases());
    const std::vector<const ser::Case*>& selected = selection.cases;
    if (selected.empty()) {
      std::cerr << "ser-suite: " << ser::noMatchMessage(selectionFlags, selection.tier) << " ("
                << ser::allCases().size() << " cases exist; try --list)\n";
      return ser::kExitNoMatch;
    }
    if (list) {
      for (const ser::Case* c : selected) std::cout << c->name << "\n";
      return ser::kExitOk;
    }

    const auto printTier = [&] {
      std::cout << "tier " << ser::tierName(selection.tier) << ": " << selected.size() << " of " << ser::allCases().size()
                << " cases selected\n";
    };
    if (!openOutputs()) return ser::kExitBadInput;
    if (isolate) {
      printTier();
      ser::IsolatedOptions o;
      o.self = ser::selfExecutable();
      o.settings = {device, validation, serEmulation, app.count("--device") > 0, app.count("--validation") > 0,
                    app.count("--ser-emulation") > 0};
      o.shard = shard;
      o.whole = selection.whole;
      o.supervisor.jobs = jobs;
      o.supervisor.batchSize = batchSize;
      o.supervisor.timeoutSeconds = timeout;
      o.results = results;
      o.resume = resume;
      o.retries = retries;
      const char* term = std::getenv("TERM");
      o.live = isatty(1) && !(term && std::string(term) == "dumb");
      std::vector<std::string> names;
      for (const ser::Case* c : selected) names.push_back(c->name);
      ser::installStopHandlers();  // a SIGTERM ends the children and still writes the reports, marked incomplete
      ser::IsolatedOutcome outcome = ser::runIsolated(o, names, baseline);
      if (outcome.exitCode != ser::kExitOk && !outcome.report) return outcome.exitCode;
      const int status = finish(*outcome.report, baseline, baselineGiven, true, outputs, outcome.exitCode);
      return outcome.exitCode != ser::kExitOk && status != ser::kExitBadInput ? outcome.exitCode : status;
    }

    const std::unique_ptr<ser::VulkanInstance> instancePtr = ser::VulkanInstance::open(mode, emulation, device);
    ser::VulkanInstance& instance = *instancePtr;
    const ser::DeviceInfo& info = instance.select(device);
    std::cout << ser::formatDeviceReport(info);
    std::cout << "  validation layer:     " << (instance.validationEnabled() ? "on" : "off") << "\n";
    printTier();
    std::cout << "\n";
    std::cout.flush();
    ser::Report report(ser::deviceReportJson(info), instance.validationEnabled());
    {
      ser::Session session(info);  // its devices go before the instance does
      PrintingSink sink(report);
      ser::installStopHandlers();  // a SIGTERM (a CI job's time limit) still gets the results written
      ser::runWithGoogleTest(session, selected, sink, faults);
    }
    if (measure) report.printErrors(std::cout);
    if (sources) report.printSources(std::cout);
    report.setValidationErrors(ser::ValidationLog::get().totalErrors());
    const int sig = ser::stopSignal();
    if (sig)
      report.addIncomplete("stopped by signal " + std::to_string(sig) + ": " + std::to_string(report.records().size()) +
                           " of " + std::to_string(selected.size()) + " cases ended");
    int status = finish(report, baseline, baselineGiven, false, outputs, 128 + sig);
    if (gtestOutput && !ser::gtestOutputWritten(*gtestOutput)) {
      std::cerr << "ser-suite: error: cannot write " << gtestOutput->path << " (--gtest_output): GoogleTest's file "
                << "did not reach the disk whole\n";
      status = ser::kExitBadInput;
    }
    if (sig && status != ser::kExitBadInput) {
      std::cerr << "ser-suite: stopped by signal " << sig << ": the cases after the one running then were not run; "
                << "the results of those that ended are written\n";
      return 128 + sig;
    }
    return status;
  } catch (const ser::NoDeviceError& e) {
    std::cerr << "ser-suite: no Vulkan device: " << e.what() << "\n";
    return ser::kExitNoDevice;
  } catch (const ser::InputError& e) {
    std::cerr << "ser-suite: error: " << e.what() << "\n";
    return ser::kExitBadInput;
  } catch (const std::logic_error& e) {  // allCases(): two cases of one name
    std::cerr << "ser-suite: error: the cases could not be generated: " << e.what() << "\n";
    return ser::kExitBadInput;
  }
}
