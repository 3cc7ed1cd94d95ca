// `touchtrack eval-touch --events E --truth T [--events E2 --truth T2 ...] [--json OUT]
// [--picture table.svg]`: detected touches (`track --out`) against touch ground truth
// (touch_gt.json), per condition: the contingency table of Fig. 5.4, Table 5.1's accuracy,
// false negatives and neighbour errors, and hover false touches, spurious up/down pairs,
// touch-down latency and contact error (eval/touch_eval.h computes them).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "touchtrack/commands.h"
#include "touchtrack/core/error.h"
#include "touchtrack/eval/touch_eval.h"
#include "touchtrack/io/atomic_file.h"
#include "touchtrack/io/touch_truth.h"

namespace touchtrack::app {
namespace {

namespace fs = std::filesystem;

// Issue 6's touch-down target: reported within this many frames of contact.
constexpr int kOnTimeFrames = 2;

struct Options {
  std::vector<std::string> events;
  std::vector<std::string> truth;
  std::string json;
  std::string picture;
  int object_id = 1;
};

// A touch_gt.json, or a BOP scene folder holding one.
fs::path TruthFile(const std::string& truth) {
  const fs::path path(truth);
  if (!fs::is_directory(path)) return path;
  const fs::path file = path / "touch_gt.json";
  if (!fs::exists(file)) throw FileError(path, "has no touch_gt.json; expected a touch-study scene folder or a touch_gt.json");
  return file;
}

nlohmann::json Optional(const std::optional<double>& value) {
  return value ? nlohmann::json(*value) : nlohmann::json(nullptr);
}

nlohmann::json StatsJson(const SummaryStats& s) {
  return {{"n", s.n}, {"median", s.median}, {"mean", s.mean}, {"max", s.max}};
}

nlohmann::json ConditionJson(const TouchConditionResult& r, bool with_table) {
  nlohmann::json out = {{"n_zones", r.n_zones},
                        {"n_scenes", r.n_scenes},
                        {"n_trials", r.n_trials},
                        {"n_correct", r.n_correct},
                        {"n_false_negative", r.n_none},
                        {"n_wrong_zone", r.n_wrong_zone},
                        {"n_neighbour_zone", r.n_neighbour},
                        {"accuracy", r.Accuracy()},
                        {"accuracy_sd_over_scenes", r.AccuracySdOverScenes()},
                        {"false_negatives", r.FalseNegativeShare()},
                        {"wrong_zone", r.WrongZoneShare()},
                        {"neighbour_zone", r.NeighbourShare()},
                        {"neighbour_share_of_wrong_zone", Optional(r.NeighbourShareOfWrong())},
                        {"hover", {{"frames", r.n_hover_frames},
                                   {"false_touch_frames", r.n_hover_false_touches},
                                   {"early_touch_down_frames", r.n_hover_early_touch_downs},
                                   {"share", Optional(r.HoverFalseTouchShare())}}},
                        {"spurious", {{"held_touches", r.n_held_touches},
                                      {"extra_touch_downs", r.n_spurious_downs},
                                      {"per_100_held", Optional(r.SpuriousPer100Held())}}},
                        {"latency_frames", StatsJson(r.Latency())},
                        {"latency_missed", r.n_latency_missed},
                        {"on_time_share", Optional(r.OnTimeShare(kOnTimeFrames))},
                        {"contact_error_mm", StatsJson(r.ContactError())}};
  if (with_table) {
    nlohmann::json columns = nlohmann::json::array();
    for (const int id : r.zone_ids) columns.push_back(id);
    columns.push_back("other");
    columns.push_back("none");
    nlohmann::json rows = nlohmann::json::array();
    for (std::size_t i = 0; i < r.zone_ids.size(); ++i) {
      rows.push_back({{"instructed", r.zone_ids[i]}, {"name", r.zone_names[i]}, {"detected", r.contingency[i]}});
    }
    out["contingency"] = {{"columns", columns}, {"rows", rows}};
  }
  return out;
}

std::string Percent(double share) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f", 100.0 * share);
  return text;
}

std::string Percent(const std::optional<double>& share) { return share ? Percent(*share) : std::string("-"); }

bool HasOther(const TouchConditionResult& r) {
  return std::any_of(r.contingency.begin(), r.contingency.end(),
                     [&r](const std::vector<std::size_t>& row) { return row[r.zone_ids.size()] > 0; });
}

void PrintContingency(const TouchConditionResult& r) {
  std::printf("%d zone%s: %zu trials in %zu scene%s; rows instructed, columns detected\n", r.n_zones, r.n_zones == 1 ? "" : "s",
              r.n_trials, r.n_scenes, r.n_scenes == 1 ? "" : "s");
  const bool other = HasOther(r);
  std::printf("  %-12s", "instructed");
  for (const int id : r.zone_ids) std::printf(" %6d", id);
  if (other) std::printf(" %6s", "other");
  std::printf(" %6s\n", "none");
  for (std::size_t i = 0; i < r.zone_ids.size(); ++i) {
    std::printf("  %-12s", r.zone_names[i].c_str());
    for (std::size_t j = 0; j < r.zone_ids.size(); ++j) std::printf(" %6zu", r.contingency[i][j]);
    if (other) std::printf(" %6zu", r.contingency[i][r.zone_ids.size()]);
    std::printf(" %6zu\n", r.contingency[i].back());
  }
}

// Table 5.1's layout: one column per condition (and all together), one row per figure.
void PrintSummary(const TouchEvaluation& evaluation) {
  std::vector<const TouchConditionResult*> columns;
  for (const TouchConditionResult& r : evaluation.conditions) columns.push_back(&r);
  if (evaluation.conditions.size() > 1) columns.push_back(&evaluation.overall);
  const auto row = [&columns](const char* label, const auto& cell) {
    std::printf("%-34s", label);
    for (const TouchConditionResult* r : columns) std::printf(" %14s", cell(*r).c_str());
    std::printf("\n");
  };
  const auto number = [](double value, const char* format) {
    char text[32];
    std::snprintf(text, sizeof text, format, value);
    return std::string(text);
  };
  row("number of zones", [](const TouchConditionResult& r) { return r.n_zones > 0 ? std::to_string(r.n_zones) : std::string("all"); });
  row("trials", [](const TouchConditionResult& r) { return std::to_string(r.n_trials); });
  row("accuracy (%, ± SD over scenes)", [](const TouchConditionResult& r) {
    return Percent(r.Accuracy()) + (r.scene_accuracies.size() > 1 ? " ± " + Percent(r.AccuracySdOverScenes()) : "");
  });
  row("false negatives (%)", [](const TouchConditionResult& r) { return Percent(r.FalseNegativeShare()); });
  row("wrong zone (%)", [](const TouchConditionResult& r) { return Percent(r.WrongZoneShare()); });
  row("  on a neighbour (% of wrong)", [](const TouchConditionResult& r) { return Percent(r.NeighbourShareOfWrong()); });
  row("hover false touches (% of frames)", [](const TouchConditionResult& r) { return Percent(r.HoverFalseTouchShare()); });
  row("  held on into the touch (% of them)", [](const TouchConditionResult& r) { return Percent(r.HoverEarlyShareOfFalse()); });
  row("spurious up/down per 100 held", [&number](const TouchConditionResult& r) {
    return r.SpuriousPer100Held() ? number(*r.SpuriousPer100Held(), "%.1f") : std::string("-");
  });
  row("touch-down latency (frames) median", [&number](const TouchConditionResult& r) { return number(r.Latency().median, "%.1f"); });
  row("  mean / max", [&number](const TouchConditionResult& r) {
    return number(r.Latency().mean, "%.2f") + " / " + number(r.Latency().max, "%.0f");
  });
  row("  within 2 frames (% of held)", [](const TouchConditionResult& r) { return Percent(r.OnTimeShare(kOnTimeFrames)); });
  row("  held touches never detected", [](const TouchConditionResult& r) { return std::to_string(r.n_latency_missed); });
  row("contact error (mm) median / mean", [&number](const TouchConditionResult& r) {
    return r.ContactError().n == 0 ? std::string("-")
                                   : number(r.ContactError().median, "%.1f") + " / " + number(r.ContactError().mean, "%.1f");
  });
}

// The contingency tables as a heat map, one per condition side by side: each cell shaded by
// its share of the row (the instructed zone's trials), with the count and the percentage.
std::string ContingencySvg(const std::vector<TouchConditionResult>& conditions) {
  constexpr int kCell = 44, kMargin = 40, kLabel = 56, kGap = 36, kTitle = 30;
  int width = kMargin, height = 0;
  for (const TouchConditionResult& r : conditions) {
    const int n_columns = static_cast<int>(r.zone_ids.size()) + (HasOther(r) ? 2 : 1);
    width += kLabel + n_columns * kCell + kGap;
    height = std::max(height, kTitle + 2 * kLabel + static_cast<int>(r.zone_ids.size()) * kCell + kMargin);
  }
  std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(width) + "\" height=\"" +
                    std::to_string(height) + "\" font-family=\"sans-serif\" font-size=\"11\">\n";
  svg += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  char text[512];
  int x0 = kMargin;
  for (const TouchConditionResult& r : conditions) {
    const bool other = HasOther(r);
    std::vector<std::string> columns;
    for (const int id : r.zone_ids) columns.push_back(std::to_string(id));
    if (other) columns.emplace_back("other");
    columns.emplace_back("none");
    const int table_x = x0 + kLabel, table_y = kTitle + kLabel;
    std::snprintf(text, sizeof text, "<text x=\"%d\" y=\"%d\" font-size=\"13\" font-weight=\"bold\">%d zone%s: %s %% correct</text>\n",
                  x0, kTitle - 8, r.n_zones, r.n_zones == 1 ? "" : "s", Percent(r.Accuracy()).c_str());
    svg += text;
    std::snprintf(text, sizeof text, "<text x=\"%d\" y=\"%d\">detected</text>\n", table_x, table_y - 26);
    svg += text;
    std::snprintf(text, sizeof text, "<text x=\"%d\" y=\"%d\" transform=\"rotate(-90 %d %d)\">instructed</text>\n", x0 + 12,
                  table_y + 70, x0 + 12, table_y + 70);
    svg += text;
    for (std::size_t j = 0; j < columns.size(); ++j) {
      std::snprintf(text, sizeof text, "<text x=\"%d\" y=\"%d\" text-anchor=\"middle\">%s</text>\n",
                    table_x + static_cast<int>(j) * kCell + kCell / 2, table_y - 8, columns[j].c_str());
      svg += text;
    }
    for (std::size_t i = 0; i < r.zone_ids.size(); ++i) {
      const int y = table_y + static_cast<int>(i) * kCell;
      std::snprintf(text, sizeof text, "<text x=\"%d\" y=\"%d\" text-anchor=\"end\">%d</text>\n", table_x - 8, y + kCell / 2 + 4,
                    r.zone_ids[i]);
      svg += text;
      std::size_t row_total = 0;
      for (const std::size_t count : r.contingency[i]) row_total += count;
      std::vector<std::size_t> cells(r.contingency[i].begin(), r.contingency[i].begin() + static_cast<std::ptrdiff_t>(r.zone_ids.size()));
      if (other) cells.push_back(r.contingency[i][r.zone_ids.size()]);
      cells.push_back(r.contingency[i].back());
      for (std::size_t j = 0; j < cells.size(); ++j) {
        const double share = row_total > 0 ? static_cast<double>(cells[j]) / static_cast<double>(row_total) : 0.0;
        const bool diagonal = j == i;
        // Correct cells in blue, errors in red; darker is more.
        const int fade = static_cast<int>(255.0 - 200.0 * share);
        const std::string fill = diagonal ? "rgb(" + std::to_string(fade) + "," + std::to_string(fade) + ",255)"
                                          : "rgb(255," + std::to_string(fade) + "," + std::to_string(fade) + ")";
        const int x = table_x + static_cast<int>(j) * kCell;
        std::snprintf(text, sizeof text,
                      "<rect x=\"%d\" y=\"%d\" width=\"%d\" height=\"%d\" fill=\"%s\" stroke=\"#888\"/>\n"
                      "<text x=\"%d\" y=\"%d\" text-anchor=\"middle\" fill=\"%s\">%zu</text>\n"
                      "<text x=\"%d\" y=\"%d\" text-anchor=\"middle\" font-size=\"9\" fill=\"%s\">%s%%</text>\n",
                      x, y, kCell, kCell, fill.c_str(), x + kCell / 2, y + kCell / 2 - 2, share > 0.6 ? "white" : "black",
                      cells[j], x + kCell / 2, y + kCell / 2 + 11, share > 0.6 ? "white" : "black", Percent(share).c_str());
        svg += text;
      }
    }
    x0 += kLabel + static_cast<int>(columns.size()) * kCell + kGap;
  }
  svg += "</svg>\n";
  return svg;
}

void Run(const Options& o) {
  if (o.events.size() != o.truth.size()) {
    throw Error("eval-touch: " + std::to_string(o.events.size()) + " --events but " + std::to_string(o.truth.size()) +
                " --truth; expected one --truth per --events, in order");
  }
  std::vector<TouchEvalScene> scenes;
  for (std::size_t i = 0; i < o.events.size(); ++i) {
    TouchEvalScene scene;
    scene.truth = ReadTouchTruth(TruthFile(o.truth[i]));
    scene.detected = ReadTrackTouches(o.events[i], o.object_id);
    scenes.push_back(std::move(scene));
  }
  const TouchEvaluation evaluation = EvaluateTouches(scenes);
  if (evaluation.n_frames_missing > 0) {
    std::fprintf(stderr, "touchtrack: warning: %zu of %zu truth frames have no line in the events; counted as not touching\n",
                 evaluation.n_frames_missing, evaluation.n_truth_frames);
  }
  for (const TouchConditionResult& r : evaluation.conditions) PrintContingency(r);
  std::printf("\n");
  PrintSummary(evaluation);

  if (!o.json.empty()) {
    nlohmann::json report = {{"format", "touchtrack eval-touch"},
                             {"version", 1},
                             {"object", o.object_id},
                             {"n_scenes", scenes.size()},
                             {"n_truth_frames", evaluation.n_truth_frames},
                             {"n_frames_missing", evaluation.n_frames_missing},
                             {"conditions", nlohmann::json::array()},
                             {"overall", ConditionJson(evaluation.overall, false)}};
    for (const TouchConditionResult& r : evaluation.conditions) report["conditions"].push_back(ConditionJson(r, true));
    WriteFileAtomically(o.json, report.dump(2) + "\n", FileSync::kToDisk);
  }
  if (!o.picture.empty()) {
    WriteFileAtomically(o.picture, ContingencySvg(evaluation.conditions), FileSync::kToDisk);
    std::printf("wrote the contingency tables to %s\n", o.picture.c_str());
  }
}

}  // namespace

void AddEvalTouchCommand(CLI::App& app) {
  auto o = std::make_shared<Options>();
  CLI::App* eval = app.add_subcommand(
      "eval-touch", "Touch detection against touch ground truth (the thesis' Fig. 5.4 and Table 5.1, and more)");
  eval->add_option("--events", o->events, "a track --out file (JSON lines with each frame's touch and events); repeatable")
      ->required();
  eval->add_option("--truth", o->truth,
                   "its touch_gt.json, or the touch-study scene folder holding it; one per --events, in order")
      ->required();
  eval->add_option("--object", o->object_id, "the object whose touches are scored (its id in track --out)")
      ->default_str("1")
      ->check(CLI::Range(0, 1000000));
  eval->add_option("--json", o->json, "write the figures as JSON to this file");
  eval->add_option("--picture", o->picture, "write the contingency tables as an SVG heat map");
  eval->callback([o] { Run(*o); });
}

}  // namespace touchtrack::app
