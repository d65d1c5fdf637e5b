// Timestamps checked against the uniform grid that fits them (io/trajectory.hpp): a log printed
// with few digits is read as it is, whatever the magnitude of t; jitter is refused naming the file
// and row, unless time.resample says otherwise.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <string>

#include "koopctl/core/config.hpp"
#include "koopctl/core/csv.hpp"
#include "koopctl/core/error.hpp"
#include "koopctl/io/trajectory.hpp"
#include "koopctl/koopman/identify.hpp"

namespace koopctl::io::trajectory_time_test {

// A linear plant x+ = A x + B u sampled at 128 Hz for `seconds`, stamps printed by `stamp`
// (t = k/128 exactly, before printing); states and inputs as shortest decimals.
const Eigen::Matrix2d kA = (Eigen::Matrix2d() << 0.99, 0.05, -0.04, 0.98).finished();
const Eigen::Vector2d kB(0.01, 0.02);

std::string Log(double seconds, const std::function<std::string(long k, double t)>& stamp) {
  std::mt19937_64 rng(19);
  std::uniform_real_distribution<double> u(-1, 1);
  std::string csv = "t,x1,x2,u1\n";
  Eigen::Vector2d x(0.5, -0.3);
  const long n = static_cast<long>(seconds * 128);
  for (long k = 0; k < n; ++k) {
    const double uk = u(rng);
    csv += stamp(k, static_cast<double>(k) / 128) + "," + FormatDouble(x[0]) + "," + FormatDouble(x[1]) + "," +
           FormatDouble(uk) + "\n";
    x = kA * x + kB * uk;
  }
  return csv;
}

std::string Printf(const char* format, double t) {
  char b[40];
  std::snprintf(b, sizeof b, format, t);
  return b;
}

koopman::Trajectories Read(const std::string& csv, koopman::TimeOptions time = {}) {
  return TrajectoriesFromTables({ParseCsv(csv, "rig.csv")}, {"x1", "x2"}, {"u1"}, time);
}

std::string ErrorOf(const std::string& csv, koopman::TimeOptions time = {}) {
  try {
    Read(csv, time);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(TrajectoryTime, FiveSignificantDigitsOverMinutesIdentifyAsTheyAre) {
  // 200 s: from 100 s on, %.5g prints 0.01 s steps of a 0.0078 s grid, so stamps repeat.
  const std::string csv = Log(200, [](long, double t) { return Printf("%.5g", t); });
  ASSERT_NE(csv.find("\n100.02,"), std::string::npos);
  const size_t at = csv.find("\n100.02,");
  ASSERT_NE(csv.find("\n100.02,", at + 1), std::string::npos);  // a repeated stamp is in the log
  const koopman::Trajectories data = Read(csv);
  // dt is the mean step: the rounding of the last stamp (up to 0.005 s) spread over the steps.
  EXPECT_NEAR(data.dt, 1.0 / 128, 0.005 / (200 * 128 - 1));
  EXPECT_EQ(data.samples(), 200 * 128);
  EXPECT_EQ(data.time["resolution"]["significant_digits"], 5);
  EXPECT_DOUBLE_EQ(data.time["resolution"]["coarsest"].get<double>(), 0.01);  // at 100..200 s
  // The rounding is measured: up to half of 0.01 s, 0.64 dt.
  EXPECT_GT(data.time["max_relative_deviation"].get<double>(), 0.5);
  EXPECT_LT(data.time["max_relative_deviation"].get<double>(), 0.65);
  // And the plant comes back: the states are exact, only the stamps were rounded.
  const auto config = koopman::IdentifyConfig::FromJson(
      Json::parse(R"({"method": "dmd", "state": ["x1", "x2"], "input": ["u1"]})"), "dmd.json");
  const auto result = koopman::Identify(data, config);
  EXPECT_LT((result.model.A() - kA).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_LT((result.model.B() - kB).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(TrajectoryTime, FixedDecimalsAreRecognizedAsTheirOwnResolution) {
  // %.4f: 5e-5 s of rounding, above time.tolerance · dt (1.6e-5 s) at every magnitude.
  const koopman::Trajectories data = Read(Log(30, [](long, double t) { return Printf("%.4f", t); }));
  EXPECT_EQ(data.time["resolution"]["decimals"], 4);
  EXPECT_NEAR(data.dt, 1.0 / 128, 1e-8);
}

TEST(TrajectoryTime, OneLateStampIsRefusedNamingFileAndRow) {
  // Row 3001 (file line 3003) comes 0.3 dt late: more than half a 1e-3 s digit (0.06 dt) can hide.
  const std::string csv = Log(60, [](long k, double t) { return Printf("%.5g", k == 3001 ? t + 0.3 / 128 : t); });
  const std::string e = ErrorOf(csv);
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  EXPECT_NE(e.find("rig.csv: line 3003, column t: time 23.448 s is off the uniform grid t0 + k dt (dt 0.0078"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("time.resample"), std::string::npos) << e;
}

TEST(TrajectoryTime, JitterPrintedInFullIsRefusedUnlessResampled) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> jitter(-0.05, 0.05);  // of dt
  const std::string csv = Log(20, [&](long, double t) { return FormatDouble(t + jitter(rng) / 128); });
  EXPECT_NE(ErrorOf(csv).find("rig.csv: line "), std::string::npos) << ErrorOf(csv);
  EXPECT_NE(ErrorOf(csv).find("is off the uniform grid"), std::string::npos) << ErrorOf(csv);
  koopman::TimeOptions resample;
  resample.resample = koopman::Resample::kLinear;
  EXPECT_EQ(ErrorOf(csv, resample), "(accepted)");
  // A wider tolerance (a stated fraction of dt) takes it as it is.
  koopman::TimeOptions wide;
  wide.tolerance = 0.06;
  EXPECT_EQ(ErrorOf(csv, wide), "(accepted)");
}

TEST(TrajectoryTime, ARepeatedStampPrintedFinelyDoesNotIncrease) {
  // Printed to 1e-7 s (k/128 in full): an equal stamp is a stamp that did not advance.
  const std::string csv = Log(2, [](long k, double t) { return FormatDouble(k == 100 ? 99.0 / 128 : t); });
  EXPECT_NE(ErrorOf(csv).find("rig.csv: line 102, column t: time 0.7734375 does not increase (previous 0.7734375)"),
            std::string::npos)
      << ErrorOf(csv);
}

TEST(TrajectoryTime, SlowDriftOfTheClockIsNoUniformGrid) {
  // Steps growing by 2e-3 dt over the log: each step within the old 2e-3 step check, but the
  // stamps leave any uniform grid by far more than their 17 digits or the tolerance allow.
  double t = 0;
  const std::string csv = Log(10, [&](long k, double) {
    const double now = t;
    t += (1 + 2e-3 * static_cast<double>(k) / 1280) / 128;
    return FormatDouble(now);
  });
  EXPECT_NE(ErrorOf(csv).find("is off the uniform grid"), std::string::npos) << ErrorOf(csv);
}

}  // namespace koopctl::io::trajectory_time_test
