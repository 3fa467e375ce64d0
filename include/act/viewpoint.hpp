// act/viewpoint.hpp: the viewpoint selection component (paper Sec. IV.A). Eigen only.
#pragma once
#include <act/viewpoint/body_model.hpp>
#include <act/viewpoint/group_view.hpp>
#include <act/viewpoint/metrics.hpp>
#include <act/viewpoint/subject_speed.hpp>
#include <act/viewpoint/view_descriptor.hpp>
#include <act/viewpoint/viewpoint_selector.hpp>
