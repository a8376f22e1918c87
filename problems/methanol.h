// methanol: methanol-to-hydrocarbons kinetics, parameter estimation (COPS 3.0 "methanol"; data
// of Maria 1989, in data/methanol.csv), with d = (θ2 + θ5) y1 + y2:
//   ẏ1 = −(2θ2 − θ1 y2 / d + θ3 + θ4) y1,
//   ẏ2 = θ1 y1 (θ2 y1 − y2) / d + θ3 y1,
//   ẏ3 = θ1 y1 (y2 + θ5 y1) / d + θ4 y1,   y(0) = (1, 0, 0),  θ ≥ 0,
//   the three fractions measured at 16 times in (0, 1.122] (dimensionless), min Σ ‖y(t_k) − ŷ_k‖²:
//   published optimum 9.02229e-3 (COPS 3.0, collocation on 100 intervals).
// Rational in y and θ: at t = 0 (y2 = 0) d = θ2 + θ5, so the model is singular where θ2 and θ5
// both reach their bound 0 — a fit that must keep away from a corner of its box.
// As an EstimationWindow: RK4 on a grid of about 0.005 (each interval between samples split
// evenly), the model exact up to a process weight W_w = 1e4, y(0) known
// (EstimationWindow::known_initial_states), W_y = 1 at the sample stages. The form's objective is
// ½ Σ r², so the published sum of squares is twice the cost. Initial guess: θ = 1, as in COPS.
#pragma once

#include <string>

#include "ocp/integrator.h"
#include "ocp/least_squares_form.h"

namespace ocp::tasks {

struct MethanolConstants {
  double published_sum_of_squares = 9.02229e-3;  // COPS 3.0
  double grid = 0.005;                           // target stage length (dimensionless time)
  double process_weight = 1e4;                   // W_w
};

// Reads the data table (default: the project's data/methanol.csv; its first row is y(0) at time
// 0); throws std::runtime_error naming the file and line on a missing or malformed file.
// stages = 0: stages of about `grid`; otherwise exactly that many, shared among the sample
// intervals in proportion to their lengths (InvalidProblemError if fewer than the intervals).
EstimationWindow MakeMethanolWindow(const std::string& csv_path = "", int stages = 0,
                                    Integrator integrator = Integrator::kRK4);

}  // namespace ocp::tasks
