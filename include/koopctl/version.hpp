#pragma once

namespace koopctl {
inline constexpr const char* kVersion = "0.1.0";
}  // namespace koopctl
