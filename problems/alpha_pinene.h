// alpha_pinene: thermal isomerisation of α-pinene, parameter estimation (COPS 3.0 "pinene";
// data of Box, Hunter, MacGregor & Erjavec 1973, in data/alpha_pinene.csv):
//   ẏ1 = −(θ1 + θ2) y1,  ẏ2 = θ1 y1,  ẏ3 = θ2 y1 − (θ3 + θ4) y3 + θ5 y5,  ẏ4 = θ3 y3,  ẏ5 = θ4 y3 − θ5 y5,
//   y(0) = (100, 0, 0, 0, 0), all five species measured at 8 times (1230 … 36420 min), θ ≥ 0,
//   min Σ ‖y(t_k) − ŷ_k‖²: published optimum 19.872 (reference fit 19.87216693 at
//   θ ≈ (5.92585e-5, 2.96340e-5, 2.04728e-5, 2.74468e-4, 3.99795e-5) per minute).
// As an EstimationWindow: θ in units of 1e-5 per minute (so the unknowns are of order 1: better
// scaled for every solver; the report's θ × 1e-5 is the published θ), RK4 on a grid of about
// 100 min (each interval between samples split evenly), the model exact up to a process weight
// W_w = 1e4 (an exact model in the least-squares form; its effect on the optimum is below 1e-6),
// x_0 pinned by an arrival weight 1e4 at y(0), W_y = 1 at the sample stages, none elsewhere.
// The form's objective is ½ Σ r², so the published sum of squares is twice the cost.
// The model has no input: nu = 0, and the window's controls are 0 × H (the shooting form's
// control is the process noise w).
// Initial guess (chosen): θ = (1, 1, 1, 1, 1) × 1e-5.
#pragma once

#include <string>

#include "ocp/integrator.h"
#include "ocp/least_squares_form.h"

namespace ocp::tasks {

struct AlphaPineneConstants {
  double published_sum_of_squares = 19.872;           // COPS
  double reference_sum_of_squares = 19.87216693;      // COPS reference fit
  double reference_theta[5] = {5.92585, 2.96340, 2.04728, 27.4468, 3.99795};  // × 1e-5 per minute
  double grid = 100.0;                                // target stage length [min]
};

// Reads the data table (default: the project's data/alpha_pinene.csv); throws std::runtime_error
// naming the file and line on a missing or malformed file. stages = 0: stages of about `grid`
// minutes (367 in all); otherwise exactly that many, shared among the sample intervals in
// proportion to their lengths (InvalidProblemError if fewer than the intervals).
EstimationWindow MakeAlphaPineneWindow(const std::string& csv_path = "", int stages = 0,
                                       Integrator integrator = Integrator::kRK4);

}  // namespace ocp::tasks
