#include "suite/case.hpp"

#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include <omp.h>

#include "io/run_output.hpp"

namespace pfsph::verify {

using nlohmann::json;

Check make_check(std::string quantity, double measured, double error, double target, double tolerance,
                 Relation relation, std::string derivation) {
  Check c{std::move(quantity), measured, error, target, tolerance, relation, std::move(derivation), false};
  const bool finite = std::isfinite(measured) && std::isfinite(tolerance) && std::isfinite(target) && tolerance >= 0;
  switch (relation) {
    case Relation::within:
      c.pass = finite && std::abs(measured - target) <= tolerance;
      break;
    case Relation::at_most:
      c.pass = finite && measured <= target + tolerance;
      break;
    case Relation::at_least:
      c.pass = finite && measured >= target - tolerance;
      break;
  }
  return c;
}

bool CaseResult::pass() const {
  if (checks.empty()) return false;
  for (const auto& c : checks)
    if (!c.pass) return false;
  return true;
}

const char* to_string(Relation r) {
  switch (r) {
    case Relation::within:
      return "within";
    case Relation::at_most:
      return "at_most";
    case Relation::at_least:
      return "at_least";
  }
  return "?";
}

namespace {
Relation parse_relation(const std::string& s) {
  if (s == "within") return Relation::within;
  if (s == "at_most") return Relation::at_most;
  if (s == "at_least") return Relation::at_least;
  throw std::invalid_argument("unknown relation '" + s + "'");
}
// JSON has no NaN: a non-finite number is written as null and read back as NaN.
json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
double get_num(const json& j, const char* key) {
  const auto& v = j.at(key);
  return v.is_null() ? std::nan("") : v.get<double>();
}
}  // namespace

std::string to_json(const CaseResult& r, const Context& ctx) {
  json j;
  j["case"] = r.name;
  j["mode"] = r.mode;
  j["pass"] = r.pass();
  j["checks"] = json::array();
  for (const auto& c : r.checks)
    j["checks"].push_back({{"quantity", c.quantity},
                           {"measured", num(c.measured)},
                           {"error", num(c.error)},
                           {"target", num(c.target)},
                           {"tolerance", num(c.tolerance)},
                           {"relation", to_string(c.relation)},
                           {"derivation", c.derivation},
                           {"pass", c.pass}});
  j["reports"] = json::array();
  for (const auto& q : r.reports)
    j["reports"].push_back(
        {{"quantity", q.quantity}, {"value", num(q.value)}, {"error", num(q.error)}, {"note", q.note}});
  j["notes"] = r.notes;
  j["files"] = r.data_files;
  j["plot"] = r.plot;
  j["seconds"] = r.seconds;
  j["provenance"] = {{"version", io::build_version()},
                     {"build", io::build_description()},
                     {"backend", to_string(ctx.backend)},
                     {"threads", ctx.threads > 0 ? ctx.threads : omp_get_max_threads()},
                     {"command", ctx.command}};
  return j.dump(2) + "\n";
}

CaseResult from_json(const std::string& text) {
  const json j = json::parse(text);
  CaseResult r;
  r.name = j.at("case").get<std::string>();
  r.mode = j.value("mode", "");
  for (const auto& c : j.at("checks")) {
    Check k;
    k.quantity = c.at("quantity").get<std::string>();
    k.measured = get_num(c, "measured");
    k.error = get_num(c, "error");
    k.target = get_num(c, "target");
    k.tolerance = get_num(c, "tolerance");
    k.relation = parse_relation(c.value("relation", "within"));
    k.derivation = c.value("derivation", "");
    k.pass = c.at("pass").get<bool>();
    r.checks.push_back(k);
  }
  for (const auto& q : j.value("reports", json::array()))
    r.reports.push_back(
        {q.at("quantity").get<std::string>(), get_num(q, "value"), get_num(q, "error"), q.value("note", "")});
  r.notes = j.value("notes", std::vector<std::string>{});
  r.data_files = j.value("files", std::vector<std::string>{});
  r.plot = j.value("plot", "");
  r.seconds = j.value("seconds", 0.0);
  return r;
}

}  // namespace pfsph::verify
