// SPDX-License-Identifier: GPL-3.0-or-later
#include "common/program_report.hpp"

#include <cstdio>
#include <string>

namespace nacelle::report {
namespace {

using distribution::Strategy;
using nlohmann::json;
using program::StepKind;

json loadJson(const program::StrategyLoad& l) {
  return {{"peak_force", l.peak_force},     {"rms_force", l.rms_force}, {"peak_time", l.peak_time},
          {"peak_drive", l.peak_drive + 1}, {"margin", l.margin},       {"within_limit", l.within}};
}

json byStrategy(const std::array<program::StrategyLoad, 3>& loads) {
  json j = json::object();
  for (const Strategy s : distribution::kAllStrategies)
    j[std::string(distribution::strategyName(s))] = loadJson(loads[static_cast<std::size_t>(s)]);
  return j;
}

/// Where a previewed step stands, as both robots' previews say it.
json timingJson(const program::StepTiming& s) {
  return {{"step", s.step},
          {"pass", s.pass},
          {"kind", program::stepName(s.kind)},
          {"start", s.start},
          {"duration", s.duration}};
}

/// What both robots' previews say of the whole program.
json verdictJson(const program::Program& program, const program::ProgramVerdict& v) {
  return {{"robot", program.robot},       {"ok", v.ok},
          {"problem", v.problem},         {"failed_step", v.failed_step},
          {"failed_time", v.failed_time}, {"duration", v.duration},
          {"repeat", program.repeat}};
}

}  // namespace

json previewJson(const program::Program& program, const program::ProgramPreview& p) {
  json steps = json::array();
  for (const program::StepPreview& s : p.steps) {
    // (nlohmann::json keeps an object's keys sorted: the output is as one literal wrote it.)
    json step = timingJson(s);
    step["runs_with"] = std::string(distribution::strategyName(s.runs_with));
    if (s.kind == StepKind::kMove) {
      const archi::Pose& to = program.steps[static_cast<std::size_t>(s.step - 1)].pose;
      step["from"] = {s.from.x(), s.from.y(), s.from.z()};
      step["to"] = {to.x(), to.y(), to.z()};
    }
    step["predicted"] = byStrategy(s.load);
    steps.push_back(step);
  }
  json within = json::array();
  for (const Strategy s : p.within_limit)
    within.push_back(std::string(distribution::strategyName(s)));
  json j = verdictJson(program, p);
  j["force_limit"] = p.force_limit;
  j["steps"] = steps;
  j["total"] = {{"predicted", byStrategy(p.total)}};
  j["within_limit"] = within;
  return j;
}

void printPreview(const program::ProgramPreview& p) {
  std::printf("%-5s %-9s %8s %8s   %-26s %-26s %-26s\n", "step", "kind", "start", "time",
              "two-arm peak/rms (N)", "min-2 peak/rms (N)", "min-inf peak/rms (N)");
  for (const program::StepPreview& s : p.steps) {
    std::printf("%-5d %-9s %8.3f %8.3f", s.step, program::stepName(s.kind), s.start, s.duration);
    for (const Strategy st : distribution::kAllStrategies) {
      const program::StrategyLoad& load = s.load[static_cast<std::size_t>(st)];
      char cell[40];
      std::snprintf(cell, sizeof cell, "%.1f / %.1f", load.peak_force, load.rms_force);
      std::printf("   %-26s", s.kind == StepKind::kMove ? cell : "-");
    }
    std::printf("\n");
  }
  std::printf("total %-9s %8s %8.3f", "", "", p.duration);
  for (const Strategy st : distribution::kAllStrategies) {
    const program::StrategyLoad& load = p.total[static_cast<std::size_t>(st)];
    char cell[48];
    std::snprintf(cell, sizeof cell, "%.1f / %.1f (drive %d)", load.peak_force, load.rms_force,
                  load.peak_drive + 1);
    std::printf("   %-26s", cell);
  }
  std::printf("\n");
  std::string within;
  for (const Strategy s : p.within_limit)
    within += (within.empty() ? "" : ", ") + std::string(distribution::strategyName(s));
  std::printf("under %.0f N throughout: %s\n", p.force_limit,
              within.empty() ? "none" : within.c_str());
}

json previewJson(const program::Program& program, const program::DextarProgramPreview& p) {
  json steps = json::array();
  for (const program::DextarStepPreview& s : p.steps) {
    json step = timingJson(s);
    step["from"] = {s.from.x(), s.from.y()};
    step["to"] = {s.to.x(), s.to.y()};
    if (s.kind == StepKind::kMove || s.kind == StepKind::kCrossing)
      step["predicted"] = {{"peak_torque", s.peak_torque}, {"peak_motor", s.peak_motor + 1}};
    steps.push_back(step);
  }
  json j = verdictJson(program, p);
  j["torque_limit"] = p.torque_limit;
  j["steps"] = steps;
  j["total"] = {
      {"predicted",
       {{"peak_torque", p.peak_torque}, {"peak_motor", p.peak_motor + 1}, {"margin", p.margin}}}};
  return j;
}

void printPreview(const program::DextarProgramPreview& p) {
  std::printf("%-5s %-9s %8s %8s   %s\n", "step", "kind", "start", "time", "peak torque (N*m)");
  for (const program::DextarStepPreview& s : p.steps) {
    std::printf("%-5d %-9s %8.3f %8.3f   ", s.step, program::stepName(s.kind), s.start, s.duration);
    if (s.kind == StepKind::kMove)
      std::printf("%.3f (motor %d)\n", s.peak_torque, s.peak_motor + 1);
    else if (s.kind == StepKind::kCrossing)
      std::printf("%.3f (motor %d), the multi-model law followed exactly\n", s.peak_torque,
                  s.peak_motor + 1);
    else
      std::printf("-\n");
  }
  std::printf("total %-9s %8s %8.3f   %.3f of %.1f N*m (margin %.2f)\n", "", "", p.duration,
              p.peak_torque, p.torque_limit, p.margin);
}

}  // namespace nacelle::report
