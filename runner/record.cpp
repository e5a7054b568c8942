#include "runner/record.h"

#include <cstdio>
#include <ostream>
#include <stdexcept>

namespace ser {

bool CaseRecord::flaky() const {
  for (Status s : retries)
    if (s != result.status) return true;
  return false;
}

nlohmann::json recordJson(const CaseRecord& r) {
  nlohmann::json j = {{"name", r.name},
                      {"status", statusName(r.result.status)},
                      {"message", r.result.message},
                      {"seconds", r.seconds}};
  if (!r.output.empty()) j["output"] = r.output;
  if (!r.errors.is_null()) j["errors"] = r.errors;
  if (!r.images.is_null()) j["images"] = r.images;
  if (r.validationErrors) j["validation_errors"] = r.validationErrors;
  if (!r.result.serEmulation.empty()) j["ser_emulation"] = r.result.serEmulation;
  if (!r.retries.empty()) {
    j["retries"] = nlohmann::json::array();
    for (Status s : r.retries) j["retries"].push_back(statusName(s));
  }
  return j;
}

namespace {

const nlohmann::json& field(const nlohmann::json& j, const char* name, nlohmann::json::value_t type) {
  auto it = j.find(name);
  const bool number = type == nlohmann::json::value_t::number_float;
  if (it == j.end() || (number ? !it->is_number() : it->type() != type))
    throw std::runtime_error(std::string("a case record needs ") + (number ? "a number" : "a string") + " '" +
                             name + "'");
  return *it;
}

}  // namespace

CaseRecord recordFromJson(const nlohmann::json& j) {
  if (!j.is_object()) throw std::runtime_error("a case record must be a JSON object");
  CaseRecord r;
  r.name = field(j, "name", nlohmann::json::value_t::string).get<std::string>();
  const std::string status = field(j, "status", nlohmann::json::value_t::string).get<std::string>();
  const auto parsed = parseStatus(status);
  if (!parsed) throw std::runtime_error("unknown status '" + status + "'");
  r.result.status = *parsed;
  r.result.message = field(j, "message", nlohmann::json::value_t::string).get<std::string>();
  r.seconds = field(j, "seconds", nlohmann::json::value_t::number_float).get<double>();
  if (auto it = j.find("output"); it != j.end() && it->is_string()) r.output = it->get<std::string>();
  if (auto it = j.find("errors"); it != j.end()) r.errors = *it;
  if (auto it = j.find("images"); it != j.end()) r.images = *it;
  if (auto it = j.find("validation_errors"); it != j.end() && it->is_number_unsigned())
    r.validationErrors = it->get<size_t>();
  if (auto it = j.find("ser_emulation"); it != j.end() && it->is_string()) r.result.serEmulation = it->get<std::string>();
  return r;
}

void printCaseLine(std::ostream& out, const CaseRecord& r) {
  char line[64];
  std::snprintf(line, sizeof line, "%-20s", std::string(statusName(r.result.status)).c_str());
  out << line << " " << r.name;
  std::snprintf(line, sizeof line, " (%.3f s)", r.seconds);
  out << line << "\n";
  if (r.result.status != Status::Pass && !r.result.message.empty()) out << "    " << r.result.message << "\n";
  out.flush();
}

}  // namespace ser
