#include "config/dextar_config.hpp"

#include "config/config_value.hpp"

namespace nacelle::config {

five_bar::FiveBarModel loadFiveBarModel(const std::filesystem::path& file) {
  const ConfigDocument doc(file, "dextar");
  five_bar::FiveBarModel m;
  m.base = doc.number("geometry.base", "m");
  m.link_length = doc.number("geometry.link_length", "m");
  if (!(m.base > 0.0)) doc.fail("geometry.base", "must be positive");
  if (!(m.link_length > 0.0)) doc.fail("geometry.link_length", "must be positive");
  if (m.base >= 2.0 * m.link_length)
    doc.fail("geometry.base", "must be shorter than two links, or the legs cannot meet");
  const std::vector<double> mode = doc.numbers("geometry.working_mode", "1", 2);
  for (int leg = 0; leg < 2; ++leg) {
    if (mode[static_cast<std::size_t>(leg)] != 1.0 && mode[static_cast<std::size_t>(leg)] != -1.0)
      doc.fail("geometry.working_mode", "each leg's mode must be -1 or 1");
    m.working_mode[leg] = mode[static_cast<std::size_t>(leg)] > 0 ? 1 : -1;
  }
  return m;
}

}  // namespace nacelle::config
