// Estimator configuration: documented defaults, YAML loading, errors naming the field.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <numbers>
#include <string>

#include "agents/core/base/config_error.h"
#include "agents/core/base/yaml_config.h"
#include "estimator/core/config.h"
#include "tests/unit/config_test_util.h"
#include "tests/unit/estimator/config_samples.h"

namespace datri::estimator {
namespace {

TEST(EstimatorConfigTest, DefaultsAreTheProjectBudget) {
  const EstimatorConfig c;
  EXPECT_DOUBLE_EQ(c.min_ray_angle_deg, 2.0);
  EXPECT_DOUBLE_EQ(c.sigma.pixel, 2.0);
  EXPECT_DOUBLE_EQ(c.sigma.position, 0.5);
  EXPECT_DOUBLE_EQ(c.sigma.attitude, 0.5 * std::numbers::pi / 180);
  EXPECT_DOUBLE_EQ(c.sigma.gimbal, 0.3 * std::numbers::pi / 180);
  EXPECT_DOUBLE_EQ(c.sigma.focal_fraction, 0.01);
  EXPECT_DOUBLE_EQ(c.sigma.principal, 2.0);
  EXPECT_NO_THROW(Validate(c));
}

TEST(EstimatorConfigTest, LoadsYamlAndRejectsBadFields) {
  const EstimatorConfig c = LoadConfig<EstimatorConfig>(
      YAML::Load("{min_ray_angle_deg: 3, sigma: {pixel: 1.5}, covariance_model: angular_only}"),
      "estimator");
  EXPECT_DOUBLE_EQ(c.min_ray_angle_deg, 3.0);
  EXPECT_DOUBLE_EQ(c.sigma.pixel, 1.5);
  EXPECT_DOUBLE_EQ(c.sigma.position, 0.5);
  EXPECT_EQ(c.covariance_model, CovarianceModel::kAngularOnly);
  auto field_of = [](const std::string& yaml) {
    try {
      LoadConfig<EstimatorConfig>(YAML::Load(yaml), "estimator");
    } catch (const ConfigError& e) {
      return e.field();
    }
    return std::string("<no error>");
  };
  EXPECT_EQ(field_of("{sigma: {pixel: -1}}"), "estimator.sigma.pixel");
  EXPECT_EQ(field_of("{sigma: {pixle: 1}}"), "estimator.sigma.pixle");
  EXPECT_EQ(field_of("{min_depth: fast}"), "estimator.min_depth");
  EXPECT_EQ(field_of("{max_condition_number: 0.5}"), "estimator.max_condition_number");
  EXPECT_EQ(field_of("{covariance_model: both}"), "estimator.covariance_model");
  EXPECT_EQ(field_of("{sigma: {attitude: 0.6}}"), "estimator.sigma.attitude");
  EXPECT_EQ(field_of("{min_ray_angle_deg: 91}"), "estimator.min_ray_angle_deg");
  EXPECT_EQ(field_of("{tracker: {accel_psd: 0}}"), "estimator.tracker.accel_psd");
  EXPECT_EQ(field_of("{tracker: {max_consecutive_gated: 0}}"),
            "estimator.tracker.max_consecutive_gated");
  EXPECT_EQ(EnumName(CovarianceModel::kMultiSource), "multi_source");
  EXPECT_EQ(testing::ErrorText([] {
              LoadConfig<EstimatorConfig>(YAML::Load("{sigma: {pixel: -1}}"), "env.estimator");
            }),
            "env.estimator.sigma.pixel: value -1 outside valid range [0, 1000]");
}

TEST(EstimatorConfigTest, EveryFieldRoundTripsThroughTheWriter) {
  const EstimatorConfig c = samples::NonDefaultEstimator();
  EXPECT_NO_THROW(Validate(c));
  testing::ExpectRoundTrip(c);
}

}  // namespace
}  // namespace datri::estimator
