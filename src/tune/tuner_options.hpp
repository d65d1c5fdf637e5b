#pragma once
// Shared by tuner.cpp and tuner_options.cpp: the NLopt algorithm table and result texts.

#include <nlopt.hpp>

#include <map>
#include <string>

namespace koopctl::tune::internal {

inline constexpr const char* kAuglagPrefix = "AUGLAG:";

const std::map<std::string, nlopt::algorithm>& Algorithms();
/// What an NLopt result means for a tuning run.
std::string Explain(nlopt::result r);
/// "AUGLAG:LN_BOBYQA" -> "LN_BOBYQA"; any other name unchanged.
std::string Inner(const std::string& algorithm);

}  // namespace koopctl::tune::internal
