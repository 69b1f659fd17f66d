// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// What Nacelle's two HAL components share: their pins and parameters made from tables,
// keeping the first error, and rtapi_app_main's frame (no exception leaves a
// module; a failed load leaves no pins). Not RT code: rtapi_app_main's thread only.

#include <hal.h>
#include <rtapi.h>

#include <cerrno>
#include <cstdio>
#include <exception>
#include <initializer_list>
#include <string>

namespace nacelle::hal {

/// One row of a component's pin table: direction, where HAL puts the pin, its name's last part.
/// (HAL's float carries an alignment attribute that a std::variant would drop: a tag instead.)
struct PinRow {
  PinRow(hal_pin_dir_t d, hal_float_t** p, const char* s)
      : dir(d), type(HAL_FLOAT), pin(p), suffix(s) {}
  PinRow(hal_pin_dir_t d, hal_bit_t** p, const char* s)
      : dir(d), type(HAL_BIT), pin(p), suffix(s) {}
  PinRow(hal_pin_dir_t d, hal_s32_t** p, const char* s)
      : dir(d), type(HAL_S32), pin(p), suffix(s) {}
  PinRow(hal_pin_dir_t d, hal_u32_t** p, const char* s)
      : dir(d), type(HAL_U32), pin(p), suffix(s) {}

  hal_pin_dir_t dir;
  hal_type_t type;
  void* pin;  ///< a hal_<type>_t**
  const char* suffix;
};

/// One row of a parameter table: a read-write float (setp), its name's last part.
struct ParamRow {
  hal_float_t* param;
  const char* suffix;
};

/// Creates a component's pins and parameters from tables, each named "<prefix>.<suffix>":
/// the component's own ("nacelle.estop-ok") or one drive's (motor's) of it
/// ("nacelle.drive.3.force-cmd"). Stops at the first HAL error, which error() keeps (0: none).
class PinTable {
 public:
  PinTable(int component_id, const char* component) : id_(component_id) {
    std::snprintf(prefix_, sizeof prefix_, "%s", component);
  }
  PinTable(int component_id, const char* component, const char* kind, int n) : id_(component_id) {
    std::snprintf(prefix_, sizeof prefix_, "%s.%s.%d", component, kind, n);
  }

  PinTable& pins(std::initializer_list<PinRow> rows) {
    for (const PinRow& row : rows)
      if (error_ == 0) error_ = newPin(row);
    return *this;
  }
  PinTable& params(std::initializer_list<ParamRow> rows) {
    for (const ParamRow& row : rows)
      if (error_ == 0)
        error_ = hal_param_float_newf(HAL_RW, row.param, id_, "%s.%s", prefix_, row.suffix);
    return *this;
  }
  int error() const { return error_; }

 private:
  int newPin(const PinRow& row) {
    switch (row.type) {
      case HAL_FLOAT:
        return hal_pin_float_newf(row.dir, static_cast<hal_float_t**>(row.pin), id_, "%s.%s",
                                  prefix_, row.suffix);
      case HAL_BIT:
        return hal_pin_bit_newf(row.dir, static_cast<hal_bit_t**>(row.pin), id_, "%s.%s", prefix_,
                                row.suffix);
      case HAL_S32:
        return hal_pin_s32_newf(row.dir, static_cast<hal_s32_t**>(row.pin), id_, "%s.%s", prefix_,
                                row.suffix);
      default:
        return hal_pin_u32_newf(row.dir, static_cast<hal_u32_t**>(row.pin), id_, "%s.%s", prefix_,
                                row.suffix);
    }
  }

  int id_;
  char prefix_[HAL_NAME_LEN + 1] = {};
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
