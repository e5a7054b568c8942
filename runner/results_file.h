// The results file (--results, --resume): JSON lines, written as cases end so that killing the runner at
// any moment loses nothing already finished.
//   line 1: {"type": "run", "format": 1, "device": {...}, "device_text": "...", "validation": bool,
//            "selection": {"cases": N, "hash": "..."}}
//   then:   {"type": "case", "attempt": 0, <record.h's fields>}   one per case, in the order they ended;
//           {"type": "case", "attempt": K, ...}                   the K-th retry of a failing case
// A run killed while writing leaves at most one incomplete last line: readers ignore it (with a warning),
// --resume cuts it off before appending.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "runner/record.h"

namespace ser {

struct RunHeader {
  nlohmann::json device;
  std::string deviceText;
  bool validation = false;
  nlohmann::json selection;  // {"cases": N, "hash": "..."}: what --resume checks it continues
};

// The selection of a run, as the header stores it: the number of cases and a hash of their names.
nlohmann::json selectionJson(const std::vector<std::string>& names);

struct ResultsFile {
  std::optional<RunHeader> header;  // none: the run ended before its first child reported a device
  std::vector<CaseRecord> records;  // attempt 0 of each case, its retries folded into record.retries
  std::map<std::string, size_t> lineOf;  // case name -> line of its first attempt
  size_t completeBytes = 0;         // the length up to the end of the last complete line
  std::optional<std::string> warning;  // about an incomplete last line
};

// Throws InputError ("FILE:LINE: ...") on anything malformed before the last line.
ResultsFile readResultsFile(const std::string& path);

class ResultsWriter {
 public:
  ResultsWriter() = default;
  ~ResultsWriter();
  ResultsWriter(const ResultsWriter&) = delete;
  ResultsWriter& operator=(const ResultsWriter&) = delete;

  // Truncates the file, or (resume) cuts it to `keepBytes` and appends. Returns false when it cannot.
  bool open(const std::string& path, std::optional<size_t> keepBytes);
  bool isOpen() const { return fd_ >= 0; }
  bool writeHeader(const RunHeader& header);
  // One attempt's own record (its retries, if any, are left out).
  bool writeAttempt(const CaseRecord& record, int attempt);

 private:
  bool writeLine(const nlohmann::json& j);
  int fd_ = -1;
};

}  // namespace ser
