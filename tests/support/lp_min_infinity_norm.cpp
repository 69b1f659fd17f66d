// SPDX-License-Identifier: GPL-3.0-or-later
#include "support/lp_min_infinity_norm.hpp"

#include <glpk.h>

namespace nacelle::testing {

LpSolution lpMinInfinityNorm(const archi::DriveJacobian& jm, const archi::Wrench& wrench,
                             bool exact) {
  glp_prob* lp = glp_create_prob();
  glp_set_obj_dir(lp, GLP_MIN);
  // Columns 1–4: F, column 5: t.
  glp_add_cols(lp, 5);
  for (int k = 1; k <= 4; ++k) glp_set_col_bnds(lp, k, GLP_FR, 0.0, 0.0);
  glp_set_col_bnds(lp, 5, GLP_LO, 0.0, 0.0);
  glp_set_obj_coef(lp, 5, 1.0);
  // Rows 1–3: J_mᵀ F = W; rows 4–7: F_k − t ≤ 0; rows 8–11: F_k + t ≥ 0.
  glp_add_rows(lp, 11);
  int ia[1 + 28], ja[1 + 28];
  double ar[1 + 28];
  int n = 0;
  for (int r = 0; r < 3; ++r) {
    glp_set_row_bnds(lp, r + 1, GLP_FX, wrench[r], wrench[r]);
    for (int k = 0; k < 4; ++k) {
      ++n;
      ia[n] = r + 1;
      ja[n] = k + 1;
      ar[n] = jm(k, r);
    }
  }
  for (int k = 0; k < 4; ++k) {
    glp_set_row_bnds(lp, 4 + k, GLP_UP, 0.0, 0.0);
    glp_set_row_bnds(lp, 8 + k, GLP_LO, 0.0, 0.0);
    for (const auto& [row, t_coef] : {std::pair{4 + k, -1.0}, std::pair{8 + k, 1.0}}) {
      ++n;
      ia[n] = row;
      ja[n] = k + 1;
      ar[n] = 1.0;
      ++n;
      ia[n] = row;
      ja[n] = 5;
      ar[n] = t_coef;
    }
  }
  glp_load_matrix(lp, n, ia, ja, ar);

  glp_smcp params;
  glp_init_smcp(&params);
  params.msg_lev = GLP_MSG_OFF;
  LpSolution out;
  int status = glp_simplex(lp, &params);
  if (status == 0 && exact) status = glp_exact(lp, &params);
  if (status == 0 && glp_get_status(lp) == GLP_OPT) {
    out.ok = true;
    out.max_abs = glp_get_obj_val(lp);
    for (int k = 0; k < 4; ++k) out.forces[k] = glp_get_col_prim(lp, k + 1);
  }
  glp_delete_prob(lp);
  return out;
}

}  // namespace nacelle::testing
