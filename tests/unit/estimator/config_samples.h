// An estimator configuration with every field set to a valid value other than its default, for
// the writer -> reader round trips of the estimator's and the world's configuration tests.
#pragma once

#include "estimator/core/config.h"

namespace datri::estimator::samples {

inline EstimatorConfig NonDefaultEstimator() {
  EstimatorConfig c;
  c.min_ray_angle_deg = 3.5;
  c.max_condition_number = 5e3;
  c.min_depth = 0.2;
  c.sigma = {1.5, 0.25, 0.01, 0.004, 3.0, 0.02, 1.5};
  c.max_record_age_s = 0.75;  // the default is -1 (from the link)
  c.weighted_refinement = false;
  c.covariance_model = CovarianceModel::kAngularOnly;
  c.tracker = {2.5, 7.0, 1.5, 40.0, 25.0, 4, 0.75, 3.5};
  return c;
}

}  // namespace datri::estimator::samples
