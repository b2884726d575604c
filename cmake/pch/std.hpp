// Precompiled into every target with a precompiled header (cmake/precompiled_headers.cmake).
// Only ever included by a target's precompiled header: as a system header, so that GCC 12's
// false -Warray-bounds reports from libstdc++, silent in a normal include, stay silent here too.
#pragma once
#pragma GCC system_header
#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <unordered_map>
#include <vector>
