// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// What Nacelle's two HAL components share: one pin named "<component>.<kind>.<n>.<suffix>"
// at a time, keeping the first error, and rtapi_app_main's frame (no exception leaves a
// module; a failed load leaves no pins). Not RT code: rtapi_app_main's thread only.

#include <hal.h>
#include <rtapi.h>

#include <cerrno>
#include <exception>
#include <string>

namespace nacelle::hal {

/// Creates pins for one drive (motor) of `component`; error() is the first HAL error, 0 if none.
class DrivePins {
 public:
  DrivePins(int component_id, const char* component, const char* kind, int n)
      : id_(component_id), component_(component), kind_(kind), n_(n) {}
  void add(hal_pin_dir_t dir, hal_float_t** pin, const char* suffix) {
    if (error_ == 0)
      error_ = hal_pin_float_newf(dir, pin, id_, "%s.%s.%d.%s", component_, kind_, n_, suffix);
  }
  void add(hal_pin_dir_t dir, hal_bit_t** pin, const char* suffix) {
    if (error_ == 0)
      error_ = hal_pin_bit_newf(dir, pin, id_, "%s.%s.%d.%s", component_, kind_, n_, suffix);
  }
  int error() const { return error_; }

 private:
  int id_;
  const char* component_;
  const char* kind_;
  int n_;
  int error_ = 0;
};

/// Logs "<component>: <what>" in HAL's log and returns the load's failure.
inline int loadFailure(const char* component, const std::string& what) {
  rtapi_print_msg(RTAPI_MSG_ERR, "%s: %s\n", component, what.c_str());
  return -EINVAL;
}

/// rtapi_app_main's body: `build()`, with no exception escaping (it would abort rtapi_app and
/// every driver in it); on failure the component `id` made so far is removed, pins and all.
template <class Build>
int loadComponent(const char* component, int& id, Build&& build) {
  int result = -EINVAL;
  try {
    result = build();
  } catch (const std::exception& e) {
    result = loadFailure(component, e.what());
  } catch (...) {
    result = loadFailure(component, "unexpected failure while loading");
  }
  if (result != 0 && id >= 0) {
    hal_exit(id);
    id = -1;
  }
  return result;
}

}  // namespace nacelle::hal
