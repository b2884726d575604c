// Precompiled into every target whose link closure has opencv_features2d (cmake/precompiled_headers.cmake).
// Only ever included by a target's precompiled header: as a system header, so that GCC 12's
// false -Warray-bounds reports from libstdc++, silent in a normal include, stay silent here too.
#pragma once
#pragma GCC system_header
#include <opencv2/features2d.hpp>
