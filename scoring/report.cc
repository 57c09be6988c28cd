#include "scoring/report.h"

#include <algorithm>
#include <fstream>
#include <functional>
#include <iomanip>
#include <map>
#include <optional>
#include <regex>
#include <set>
#include <sstream>

#include "core/input_error.h"
#include "scoring/box_plot_svg.h"
#include "scoring/internal/text_table.h"
#include "scoring/paper_figures.h"
#include "scoring/statistics.h"
#include "scoring/task_kind.h"

namespace ihm::scoring {
namespace {

using internal::CsvField;
using internal::Escape;
using internal::HtmlOf;
using internal::MarkdownOf;
using internal::TextTable;

// A success that made less of its change than this is counted apart in the strategies table.
constexpr double kLittleProgress = 0.1;

const char* LevelName(int level) { return level == 1 ? "I" : level == 2 ? "II" : "III"; }

// One trial, flattened, with what the tables need.
struct Row {
  const TrialRecord* trial;
  std::string source;
  int level;
  std::string object;
  std::string method;
  bool discarded;
  std::string outcome;  // "success" when the record has none
  TaskKind kind;
};

using Getter = std::function<std::optional<double>(const TrialRecord&)>;

struct Column {
  const char* header;
  double scale;  // SI → report unit (cm, %, s)
  Getter get;
};

std::optional<double> Scaled(const std::optional<double>& v, double scale) {
  return v ? std::optional<double>(*v * scale) : std::nullopt;
}

std::string Fmt(const std::optional<double>& v, int digits = 3) {
  if (!v) return "–";
  std::ostringstream out;
  out.precision(digits);
  out << *v;
  return out.str();
}

// With `digits` decimals (Fmt gives significant digits): the kinds table's 0.34 cm and 1.2 %.
std::string Fixed(const std::optional<double>& v, int digits) {
  if (!v) return "–";
  std::ostringstream out;
  out << std::fixed << std::setprecision(digits) << *v;
  return out.str();
}

// A percentage of `of` trials, or a dash when there are none.
std::string PercentText(int n, int of, int digits) {
  if (of <= 0) return "–";
  std::ostringstream out;
  out.precision(digits);
  out << 100.0 * n / of;
  return out.str();
}

std::string CsvNumber(const std::optional<double>& v) { return v ? Fmt(v, 8) : std::string(); }

std::optional<double> MedianOf(const std::vector<const Row*>& rows, const Getter& get,
                               double scale) {
  std::vector<double> values;
  for (const Row* r : rows) {
    if (r->discarded) continue;
    if (const auto v = get(*r->trial)) values.push_back(*v * scale);
  }
  if (values.empty()) return std::nullopt;
  return Median(values);
}

const std::vector<Column>& SetupColumns() {
  static const std::vector<Column> columns = {
      {"setup err_pos (cm)", 100,
       [](const TrialRecord& t) {
         return t.setup.errors ? t.setup.errors->err_pos_m : std::nullopt;
       }},
      {"setup err_or %", 1,
       [](const TrialRecord& t) {
         return t.setup.errors ? t.setup.errors->err_or_pct : std::nullopt;
       }},
      {"setup G_euc (cm)", 100,
       [](const TrialRecord& t) {
         return t.setup.errors ? t.setup.errors->g_euc_m : std::nullopt;
       }},
      {"setup G_geo (cm)", 100,
       [](const TrialRecord& t) {
         return t.setup.errors ? t.setup.errors->g_geo_m : std::nullopt;
       }},
  };
  return columns;
}

std::optional<double> Metric(const TrialRecord& t, std::optional<double> TrialMetrics::*field) {
  return t.metrics ? (*t.metrics).*field : std::nullopt;
}

const std::vector<Column>& ReachedColumns() {
  static const std::vector<Column> columns = {
      {"err_pos (cm)", 100,
       [](const TrialRecord& t) { return Metric(t, &TrialMetrics::err_pos_m); }},
      {"err_pos %", 1, [](const TrialRecord& t) { return Metric(t, &TrialMetrics::err_pos_pct); }},
      {"err_or %", 1, [](const TrialRecord& t) { return Metric(t, &TrialMetrics::err_or_pct); }},
      {"G_euc (cm)", 100, [](const TrialRecord& t) { return Metric(t, &TrialMetrics::g_euc_m); }},
      {"G_geo (cm)", 100, [](const TrialRecord& t) { return Metric(t, &TrialMetrics::g_geo_m); }},
      {"G_min (cm)", 100, [](const TrialRecord& t) { return Metric(t, &TrialMetrics::g_min_m); }},
  };
  return columns;
}

const std::vector<Column>& TimeColumns() {
  static const std::vector<Column> columns = {
      {"plan (s)", 1, [](const TrialRecord& t) { return t.times.plan_s; }},
      {"execution (s)", 1, [](const TrialRecord& t) { return t.times.exec_s; }},
      {"offline (s)", 1, [](const TrialRecord& t) { return t.times.offline_s; }},
  };
  return columns;
}

// "2 dropped; 1 violation (R-hold)" over the non-discarded trials. Causes that differ only in
// their numbers (ten infeasible tosses, each a few ms longer in the air) count as one, shown as
// the first of them was given.
std::string FailureCauses(const std::vector<const Row*>& rows, int* failed) {
  static const std::regex kNumber(R"([0-9]+(\.[0-9]+)?)");
  struct Cause {
    std::string first;
    int count = 0;
  };
  std::map<std::string, Cause> causes;  // by the cause with its numbers masked
  *failed = 0;
  for (const Row* r : rows) {
    if (r->discarded || r->outcome == "success") continue;
    ++*failed;
    std::string cause = r->outcome;
    if (r->outcome == "violation" && !r->trial->violations.empty())
      cause += " (" + r->trial->violations[0].rule + ")";
    else if (!r->trial->cause.empty())
      cause += " (" + r->trial->cause + ")";
    Cause& c = causes[std::regex_replace(cause, kNumber, "#")];
    if (c.count++ == 0) c.first = cause;
  }
  std::string text;
  for (const auto& [key, c] : causes)
    text += (text.empty() ? "" : "; ") + std::to_string(c.count) + " " + c.first;
  return text.empty() ? "none" : text;
}

// The strategies × task kinds table, as rows of cells (the first the header): per method and kind,
// the trials that succeeded (kept every rule, held the object, not discarded) of those attempted
// (not answered infeasible), then the median err_pos and err_or over them, and what else happened;
// "—" where the method answered infeasible to every trial of the kind. Last, the median plan and
// execution times over the attempted trials.
TextTable KindsTable(const std::vector<Row>& rows) {
  std::vector<TaskKind> kinds;
  std::vector<std::string> methods;
  for (const Row& r : rows) {
    if (std::none_of(kinds.begin(), kinds.end(),
                     [&](const TaskKind& k) { return k.label == r.kind.label; }))
      kinds.push_back(r.kind);
    if (std::find(methods.begin(), methods.end(), r.method) == methods.end())
      methods.push_back(r.method);
  }
  std::stable_sort(kinds.begin(), kinds.end(),
                   [](const TaskKind& a, const TaskKind& b) { return a.order < b.order; });
  TextTable table(1, {"strategy"});
  for (const TaskKind& k : kinds) table[0].push_back(k.label);
  table[0].push_back("median plan / execution");
  for (const std::string& method : methods) {
    std::vector<std::string>& cells = table.emplace_back(1, method);
    std::vector<const Row*> attempted_all;
    for (const TaskKind& k : kinds) {
      std::vector<const Row*> attempted, succeeded;
      int seen = 0, no_progress = 0;
      std::map<std::string, int> others;
      for (const Row& r : rows) {
        if (r.method != method || r.kind.label != k.label) continue;
        ++seen;
        if (r.outcome == "infeasible") continue;
        attempted.push_back(&r);
        attempted_all.push_back(&r);
        if (r.outcome == "success") {
          succeeded.push_back(&r);
          const auto& m = r.trial->metrics;
          no_progress += m && m->progress && *m->progress < kLittleProgress;
        } else {
          ++others[r.outcome];
        }
      }
      if (seen == 0 || attempted.empty()) {
        cells.push_back(seen == 0 ? "" : "—");
        continue;
      }
      // A Level II kind has no pose errors: its cell gives the region error G_euc.
      const auto median = [&](int column) {
        return MedianOf(succeeded, ReachedColumns()[column].get, ReachedColumns()[column].scale);
      };
      std::string cell =
          std::to_string(succeeded.size()) + "/" + std::to_string(attempted.size()) + " · " +
          (attempted[0]->level == 2 ? "G_euc " + Fixed(median(3), 2) + " cm"
                                    : Fixed(median(0), 2) + " cm · " + Fixed(median(2), 1) + " %");
      std::string extra;
      if (no_progress > 0) extra = std::to_string(no_progress) + " went < 10 % of the way";
      for (const auto& [outcome, n] : others)
        extra += (extra.empty() ? "" : ", ") + std::to_string(n) + " " + outcome;
      if (!extra.empty()) cell += " (" + extra + ")";
      cells.push_back(cell);
    }
    // Times over every attempted trial (a discarded one ran no strategy and has none).
    std::vector<double> plan, exec;
    for (const Row* r : attempted_all) {
      if (r->trial->times.plan_s) plan.push_back(*r->trial->times.plan_s);
      if (r->trial->times.exec_s) exec.push_back(*r->trial->times.exec_s);
    }
    const auto median = [](const std::vector<double>& v) {
      return v.empty() ? std::nullopt : std::optional<double>(Median(v));
    };
    cells.push_back(Fixed(median(plan), 2) + " / " + Fixed(median(exec), 1) + " s");
  }
  return table;
}

void WriteFile(const std::filesystem::path& file, const std::string& text, ReportSummary* summary) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) throw InputError(file.string(), "", "cannot write report file");
  summary->files.push_back(file);
}

// What a table calls a trial's method: the strategy's name, and its parameters where the input
// runs that strategy in more than one configuration (two configurations are two methods).
std::map<const TrialRecord*, std::string> MethodLabels(const std::vector<TrialRecord>& trials) {
  std::map<std::string, std::set<std::string>> configurations;
  for (const TrialRecord& t : trials)
    configurations[t.strategy_name].insert(t.strategy_params.dump());
  std::map<const TrialRecord*, std::string> labels;
  for (const TrialRecord& t : trials) {
    std::string label = t.strategy_name.empty() ? "(unnamed)" : t.strategy_name;
    if (configurations[t.strategy_name].size() > 1) label += " " + t.strategy_params.dump();
    labels[&t] = label;
  }
  return labels;
}

// One row per trial, with what the tables group it by.
std::vector<Row> RowsOf(const ReportInput& input, const std::map<std::string, Task>& tasks) {
  const std::map<const TrialRecord*, std::string> methods = MethodLabels(input.trials);
  std::vector<Row> rows;
  for (std::size_t i = 0; i < input.trials.size(); ++i) {
    const TrialRecord& t = input.trials[i];
    const Task& task = tasks.at(t.task);
    // A strategy's infeasible answer stands whatever the setup error: it ran nothing.
    const bool infeasible = t.outcome && *t.outcome == Outcome::kInfeasible;
    const bool discarded = (t.setup.discarded.value_or(false) && !infeasible) ||
                           (t.outcome && *t.outcome == Outcome::kDiscarded);
    rows.push_back({&t, i < input.sources.size() ? input.sources[i] : "", task.level,
                    task.object.id, methods.at(&t), discarded,
                    discarded ? "discarded" : (t.outcome ? OutcomeName(*t.outcome) : "success"),
                    KindOf(task)});
  }
  return rows;
}

// trials.csv: every per-trial value, SI units.
std::string TrialsCsv(const std::vector<Row>& rows) {
  std::ostringstream csv;
  csv << "source,task,level,object,method,trial,seed,outcome,cause,discarded,setup_err_pos_m,setup_"
         "err_pos_pct,"
         "setup_err_or_pct,setup_g_euc_m,setup_g_geo_m,err_pos_m,err_pos_pct,err_or_pct,g_euc_m,g_"
         "geo_m,g_min_m,"
         "geodesic,plan_s,exec_s,offline_s\n";
  auto put = [&](const std::optional<double>& v) {
    csv << ",";
    if (v) {
      std::ostringstream n;
      n.precision(10);
      n << *v;
      csv << n.str();
    }
  };
  for (const Row& r : rows) {
    const TrialRecord& t = *r.trial;
    csv << CsvField(r.source) << "," << CsvField(t.task) << "," << r.level << "," << r.object << ","
        << CsvField(r.method) << "," << (t.trial ? std::to_string(*t.trial) : "") << ","
        << (t.seed ? std::to_string(*t.seed) : "") << "," << r.outcome << "," << CsvField(t.cause)
        << "," << (r.discarded ? "true" : "false");
    const PoseErrors se = t.setup.errors.value_or(PoseErrors{});
    put(se.err_pos_m), put(se.err_pos_pct), put(se.err_or_pct), put(se.g_euc_m), put(se.g_geo_m);
    const TrialMetrics m = t.metrics.value_or(TrialMetrics{});
    put(m.err_pos_m), put(m.err_pos_pct), put(m.err_or_pct), put(m.g_euc_m), put(m.g_geo_m),
        put(m.g_min_m);
    csv << "," << m.geodesic;
    put(t.times.plan_s), put(t.times.exec_s), put(t.times.offline_s);
    csv << "\n";
  }
  return csv.str();
}

// The page's head: what the report holds, the geodesic method, the robots the trials ran on;
// *idealised_out counts the trials on idealised robots.
// The start of a page of the report: its style, its title as the heading.
std::string PageStart(const std::string& title) {
  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>" << Escape(title)
       << "</title><style>"
          "body{font-family:Helvetica,Arial,sans-serif;margin:2em;max-width:1400px}table{border-"
          "collapse:collapse;margin:1em 0}td,th{border:1px solid #bbb;padding:3px "
          "8px;text-align:right}th{background:#eee}"
          "td:first-child,th:first-child{text-align:left}div.wide{overflow-x:auto}caption{text-"
          "align:left;font-weight:bold;margin:.3em 0}img{max-width:100%}"
          "</style></head><body>\n<h1>"
       << Escape(title) << "</h1>\n";
  return html.str();
}

std::string ReportHead(const std::vector<Row>& rows, int* idealised_out) {
  int& idealised = *idealised_out;
  idealised = 0;
  std::ostringstream html;
  html << PageStart("In-hand manipulation benchmark report") << "<p>" << rows.size()
       << " trials. Protocol: Cruciani et al., \"Benchmarking In-Hand Manipulation\", RA-L 2020. "
          "Errors are "
          "medians over the trials that were not discarded (setup error above 10 %); unsuccessful "
          "trials are "
          "counted over the same trials. All per-trial values: <a "
          "href=\"trials.csv\">trials.csv</a>.</p>\n";
  std::map<std::string, int> geodesics;
  for (const Row& r : rows) {
    if (r.trial->metrics && !r.trial->metrics->geodesic.empty())
      ++geodesics[r.trial->metrics->geodesic];
  }
  if (!geodesics.empty()) {
    html << "<p>G_geo computed with: ";
    for (const auto& [method, n] : geodesics) {
      html << Escape(method)
           << (method == "heat" ? " (heat method refined to certified exact distances)"
                                : " (exact polyhedral)")
           << " for " << n << " trials; ";
    }
    html << "see docs/scoring.md.</p>\n";
  }

  // Which robots the trials ran on: within their hardware's limits, idealised, or real ones.
  int hardware = 0;
  for (const Row& r : rows) {
    if (r.trial->limits == "hardware") ++hardware;
    if (r.trial->limits == "none") ++idealised;
  }
  const int real = static_cast<int>(rows.size()) - hardware - idealised;
  html << "<p>Robots: " << hardware
       << " trials simulated within their hardware's published limits, " << idealised
       << " on idealised robots (<code>\"limits\": \"none\"</code>), " << real
       << " recorded (docs/hardware.md).</p>\n";
  return html.str();
}

// What the per-group tables and box plots split a level's rows by: the object, or the kind of
// change (a 30° and a 60° turn of one object are two groups).
enum class GroupBy { kObject, kKind };

// One level's rows, with the methods, objects and kinds among them.
struct LevelRows {
  int level = 1;
  std::vector<const Row*> rows;
  std::vector<std::string> methods;  // as they first appear
  std::vector<std::string> objects;  // sorted
  std::vector<std::string> kinds;    // in the kinds table's order
  bool region_level = false;         // Levels II and III: contact-region metrics
  bool pose_level = false;           // Levels I and III: pose metrics
  // The rows of `method` (and of `group`, an object or a kind, unless empty).
  std::vector<const Row*> Of(const std::string& method, const std::string& group,
                             GroupBy by = GroupBy::kObject) const {
    std::vector<const Row*> out;
    for (const Row* r : rows) {
      const std::string& its = by == GroupBy::kObject ? r->object : r->kind.label;
      if (r->method == method && (group.empty() || its == group)) out.push_back(r);
    }
    return out;
  }
  const std::vector<std::string>& Groups(GroupBy by) const {
    return by == GroupBy::kObject ? objects : kinds;
  }
  // Whether a column belongs in this level's tables: G_ columns where regions count, the others
  // where poses do.
  bool Shows(const Column& c) const {
    const bool is_g = std::string(c.header).find("G_") != std::string::npos;
    return is_g ? region_level : pose_level;
  }
};

LevelRows RowsAtLevel(const std::vector<Row>& rows, int level) {
  LevelRows l;
  l.level = level;
  for (const Row& r : rows) {
    if (r.level != level) continue;
    l.rows.push_back(&r);
    if (std::find(l.methods.begin(), l.methods.end(), r.method) == l.methods.end())
      l.methods.push_back(r.method);
    if (std::find(l.objects.begin(), l.objects.end(), r.object) == l.objects.end())
      l.objects.push_back(r.object);
  }
  std::sort(l.objects.begin(), l.objects.end());
  std::vector<TaskKind> kinds;
  for (const Row* r : l.rows) {
    if (std::none_of(kinds.begin(), kinds.end(),
                     [&](const TaskKind& k) { return k.label == r->kind.label; }))
      kinds.push_back(r->kind);
  }
  std::stable_sort(kinds.begin(), kinds.end(),
                   [](const TaskKind& a, const TaskKind& b) { return a.order < b.order; });
  for (const TaskKind& k : kinds) l.kinds.push_back(k.label);
  l.region_level = level != 1;
  l.pose_level = level != 2;
  return l;
}

// The results to report (paper Sec. III-C), one row per method: the page's table, and the same
// figures for summary-level<k>.csv in *csv_out.
std::string ResultsTable(const LevelRows& l, std::string* csv_out) {
  std::ostringstream html;
  std::vector<Column> columns;
  for (const Column& c : SetupColumns()) {
    if (l.Shows(c)) columns.push_back(c);
  }
  for (const Column& c : ReachedColumns()) {
    if (l.Shows(c)) columns.push_back(c);
  }
  for (const Column& c : TimeColumns()) columns.push_back(c);
  html << "<table><caption>Results to report (paper Sec. III-C), "
          "medians</caption><tr><th>method</th><th>trials</th>"
          "<th>discarded</th><th>unsuccessful %</th><th>causes</th>";
  for (const Column& c : columns) html << "<th>" << Escape(c.header) << "</th>";
  html << "</tr>\n";
  std::ostringstream summary_csv;
  summary_csv << "method,trials,discarded,unsuccessful_pct,drops_pct";
  for (const Column& c : columns) summary_csv << "," << CsvField(c.header);
  summary_csv << "\n";
  for (const auto& method : l.methods) {
    const auto mr = l.Of(method, "");
    int discarded = 0, failed = 0, dropped = 0;
    for (const Row* r : mr) {
      discarded += r->discarded;
      dropped += !r->discarded && r->outcome == "dropped";
    }
    const std::string causes = FailureCauses(mr, &failed);
    const int kept = static_cast<int>(mr.size()) - discarded;
    html << "<tr><td>" << Escape(method) << "</td><td>" << mr.size() << "</td><td>" << discarded
         << "</td><td>" << PercentText(failed, kept, 3) << "</td><td>" << Escape(causes) << "</td>";
    summary_csv << CsvField(method) << "," << mr.size() << "," << discarded << ","
                << PercentText(failed, kept, 6) << "," << PercentText(dropped, kept, 6);
    for (const Column& c : columns) {
      const auto v = MedianOf(mr, c.get, c.scale);
      html << "<td>" << Fmt(v) << "</td>";
      summary_csv << "," << CsvNumber(v);
    }
    html << "</tr>\n";
    summary_csv << "\n";
  }
  html << "</table>\n";
  *csv_out = summary_csv.str();
  return html.str();
}

// Drops and median pose errors per method, like the paper's Table II.
TextTable TableII(const LevelRows& l) {
  TextTable table = {{"method", "drops %", "err_pos (cm)", "err_pos %", "err_or %"}};
  for (const auto& method : l.methods) {
    const auto mr = l.Of(method, "");
    int kept = 0, dropped = 0;
    for (const Row* r : mr) {
      kept += !r->discarded;
      dropped += !r->discarded && r->outcome == "dropped";
    }
    std::vector<std::string>& row = table.emplace_back();
    row = {method, PercentText(dropped, kept, 3)};
    for (int k = 0; k < 3; ++k)
      row.push_back(Fmt(MedianOf(mr, ReachedColumns()[k].get, ReachedColumns()[k].scale)));
  }
  return table;
}

TextTable PaperTableII() {
  TextTable table = {{"method (the paper)", "drops %", "err_pos (cm)", "err_pos %", "err_or %"}};
  for (const PaperTableIIRow& r : kPaperTableII) {
    table.push_back({std::string(r.method), Fmt(r.drops_pct), Fmt(r.err_pos_cm),
                     Fmt(r.err_pos_pct, 4), Fmt(r.err_or_pct)});
  }
  return table;
}

// The rows of a Table III: this level's metrics, the plan and offline times.
std::vector<Column> TableIIIColumns(const LevelRows& l) {
  std::vector<Column> columns;
  for (const Column& c : ReachedColumns()) {
    if (l.Shows(c)) columns.push_back(c);
  }
  columns.push_back(TimeColumns()[0]);
  columns.push_back(TimeColumns()[2]);
  return columns;
}

// One method's medians per object (or per kind of change), like the paper's Table III.
TextTable TableIII(const LevelRows& l, const std::string& method, GroupBy by = GroupBy::kObject) {
  TextTable table = {{"metric"}};
  for (const auto& group : l.Groups(by)) table[0].push_back(group);
  for (const Column& c : TableIIIColumns(l)) {
    std::vector<std::string>& row = table.emplace_back(1, c.header);
    for (const auto& group : l.Groups(by))
      row.push_back(Fmt(MedianOf(l.Of(method, group, by), c.get, c.scale)));
  }
  return table;
}

// The paper's own Table III for the objects of this level that it has; empty when none.
TextTable PaperTableIII(const LevelRows& l) {
  std::vector<const PaperTableIIIColumn*> columns;
  for (const auto& object : l.objects) {
    for (const PaperTableIIIColumn& c : kPaperTableIII) {
      if (c.object_id == object) columns.push_back(&c);
    }
  }
  if (columns.empty()) return {};
  TextTable table = {{"metric"}};
  for (const auto* c : columns) table[0].emplace_back(c->object_id);
  const std::pair<const char*, double PaperTableIIIColumn::*> rows[] = {
      {"err_pos (cm)", &PaperTableIIIColumn::err_pos_cm},
      {"err_pos %", &PaperTableIIIColumn::err_pos_pct},
      {"err_or %", &PaperTableIIIColumn::err_or_pct},
      {"G_euc (cm)", &PaperTableIIIColumn::g_euc_cm},
      {"G_geo (cm)", &PaperTableIIIColumn::g_geo_cm},
      {"G_min (cm)", &PaperTableIIIColumn::g_min_cm},
      {"plan (s)", &PaperTableIIIColumn::plan_s},
      {"DMG offline (s)", &PaperTableIIIColumn::dmg_s}};
  for (const auto& [name, field] : rows) {
    std::vector<std::string>& row = table.emplace_back(1, name);
    for (const auto* c : columns) row.push_back(Fmt(c->*field, 4));
  }
  return table;
}

// Table II and Table III of one level in the page, and as CSV and LaTeX beside it:
// table2-level<k>.{csv,tex}, table3-level<k>.{csv,tex} (every method, one after another).
std::string PaperTables(const LevelRows& l, const std::filesystem::path& out_dir,
                        ReportSummary* summary) {
  std::ostringstream html;
  const std::string level = std::to_string(l.level);
  if (l.pose_level) {
    const TextTable table2 = TableII(l);
    const std::string caption = std::string("Level ") + LevelName(l.level) +
                                ": summary like the paper's Table II (medians of all trials)";
    html << HtmlOf(table2, caption + "; also table2-level" + level + ".csv and .tex");
    WriteFile(out_dir / ("table2-level" + level + ".csv"), internal::CsvOf(table2), summary);
    WriteFile(out_dir / ("table2-level" + level + ".tex"), internal::LatexOf(table2, caption),
              summary);
    if (l.level == 1) {
      html << HtmlOf(PaperTableII(),
                     "The paper's Table II, for comparison: four methods on a real Allegro hand "
                     "(a multi-fingered hand, not this robot), on its own Level I tasks, 500 "
                     "trials each; not a simulation");
    }
  }
  std::string csv, tex;
  for (const auto& method : l.methods) {
    const TextTable table3 = TableIII(l, method);
    const std::string caption = std::string("Level ") + LevelName(l.level) +
                                ": per object like the paper's Table III: " + method;
    html << HtmlOf(table3, caption);
    if (l.kinds.size() > 1) {
      html << HtmlOf(TableIII(l, method, GroupBy::kKind),
                     std::string("Level ") + LevelName(l.level) +
                         ": per kind of change, the same medians: " + method);
    }
    TextTable with_method = table3;
    for (std::size_t r = 0; r < with_method.size(); ++r)
      with_method[r].insert(with_method[r].begin(), r == 0 ? "method" : method);
    // One header for all methods: their tables have the same objects.
    csv += internal::CsvOf(csv.empty() ? with_method
                                       : TextTable(with_method.begin() + 1, with_method.end()));
    tex += internal::LatexOf(table3, caption);
  }
  WriteFile(out_dir / ("table3-level" + level + ".csv"), csv, summary);
  WriteFile(out_dir / ("table3-level" + level + ".tex"), tex, summary);
  if (l.level == 3) {
    if (const TextTable paper = PaperTableIII(l); !paper.empty()) {
      html << HtmlOf(paper,
                     "The paper's Table III, for comparison: the DMG planner's planned paths for "
                     "a real ABB YuMi (planned, not executed), on the paper's own Level III tasks");
    }
  }
  return html.str();
}

// The hold baseline (a strategy that does nothing): its errors are the whole change, and drawn
// beside the methods compared they set the box plots' scale.
bool IsBaseline(const std::string& method) { return method.rfind("hold", 0) == 0; }

// err_pos, err_pos % and err_or % per object (or kind) and method, like the paper's Fig. 7; the
// hold baseline left out unless `with_baseline` (or it is the only method).
BoxPlotFigure ErrorFigure(const LevelRows& l, GroupBy by, bool with_baseline) {
  BoxPlotFigure figure;
  figure.title = std::string("Level ") + LevelName(l.level) + ": errors per " +
                 (by == GroupBy::kObject ? "object" : "kind of change") + " and method";
  figure.objects = l.Groups(by);
  for (const auto& method : l.methods) {
    if (with_baseline || !IsBaseline(method)) figure.methods.push_back(method);
  }
  if (figure.methods.empty()) figure.methods = l.methods;
  const char* labels[] = {"Position error (cm)", "Position error %", "Orientation error %"};
  for (int k = 0; k < 3; ++k) {
    BoxPlotPanel panel;
    panel.y_label = labels[k];
    for (const auto& group : figure.objects) {
      std::vector<std::vector<double>> per_method;
      for (const auto& method : figure.methods) {
        std::vector<double> values;
        for (const Row* r : l.Of(method, group, by)) {
          if (r->discarded) continue;
          if (const auto v = Scaled(ReachedColumns()[k].get(*r->trial), ReachedColumns()[k].scale))
            values.push_back(*v);
        }
        per_method.push_back(values);
      }
      panel.values.push_back(per_method);
    }
    figure.panels.push_back(panel);
  }
  return figure;
}

// A level's box plots per object and per kind, as SVG files beside the page.
std::string BoxPlots(const LevelRows& l, bool with_baseline, const std::filesystem::path& out_dir,
                     ReportSummary* summary) {
  std::ostringstream html;
  const std::string level = std::to_string(l.level);
  for (const GroupBy by : {GroupBy::kObject, GroupBy::kKind}) {
    if (by == GroupBy::kKind && l.kinds.size() < 2) continue;
    const std::string svg_name =
        "boxplot-level" + level + (by == GroupBy::kKind ? "-kinds" : "") + ".svg";
    WriteFile(out_dir / svg_name, BoxPlotSvg(ErrorFigure(l, by, with_baseline)), summary);
    html << "<p><img src=\"" << svg_name << "\" alt=\"box plots, level " << LevelName(l.level)
         << (by == GroupBy::kKind ? ", per kind" : "") << "\"></p>\n";
  }
  const bool baseline_left_out = !with_baseline &&
                                 std::any_of(l.methods.begin(), l.methods.end(), IsBaseline) &&
                                 !std::all_of(l.methods.begin(), l.methods.end(), IsBaseline);
  html << "<p>Boxes: first to third quartile with the median as the middle line; whiskers at the "
          "extreme inliers within 1.5 × IQR; outliers as circles."
       << (baseline_left_out ? " The hold baseline is left out so that the methods compared set "
                               "the scale (its figures are in the tables; "
                               "<code>ihmbench report --plot-baseline</code> draws it)."
                             : "")
       << "</p>\n";
  return html.str();
}

// The page of one level: the results to report, Tables II and III, the box plots.
std::string LevelPage(const LevelRows& l, bool plot_baseline, const std::filesystem::path& out_dir,
                      ReportSummary* summary) {
  std::ostringstream html;
  html << PageStart(std::string("Level ") + LevelName(l.level) + " — ihmbench report")
       << "<p><a href=\"index.html\">All levels and the strategies × task kinds table</a>. "
       << l.rows.size()
       << " trials; errors are medians over the trials not discarded (docs/scoring.md).</p>\n";
  std::string summary_csv;
  html << ResultsTable(l, &summary_csv);
  WriteFile(out_dir / ("summary-level" + std::to_string(l.level) + ".csv"), summary_csv, summary);
  html << PaperTables(l, out_dir, summary);
  if (l.pose_level) html << BoxPlots(l, plot_baseline, out_dir, summary);
  html << "</body></html>\n";
  return html.str();
}

}  // namespace

ReportSummary WriteReport(const ReportInput& input, const std::map<std::string, Task>& tasks,
                          const std::filesystem::path& out_dir) {
  std::filesystem::create_directories(out_dir);
  ReportSummary summary;
  const std::vector<Row> rows = RowsOf(input, tasks);
  summary.trials = static_cast<int>(rows.size());
  WriteFile(out_dir / "trials.csv", TrialsCsv(rows), &summary);

  int idealised = 0;
  std::ostringstream html;
  html << ReportHead(rows, &idealised);
  const TextTable kinds = KindsTable(rows);
  std::string kinds_md = MarkdownOf(kinds);
  if (idealised > 0) {
    kinds_md += "\nIdealised robots (\"limits\": \"none\", without the hardware's limits): " +
                std::to_string(idealised) + " of " + std::to_string(rows.size()) + " trials.\n";
  }
  WriteFile(out_dir / "kinds.md", kinds_md, &summary);
  html << "<h2>Strategies × task kinds</h2>\n"
       << HtmlOf(kinds,
                 "Per method and kind of change: succeeded of attempted (not infeasible) · median "
                 "err_pos · "
                 "median err_or over the successes; — where every trial was infeasible (also in "
                 "kinds.md)");

  std::set<int> levels;
  for (const Row& r : rows) levels.insert(r.level);
  summary.levels = static_cast<int>(levels.size());
  std::set<std::string> all_methods;
  html << "<h2>Levels</h2>\n<ul>\n";
  for (int level : levels) {
    const LevelRows l = RowsAtLevel(rows, level);
    all_methods.insert(l.methods.begin(), l.methods.end());
    const std::string page = "level" + std::to_string(level) + ".html";
    html << "<li><a href=\"" << page << "\">Level " << LevelName(level) << "</a>: " << l.rows.size()
         << " trials, " << l.methods.size() << " methods, " << l.objects.size() << " objects, "
         << l.kinds.size() << " kinds of change</li>\n";
    WriteFile(out_dir / page, LevelPage(l, input.plot_baseline, out_dir, &summary), &summary);
  }
  html << "</ul>\n";
  summary.methods = static_cast<int>(all_methods.size());
  html << "</body></html>\n";
  WriteFile(out_dir / "index.html", html.str(), &summary);
  return summary;
}

}  // namespace ihm::scoring
