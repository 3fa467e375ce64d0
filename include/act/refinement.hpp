// act/refinement.hpp: skeleton refinement (paper Sec. III.B): the polynomial keypoint
// predictor, the voter, the refiner built from them, the Kalman alternative, and the tracker
// that keeps several people apart (one refiner each).
#pragma once

#include <act/refinement/kalman_refiner.hpp>
#include <act/refinement/polynomial_predictor.hpp>
#include <act/refinement/polynomial_refiner.hpp>
#include <act/refinement/refine_status.hpp>
#include <act/refinement/subject_tracker.hpp>
#include <act/refinement/subject_types.hpp>
#include <act/refinement/voter.hpp>
