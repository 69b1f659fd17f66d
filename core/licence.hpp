// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Nacelle's licence as its programs state it (--version, Help → About). GPL-3.0-or-later fits
// what the builds link: QCustomPlot (GPL-3.0-or-later) in the console, LinuxCNC's HAL and RTAPI
// (LGPL-2.1) in the HAL component.

#define NACELLE_COPYRIGHT "Copyright (C) 2026 the Nacelle developers"
#define NACELLE_LICENCE_NOTICE                                                                 \
  NACELLE_COPYRIGHT                                                                            \
      "\n"                                                                                     \
      "Licence GPL-3.0-or-later <https://www.gnu.org/licenses/gpl-3.0.html>: you may change\n" \
      "and redistribute it under its terms. There is NO WARRANTY, to the extent permitted by law."
