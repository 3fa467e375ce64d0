// act/refinement.hpp: skeleton refinement (paper Sec. III.B): the polynomial keypoint
// predictor, the voter, the refiner built from them, and the Kalman alternative.
#pragma once

#include <act/refinement/kalman_refiner.hpp>
#include <act/refinement/polynomial_predictor.hpp>
#include <act/refinement/polynomial_refiner.hpp>
#include <act/refinement/refine_status.hpp>
#include <act/refinement/voter.hpp>
