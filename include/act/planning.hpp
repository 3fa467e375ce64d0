// act/planning.hpp: everything in act::planning (Eigen only): the min-snap segment of
// Sec. IV.B, its certified feasibility and safety checks, and the per-frame re-planner.
#pragma once
#include <act/planning/bernstein.hpp>
#include <act/planning/closed_form.hpp>
#include <act/planning/escape.hpp>
#include <act/planning/drone_state.hpp>
#include <act/planning/feasibility.hpp>
#include <act/planning/forecast.hpp>
#include <act/planning/min_snap_kkt.hpp>
#include <act/planning/min_snap_segment.hpp>
#include <act/planning/minimal_time.hpp>
#include <act/planning/polynomial.hpp>
#include <act/planning/replanner.hpp>
#include <act/planning/safety_guard.hpp>
#include <act/planning/safety_sphere.hpp>
#include <act/planning/subjects.hpp>
#include <act/planning/timed_plan.hpp>
#include <act/planning/trapezoidal_time.hpp>
