// Parsing and argument validation: bad input throws InputError naming the argument and value.

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "koopctl/core/error.hpp"
#include "koopctl/fractional/operator.hpp"

namespace koopctl::fractional {
namespace {

void ExpectInputError(const std::function<void()>& call, const std::vector<std::string>& words) {
  try {
    call();
    ADD_FAILURE() << "expected InputError";
  } catch (const InputError& e) {
    for (const auto& word : words) {
      EXPECT_NE(std::string(e.what()).find(word), std::string::npos)
          << "'" << e.what() << "' lacks '" << word << "'";
    }
  }
}

TEST(fractional_options, ParsesFormsAndMethods) {
  EXPECT_EQ(ParseForm("rl", "k"), Form::kRiemannLiouville);
  EXPECT_EQ(ParseForm("riemann_liouville", "k"), Form::kRiemannLiouville);
  EXPECT_EQ(ParseForm("caputo", "k"), Form::kCaputo);
  EXPECT_EQ(ParseMethod("exact", "k"), Method::kExact);
  EXPECT_EQ(ParseMethod("fast", "k"), Method::kFast);
  EXPECT_EQ(ParseForm(ToString(Form::kCaputo), "k"), Form::kCaputo);
  EXPECT_EQ(ParseMethod(ToString(Method::kFast), "k"), Method::kFast);
  ExpectInputError([] { ParseForm("Caputo ", "control.fosmc.form"); },
                   {"control.fosmc.form", "\"Caputo \""});
  ExpectInputError([] { ParseMethod("slow", "control.fosmc.method"); },
                   {"control.fosmc.method", "\"slow\""});
}

TEST(fractional_options, BadArgumentsNameThemselves) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Form rl = Form::kRiemannLiouville;
  for (Method method : {Method::kExact, Method::kFast}) {
    const OperatorOptions o{method, 1e-10, 1000};
    ExpectInputError([&] { MakeOperator(0.0, 0.01, 1, rl, o); }, {"order", "got 0"});
    ExpectInputError([&] { MakeOperator(nan, 0.01, 1, rl, o); }, {"order", "nan"});
    ExpectInputError([&] { MakeOperator(-1.0, 0.01, 1, rl, o); }, {"order", "got -1"});
    ExpectInputError([&] { MakeOperator(0.5, 0.0, 1, rl, o); }, {"h", "got 0"});
    ExpectInputError([&] { MakeOperator(0.5, -0.1, 1, rl, o); }, {"h", "got -0.1"});
    ExpectInputError([&] { MakeOperator(0.5, nan, 1, rl, o); }, {"h", "nan"});
    ExpectInputError([&] { MakeOperator(0.5, 0.01, 0, rl, o); }, {"channels", "got 0"});
    auto op = MakeOperator(0.5, 0.01, 2, rl, o);
    std::vector<double> out(2);
    ExpectInputError([&] { op->Push(std::vector<double>{1.0}, out); }, {"Push f", "got 1"});
    ExpectInputError([&] { op->Push(std::vector<double>{1.0, nan}, out); }, {"f[1]", "nan"});
  }
  // Order ranges differ by method: fast needs |a| < 1, exact allows up to 2 (RL).
  ExpectInputError([] { MakeOperator(1.5, 0.01, 1, Form::kRiemannLiouville, {Method::kFast}); },
                   {"order", "fast", "1.5"});
  EXPECT_NO_THROW(MakeOperator(1.5, 0.01, 1, Form::kRiemannLiouville, {Method::kExact}));
  ExpectInputError([] { MakeOperator(1.5, 0.01, 1, Form::kCaputo, {Method::kExact}); },
                   {"order", "Caputo", "1.5"});
  ExpectInputError([] { MakeOperator(2.0, 0.01, 1, Form::kRiemannLiouville); },
                   {"order", "got 2"});
}

TEST(fractional_options, BadOptionsNameTheField) {
  const Form rl = Form::kRiemannLiouville;
  ExpectInputError([&] { MakeOperator(0.5, 0.01, 1, rl, {Method::kFast, 0.0, 1000}); },
                   {"tolerance", "got 0"});
  ExpectInputError([&] { MakeOperator(0.5, 0.01, 1, rl, {Method::kFast, 1e-10, 0}); },
                   {"max_samples", "got 0"});
}

}  // namespace
}  // namespace koopctl::fractional
