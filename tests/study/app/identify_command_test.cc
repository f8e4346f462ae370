// Tests for study/app/identify_command.h: `mfstudy identify` on logs it must
// refuse (nothing written) and on a good one (identify.json and the figure).
#include "study/app/identify_command.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "tests/test_utilities.h"

namespace mfstudy::study {
namespace {

std::string Write(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

void ExpectBadLog(const std::string& text, const std::string& part,
                  std::optional<model::ContactLaw> law = std::nullopt) {
  IdentifyCommandOptions options;
  options.log_path = Write("bad.csv", text);
  options.law = law;
  options.out_dir = ::testing::TempDir() + "identify_out";
  options.quiet = true;
  std::filesystem::remove_all(options.out_dir);
  EXPECT_TRUE(testing::ThrowsContaining<std::invalid_argument>(
      [&] { RunIdentify(options); }, {part, "bad.csv"}));
  EXPECT_FALSE(std::filesystem::exists(options.out_dir));  // nothing written
}

TEST(IdentifyCommandTest, BadLogs) {
  ExpectBadLog("t,force\n0,1\n", "missing column \"depth\"");
  ExpectBadLog("depth,f\n0.001,1\n", "missing column \"force\"");
  ExpectBadLog("depth,force\n0.001,nan\n0.002,2\n", "not a finite number");
  ExpectBadLog("depth,force\n0.001,0\n0.002,0\n", "zero everywhere");
  ExpectBadLog("depth,force\n0.001,1\n",
               "need more samples in contact",
               model::ContactLaw::kLinear);
  ExpectBadLog("depth,force\n0.001,1\n0.002,2\n0.003,3\n0.004,4\n",
               "needs a \"depth_rate\"", model::ContactLaw::kKelvinVoigt);
  ExpectBadLog("", "empty file");
  ExpectBadLog("depth,force\n1e300,1\n0.002,2\n", "not a contact depth");
  std::string flat = "depth,force\n", zero = "depth,force\n";
  for (int i = 0; i < 50; ++i) {
    flat += "0.001,1\n";  // constant depth and force: no stiffness in it
    zero += "0," + std::to_string(1 + i) + "\n";  // force with no depth
  }
  ExpectBadLog(flat, "too little excitation", model::ContactLaw::kLinear);
  ExpectBadLog(zero, "need more samples in contact (depth > 0)",
               model::ContactLaw::kLinear);
  ExpectBadLog("depth,force\n0.001,1e300\n0.002,2\n", "not a contact force");
}

// A Kelvin–Voigt press (k = 2000 N/m, c = 50 N s/m, offset 1 mm) with 1 %
// seeded force noise, 2 s of a 2 Hz cycle: `auto` must pick that law and k.
TEST(IdentifyCommandTest, WritesJsonAndFigure) {
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.01);
  std::string text = "t,depth,force,depth_rate\n";
  for (int i = 0; i < 2000; ++i) {
    const double t = 1e-3 * i, w = 2 * M_PI * 2.0;
    const double depth = 0.001 - 0.001 + 0.002 * (1 + std::sin(w * t));
    const double rate = 0.002 * w * std::cos(w * t);
    const double d = depth - 0.001;
    const double force =
        (d > 0 ? std::max(0.0, 2000.0 * d + 50.0 * rate) : 0.0) *
        (1 + noise(rng));
    char buf[160];
    std::snprintf(buf, sizeof buf, "%.17g,%.17g,%.17g,%.17g\n", t, depth, force,
                  rate);
    text += buf;
  }
  IdentifyCommandOptions options;
  options.log_path = Write("kv.csv", text);
  options.out_dir = ::testing::TempDir() + "identify_ok";
  options.quiet = true;
  std::filesystem::remove_all(options.out_dir);
  const nlohmann::json j = RunIdentify(options);
  EXPECT_EQ(j["model"], "kelvin_voigt");
  EXPECT_NEAR(j["parameters"]["k"]["value"].get<double>(), 2000.0, 20.0);
  EXPECT_TRUE(j["models"].contains("hunt_crossley"));
  EXPECT_TRUE(std::filesystem::exists(options.out_dir + "/identify.json"));
  EXPECT_GT(std::filesystem::file_size(options.out_dir + "/identify_fit.png"),
            1000u);
}

// One huge outlier among 500 good samples: the contact samples are found by
// the typical force, and the robust loss keeps k; a BOM before the header is
// read as such.
TEST(IdentifyCommandTest, OutlierAndBom) {
  std::string text = "\xEF\xBB\xBF" "depth,force\n";
  for (int i = 0; i < 500; ++i) {
    const double depth = 1e-5 * (i + 1);
    text += std::to_string(depth) + "," + std::to_string(2000.0 * depth) + "\n";
  }
  text += "0.003,1e6\n";
  IdentifyCommandOptions options;
  options.log_path = Write("outlier.csv", text);
  options.law = model::ContactLaw::kLinear;
  options.out_dir = ::testing::TempDir() + "identify_outlier";
  options.quiet = true;
  std::filesystem::remove_all(options.out_dir);
  const nlohmann::json j = RunIdentify(options);
  EXPECT_NEAR(j["parameters"]["k"]["value"].get<double>(), 2000.0, 20.0)
      << j.dump();
}

// Sensor noise makes some readings negative near and out of contact: they are
// data (the law gives 0 there), not errors; the identified k is the truth's.
TEST(IdentifyCommandTest, NegativeReadingsAreData) {
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 0.05);
  std::string text = "depth,force\n";
  int negative = 0;
  for (int i = 0; i < 3000; ++i) {
    const double depth = -0.002 + 4e-3 * i / 3000.0;
    const double force = std::max(0.0, 1000.0 * depth) + noise(rng);
    negative += force < 0;
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g,%.17g\n", depth, force);
    text += buf;
  }
  ASSERT_GT(negative, 500);
  IdentifyCommandOptions options;
  options.log_path = Write("noisy.csv", text);
  options.out_dir = ::testing::TempDir() + "identify_noisy";
  options.quiet = true;
  std::filesystem::remove_all(options.out_dir);
  const nlohmann::json j = RunIdentify(options);
  EXPECT_EQ(j["model"], "linear");
  EXPECT_NEAR(j["parameters"]["k"]["value"].get<double>(), 1000.0, 10.0);
  EXPECT_EQ(j["samples"], 3000);
  EXPECT_EQ(j["contact_samples"], 1499);  // depth > 0 from i = 1501 on
}

// A log with no depth rate variation cannot identify a damped law: asked for
// one, the output says `unidentifiable` with the reason and no standard
// errors; under `auto` the law it can determine is chosen.
TEST(IdentifyCommandTest, UnidentifiableLawIsSaidSo) {
  std::string text = "depth,force,depth_rate\n";
  for (int i = 0; i < 500; ++i) {
    const double depth = 1e-5 * (i + 1);
    text += std::to_string(depth) + "," + std::to_string(2000.0 * depth) +
            ",0\n";
  }
  IdentifyCommandOptions options;
  options.log_path = Write("static.csv", text);
  options.law = model::ContactLaw::kKelvinVoigt;
  options.out_dir = ::testing::TempDir() + "identify_static";
  options.quiet = true;
  std::filesystem::remove_all(options.out_dir);
  const nlohmann::json j = RunIdentify(options);
  EXPECT_EQ(j["status"], "unidentifiable");
  EXPECT_NE(j["message"].get<std::string>().find("does not determine c"),
            std::string::npos);
  EXPECT_TRUE(j["parameters"]["c"]["stderr"].is_null());
  options.law.reset();
  std::filesystem::remove_all(options.out_dir);
  const nlohmann::json any = RunIdentify(options);
  EXPECT_EQ(any["status"], "converged");
  EXPECT_EQ(any["model"], "linear");
}

}  // namespace
}  // namespace mfstudy::study
