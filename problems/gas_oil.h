// gas_oil: catalytic cracking of gas oil, parameter estimation (COPS 3.0 "gasoil"; data of Tjoa
// & Biegler 1991, in data/gas_oil.csv):
//   ẏ1 = −(θ1 + θ3) y1²,  ẏ2 = θ1 y1² − θ2 y2,  y(0) = (1, 0),  θ ≥ 0,
//   both fractions measured at 20 times in (0, 0.95] (dimensionless), min Σ ‖y(t_k) − ŷ_k‖²:
//   published optimum 5.2366e-3 (COPS 3.0, collocation on 100 intervals).
// Unlike alpha_pinene the model is nonlinear in the states (second-order cracking), and the
// optimum is a small residual: the fit is close to the data everywhere.
// As an EstimationWindow: RK4 on a grid of about 0.005 (each interval between samples split
// evenly), the model exact up to a process weight W_w = 1e4 (the sum of squares moves by 2.6e-7
// relative against 1e8; a stiffer weight only slows Ceres, which then stops at max_iterations),
// y(0) known (EstimationWindow::known_initial_states), W_y = 1 at the sample stages. The form's objective is ½ Σ r², so the published sum of squares is twice the cost.
// Initial guess: θ = 0, as in COPS (every rate on its bound; y stays at y(0)).
#pragma once

#include <string>

#include "ocp/integrator.h"
#include "ocp/least_squares_form.h"

namespace ocp::tasks {

struct GasOilConstants {
  double published_sum_of_squares = 5.2366e-3;  // COPS 3.0
  double grid = 0.005;                          // target stage length (dimensionless time)
  double process_weight = 1e4;                  // W_w
};

// Reads the data table (default: the project's data/gas_oil.csv; its first row is y(0) at time
// 0); throws std::runtime_error naming the file and line on a missing or malformed file.
// stages = 0: stages of about `grid` (190 in all); otherwise exactly that many, shared among the
// sample intervals in proportion to their lengths (InvalidProblemError if fewer than the intervals).
EstimationWindow MakeGasOilWindow(const std::string& csv_path = "", int stages = 0,
                                  Integrator integrator = Integrator::kRK4);

}  // namespace ocp::tasks
