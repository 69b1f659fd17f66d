// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// What both robots' previews do alike: walk a program's passes and steps in order on program
// time, stop at the first refusal, and count a pass that repeats the first one instead of
// walking it again. Each robot's preview says only what one step asks of its robot.

#include <cstddef>
#include <string>

#include "program/program.hpp"

namespace nacelle::program {

/// Where a previewed step stands in the program, the part every robot's step preview shares.
struct StepTiming {
  int step = 0;  ///< 1-based, in the file
  int pass = 1;  ///< 1-based pass of `repeat`
  StepKind kind = StepKind::kDwell;
  double start = 0.0, duration = 0.0;  ///< program time (s)
};

/// Walks `program` into `preview` (a ProgramVerdict with `steps` of a StepTiming type): each
/// step of each pass, while `preview.ok`, gets an entry with its place and start time set,
/// which `preview_step(step, entry, refuse)` completes (its duration, what it asks of the
/// robot) or refuses with `refuse(t, what)` at program time t; an entry not refused is listed
/// and its duration counted. From
/// pass 2 on, `repeats_first(pass)` true means the rest would do what the first pass did:
/// their time is counted and the walk ends. Sets preview.duration, of every pass.
template <class Preview, class RepeatsFirst, class PreviewStep>
void walkProgram(const Program& program, Preview& preview, RepeatsFirst&& repeats_first,
                 PreviewStep&& preview_step) {
  using Entry = typename decltype(preview.steps)::value_type;
  double time = 0.0, first_pass_time = 0.0;
  for (int pass = 1; pass <= program.repeat && preview.ok; ++pass) {
    if (pass > 1 && repeats_first(pass)) {
      time += first_pass_time * (program.repeat - pass + 1);
      break;
    }
    for (std::size_t k = 0; k < program.steps.size() && preview.ok; ++k) {
      Entry entry;
      entry.step = static_cast<int>(k) + 1;
      entry.pass = pass;
      entry.kind = program.steps[k].kind;
      entry.start = time;
      const auto refuse = [&](double t, const std::string& what) {
        preview.refuse(program, entry.step, entry.pass, t, what);
      };
      preview_step(program.steps[k], entry, refuse);
      if (!preview.ok) break;
      time += entry.duration;
      preview.steps.push_back(entry);
    }
    if (pass == 1) first_pass_time = time;
  }
  preview.duration = time;
}

}  // namespace nacelle::program
