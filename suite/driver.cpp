#include "suite/driver.hpp"

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <sstream>

#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include "io/atomic_file.hpp"
#include "io/run_output.hpp"

namespace pfsph::verify {

namespace fs = std::filesystem;

const CaseInfo& Suite::find(const std::string& name) const {
  std::string known;
  for (const auto& c : cases) {
    if (c.name == name) return c;
    known += (known.empty() ? "" : ", ") + c.name;
  }
  throw std::invalid_argument("unknown " + command + " case '" + name + "' (known: " + known + ")");
}

namespace {

void plot(const VerifyOptions& o, CaseResult& r, std::ostream& log) {
  if (o.plot_script.empty()) return;
  const fs::path png = o.out / (r.name + ".png");
  const std::string cmd = o.python + " '" + o.plot_script.string() + "' '" + (o.out / (r.name + ".json")).string() +
                          "' '" + png.string() + "' > '" + (o.out / (r.name + ".plot.log")).string() + "' 2>&1";
  if (std::system(cmd.c_str()) == 0 && fs::exists(png)) {
    r.plot = r.name + ".png";
  } else {
    log << "warning: the plot of " << r.name << " failed (see " << (o.out / (r.name + ".plot.log")).string() << ")\n";
  }
}

std::string num(double v, int prec = 4) {
  if (!std::isfinite(v)) return "n/a";
  std::ostringstream s;
  s << std::setprecision(prec) << v;
  return s.str();
}

std::string seconds(double v) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(v < 10 ? 2 : 0) << v << " s";
  return s.str();
}

std::string md(std::string s) {  // table cells: no pipes
  for (auto& c : s)
    if (c == '|') c = '/';
  return s;
}

}  // namespace

int run_verify(const VerifyOptions& o, std::ostream& log) {
  fs::create_directories(o.out);
  if (!o.suite) throw std::invalid_argument("run_verify: no suite given");
  int failed = 0;
  const Suite& suite = *o.suite;
  if (!o.report_only) {
    std::vector<const CaseInfo*> todo;
    if (o.cases.empty())
      for (const auto& c : suite.cases) todo.push_back(&c);
    else
      for (const auto& n : o.cases) todo.push_back(&suite.find(n));
    Context ctx;
    ctx.suite = suite.command;
    ctx.quick = o.quick || o.smoke;
    ctx.smoke = o.smoke;
    ctx.out = o.out;
    ctx.backend = o.backend;
    ctx.threads = o.threads;
    ctx.command = o.command;
    ctx.log = [&log](const std::string& m) { log << m << std::endl; };
    for (const auto* c : todo) {
      log << "== " << c->name << (o.quick ? " (quick)" : " (full)") << std::endl;
      const auto t0 = std::chrono::steady_clock::now();
      CaseResult r;
      try {
        r = c->run(ctx);
      } catch (const std::exception& e) {
        r = CaseResult{};
        r.name = c->name;
        r.mode = o.smoke ? "smoke" : o.quick ? "quick" : "full";
        r.notes.push_back(std::string("the case stopped with an error: ") + e.what());
        log << "error: " << c->name << ": " << e.what() << std::endl;
      }
      r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      io::write_atomically(o.out / (r.name + ".json"), [&](std::ostream& s) { s << to_json(r, ctx); });
      plot(o, r, log);
      if (!r.plot.empty())  // rewrite with the plot's name
        io::write_atomically(o.out / (r.name + ".json"), [&](std::ostream& s) { s << to_json(r, ctx); });
      for (const auto& k : r.checks)
        log << "  [" << (k.pass ? "pass" : "FAIL") << "] " << k.quantity << ": " << num(k.measured) << " +- "
            << num(k.error) << " vs " << num(k.target) << " (" << to_string(k.relation) << ", tol " << num(k.tolerance)
            << ")" << std::endl;
      log << c->name << ": " << (r.pass() ? "PASS" : "FAIL") << " in " << seconds(r.seconds) << std::endl;
      if (!r.pass()) ++failed;
    }
  }
  if (!o.report.empty()) {
    // the full mode ships the contact-angle calibration it measured (compiled in at the next build),
    // when the results folder holds a full-mode contact-angle result that ran to the end
    const fs::path cal = o.out / "contact-angle-calibration.csv", js = o.out / "contact-angle.json";
    if (o.source.empty())
      throw std::invalid_argument("run_verify: a report needs the source tree (VerifyOptions::source)");
    const fs::path shipped = o.source / "data" / "contact-angle-calibration.csv";
    if (fs::exists(cal) && fs::exists(js)) {
      std::ifstream in(js);
      std::stringstream ss;
      ss << in.rdbuf();
      const CaseResult ca = from_json(ss.str());
      if (ca.mode == "full" && !ca.checks.empty()) {
        fs::create_directories(shipped.parent_path());
        fs::copy_file(cal, shipped, fs::copy_options::overwrite_existing);
        log << "calibration table written to " << shipped.string() << " (rebuild to use it)" << std::endl;
      }
    }
    write_report(suite, o.out, o.report, o.source);
    log << "report written to " << o.report.string() << std::endl;
  }
  return failed;
}

std::string expand_fragment(const std::string& text, const CaseResult& r, const std::string& where) {
  std::string out;
  std::size_t pos = 0;
  while (true) {
    const std::size_t open = text.find("{{", pos);
    if (open == std::string::npos) break;
    const std::size_t close = text.find("}}", open);
    if (close == std::string::npos) throw std::invalid_argument(where + ": '{{' without '}}'");
    const std::string q = text.substr(open + 2, close - open - 2);
    std::optional<double> v;
    for (const auto& k : r.checks)
      if (k.quantity == q) v = k.measured;
    for (const auto& k : r.reports)
      if (!v && k.quantity == q) v = k.value;
    if (!v) throw std::invalid_argument(where + " cites '" + q + "', which " + r.name + "'s results do not hold");
    out += text.substr(pos, open - pos) + num(*v);
    pos = close + 2;
  }
  return out + text.substr(pos);
}

void write_report(const Suite& suite, const fs::path& results, const fs::path& report, const fs::path& source) {
  const fs::path fragments = source / suite.fragments;
  const auto fragment = [&](const std::string& name) -> std::optional<std::string> {
    std::ifstream in(fragments / (name + ".md"));
    if (!in) return std::nullopt;
    std::stringstream ss;
    ss << in.rdbuf();
    std::string t = ss.str();
    while (!t.empty() && (t.back() == '\n' || t.back() == ' ')) t.pop_back();
    return t;
  };
  const auto intro = fragment("intro");
  if (!intro)
    throw std::invalid_argument("the report's intro fragment " + (fragments / "intro.md").string() + " is missing");
  std::vector<std::pair<const CaseInfo*, std::optional<CaseResult>>> all;
  std::map<std::string, std::string> provenance;
  for (const auto& c : suite.cases) {
    const fs::path f = results / (c.name + ".json");
    if (!fs::exists(f)) {
      all.emplace_back(&c, std::nullopt);
      continue;
    }
    std::ifstream in(f);
    std::stringstream ss;
    ss << in.rdbuf();
    CaseResult r = from_json(ss.str());
    if (r.mode != "full")
      throw std::invalid_argument("the report is made from full-mode results; " + f.string() + " is " + r.mode);
    const auto j = nlohmann::json::parse(ss.str());
    const auto& pv = j["provenance"];
    provenance[c.name] = pv.value("version", "?") + ", " + pv.value("build", "?") + ", backend " +
                         pv.value("backend", "?") + ", " + std::to_string(pv.value("threads", 0)) + " thread(s), `" +
                         pv.value("command", "") + "`";
    all.emplace_back(&c, std::move(r));
  }
  io::write_atomically(report, [&](std::ostream& o) {
    const std::string cmd = "pfsph " + suite.command;
    o << "# " << suite.title << "\n\n"
      << "Generated by `" << cmd << "` (full mode) from the CASE.json files in `" << results.string()
      << "`; do not edit by hand (its prose: `" << suite.fragments << "/`). " << *intro
      << " Quick variants run in the test command under the CTest label `" << suite.label
      << "` (tests/CMakeLists.txt lists which); this report comes from the full mode.\n\n"
      << "Provenance: per case, below (version, build, backend, threads, the command that ran it).\n\n"
      << "Reproduce: `build/release/" << cmd << "` (all cases, full mode; writes " << suite.results.string()
      << "/ and this file), or one case: `build/release/" << cmd << " CASE`. Quick variants: `" << cmd
      << " --quick --output DIR`.\n\n"
      << "| case | paper | mode | verdict | checks passed | wall time |\n|---|---|---|---|---|---|\n";
    for (const auto& [c, r] : all) {
      if (!r) {
        o << "| " << c->name << " | " << c->section << " | - | not run | - | - |\n";
        continue;
      }
      int passed = 0;
      for (const auto& k : r->checks) passed += k.pass;
      o << "| [" << c->name << "](#" << c->name << ") | " << c->section << " | " << r->mode << " | "
        << (r->pass() ? "**pass**" : "**FAIL**") << " | " << passed << "/" << r->checks.size() << " | "
        << (c->name == "diffusion" ? "(in thermostat)" : seconds(r->seconds)) << " |\n";
    }
    if (!suite.summary_prefix.empty()) {
      o << "\n## Summary\n\n| case | " << md(suite.summary_prefix) << " | value |\n|---|---|---|\n";
      for (const auto& [c, r] : all)
        if (r)
          for (const auto& q : r->reports)
            if (q.quantity.rfind(suite.summary_prefix, 0) == 0)
              o << "| [" << c->name << "](#" << c->name << ") | " << md(q.quantity.substr(suite.summary_prefix.size()))
                << " | " << md(q.note) << " |\n";
    }
    for (const auto& [c, r] : all) {
      o << "\n## " << c->name << "\n\n" << c->title << " (paper " << c->section << ").\n\n";
      if (!r) {
        o << "Not run.\n";
        continue;
      }
      o << "Provenance: " << provenance[c->name] << ".\n\n";
      // every case has its prose: a renamed case without its fragment stops the report (as the intro does)
      const auto f = fragment(c->name);
      if (!f)
        throw std::invalid_argument("the report's fragment " + (fragments / (c->name + ".md")).string() +
                                    " for case '" + c->name + "' is missing");
      o << "**What the full runs showed** (`" << suite.fragments << "/" << c->name
        << ".md`): " << expand_fragment(*f, *r, (fragments / (c->name + ".md")).string()) << "\n\n";
      o << "Command: `" << cmd << " " << (r->mode == "quick" ? "--quick " : "") << c->name << "`; mode " << r->mode
        << ", " << seconds(r->seconds) << "; verdict " << (r->pass() ? "**pass**" : "**FAIL**") << ".\n\n";
      for (const auto& n : r->notes) o << n << "\n\n";
      o << "| check | measured | ± | target | relation | tolerance | verdict | derivation of the tolerance |\n"
        << "|---|---|---|---|---|---|---|---|\n";
      for (const auto& k : r->checks)
        o << "| " << md(k.quantity) << " | " << num(k.measured) << " | " << num(k.error, 2) << " | " << num(k.target)
          << " | " << to_string(k.relation) << " | " << num(k.tolerance, 3) << " | " << (k.pass ? "pass" : "**FAIL**")
          << " | " << md(k.derivation) << " |\n";
      if (!r->reports.empty()) {
        o << "\n*Reported* (not gated):\n\n| quantity | value | ± | note |\n|---|---|---|---|\n";
        for (const auto& q : r->reports)
          o << "| " << md(q.quantity) << " | " << num(q.value) << " | " << num(q.error, 2) << " | " << md(q.note)
            << " |\n";
      }
      if (!r->plot.empty() && fs::exists(results / r->plot)) {  // the plot stays with its results
        const fs::path link = fs::weakly_canonical(fs::absolute(results / r->plot))
                                  .lexically_relative(fs::weakly_canonical(fs::absolute(report)).parent_path());
        o << "\n![" << c->name << "](" << link.generic_string() << ")\n";
      }
      if (!r->data_files.empty()) {
        o << "\nData: ";
        for (std::size_t k = 0; k < r->data_files.size(); ++k) o << (k ? ", " : "") << "`" << r->data_files[k] << "`";
        o << " (in the results folder).\n";
      }
    }
  });
}

}  // namespace pfsph::verify
