// marine: marine population dynamics, parameter estimation (COPS 3.0 "marine", data in
// data/marine.csv): the counts y1..y8 of eight development stages,
//   ẏ1 = −(m1 + g1) y1,  ẏi = g(i−1) y(i−1) − (mi + gi) yi (i = 2..7),  ẏ8 = g7 y7 − m8 y8,
//   growth rates g1..g7 ≥ 0 and mortalities m1..m8 ≥ 0 (θ = (g, m), 15 parameters), y(0)
//   estimated too; all stages measured at 21 times in [0, 10], the first at t = 0;
//   min Σ ‖y(t_k) − ŷ_k‖²: published optimum 1.97462e7 (COPS 3.0, collocation on 100 intervals).
// That value is the optimum of COPS' own discretisation (one-point collocation, the implicit
// midpoint rule, h = 0.1): re-solved with SciPy's least_squares it is 1.9746263e7 at 100
// intervals, 1.9746461e7 at 200 and 1.9746512e7 at 400, whose Richardson extrapolation
// 1.9746529e7 is the continuous optimum, the reference here (RK4 on this grid: 1.97465293e7).
// Linear in y, bilinear in (θ, y): the largest fit here (8 states, 15 + 8 unknowns).
// As an EstimationWindow: counts in thousands (the unknowns and residuals of order 1: better
// scaled for every solver; the cost × 2e6 is the published sum of squares), RK4 on a grid of
// about 0.05 (each interval between samples split evenly), the model exact up to a process weight
// W_w = 1e6, x_0 free (no arrival cost; its guess the first sample), W_y = 1 at the sample
// stages. Initial guess: θ = 0, as in COPS, and the rollout of x_0's guess (flat). From there
// Ceres' full-state form stalls (max_iterations); started from the measurements instead, the
// initial cost is 1e13 and Ipopt's gradient-based scaling stops it 6e-6 above the optimum.
#pragma once

#include <string>

#include "ocp/integrator.h"
#include "ocp/least_squares_form.h"

namespace ocp::tasks {

struct MarineConstants {
  double published_sum_of_squares = 1.97462e7;  // COPS 3.0, in counts² (its midpoint rule, 100 intervals)
  double continuous_sum_of_squares = 1.9746529e7;  // the same discretisation extrapolated (see above)
  double count_unit = 1000.0;                   // the window's states are counts / count_unit
  double grid = 0.05;                           // target stage length
  double process_weight = 1e6;                  // W_w
};

// Reads the data table (default: the project's data/marine.csv); throws std::runtime_error
// naming the file and line on a missing or malformed file. stages = 0: stages of about `grid`
// (200 in all); otherwise exactly that many, shared among the sample intervals in proportion to
// their lengths (InvalidProblemError if fewer than the intervals).
EstimationWindow MakeMarineWindow(const std::string& csv_path = "", int stages = 0,
                                  Integrator integrator = Integrator::kRK4);

}  // namespace ocp::tasks
